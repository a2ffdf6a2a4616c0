// A headless Dear ImGui context for the canvas and inspector tests: a display size, a built font
// atlas and a key map, configured as the editor configures its own (configure_editor_io). No
// window, no GL, no backend (STYLE.md section 9).
#pragma once

#include <imgui.h>

#include "editor/canvas/canvas.hpp"
#include "editor/canvas/number_field.hpp"

namespace grotto::editor::tests {

// Keys are numbered 300 + ImGuiKey_*: io.KeysDown[io.KeyMap[ImGuiKey_A]] presses A.
inline ImGuiContext* make_test_imgui_context(ImVec2 display_size) {
  ImGuiContext* ctx = ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize = display_size;
  io.DeltaTime = 1.0f / 60.0f;
  io.IniFilename = nullptr;
  configure_editor_io(io);
  unsigned char* pixels = nullptr;
  int w = 0, h = 0;
  io.Fonts->GetTexDataAsRGBA32(&pixels, &w, &h);  // builds the atlas
  for (int k = 0; k < ImGuiKey_COUNT; ++k) io.KeyMap[k] = 300 + k;
  return ctx;
}

// One frame drawing only the inspector of state.active_node, in a 500x800 window.
inline void inspector_frame(Document& doc, CanvasState& state) {
  ImGui::NewFrame();
  ImGui::SetNextWindowPos({0, 0});
  ImGui::SetNextWindowSize({500, 800});
  ImGui::Begin("inspector");
  draw_inspector(doc, state);
  ImGui::End();
  ImGui::Render();
}

}  // namespace grotto::editor::tests
