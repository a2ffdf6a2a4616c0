#include "editor/platform/editor_window.hpp"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <algorithm>

#include "editor/platform/draw_callbacks.hpp"
#include "editor/platform/gl.hpp"

namespace grotto::editor {

EditorWindow::EditorWindow(int width, int height, bool is_vsync, bool is_full_frames) {
  if (!glfwInit()) {
    error_ = "could not initialise GLFW (no display?)";
    return;
  }
  is_glfw_ = true;
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  window_ = glfwCreateWindow(width, height, "Grotto", nullptr, nullptr);
  if (!window_) {
    error_ = "could not open an OpenGL 3.3 core window";
    return;
  }
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(is_vsync ? 1 : 0);
  if (const char* missing = gl::load(glfwGetProcAddress)) {
    error_ = std::string("OpenGL function ") + missing + " is missing";
    return;
  }
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForOpenGL(window_, false);  // WindowEvents installs the callbacks
  ImGui_ImplOpenGL3_Init("#version 330 core");
  is_imgui_ = true;
  events_ = std::make_unique<WindowEvents>(window_);
  if (!is_full_frames) copy_sub_buffer_ = sub_buffer_copy(window_);
}

EditorWindow::~EditorWindow() {
  events_.reset();
  if (is_imgui_) {
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
  }
  if (window_) glfwDestroyWindow(window_);
  if (is_glfw_) glfwTerminate();
}

bool EditorWindow::is_close_requested() const { return glfwWindowShouldClose(window_); }

void EditorWindow::poll_events() { glfwPollEvents(); }

bool EditorWindow::take_close_request() {
  if (!glfwWindowShouldClose(window_)) return false;
  glfwSetWindowShouldClose(window_, GLFW_FALSE);
  return true;
}

void EditorWindow::begin_frame(int& width, int& height) {
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  if (double x = 0, y = 0; events_->take_button_cursor(x, y))
    ImGui::GetIO().MousePos = {static_cast<float>(x), static_cast<float>(y)};
  ImGui::NewFrame();
  glfwGetFramebufferSize(window_, &width, &height);
}

void EditorWindow::end_frame(int width, int height, const std::vector<ScreenRect>& changed,
                             bool is_whole) {
  ImGui::Render();
  ImDrawData* const data = ImGui::GetDrawData();
  gl::Viewport(0, 0, width, height);
  // The window background's colour: the panels draw none of their own (editor/app/app.cpp).
  const ImVec4 bg = ImGui::GetStyle().Colors[ImGuiCol_WindowBg];
  auto draw_whole = [&] {
    gl::ClearColor(bg.x, bg.y, bg.z, 1.0f);
    gl::Clear(GL_COLOR_BUFFER_BIT);
    ImGui_ImplOpenGL3_RenderDrawData(data);
  };
  if (!is_partial()) {
    draw_whole();
    return;
  }
  // Pixels shown before an expose may be gone from the screen: show the whole frame again.
  if (events_->take_exposed()) damage_.invalidate();
  redrawn_ = damage_.update(*data, changed);
  const float window_area = data->DisplaySize.x * data->DisplaySize.y;
  float area = 0;
  for (const ScreenRect& r : redrawn_) area += r.area();
  redrawn_fraction_ = window_area > 0 ? std::min(1.0, double(area) / window_area) : 0;
  if (is_whole) {
    draw_whole();  // swap() still shows only redrawn_
    return;
  }
  // Each rectangle is drawn with every command clipped to it, from the frame's own clip
  // rectangles each time.
  std::vector<ImVec4> clips;
  for (int i = 0; i < data->CmdListsCount; ++i)
    for (const ImDrawCmd& c : data->CmdLists[i]->CmdBuffer) clips.push_back(c.ClipRect);
  for (const ScreenRect& rect : redrawn_) {
    std::size_t k = 0;
    for (int i = 0; i < data->CmdListsCount; ++i)
      for (ImDrawCmd& c : data->CmdLists[i]->CmdBuffer) c.ClipRect = clips[k++];
    clip_draw_data(*data, rect);
    const gl::PixelRect r = gl::framebuffer_rect({rect.x0, rect.y0, rect.x1, rect.y1});
    gl::Enable(GL_SCISSOR_TEST);
    gl::Scissor(r.x, r.y, r.width, r.height);
    gl::ClearColor(bg.x, bg.y, bg.z, 1.0f);  // a draw callback may have set another
    gl::Clear(GL_COLOR_BUFFER_BIT);
    gl::Disable(GL_SCISSOR_TEST);
    ImGui_ImplOpenGL3_RenderDrawData(data);
  }
}

void EditorWindow::swap() {
  if (!is_partial()) {
    glfwSwapBuffers(window_);
    return;
  }
  for (const ScreenRect& rect : redrawn_) {
    const gl::PixelRect r = gl::framebuffer_rect({rect.x0, rect.y0, rect.x1, rect.y1});
    copy_sub_buffer_(r.x, r.y, r.width, r.height);
  }
}

}  // namespace grotto::editor
