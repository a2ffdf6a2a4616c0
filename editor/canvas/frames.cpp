#include "editor/canvas/frames.hpp"

#include <imgui_stdlib.h>

#include <algorithm>
#include <cmath>

#include "editor/model/commands.hpp"

namespace grotto::editor {
namespace {

constexpr const char* kFrameMenu = "frame_menu";
// The colours offered in a frame's menu (0xRRGGBB): muted, so node titles stay readable.
constexpr std::uint32_t kPalette[] = {0x3a6ea5, 0x4f8a4f, 0x8a6d3b, 0x8a3b3b, 0x6b4f8a, 0x5a5a5a};
constexpr float kFrameMargin = 30.0f;  // canvas units around the nodes a new frame holds

ImU32 with_alpha(std::uint32_t rgb, int alpha) {
  return IM_COL32((rgb >> 16) & 0xff, (rgb >> 8) & 0xff, rgb & 0xff, alpha);
}

void frame_screen_rect(const CanvasState& s, const Frame& f, ImVec2& a, ImVec2& b) {
  a = canvas_to_screen(s, {static_cast<float>(f.x), static_cast<float>(f.y)});
  b = canvas_to_screen(s, {static_cast<float>(f.x + f.w), static_cast<float>(f.y + f.h)});
}

bool is_inside(ImVec2 p, ImVec2 a, ImVec2 b) {
  return p.x >= a.x && p.x <= b.x && p.y >= a.y && p.y <= b.y;
}

// The nodes whose whole rectangle lies inside frame `f`: they move with it.
std::vector<std::string> nodes_inside(const CanvasState& s, const graph::Graph& g, const Frame& f) {
  ImVec2 fa, fb;
  frame_screen_rect(s, f, fa, fb);
  std::vector<std::string> ids;
  for (const auto& [id, n] : g.nodes()) {
    ImVec2 a, b;
    node_rect(s, g, id, a, b);
    if (is_inside(a, fa, fb) && is_inside(b, fa, fb)) ids.push_back(id);
  }
  return ids;
}

}  // namespace

int frame_title_at(const CanvasState& s, const Document& doc, ImVec2 mouse) {
  if (!doc.scope().empty()) return -1;
  const auto& frames = doc.layout().frames;
  for (int i = static_cast<int>(frames.size()) - 1; i >= 0; --i) {
    ImVec2 a, b;
    frame_screen_rect(s, frames[i], a, b);
    if (is_inside(mouse, a, {b.x, a.y + kFrameTitleHeight * s.zoom})) return i;
  }
  return -1;
}

bool press_frame(Document& doc, CanvasState& s, ImVec2 mouse, bool is_double_click) {
  if (!doc.scope().empty()) return false;
  const auto& frames = doc.layout().frames;
  for (int i = static_cast<int>(frames.size()) - 1; i >= 0; --i) {
    ImVec2 a, b;
    frame_screen_rect(s, frames[i], a, b);
    const float grip = kFrameGrip * s.zoom;
    if (is_inside(mouse, {b.x - grip, b.y - grip}, b)) {
      s.frame = i;
      s.drag = CanvasState::Drag::kFrameResize;
      return true;
    }
  }
  const int i = frame_title_at(s, doc, mouse);
  if (i < 0) return false;
  s.frame = i;
  if (is_double_click) {
    open_frame_menu(s, doc, i);
    return true;
  }
  s.frame_nodes = nodes_inside(s, doc.shown(), frames[i]);
  s.drag = CanvasState::Drag::kFrameMove;
  return true;
}

void drag_frame(Document& doc, CanvasState& s) {
  const ImGuiIO& io = ImGui::GetIO();
  const auto index = static_cast<std::size_t>(s.frame);
  if (s.frame >= 0 && index < doc.layout().frames.size()) {
    if (s.drag == CanvasState::Drag::kFrameMove && (io.MouseDelta.x != 0 || io.MouseDelta.y != 0)) {
      if (auto st = move_frame(doc, index, s.frame_nodes, io.MouseDelta.x / s.zoom,
                               io.MouseDelta.y / s.zoom, "frame");
          !st)
        s.message = st.error().to_string();
    } else if (s.drag == CanvasState::Drag::kFrameResize &&
               (io.MouseDelta.x != 0 || io.MouseDelta.y != 0)) {
      const Frame& f = doc.layout().frames[index];
      (void)resize_frame(doc, index, f.w + io.MouseDelta.x / s.zoom, f.h + io.MouseDelta.y / s.zoom,
                         "frame-size");
    }
  }
  if (!ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
    doc.end_coalescing();
    s.frame_nodes.clear();
    s.drag = CanvasState::Drag::kNone;
  }
}

void draw_frames(ImDrawList* dl, CanvasState& s, const Document& doc) {
  if (!doc.scope().empty()) return;
  const auto& frames = doc.layout().frames;
  ImFont* font = ImGui::GetFont();
  const float fs = ImGui::GetFontSize() * std::clamp(s.zoom, 0.6f, 1.6f);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const Frame& f = frames[i];
    ImVec2 a, b;
    frame_screen_rect(s, f, a, b);
    const float z = s.zoom, title_b = a.y + kFrameTitleHeight * z;
    dl->AddRectFilled(a, b, with_alpha(f.rgb, 55), 6.0f * z);
    dl->AddRectFilled(a, {b.x, title_b}, with_alpha(f.rgb, 200), 6.0f * z,
                      ImDrawFlags_RoundCornersTop);
    const bool is_selected = s.frame == static_cast<int>(i);
    dl->AddRect(a, b, is_selected ? IM_COL32(255, 200, 60, 255) : with_alpha(f.rgb, 230), 6.0f * z,
                0, is_selected ? 2.5f : 1.5f);
    dl->PushClipRect(a, {b.x - 6 * z, title_b}, true);
    dl->AddText(font, fs, {a.x + 8 * z, a.y + (kFrameTitleHeight * z - fs) * 0.5f},
                IM_COL32(240, 240, 240, 255), f.title.empty() ? "(untitled)" : f.title.c_str());
    dl->PopClipRect();
    const float grip = kFrameGrip * z;
    dl->AddTriangleFilled({b.x - grip, b.y - 2}, {b.x - 2, b.y - grip}, {b.x - 2, b.y - 2},
                          with_alpha(f.rgb, 255));
    const std::string key = "frame/" + std::to_string(i);
    s.item_rects[key + "/title"] = {a.x, a.y, b.x, title_b};
    s.item_rects[key + "/corner"] = {b.x - grip, b.y - grip, b.x, b.y};
  }
}

