#include "editor/platform/draw_callbacks.hpp"

#include <cmath>
#include <cstdint>

#include "editor/platform/gl.hpp"

namespace grotto::editor::gl {

PixelRect framebuffer_rect(const ImVec4& r) {
  const ImGuiIO& io = ImGui::GetIO();
  const ImVec2 scale = io.DisplayFramebufferScale;
  const float fb_h = io.DisplaySize.y * scale.y;
  const auto px = [](float v) { return static_cast<int>(std::lround(v)); };
  const int x0 = px(r.x * scale.x), x1 = px(r.z * scale.x);
  const int y0 = px(fb_h - r.w * scale.y), y1 = px(fb_h - r.y * scale.y);
  return {x0, y0, x1 - x0, y1 - y0};
}

void opaque_fill_callback(const ImDrawList*, const ImDrawCmd* cmd) {
  const PixelRect r = framebuffer_rect(cmd->ClipRect);
  if (r.width <= 0 || r.height <= 0) return;
  const ImVec4 c = ImGui::ColorConvertU32ToFloat4(
      static_cast<ImU32>(reinterpret_cast<std::uintptr_t>(cmd->UserCallbackData)));
  Enable(GL_SCISSOR_TEST);
  Scissor(r.x, r.y, r.width, r.height);
  ClearColor(c.x, c.y, c.z, 1.0f);
  Clear(GL_COLOR_BUFFER_BIT);
}

}  // namespace grotto::editor::gl
