// The editor's window: GLFW, an OpenGL 3.3 core context with editor/platform/gl.hpp loaded, the
// Dear ImGui context and its GLFW and OpenGL3 backends, and the window's input (WindowEvents).
// With window_events.cpp, the only GLFW code.
#pragma once

#include <memory>
#include <string>

#include "editor/platform/frame_damage.hpp"
#include "editor/platform/sub_buffer.hpp"
#include "editor/platform/window_events.hpp"

struct GLFWwindow;

namespace grotto::editor {

class EditorWindow {
 public:
  // Opens a `width` x `height` window titled "Grotto" (swap interval 1 when `is_vsync`). On
  // failure ok() is false and error() says why (no display, no OpenGL 3.3, a missing function).
  // Frames redraw and show only what changed where the window system can show part of a frame,
  // unless `is_full_frames`.
  EditorWindow(int width, int height, bool is_vsync, bool is_full_frames = false);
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
  // Renders the ImGui frame into the back buffer (not yet shown: see swap()). With partial
  // frames, only the part that differs from the last frame is redrawn (FrameDamage); `changed`
  // adds rectangles whose pixels change although their draw lists do not (a picture blitted by
  // a draw callback). The back buffer then holds the whole frame only if the damage found is
  // right: `is_whole` redraws all of it (a screenshot of the frame as it is), while swap()
  // still shows only the part partial frames would redraw, so that a test can compare the
  // screen with the truth.
  void end_frame(int width, int height, const std::vector<ScreenRect>& changed = {},
                 bool is_whole = false);
  // Shows the frame: the part end_frame() redrew (glXCopySubBufferMESA), or all of it (a swap).
  void swap();
  // Frames redraw and show only what changed (see the constructor).
  bool is_partial() const { return static_cast<bool>(copy_sub_buffer_); }
  // The part of the window the last end_frame() redrew: 0 to 1.
  double redrawn_fraction() const { return redrawn_fraction_; }

 private:
  std::string error_;
  bool is_glfw_ = false, is_imgui_ = false;
  GLFWwindow* window_ = nullptr;
  std::unique_ptr<WindowEvents> events_;
  SubBufferCopy copy_sub_buffer_;  // empty: whole frames, swapped
  FrameDamage damage_;
  std::vector<ScreenRect> redrawn_;
  double redrawn_fraction_ = 1;
};

}  // namespace grotto::editor
