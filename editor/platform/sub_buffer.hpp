// Shows a rectangle of a window's back buffer without swapping buffers, where the window system
// can (GLX_MESA_copy_sub_buffer: Mesa's drivers, software GL included, have it). The back buffer
// then keeps the whole frame, so the next frame needs to redraw only what changed
// (editor/platform/frame_damage.hpp). Kept apart from editor_window.cpp: the GLX header
// declares the legacy GL API, which editor/platform/gl.hpp's core profile header must not meet.
#pragma once

#include <functional>

struct GLFWwindow;

namespace grotto::editor {

// Copies the rectangle (framebuffer pixels, rows from the bottom) of the back buffer of the
// current context's window to the screen.
using SubBufferCopy = std::function<void(int x, int y, int width, int height)>;

// The copy for `window`, or an empty function when its context cannot show part of a frame
// (not GLX, or no GLX_MESA_copy_sub_buffer).
SubBufferCopy sub_buffer_copy(GLFWwindow* window);

}  // namespace grotto::editor
