#include "editor/canvas/minimap.hpp"

#include <algorithm>

#include "editor/canvas/reroutes.hpp"

namespace grotto::editor {
namespace {

constexpr float kMaxWidth = 220.0f, kMaxHeight = 150.0f, kInset = 10.0f;  // screen pixels
constexpr float kMinCanvasWidth = 240.0f, kMinCanvasHeight = 160.0f;  // smaller: no map

ImVec2 to_map(const CanvasState& s, ImVec2 c) {
  return {s.minimap_min.x + (c.x - s.minimap_canvas_min.x) * s.minimap_scale,
          s.minimap_min.y + (c.y - s.minimap_canvas_min.y) * s.minimap_scale};
}

}  // namespace

bool is_on_minimap(const CanvasState& s, ImVec2 m) {
  return s.minimap_scale > 0 && m.x >= s.minimap_min.x && m.x <= s.minimap_max.x &&
         m.y >= s.minimap_min.y && m.y <= s.minimap_max.y;
}

void drag_minimap(CanvasState& s, ImVec2 mouse) {
  if (s.minimap_scale > 0) {
    const ImVec2 c{s.minimap_canvas_min.x + (mouse.x - s.minimap_min.x) / s.minimap_scale,
                   s.minimap_canvas_min.y + (mouse.y - s.minimap_min.y) / s.minimap_scale};
    s.pan = {s.size.x * 0.5f - c.x * s.zoom, s.size.y * 0.5f - c.y * s.zoom};
  }
  if (!ImGui::IsMouseDown(ImGuiMouseButton_Left)) s.drag = CanvasState::Drag::kNone;
}

void draw_minimap(ImDrawList* dl, CanvasState& s, const Document& doc) {
  const graph::Graph& g = doc.shown();
  // Bounds of the graph, in canvas units.
  ImVec2 lo{1e30f, 1e30f}, hi{-1e30f, -1e30f};
  auto grow = [&](ImVec2 a, ImVec2 b) {
    lo = {std::min(lo.x, a.x), std::min(lo.y, a.y)};
    hi = {std::max(hi.x, b.x), std::max(hi.y, b.y)};
  };
  std::vector<std::pair<ImVec2, ImVec2>> nodes;
  for (const auto& [id, n] : g.nodes()) {
    ImVec2 a, b;
    node_rect(s, g, id, a, b);
    nodes.emplace_back(screen_to_canvas(s, a), screen_to_canvas(s, b));
    grow(nodes.back().first, nodes.back().second);
  }
  for (const auto& f : shown_layout(doc).frames)
    grow({static_cast<float>(f.x), static_cast<float>(f.y)},
         {static_cast<float>(f.x + f.w), static_cast<float>(f.y + f.h)});
  const ImVec2 view_lo = screen_to_canvas(s, s.origin);
  const ImVec2 view_hi = screen_to_canvas(s, {s.origin.x + s.size.x, s.origin.y + s.size.y});
  const bool is_all_visible =
      lo.x >= view_lo.x && lo.y >= view_lo.y && hi.x <= view_hi.x && hi.y <= view_hi.y;
  // While the map is dragged it keeps its scale and place: the point under the mouse must not
  // move as the view (part of what the map shows) does.
  const bool is_frozen = s.drag == CanvasState::Drag::kMinimap && s.minimap_scale > 0;
  if (!is_frozen) {
    if (nodes.empty() || is_all_visible || s.size.x < kMinCanvasWidth ||
        s.size.y < kMinCanvasHeight) {
      s.minimap_scale = 0;
      return;
    }
    grow(view_lo, view_hi);  // the map shows the visible area too
    // At most a third of the canvas each way.
    const float max_w = std::min(kMaxWidth, s.size.x / 3),
                max_h = std::min(kMaxHeight, s.size.y / 3);
    const float scale = std::min(max_w / (hi.x - lo.x), max_h / (hi.y - lo.y));
    const ImVec2 size{(hi.x - lo.x) * scale, (hi.y - lo.y) * scale};
    s.minimap_scale = scale;
    s.minimap_canvas_min = lo;
    s.minimap_max = {s.origin.x + s.size.x - kInset, s.origin.y + s.size.y - kInset};
    s.minimap_min = {s.minimap_max.x - size.x, s.minimap_max.y - size.y};
  }
  dl->AddRectFilled({s.minimap_min.x - 4, s.minimap_min.y - 4},
                    {s.minimap_max.x + 4, s.minimap_max.y + 4}, IM_COL32(18, 19, 22, 225), 4.0f);
  dl->PushClipRect({s.minimap_min.x - 4, s.minimap_min.y - 4},
                   {s.minimap_max.x + 4, s.minimap_max.y + 4}, true);
  for (const auto& f : shown_layout(doc).frames)
    dl->AddRect(to_map(s, {static_cast<float>(f.x), static_cast<float>(f.y)}),
                to_map(s, {static_cast<float>(f.x + f.w), static_cast<float>(f.y + f.h)}),
                IM_COL32(140, 140, 150, 200));
  for (const auto& [a, b] : nodes) {
    const ImVec2 ma = to_map(s, a), mb = to_map(s, b);
    dl->AddRectFilled(ma, {std::max(mb.x, ma.x + 2), std::max(mb.y, ma.y + 2)},
                      IM_COL32(120, 150, 190, 255));
  }
  dl->AddRect(to_map(s, view_lo), to_map(s, view_hi), IM_COL32(255, 200, 60, 255), 0, 0, 1.5f);
  dl->PopClipRect();
  s.item_rects["minimap"] = {s.minimap_min.x, s.minimap_min.y, s.minimap_max.x, s.minimap_max.y};
}

}  // namespace grotto::editor
