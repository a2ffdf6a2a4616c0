// GL work inside ImGui draw lists, run when ImGui renders the list (ImDrawList::AddCallback).
// On software GL (llvmpipe) a scissored clear or a framebuffer blit is a memset or a copy, where
// ImDrawList::AddRectFilled or ImGui::Image is a textured, blended quad: a panel-sized quad costs
// ~4 ms of CPU per frame, a fifth of a frame.
#pragma once

#include <imgui.h>

namespace grotto::editor::gl {

// A rectangle in framebuffer pixels, rows from the bottom (as glScissor and glBlitFramebuffer
// take it).
struct PixelRect {
  int x = 0, y = 0, width = 0, height = 0;
};
// `rect` (min x, min y, max x, max y in ImGui's screen coordinates, rows from the top, as an
// ImDrawCmd's ClipRect) in framebuffer pixels of the current ImGui display.
PixelRect framebuffer_rect(const ImVec4& rect);

// An ImDrawCallback that clears the command's clip rectangle to the opaque colour packed in its
// user data (an ImU32 cast to a pointer; alpha ignored). Follow it with
// ImDrawCallback_ResetRenderState.
void opaque_fill_callback(const ImDrawList* list, const ImDrawCmd* cmd);

}  // namespace grotto::editor::gl
