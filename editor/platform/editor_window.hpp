// The editor's window: GLFW, an OpenGL 3.3 core context with editor/platform/gl.hpp loaded, the
// Dear ImGui context and its GLFW and OpenGL3 backends, and the window's input (WindowEvents).
// With window_events.cpp, the only GLFW code.
#pragma once

#include <memory>
#include <string>

#include "editor/platform/window_events.hpp"

struct GLFWwindow;

namespace grotto::editor {

class EditorWindow {
 public:
  // Opens a `width` x `height` window titled "Grotto" (swap interval 1 when `is_vsync`). On
  // failure ok() is false and error() says why (no display, no OpenGL 3.3, a missing function).
  EditorWindow(int width, int height, bool is_vsync);
  ~EditorWindow();
  EditorWindow(const EditorWindow&) = delete;
  EditorWindow& operator=(const EditorWindow&) = delete;

  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }
  WindowEvents& events() { return *events_; }
  // The window's close button was pressed; take_close_request() also clears the request (the
  // window stays open until the editor quits).
  bool is_close_requested() const;
  bool take_close_request();
  // Processes pending events without waiting and without WindowEvents' frame logic (for
  // --screenshot, which draws frames back to back).
  void poll_events();
  // Starts an ImGui frame; `width` and `height` get the framebuffer's size in pixels.
  void begin_frame(int& width, int& height);
  // Renders the ImGui frame into the framebuffer (not yet shown: see swap()).
  void end_frame(int width, int height);
  void swap();

 private:
  std::string error_;
  bool is_glfw_ = false, is_imgui_ = false;
  GLFWwindow* window_ = nullptr;
  std::unique_ptr<WindowEvents> events_;
};

}  // namespace grotto::editor
