#include "editor/platform/sub_buffer.hpp"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

// GLFW's native access (GLFW/glfw3native.h), declared here with the X11 and GLX types spelled
// out (a Display is `struct _XDisplay`, a GLXWindow an XID): glfw3native.h pulls in Xlib's,
// XRandR's and GLX's headers, which the editor needs nothing else of.
struct _XDisplay;
extern "C" {
_XDisplay* glfwGetX11Display(void);
unsigned long glfwGetGLXWindow(GLFWwindow* window);
}

namespace grotto::editor {

SubBufferCopy sub_buffer_copy(GLFWwindow* window) {
  // The extension is the client's and the server's (glfwExtensionSupported searches the GLX
  // extension string too); the context must be GLX, not EGL, for the drawable to exist.
  if (!window || !glfwExtensionSupported("GLX_MESA_copy_sub_buffer")) return {};
  _XDisplay* const display = glfwGetX11Display();
  const unsigned long drawable = glfwGetGLXWindow(window);
  using CopyFn = void (*)(_XDisplay*, unsigned long, int, int, int, int);
  const auto copy = reinterpret_cast<CopyFn>(glfwGetProcAddress("glXCopySubBufferMESA"));
  if (!display || drawable == 0 || !copy) return {};
  return [display, drawable, copy](int x, int y, int width, int height) {
    copy(display, drawable, x, y, width, height);
  };
}

}  // namespace grotto::editor
