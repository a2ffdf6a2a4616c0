// The add-node search: Tab or a right-click on empty canvas opens it at the cursor; a link
// dropped from an output on empty canvas opens it filtered to the node types that take that
// output, and the one chosen comes connected (editor/model/wiring.hpp). Its last entry adds a
// comment frame (editor/canvas/frames.hpp).
#pragma once

#include <imgui.h>

#include "editor/canvas/canvas.hpp"

namespace grotto::editor {

// Opens the search at canvas point `at` next frame; a non-empty `from` (an output) connects the
// node added to it.
void request_add_menu(CanvasState& state, ImVec2 at, graph::Endpoint from = {});
// Draws the search while it is open and adds what is chosen (one undo step).
void add_node_menu(Document& doc, CanvasState& state);

}  // namespace grotto::editor
