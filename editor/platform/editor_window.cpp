#include "editor/platform/editor_window.hpp"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include "editor/platform/gl.hpp"

namespace grotto::editor {

EditorWindow::EditorWindow(int width, int height, bool is_vsync) {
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
  ImGui::NewFrame();
  glfwGetFramebufferSize(window_, &width, &height);
}

void EditorWindow::end_frame(int width, int height) {
  ImGui::Render();
  gl::Viewport(0, 0, width, height);
  // The window background's colour: the panels draw none of their own (editor/app/app.cpp).
  const ImVec4 bg = ImGui::GetStyle().Colors[ImGuiCol_WindowBg];
  gl::ClearColor(bg.x, bg.y, bg.z, 1.0f);
  gl::Clear(GL_COLOR_BUFFER_BIT);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

void EditorWindow::swap() { glfwSwapBuffers(window_); }

}  // namespace grotto::editor
