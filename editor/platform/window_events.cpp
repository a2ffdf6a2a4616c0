#include "editor/platform/window_events.hpp"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>

#include <cassert>

namespace grotto::editor {

WindowEvents::WindowEvents(GLFWwindow* window) : window_(window) {
  assert(window && !glfwGetWindowUserPointer(window) && "one WindowEvents per window");
  glfwSetWindowUserPointer(window, this);
  glfwSetKeyCallback(window, [](GLFWwindow* w, int key, int scancode, int action, int mods) {
    from(w)->on_key({key, scancode, action, mods});
  });
  glfwSetCharCallback(window, [](GLFWwindow* w, unsigned int c) { from(w)->on_char(c); });
  glfwSetMouseButtonCallback(window, [](GLFWwindow* w, int button, int action, int mods) {
    WindowEvents* self = from(w);
    self->has_event_ = true;
    // Ctrl+click: a Ctrl released in this batch is released after the click's frame.
    if (action == GLFW_PRESS) self->has_press_this_pump_ = true;
    if (self->has_cursor_) {
      self->has_button_ = true;
      self->button_x_ = self->cursor_x_;
      self->button_y_ = self->cursor_y_;
    }
    ImGui_ImplGlfw_MouseButtonCallback(w, button, action, mods);
  });
  glfwSetScrollCallback(window, [](GLFWwindow* w, double x, double y) {
    from(w)->has_event_ = true;
    ImGui_ImplGlfw_ScrollCallback(w, x, y);
  });
  glfwSetWindowFocusCallback(window, [](GLFWwindow* w, int focused) {
    from(w)->has_event_ = true;
    ImGui_ImplGlfw_WindowFocusCallback(w, focused);
  });
  glfwSetCursorEnterCallback(window, [](GLFWwindow* w, int entered) {
    from(w)->has_event_ = true;
    ImGui_ImplGlfw_CursorEnterCallback(w, entered);
  });
  // The 1.86 backend reads the cursor position itself each frame; note that it moved, and
  // where to (take_button_cursor).
  glfwSetCursorPosCallback(window, [](GLFWwindow* w, double x, double y) {
    WindowEvents* self = from(w);
    self->has_event_ = true;
    self->cursor_x_ = x;
    self->cursor_y_ = y;
    self->has_cursor_ = true;
  });
  glfwSetFramebufferSizeCallback(window,
                                 [](GLFWwindow* w, int, int) { from(w)->has_event_ = true; });
  glfwSetWindowRefreshCallback(window, [](GLFWwindow* w) {
    from(w)->has_event_ = true;
    from(w)->is_exposed_ = true;
  });
  glfwSetWindowCloseCallback(window, [](GLFWwindow* w) { from(w)->has_event_ = true; });
  glfwSetDropCallback(window, [](GLFWwindow* w, int count, const char** paths) {
    WindowEvents* self = from(w);
    self->has_event_ = true;
    for (int i = 0; i < count; ++i) self->dropped_.emplace_back(paths[i]);
  });
  glfwSetMonitorCallback(ImGui_ImplGlfw_MonitorCallback);
}

WindowEvents* WindowEvents::from(GLFWwindow* window) {
  return static_cast<WindowEvents*>(glfwGetWindowUserPointer(window));
}

void WindowEvents::on_key(const KeyEvent& e) {
  has_event_ = true;
  // After a key or mouse-button press, every key release of this pump waits for the next frame,
  // so that the frame sees the press with the modifiers held with it (xdotool's ctrl+z releases
  // Ctrl first, and Ctrl may have been pressed a frame earlier).
  if ((e.action == GLFW_RELEASE && has_press_this_pump_) || !deferred_.empty()) {
    deferred_.push_back({e, 0});  // keep the order of everything after a held-back release
    return;
  }
  if (e.action == GLFW_PRESS) has_press_this_pump_ = true;
  ImGui_ImplGlfw_KeyCallback(window_, e.key, e.scancode, e.action, e.mods);
}

void WindowEvents::on_char(unsigned int c) {
  has_event_ = true;
  // Behind a held-back release (say Ctrl's), a character must wait too: ImGui ignores typed
  // characters while Ctrl is down.
  if (!deferred_.empty()) {
    deferred_.push_back({{}, c});
    return;
  }
  ImGui_ImplGlfw_CharCallback(window_, c);
}

bool WindowEvents::take_button_cursor(double& x, double& y) {
  // Held whenever a button went up or down in this pump, moved after or not: the backend's own
  // read (XQueryPointer on X11) can already see a move whose event has not been pumped yet, as
  // when xdotool sends a release and a move in one call.
  const bool is_held = has_button_;
  has_button_ = false;
  is_cursor_held_ = is_held;
  if (is_held) x = button_x_, y = button_y_;
  return is_held;
}

bool WindowEvents::pump(double timeout_s) {
  has_event_ = false;
  has_press_this_pump_ = false;
  const bool was_cursor_held = is_cursor_held_;  // the next frame must see the live cursor
  is_cursor_held_ = false;
  // Releases (and what followed them) held back from the last pump reach ImGui one frame after
  // their press. A press among them starts a new frame's worth of taps.
  std::vector<Deferred> replay;
  replay.swap(deferred_);
  for (const auto& e : replay) e.codepoint ? on_char(e.codepoint) : on_key(e.key);
  const bool had_replay = !replay.empty();
  if (had_replay || timeout_s <= 0)
    glfwPollEvents();
  else
    glfwWaitEventsTimeout(timeout_s);
  return has_event_ || had_replay || was_cursor_held;
}

void WindowEvents::wake_up() { glfwPostEmptyEvent(); }

std::vector<std::string> WindowEvents::take_dropped() {
  std::vector<std::string> out;
  out.swap(dropped_);
  return out;
}

}  // namespace grotto::editor
