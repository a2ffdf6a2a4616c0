// The viewport's control points and tangent handles: where they are on screen, how big, which
// one the mouse picks, and drawing them.
#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "editor/viewport/viewport.hpp"
#include "editor/viewport/viewport_detail.hpp"

namespace grotto::editor {
namespace {

using viewport_detail::kTangentHandle;
using viewport_detail::to_glm;

float distance2(ImVec2 a, ImVec2 b) {
  return (a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y);
}

}  // namespace

std::vector<float> handle_radii(const std::vector<Handle>& handles, const std::string& selected) {
  std::vector<float> radii(handles.size(), 4.0f);
  std::vector<std::size_t> points;  // indices of the point handles, in table order per node
  for (std::size_t i = 0; i < handles.size(); ++i)
    if (!handles[i].is_tangent) points.push_back(i);
  for (std::size_t k = 0; k < points.size(); ++k) {
    const Handle& h = handles[points[k]];
    float nearest = 1e9f;
    for (const std::size_t j : {k - 1, k + 1}) {
      if (j >= points.size() || handles[points[j]].table.node != h.table.node) continue;
      nearest = std::min(nearest, std::sqrt(distance2(h.screen, handles[points[j]].screen)));
    }
    const float cap = h.table.node == selected ? 7.0f : 6.0f;
    radii[points[k]] = std::clamp(nearest / 3.0f, 2.0f, cap);
  }
  return radii;
}

const Handle* pick_handle(const std::vector<Handle>& handles, ImVec2 mouse,
                          const PickedPoint& picked) {
  constexpr float kReach2 = 100.0f;  // (10 px)^2
  const Handle* best = nullptr;
  float best_score = 1e30f;
  for (const auto& h : handles) {
    const float d2 = distance2(h.screen, mouse);
    if (d2 >= kReach2) continue;
    const float bonus = !h.is_tangent && picked.is(h.table.node, h.row) ? -2 * kReach2
                        : h.is_tangent                                  ? -kReach2
                                                                        : 0;
    if (d2 + bonus < best_score) best_score = d2 + bonus, best = &h;
  }
  return best;
}

std::vector<Handle> Viewport::draw_handles(const Document& doc, const std::string& selected_node,
                                           const PickedPoint& picked, ImVec2 origin, ImVec2 size) {
  const ViewportState& s = state_;
  ImDrawList* dl = ImGui::GetWindowDrawList();
  std::vector<Handle> handles;
  // Handles are shown with the guide curve (and while one is dragged), inside the viewport only.
  // They belong to top-level Spline nodes: while the canvas shows a group (whose edits and
  // selection are the group's), they are not offered.
  const bool is_handles_shown =
      doc.scope().empty() && (s.options.is_curve_shown || !s.drag_node.empty());
  dl->PushClipRect(origin, {origin.x + size.x, origin.y + size.y}, true);
  for (const auto& t :
       is_handles_shown ? control_tables(doc.graph()) : std::vector<ControlTable>{}) {
    const auto& value = doc.graph().find_node(t.node)->params.at(t.param);
    const auto& table = std::get<graph::Table>(value);
    const bool is_selected = t.node == selected_node;
    ImVec2 prev{};
    for (std::size_t r = 0; r < table.rows.size(); ++r) {
      const glm::vec3 p = to_glm(std::get<graph::Vec3>(table.rows[r][t.position_column]));
      float x, y;
      if (!project(s.camera, p, size.x, size.y, x, y)) continue;
      const ImVec2 sp{origin.x + x, origin.y + y};
      if (r > 0 && is_selected) dl->AddLine(prev, sp, IM_COL32(255, 200, 60, 90));
      prev = sp;
      handles.push_back({t, static_cast<int>(r), false, p, sp});
      if (t.tangent_column >= 0 && is_selected &&
          std::holds_alternative<graph::Vec3>(table.rows[r][t.tangent_column])) {
        const glm::vec3 tp =
            p + to_glm(std::get<graph::Vec3>(table.rows[r][t.tangent_column])) * kTangentHandle;
        float tx, ty;
        if (project(s.camera, tp, size.x, size.y, tx, ty)) {
          const ImVec2 tsp{origin.x + tx, origin.y + ty};
          dl->AddLine(sp, tsp, IM_COL32(120, 200, 255, 200), 1.5f);
          handles.push_back({t, static_cast<int>(r), true, tp, tsp});
        }
      }
    }
  }
  const std::vector<float> radii = handle_radii(handles, selected_node);
  for (std::size_t i = 0; i < handles.size(); ++i) {
    const Handle& h = handles[i];
    const bool is_dragged =
        h.table.node == s.drag_node && h.row == s.drag_row && h.is_tangent == s.is_drag_tangent;
    const bool is_picked = !h.is_tangent && picked.is(h.table.node, h.row);
    const ImU32 col = h.is_tangent                ? IM_COL32(120, 200, 255, 255)
                      : (is_dragged || is_picked) ? IM_COL32(255, 255, 255, 255)
                                                  : IM_COL32(255, 200, 60, 255);
    const float r = radii[i];
    if (h.is_tangent)
      dl->AddRectFilled({h.screen.x - r, h.screen.y - r}, {h.screen.x + r, h.screen.y + r}, col);
    else
      dl->AddCircleFilled(h.screen, r, col);
    if (is_picked) dl->AddCircle(h.screen, r + 4, IM_COL32(255, 255, 255, 220), 0, 1.5f);
  }
  dl->PopClipRect();
  return handles;
}

}  // namespace grotto::editor
