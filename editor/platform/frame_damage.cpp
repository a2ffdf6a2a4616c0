#include "editor/platform/frame_damage.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace grotto::editor {

ScreenRect united(const ScreenRect& a, const ScreenRect& b) {
  if (a.is_empty()) return b;
  if (b.is_empty()) return a;
  return {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1),
          std::max(a.y1, b.y1)};
}

ScreenRect intersected(const ScreenRect& a, const ScreenRect& b) {
  const ScreenRect r{std::max(a.x0, b.x0), std::max(a.y0, b.y0), std::min(a.x1, b.x1),
                     std::min(a.y1, b.y1)};
  return r.is_empty() ? ScreenRect{} : r;
}

ScreenRect whole_pixels(const ScreenRect& r) {
  if (r.is_empty()) return {};
  return {std::floor(r.x0), std::floor(r.y0), std::ceil(r.x1), std::ceil(r.y1)};
}

namespace {

ScreenRect clip_of(const ImVec4& c) { return {c.x, c.y, c.z, c.w}; }

ScreenRect box_of(std::initializer_list<ImVec2> points) {
  ScreenRect r{std::numeric_limits<float>::max(), std::numeric_limits<float>::max(),
               std::numeric_limits<float>::lowest(), std::numeric_limits<float>::lowest()};
  for (const ImVec2& p : points) {
    r.x0 = std::min(r.x0, p.x), r.y0 = std::min(r.y0, p.y);
    r.x1 = std::max(r.x1, p.x), r.y1 = std::max(r.y1, p.y);
  }
  return whole_pixels(r);
}

bool same_vertex(const ImDrawVert& a, const ImDrawVert& b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

template <typename T>
bool same_array(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

}  // namespace

bool FrameDamage::Command::is_same_state(const Command& o) const {
  return std::memcmp(clip, o.clip, sizeof clip) == 0 && texture == o.texture &&
         callback == o.callback && callback_data == o.callback_data;
}

void FrameDamage::copy(const ImDrawList& from, List& to, const ScreenRect& display) {
  to.vertices.assign(from.VtxBuffer.begin(), from.VtxBuffer.end());
  to.indices.assign(from.IdxBuffer.begin(), from.IdxBuffer.end());
  to.commands.clear();
  to.bounds = {};
  for (const ImDrawCmd& c : from.CmdBuffer) {
    Command k;
    std::memset(&k, 0, sizeof k);  // padding too: commands are compared byte for byte
    k.clip[0] = c.ClipRect.x, k.clip[1] = c.ClipRect.y, k.clip[2] = c.ClipRect.z,
    k.clip[3] = c.ClipRect.w;
    k.texture = reinterpret_cast<const void*>(c.TextureId);
    k.vertex_offset = c.VtxOffset, k.index_offset = c.IdxOffset, k.index_count = c.ElemCount;
    k.callback = reinterpret_cast<const void*>(c.UserCallback);
    k.callback_data = c.UserCallbackData;
    to.commands.push_back(k);
    // Where the list can draw: each command's vertices within its clip rectangle (a window's
    // first command is clipped to the whole display, though it draws only the window's frame),
    // and a draw callback's whole clip rectangle.
    const ScreenRect clip = intersected(clip_of(c.ClipRect), display);
    if (c.UserCallback) {
      to.bounds = united(to.bounds, clip);
      continue;
    }
    if (c.ElemCount == 0 || clip.is_empty()) continue;
    ScreenRect drawn;
    for (unsigned int i = c.IdxOffset; i + 2 < c.IdxOffset + c.ElemCount; i += 3)
      drawn = united(drawn, triangle_box(to, c.VtxOffset, i));
    to.bounds = united(to.bounds, intersected(drawn, clip));
  }
}

ScreenRect FrameDamage::triangle_box(const List& list, unsigned int vertex_offset,
                                     unsigned int first_index) {
  const auto at = [&](unsigned int k) {
    return list.vertices[vertex_offset + list.indices[first_index + k]].pos;
  };
  return box_of({at(0), at(1), at(2)});
}

bool FrameDamage::is_same(const List& a, const List& b) {
  return same_array(a.vertices, b.vertices) && same_array(a.indices, b.indices) &&
         same_array(a.commands, b.commands);
}

// The triangles of `list`, in drawing order with their draw state, and its draw callbacks: a
// triangle that uses none of the changed vertices (those in [first_changed, end_changed)) is
// kept in `steps` under vertex names shared by both frames (a prefix vertex by its index, a
// suffix vertex by its distance from the end); the others, and what they cover, go to `area`.
void FrameDamage::walk(const List& list, std::size_t first_changed, std::size_t end_changed,
                       const ScreenRect& display, std::vector<Step>& steps, ScreenRect& area) {
  const std::size_t n = list.vertices.size();
  constexpr std::int64_t kSuffix = std::int64_t{1} << 40;
  const auto name = [&](std::size_t v) -> std::int64_t {
    if (v < first_changed) return static_cast<std::int64_t>(v);
    if (v >= end_changed) return kSuffix + static_cast<std::int64_t>(n - v);
    return -1;
  };
  steps.clear();
  for (std::size_t c = 0; c < list.commands.size(); ++c) {
    const Command& k = list.commands[c];
    if (k.callback) {
      steps.push_back({-2, -2, -2, c});
      continue;
    }
    const ScreenRect clip = intersected({k.clip[0], k.clip[1], k.clip[2], k.clip[3]}, display);
    for (unsigned int i = k.index_offset; i + 2 < k.index_offset + k.index_count; i += 3) {
      const std::int64_t a = name(k.vertex_offset + list.indices[i]),
                         b = name(k.vertex_offset + list.indices[i + 1]),
                         d = name(k.vertex_offset + list.indices[i + 2]);
      if (a < 0 || b < 0 || d < 0)
        area = united(area, intersected(triangle_box(list, k.vertex_offset, i), clip));
      else
        steps.push_back({a, b, d, c});
    }
  }
}

bool FrameDamage::changed_part(const List& before, const List& now, const ScreenRect& display,
                               ScreenRect& area) {
  const std::size_t n0 = before.vertices.size(), n1 = now.vertices.size(), m = std::min(n0, n1);
  std::size_t prefix = 0, suffix = 0;
  while (prefix < m && same_vertex(before.vertices[prefix], now.vertices[prefix])) ++prefix;
  while (suffix < m - prefix &&
         same_vertex(before.vertices[n0 - 1 - suffix], now.vertices[n1 - 1 - suffix]))
    ++suffix;
  walk(before, prefix, n0 - suffix, display, steps_before_, area);
  walk(now, prefix, n1 - suffix, display, steps_now_, area);
  if (steps_before_.size() != steps_now_.size()) return false;
  for (std::size_t i = 0; i < steps_now_.size(); ++i) {
    const Step &a = steps_before_[i], &b = steps_now_[i];
    if (a.a != b.a || a.b != b.b || a.c != b.c ||
        !before.commands[a.command].is_same_state(now.commands[b.command]))
      return false;
  }
  return true;
}

std::vector<ScreenRect> FrameDamage::update(const ImDrawData& data, const std::vector<ScreenRect>& extra) {
  const ScreenRect display{data.DisplayPos.x, data.DisplayPos.y,
                           data.DisplayPos.x + data.DisplaySize.x,
                           data.DisplayPos.y + data.DisplaySize.y};
  const bool is_same_display =
      is_valid_ && data.DisplaySize.x == display_size_.x && data.DisplaySize.y == display_size_.y;
  std::vector<ScreenRect> changed;
  const std::size_t count = static_cast<std::size_t>(std::max(data.CmdListsCount, 0));
  for (std::size_t i = 0; i < count; ++i) {
    if (i == lists_.size()) lists_.emplace_back();
    List& kept = lists_[i];
    copy(*data.CmdLists[i], scratch_, display);
    if (!is_same(scratch_, kept)) {
      // Only the triangles that changed, where the rest are drawn the same, in the same order;
      // else all the list covered and covers.
      ScreenRect part;
      if (changed_part(kept, scratch_, display, part)) {
        add_rect(changed, part);
      } else {
        add_rect(changed, kept.bounds);
        add_rect(changed, scratch_.bounds);
      }
    }
    std::swap(kept, scratch_);  // no allocation once the buffers have grown
  }
  // Lists that are gone (a popup closed): their pixels were drawn last frame.
  for (std::size_t i = count; i < lists_.size(); ++i) add_rect(changed, lists_[i].bounds);
  lists_.resize(count);
  for (const ScreenRect& r : extra) add_rect(changed, intersected(r, display));
  const bool is_whole = !is_same_display;
  display_size_ = data.DisplaySize;
  is_valid_ = true;
  if (is_whole) return {whole_pixels(display)};
  return changed;
}

void add_rect(std::vector<ScreenRect>& rects, const ScreenRect& rect) {
  ScreenRect r = whole_pixels(rect);
  if (r.is_empty()) return;
  // Merged with every rectangle it overlaps or touches (a union no bigger than the two apart).
  for (bool is_merged = true; is_merged;) {
    is_merged = false;
    for (std::size_t i = 0; i < rects.size(); ++i) {
      const ScreenRect u = united(rects[i], r);
      if (u.area() <= rects[i].area() + r.area()) {
        r = u;
        rects.erase(rects.begin() + static_cast<std::ptrdiff_t>(i));
        is_merged = true;
        break;
      }
    }
  }
  rects.push_back(r);
  // At most kMaxRects: merge the pair whose union adds the least area.
  while (rects.size() > kMaxRects) {
    std::size_t best_i = 0, best_j = 1;
    float best = std::numeric_limits<float>::max();
    for (std::size_t i = 0; i < rects.size(); ++i)
      for (std::size_t j = i + 1; j < rects.size(); ++j)
        if (const float waste = united(rects[i], rects[j]).area() - rects[i].area() -
                                rects[j].area();
            waste < best)
          best = waste, best_i = i, best_j = j;
    rects[best_i] = united(rects[best_i], rects[best_j]);
    rects.erase(rects.begin() + static_cast<std::ptrdiff_t>(best_j));
  }
}

void clip_draw_data(ImDrawData& data, const ScreenRect& rect) {
  for (int i = 0; i < data.CmdListsCount; ++i)
    for (ImDrawCmd& c : data.CmdLists[i]->CmdBuffer) {
      const ScreenRect r =
          intersected({c.ClipRect.x, c.ClipRect.y, c.ClipRect.z, c.ClipRect.w}, rect);
      // An empty clip rectangle (min at max) makes the backend skip the command.
      c.ClipRect = r.is_empty() ? ImVec4{rect.x0, rect.y0, rect.x0, rect.y0}
                                : ImVec4{r.x0, r.y0, r.x1, r.y1};
    }
}

}  // namespace grotto::editor
