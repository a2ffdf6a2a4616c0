// GLFW input for the editor window, event-driven. It installs the window's GLFW callbacks itself
// and forwards them to the Dear ImGui GLFW backend (initialised with install_callbacks = false),
// so that it can
// - tell whether anything happened since the last frame (the loop sleeps in
//   glfwWaitEventsTimeout while nothing changes: no input, no evaluation, no camera motion);
// - keep quick key taps: a key pressed and released between two frames reaches ImGui as a press
//   in one frame and a release in the next (ImGui 1.86 only samples io.KeysDown per frame), with
//   the modifiers that were held when it went down;
// - collect files dropped on the window.
// The only other GLFW code is the window set-up, editor/platform/editor_window.cpp.
#pragma once

#include <string>
#include <vector>

struct GLFWwindow;

namespace grotto::editor {

class WindowEvents {
 public:
  // Installs the callbacks on `window`; one WindowEvents per window, living as long as it.
  explicit WindowEvents(GLFWwindow* window);
  WindowEvents(const WindowEvents&) = delete;
  WindowEvents& operator=(const WindowEvents&) = delete;

  // Delivers deferred key releases, then processes events: waits up to `timeout_s` for one
  // (0 = just poll). Returns true if any input or window event arrived, or a deferred release
  // was delivered: the next frame may look different. (A wake_up() only ends the wait.)
  bool pump(double timeout_s);
  // Thread-safe: makes a pump() waiting in another thread return (glfwPostEmptyEvent).
  static void wake_up();
  // Key releases are waiting for the next pump(), or the last frame saw the mouse where a
  // button went up or down rather than where it is now: the loop must not sleep.
  bool has_deferred() const { return !deferred_.empty() || is_cursor_held_; }
  // Where the frame about to start must see the mouse, when a button went up or down in this
  // pump: the position of the button's event. (The backend reads the live cursor once a frame,
  // so a release and a move in one frame would end a drag where the mouse went next, and a
  // press and a move would press where it went; the live read can see the move before its
  // event is pumped.) The next frame sees the live cursor again.
  bool take_button_cursor(double& x, double& y);
  // The window was exposed (its pixels on screen may be lost) since the last call.
  bool take_exposed() {
    const bool was = is_exposed_;
    is_exposed_ = false;
    return was;
  }
  // Paths dropped on the window since the last call.
  std::vector<std::string> take_dropped();

 private:
  struct KeyEvent {
    int key = 0, scancode = 0, action = 0, mods = 0;
  };
  struct Deferred {
    KeyEvent key;  // when codepoint is 0
    unsigned int codepoint = 0;  // a typed character
  };
  static WindowEvents* from(GLFWwindow* window);
  void on_key(const KeyEvent& e);
  void on_char(unsigned int c);

  GLFWwindow* window_;
  bool has_event_ = false;
  bool is_exposed_ = false;
  // The cursor as its events left it (the window's coordinates), and where it was at this
  // pump's last button event, if it moved after that.
  double cursor_x_ = 0, cursor_y_ = 0, button_x_ = 0, button_y_ = 0;
  bool has_cursor_ = false, has_button_ = false;
  bool is_cursor_held_ = false;  // the last frame was given button_x_, button_y_
  bool has_press_this_pump_ = false;  // a key or button went down since the last pump() began
  std::vector<Deferred> deferred_;  // releases (and what came after them) for the next frame
  std::vector<std::string> dropped_;
};

}  // namespace grotto::editor
