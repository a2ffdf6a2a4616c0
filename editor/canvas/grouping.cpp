#include "editor/canvas/grouping.hpp"

#include "editor/model/grouping.hpp"
#include "graph/compose.hpp"

namespace grotto::editor {

void handle_group_key(Document& doc, CanvasState& state, const std::vector<std::string>& selected,
                      bool is_ungroup) {
  if (selected.empty()) return;
  if (!is_ungroup) {
    auto id = group_selection(doc, {}, selected);
    if (!id) {
      state.message = "group: " + id.error().to_string();
      return;
    }
    state.active_node = id.value();
    return;
  }
  for (const auto& id : selected) {
    const graph::Node* n = doc.graph().find_node(id);
    if (!n || n->type != graph::kGroupType) continue;
    if (auto s = ungroup_node(doc, {}, id); !s) state.message = "ungroup: " + s.error().to_string();
  }
}

}  // namespace grotto::editor
