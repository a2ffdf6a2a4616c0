// Dragging a control point or tangent handle: on the plane facing the camera through the
// handle, or along one axis (X, Y, Z keys). Each drag is one undo step (coalesced set_param).
#include <imgui.h>

#include <cmath>

#include <glm/geometric.hpp>

#include "editor/model/commands.hpp"
#include "editor/viewport/viewport.hpp"
#include "editor/viewport/viewport_detail.hpp"

namespace grotto::editor {

using viewport_detail::kTangentHandle;
using viewport_detail::to_glm;

void Viewport::start_drag(Document& doc, const Handle& hit, PickedPoint& picked, ImVec2 mouse,
                          ImVec2 size) {
  ViewportState& s = state_;
  if (!hit.is_tangent) picked = {hit.table.node, hit.row};
  s.drag_node = hit.table.node;
  s.drag_param = hit.table.param;
  s.drag_row = hit.row;
  s.is_drag_tangent = hit.is_tangent;
  s.drag_start_world = hit.world;
  s.drag_plane_normal = s.camera.forward();
  const Ray ray = pixel_ray(s.camera, mouse.x, mouse.y, size.x, size.y);
  const float t = glm::dot(hit.world - ray.origin, s.drag_plane_normal) /
                  glm::dot(ray.direction, s.drag_plane_normal);
  s.drag_grab_offset = hit.world - (ray.origin + ray.direction * t);
  s.axis = -1;
  doc.selection() = {s.drag_node};
}

void Viewport::update_drag(Document& doc, ImVec2 mouse, ImVec2 origin, ImVec2 size) {
  ViewportState& s = state_;
  const ImGuiIO& io = ImGui::GetIO();
  if (ImGui::IsKeyPressed('X', false)) s.axis = s.axis == 0 ? -1 : 0;
  if (ImGui::IsKeyPressed('Y', false)) s.axis = s.axis == 1 ? -1 : 1;
  if (ImGui::IsKeyPressed('Z', false) && !io.KeyCtrl) s.axis = s.axis == 2 ? -1 : 2;
  const Ray ray = pixel_ray(s.camera, mouse.x, mouse.y, size.x, size.y);
  const float denom = glm::dot(ray.direction, s.drag_plane_normal);
  const auto* node = doc.graph().find_node(s.drag_node);
  if (node && std::fabs(denom) > 1e-6f) {
    const float t = glm::dot(s.drag_start_world - ray.origin, s.drag_plane_normal) / denom;
    glm::vec3 target = ray.origin + ray.direction * t + s.drag_grab_offset;
    if (s.axis >= 0) {
      glm::vec3 axis(0);
      axis[s.axis] = 1;
      target = s.drag_start_world + axis * glm::dot(target - s.drag_start_world, axis);
      const ImU32 axis_col = s.axis == 0   ? IM_COL32(230, 70, 70, 255)
                             : s.axis == 1 ? IM_COL32(70, 230, 70, 255)
                                           : IM_COL32(70, 120, 230, 255);
      ImGui::GetWindowDrawList()->AddText({origin.x + 8, origin.y + size.y - 20}, axis_col,
                                          s.axis == 0   ? "constrained to X"
                                          : s.axis == 1 ? "constrained to Y"
                                                        : "constrained to Z");
    }
    graph::Table table = std::get<graph::Table>(node->params.at(s.drag_param));
    const auto& decl = *doc.graph().decl(*node).find_param(s.drag_param);
    if (s.drag_row < static_cast<int>(table.rows.size())) {
      auto& row = table.rows[s.drag_row];
      const int pc = decl.column_index("position"), tc = decl.column_index("tangent");
      if (s.is_drag_tangent && tc >= 0) {
        const glm::vec3 p = to_glm(std::get<graph::Vec3>(row[pc]));
        const glm::vec3 tan = (target - p) / kTangentHandle;
        row[tc] = graph::Vec3{tan.x, tan.y, tan.z};
      } else {
        row[pc] = graph::Vec3{std::round(target.x), std::round(target.y), std::round(target.z)};
      }
      if (auto st = set_param(doc, s.drag_node, s.drag_param, std::move(table),
                              coalesce_key_for(s.drag_node, s.drag_param));
          !st)
        s.message = st.error().to_string();
    }
  }
  if (!ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
    s.drag_node.clear();
    doc.end_coalescing();
  }
}

}  // namespace grotto::editor
