// A node's context menu on the canvas (right-click on a node): rename (the id, checked like the
// loader checks it), duplicate, delete, bypass (disabled, with the reason, for a type without a
// pass-through), show output, help (the node's doc, ports and params); for a group also enter,
// ungroup and save as file. Dear ImGui only, like the rest of canvas/.
#pragma once

#include <string>

#include "editor/canvas/canvas.hpp"

namespace grotto::editor {

// Opens the menu of `node` (of the graph at `scope`) at the mouse on the next draw_node_menu.
void open_node_menu(CanvasState& state, const GroupPath& scope, const std::string& node);
// Draws the menu (and the help window it opens) and applies its commands; call once a frame
// from the canvas window.
void draw_node_menu(Document& doc, CanvasState& state);
// The help text of a node type: its doc, ports and params with type, unit, ranges and default.
std::string node_help(const graph::NodeDecl& decl);

}  // namespace grotto::editor
