// Canvas side of composition (issue 13): the keys that group and ungroup the selection, entering
// a group (double-click) and the breadcrumb that leads back up, and what a group's badge says.
// The edits themselves are editor/model/grouping.hpp.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "editor/canvas/canvas.hpp"

namespace grotto::editor {

// Ctrl+G groups the selection (Ctrl+Shift+G ungroups each selected group) in the graph shown; a
// refusal goes to state.message.
void handle_group_key(Document& doc, CanvasState& state, const std::vector<std::string>& selected,
                      bool is_ungroup);

// Double-click on a Group node: the canvas shows its inner nodes (framed). Does nothing for
// other nodes.
void enter_group(Document& doc, CanvasState& state, const std::string& id);
// Back up to `depth` groups deep (0 = the top-level graph); Escape goes up one.
void leave_group(Document& doc, CanvasState& state, std::size_t depth);

// The breadcrumb bar over the canvas while a group is shown: "graph > tunnel_a > inner", each
// crumb a button that goes back to it. Draws nothing at the top level. Records each crumb's
// screen rectangle in state.item_rects ("crumb/graph", "crumb/graph/tunnel_a", ...).
void draw_breadcrumb(Document& doc, CanvasState& state);

// The evaluation's ids of the nodes shown: "a/b/" inside groups a then b, "" at the top level.
std::string scope_prefix(const Document& doc);

// What the last evaluation says about node `id` (a flattened id, "a/b" inside groups): its own
// report, or for a Group or Subgraph node (which evaluate as their inner nodes "id/...") one
// made from those: failed if one failed (its message), upstream failed if one was, else computed
// in the sum of their times (warnings joined) if one ran, else cached. Null when it has none.
std::optional<graph::NodeReport> report_for(const graph::EvalResult& result, const std::string& id);

}  // namespace grotto::editor
