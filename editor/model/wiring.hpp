// Link-drop wiring: a link dragged from an output and dropped on empty canvas offers the node
// types that can take it, and the chosen one is added already connected. No ImGui.
#pragma once

#include <string>
#include <vector>

#include "editor/model/document.hpp"

namespace grotto::editor {

// The node types (registry order, composites excluded) with at least one input of `port_type`.
std::vector<std::string> types_taking(const graph::Registry& registry,
                                      const std::string& port_type);

// The links that connect output `from` of `graph` to a new node of declaration `decl` with id
// `new_id`. The dragged output feeds the new node's input of the same name if it has one of its
// type, else its first input of that type. When the source node has several outputs of that
// type and the new node several inputs of it, they are paired instead: same names first, then
// the rest in declaration order into required inputs (Noise's mesh and tunnel feed Boolean's
// solid and cut; Sweep's tube and tunnel feed Noise's mesh and tunnel), as long as the dragged
// output is among the pairs. Empty when no input takes the type.
std::vector<graph::Link> links_for_drop(const graph::Graph& graph, const graph::Endpoint& from,
                                        const graph::NodeDecl& decl, const std::string& new_id);

// Adds a node of `type` at canvas position (x, y), connected to output `from` of the shown
// graph as links_for_drop says: one undo step. Returns the new id; a refused edit changes
// nothing and returns the graph's message.
graph::Expected<std::string> add_node_connected(Document& doc, const std::string& type, double x,
                                                double y, const graph::Endpoint& from);

}  // namespace grotto::editor
