#include "editor/model/grouping.hpp"

#include "editor/model/commands.hpp"
#include "graph/compose.hpp"

namespace grotto::editor {

const graph::Graph* graph_at(const graph::Graph& top, const GroupPath& path) {
  const graph::Graph* g = &top;
  for (const auto& id : path) {
    const graph::Node* n = g->find_node(id);
    if (!n || !n->composite || n->type != graph::kGroupType) return nullptr;
    g = n->composite->body.get();
  }
  return g;
}

graph::Status edit_at(graph::Graph& top, const GroupPath& path, const EditFn& edit) {
  if (path.empty()) return edit(top);
  const graph::Node* n = top.find_node(path.front());
  if (!n || !n->composite || n->type != graph::kGroupType)
    return graph::node_error(path.front(), "is not a group (any more)");
  graph::Graph body = *n->composite->body;
  if (auto s = edit_at(body, GroupPath(path.begin() + 1, path.end()), edit); !s) return s;
  auto composite = graph::make_composite(std::make_shared<const graph::Graph>(std::move(body)),
                                         graph::kGroupType, "");
  return top.replace_composite(path.front(), std::move(composite));
}

graph::Expected<std::string> group_selection(Document& doc, const GroupPath& path,
                                             const std::vector<std::string>& ids) {
  const graph::Graph* at = graph_at(doc.graph(), path);
  if (!at) return graph::Error{"", "", "", "the group shown was removed; go back up"};
  const std::string id = unique_node_id(*at, "group");
  auto s = doc.apply("Group " + std::to_string(ids.size()) + " nodes", [&](graph::Graph& top) {
    return edit_at(top, path, [&](graph::Graph& g) { return graph::group_nodes(g, ids, id); });
  });
  if (!s) return s.error();
  doc.selection() = {id};
  return id;
}

graph::Status ungroup_node(Document& doc, const GroupPath& path, const std::string& id) {
  std::vector<std::string> restored;
  auto s = doc.apply("Ungroup " + id, [&](graph::Graph& top) {
    return edit_at(top, path, [&](graph::Graph& g) -> graph::Status {
      auto ids = graph::ungroup(g, id);
      if (!ids) return ids.error();
      restored = std::move(ids).value();
      return graph::ok_status();
    });
  });
  if (s) doc.selection() = Selection(restored.begin(), restored.end());
  return s;
}

graph::Status set_bypassed(Document& doc, const GroupPath& path,
                           const std::vector<std::string>& ids, bool is_bypassed) {
  if (ids.empty()) return graph::ok_status();
  return doc.apply(is_bypassed ? "Bypass" : "Un-bypass", [&](graph::Graph& top) {
    return edit_at(top, path, [&](graph::Graph& g) -> graph::Status {
      for (const auto& id : ids)
        if (auto st = g.set_bypassed(id, is_bypassed); !st) return st;
      return graph::ok_status();
    });
  });
}

graph::Expected<std::string> expose_param(Document& doc, const GroupPath& path,
                                          const std::string& node, const std::string& param) {
  const graph::Graph* at = graph_at(doc.graph(), path);
  const graph::Node* n = at ? at->find_node(node) : nullptr;
  const graph::ParamDecl* decl = n ? at->decl(*n).find_param(param) : nullptr;
  if (!decl) return graph::param_error(node, param, "no such parameter to expose");
  if (const auto* driver = at->interface().driver_of(node, param))
    return graph::param_error(node, param, "is already exposed as \"" + driver->decl.name + "\"");
  std::string name = param;
  for (int i = 2; at->interface().find_param(name); ++i) name = param + "_" + std::to_string(i);
  graph::ExposedParam exposed;
  exposed.decl = *decl;
  exposed.decl.name = name;
  exposed.decl.default_value = n->params.at(param);
  exposed.targets = {{node, param}};
  auto s = doc.apply("Expose " + node + "." + param, [&](graph::Graph& top) {
    return edit_at(top, path, [&](graph::Graph& g) { return g.expose_param(exposed); });
  });
  if (!s) return s.error();
  return name;
}

}  // namespace grotto::editor
