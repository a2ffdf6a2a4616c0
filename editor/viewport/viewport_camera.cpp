// The viewport's camera input: orbit, pan, dolly, and the fly keys.
#include <imgui.h>

#include "editor/viewport/viewport.hpp"

namespace grotto::editor {

void Viewport::camera_input(ImVec2 size) {
  Camera& camera = state_.camera;
  ImGuiIO& io = ImGui::GetIO();
  if (ImGui::IsMouseDragging(ImGuiMouseButton_Left) ||
      ImGui::IsMouseDragging(ImGuiMouseButton_Right)) {
    if (camera.is_fly)
      camera.orbit(io.MouseDelta.x * 0.25f, io.MouseDelta.y * 0.25f);
    else
      camera.orbit(io.MouseDelta.x * 0.4f, io.MouseDelta.y * 0.4f);
  }
  if (ImGui::IsMouseDragging(ImGuiMouseButton_Middle))
    camera.pan(io.MouseDelta.x, io.MouseDelta.y, size.y);
  if (io.MouseWheel != 0) camera.dolly(io.MouseWheel);
  if (camera.is_fly && !io.WantTextInput) {
    const float speed = (io.KeyShift ? 2000.0f : 500.0f) * io.DeltaTime;  // cm per second
    glm::vec3 move(0);
    if (ImGui::IsKeyDown('W')) move.z += speed;
    if (ImGui::IsKeyDown('S')) move.z -= speed;
    if (ImGui::IsKeyDown('D')) move.x += speed;
    if (ImGui::IsKeyDown('A')) move.x -= speed;
    if (ImGui::IsKeyDown('E')) move.y += speed;
    if (ImGui::IsKeyDown('Q')) move.y -= speed;
    camera.fly(move);
  }
}

}  // namespace grotto::editor
