// Comment frames on the canvas (editor/model/layout.hpp): titled, coloured rectangles behind the
// nodes. Drag a frame's title bar to move it with the nodes inside it, its bottom-right corner to
// resize it; click the title to select it (Delete removes the frame, not its nodes);
// double-click or right-click the title for its menu (title, colour, delete). Ctrl+J frames the
// selection; "Comment frame" in the add-node search adds one at the cursor. Top level only.
#pragma once

#include <imgui.h>

#include "editor/canvas/canvas.hpp"

namespace grotto::editor {

inline constexpr float kFrameTitleHeight = 26.0f;  // canvas units
inline constexpr float kFrameGrip = 14.0f;  // the resize corner, canvas units

// The frame whose title bar is under `mouse` (topmost first), or -1.
int frame_title_at(const CanvasState& state, const Document& doc, ImVec2 mouse);
// Left press on the canvas not on a pin, dot or node: a frame's corner starts a resize, its
// title a move (with the nodes inside it) or, on a double-click, its menu. True when taken.
bool press_frame(Document& doc, CanvasState& state, ImVec2 mouse, bool is_double_click);
// While Drag::kFrameMove or kFrameResize: one undo step per drag.
void drag_frame(Document& doc, CanvasState& state);
// Behind the links and nodes; notes each frame's title and corner rectangles in item_rects
// ("frame/0/title", "frame/0/corner") for the test hook.
void draw_frames(ImDrawList* dl, CanvasState& state, const Document& doc);
// Opens frame `index`'s menu next frame.
void open_frame_menu(CanvasState& state, const Document& doc, int index);
void draw_frame_menu(Document& doc, CanvasState& state);
// A frame around the selected nodes (or 400 x 240 at canvas point `at` when none): Ctrl+J.
void frame_selection(Document& doc, CanvasState& state, ImVec2 at);

}  // namespace grotto::editor