void open_frame_menu(CanvasState& s, const Document& doc, int index) {
  if (index < 0 || static_cast<std::size_t>(index) >= doc.layout().frames.size()) return;
  s.frame_menu = index;
  s.frame = index;
  s.frame_title = doc.layout().frames[index].title;
  s.is_frame_menu_requested = true;
}

void draw_frame_menu(Document& doc, CanvasState& s) {
  if (s.is_frame_menu_requested) {
    ImGui::OpenPopup(kFrameMenu);
    s.is_frame_menu_requested = false;
  }
  if (!ImGui::BeginPopup(kFrameMenu)) return;
  const auto index = static_cast<std::size_t>(s.frame_menu);
  if (s.frame_menu < 0 || index >= doc.layout().frames.size()) {
    ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
    return;
  }
  const Frame frame = doc.layout().frames[index];
  ImGui::TextDisabled("Comment frame");
  if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
  ImGui::SetNextItemWidth(240);
  const bool is_enter =
      ImGui::InputText("##frame_title", &s.frame_title, ImGuiInputTextFlags_EnterReturnsTrue);
  if (is_enter || ImGui::IsItemDeactivatedAfterEdit()) {
    if (auto st = edit_frame(doc, index, s.frame_title, frame.rgb); !st)
      s.message = st.error().to_string();
    if (is_enter) ImGui::CloseCurrentPopup();
  }
  for (std::size_t c = 0; c < std::size(kPalette); ++c) {
    if (c) ImGui::SameLine();
    const std::uint32_t rgb = kPalette[c];
    ImGui::PushID(static_cast<int>(c));
    const ImVec4 col = ImGui::ColorConvertU32ToFloat4(with_alpha(rgb, 255));
    if (ImGui::ColorButton("##colour", col, ImGuiColorEditFlags_NoTooltip, {22, 22}))
      (void)edit_frame(doc, index, frame.title, rgb);
    const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
    s.item_rects["frame_menu/colour" + std::to_string(c)] = {a.x, a.y, b.x, b.y};
    ImGui::PopID();
  }
  if (ImGui::MenuItem("Delete frame (its nodes stay)")) {
    (void)remove_frame(doc, index);
    s.frame = -1;
    ImGui::CloseCurrentPopup();
  }
  ImGui::EndPopup();
}

void frame_selection(Document& doc, CanvasState& s, ImVec2 at) {
  if (!doc.scope().empty()) {
    s.message = "comment frames are kept at the top level; leave the group first";
    return;
  }
  const graph::Graph& g = doc.shown();
  Frame f;
  f.title = "Frame";
  f.x = at.x;
  f.y = at.y;
  float x0 = 1e30f, y0 = 1e30f, x1 = -1e30f, y1 = -1e30f;
  for (const auto& id : doc.selection()) {
    if (!g.find_node(id)) continue;
    ImVec2 a, b;
    node_rect(s, g, id, a, b);
    const ImVec2 ca = screen_to_canvas(s, a), cb = screen_to_canvas(s, b);
    x0 = std::min(x0, ca.x);
    y0 = std::min(y0, ca.y);
    x1 = std::max(x1, cb.x);
    y1 = std::max(y1, cb.y);
  }
  if (x0 <= x1) {
    f.x = x0 - kFrameMargin;
    f.y = y0 - kFrameMargin - kFrameTitleHeight;
    f.w = x1 - x0 + 2 * kFrameMargin;
    f.h = y1 - y0 + 2 * kFrameMargin + kFrameTitleHeight;
  }
  auto index = add_frame(doc, f);
  if (!index) {
    s.message = index.error().to_string();
    return;
  }
  s.frame = static_cast<int>(index.value());
  open_frame_menu(s, doc, s.frame);  // name it at once
}

}  // namespace grotto::editor
