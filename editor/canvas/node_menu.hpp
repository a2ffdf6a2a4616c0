// A node's context menu on the canvas (right-click on a node): rename (the id, checked like the
// loader checks it), duplicate, delete, show output, and help (the node's doc, ports and
// params). Dear ImGui only, like the rest of canvas/.
#pragma once

#include <string>

#include "editor/canvas/canvas.hpp"

namespace grotto::editor {

// Opens `node`'s menu at the mouse on the next draw_node_menu.
void open_node_menu(CanvasState& state, const std::string& node);
// Draws the menu (and the help window it opens) and applies its commands; call once a frame
// from the canvas window.
void draw_node_menu(Document& doc, CanvasState& state);
// The help text of a node type: its doc, ports and params with type, unit, ranges and default.
std::string node_help(const graph::NodeDecl& decl);

}  // namespace grotto::editor
