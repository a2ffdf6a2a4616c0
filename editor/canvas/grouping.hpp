// Canvas side of composition (issue 13): the keys that group, ungroup and bypass the selection.
// The edits themselves are editor/model/grouping.hpp.
#pragma once

#include <string>
#include <vector>

#include "editor/canvas/canvas.hpp"

namespace grotto::editor {

// Ctrl+G groups the selection (Ctrl+Shift+G ungroups each selected group); a refusal goes to
// state.message.
void handle_group_key(Document& doc, CanvasState& state, const std::vector<std::string>& selected,
                      bool is_ungroup);

}  // namespace grotto::editor
