// The canvas minimap: when the graph (nodes and frames) does not fit in the canvas, a small map
// in its bottom-right corner shows every node as a rectangle and the visible area as a frame.
// Click or drag on it to centre the canvas there.
#pragma once

#include <imgui.h>

#include "editor/canvas/canvas.hpp"

namespace grotto::editor {

// Whether `mouse` is on the minimap drawn last frame.
bool is_on_minimap(const CanvasState& state, ImVec2 mouse);
// While Drag::kMinimap: centres the view on the canvas point under the mouse.
void drag_minimap(CanvasState& state, ImVec2 mouse);
// Draws it over the nodes (or nothing when everything is in view) and keeps where it is for the
// next frame's clicks; its rectangle is item_rects["minimap"] for the test hook.
void draw_minimap(ImDrawList* dl, CanvasState& state, const Document& doc);

}  // namespace grotto::editor
