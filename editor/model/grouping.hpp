// Composition edits in the editor (issue 13): group and ungroup, bypass, expose a param, and
// edits inside a group. Each is one undo step on the Document and goes through the graph's own
// checks (graph/compose.hpp, graph/interface.cpp).
#pragma once

#include <string>
#include <vector>

#include "editor/model/document.hpp"

namespace grotto::editor {

// Where the canvas is: the ids of the groups entered from the top level, outermost first
// (empty = the top level). The breadcrumb shows them.
using GroupPath = std::vector<std::string>;

// The graph shown at `path` (the document's graph for an empty path), or null when the path no
// longer leads to a group (e.g. after an undo removed it).
const graph::Graph* graph_at(const graph::Graph& top, const GroupPath& path);

// Runs `edit` on the graph at `path` inside `top`, then puts the edited graph back into each
// enclosing group (their interfaces are re-read, so ports and params follow). For Document::apply.
graph::Status edit_at(graph::Graph& top, const GroupPath& path, const EditFn& edit);

// Ctrl+G: collapses the selected nodes of the graph at `path` into a new group (id "group",
// "group_2"...), its interface inferred from the cut links; selects the group.
graph::Expected<std::string> group_selection(Document& doc, const GroupPath& path,
                                             const std::vector<std::string>& ids);
// Ungroup: puts a group's nodes back in its place; selects them.
graph::Status ungroup_node(Document& doc, const GroupPath& path, const std::string& id);
// Bypass on or off for the nodes `ids` (refused, with the message, for a type without a
// pass-through; then nothing changes).
graph::Status set_bypassed(Document& doc, const GroupPath& path,
                           const std::vector<std::string>& ids, bool is_bypassed);
// Right-click a param > Expose: adds it to the interface of the graph at `path` as an exposed
// param named after it (made unique), with its declaration's range and doc, its current value
// as default. Returns the exposed name.
graph::Expected<std::string> expose_param(Document& doc, const GroupPath& path,
                                          const std::string& node, const std::string& param);

}  // namespace grotto::editor
