// The viewport's toolbar: shading, overlays, navmesh toggle, fly camera, framing, counts, and
// the navigation and stale lines under it.
#include <imgui.h>

#include "editor/viewport/viewport.hpp"

namespace grotto::editor {

void Viewport::draw_toolbar(bool is_busy) {
  ViewportState& s = state_;
  int mode = static_cast<int>(s.options.shade);
  ImGui::SetNextItemWidth(110);
  ImGui::Combo("##shade", &mode, "shaded\0normals\0UV checker\0");
  s.options.shade = static_cast<ShadeMode>(mode);
  ImGui::SameLine();
  ImGui::Checkbox("wireframe", &s.options.is_wireframe);
  ImGui::SameLine();
  auto keep_rect = [&](const char* name) {
    s.toggle_rects[name] = {ImGui::GetItemRectMin().x, ImGui::GetItemRectMin().y,
                            ImGui::GetItemRectMax().x, ImGui::GetItemRectMax().y};
  };
  ImGui::Checkbox("curve", &s.options.is_curve_shown);
  keep_rect("viewport.curve");
  ImGui::SameLine();
  ImGui::Checkbox("navmesh", &s.is_nav_shown);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip(
        "Can a 40 cm agent walk the cave? Draws the navmesh, the paths between "
        "the passage ends and where the walk is blocked (as `grotto check`)");
  keep_rect("viewport.navmesh");
  ImGui::SameLine();
  bool is_fly = s.camera.is_fly;
  if (ImGui::Checkbox("fly (WASD)", &is_fly)) s.camera.set_fly(is_fly);
  ImGui::SameLine();
  if (ImGui::Button("frame") && !scene_.is_empty)
    s.camera.frame(scene_.bounds_min, scene_.bounds_max);
  ImGui::SameLine();
  ImGui::TextDisabled("%zu tris, %zu inst%s", scene_.triangle_count, scene_.instance_count,
                      is_busy ? "  | evaluating..." : "");
  if (s.is_nav_shown) {
    const bool is_ok = nav_.is_passable && nav_.error.empty();
    ImGui::TextColored(is_ok ? ImVec4{0.4f, 0.95f, 0.45f, 1.0f} : ImVec4{1.0f, 0.4f, 0.35f, 1.0f},
                       "navigation: %s",
                       nav_.has_result ? nav_.summary.c_str()
                       : is_busy       ? "evaluating..."
                                 : "not checked (the graph needs an export node and a Spline)");
  }
  if (is_stale()) {
    ImGui::TextColored({1.0f, 0.55f, 0.3f, 1.0f}, "stale: last good cave shown; %s",
                       stale_reason_.c_str());
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", stale_reason_.c_str());
  }
}

}  // namespace grotto::editor
