// Composition edits in the editor (issue 13): group and ungroup, bypass, expose and unexpose a
// param, and turning a group into a file. Each is one undo step on the Document and goes through
// the graph's own checks (graph/compose.hpp, graph/interface.cpp). Each takes the GroupPath of
// the graph it edits (the canvas passes doc.scope()); GroupPath, graph_at and edit_at are in
// editor/model/document.hpp.
#pragma once

#include <string>
#include <vector>

#include "editor/model/document.hpp"

namespace grotto::editor {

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
// Why a node of this declaration cannot be bypassed ("" when it can), for a disabled menu item.
std::string bypass_refusal(const graph::NodeDecl& decl);

// Right-click a param > Expose: adds node.param to the interface of the graph at `path` (the
// group's when `path` names one, else the top-level graph's) as an exposed param named `name`
// (empty: the param's own name, made unique with _2, _3...), with the declaration's type, hard
// and soft range, unit and doc, and the param's current value as default. A taken or malformed
// name is refused, naming it. Returns the exposed name.
graph::Expected<std::string> expose_param(Document& doc, const GroupPath& path,
                                          const std::string& node, const std::string& param,
                                          const std::string& name = "");
// `param` itself when no exposed param of `iface` has that name, else param_2, param_3...
std::string free_exposed_name(const graph::Interface& iface, const std::string& param);
// The name under which node.param is exposed in the graph at `path`, or "" when it is not.
std::string exposed_name(const Document& doc, const GroupPath& path, const std::string& node,
                         const std::string& param);
// Right-click an exposed param > Unexpose: removes the exposed param that drives node.param (and
// so stops driving every param it drove; they keep the value they had).
graph::Status unexpose_param(Document& doc, const GroupPath& path, const std::string& node,
                             const std::string& param);

// "Save group as file...": writes the inside of Group node `id` (of the graph at `path`) as its
// own graph file `file`, and replaces the group by a Subgraph node of the same id, params,
// position and links whose `path` is `file` relative to the document's folder (one undo step;
// the file stays). The cave is the same. Refused with a message, writing nothing, when the
// document has no file yet, `file` would not be reachable from it (outside its folder and the
// asset roots), or the group holds file paths (LoadMesh, Subgraph) and `file` is in another
// folder (they would point elsewhere).
graph::Status save_group_as_file(Document& doc, const GroupPath& path, const std::string& id,
                                 const std::string& file);

}  // namespace grotto::editor
