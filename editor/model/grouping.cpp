#include "editor/model/grouping.hpp"

#include <filesystem>

#include "editor/model/commands.hpp"
#include "graph/compose.hpp"
#include "graph/registry.hpp"
#include "graph/serialize.hpp"

namespace grotto::editor {
namespace {

namespace fs = std::filesystem;

// True when a node of `g` (or of a group inside it) has a file path param (LoadMesh, Subgraph):
// such a path is written relative to the file that holds it.
bool has_file_paths(const graph::Graph& g) {
  for (const auto& [id, n] : g.nodes()) {
    if (n.composite && n.type == graph::kGroupType && has_file_paths(*n.composite->body))
      return true;
    if (n.composite && n.type == graph::kGroupType) continue;
    if (const auto* p = g.decl(n).find_param("path"); p && p->type == graph::ParamType::kString)
      return true;
  }
  return false;
}

// Puts a Subgraph node `id` running `rel` (relative to g's folder) in place of the Group `id`,
// with the group's params, position, links and the interface bindings that reached it.
graph::Status replace_by_subgraph(graph::Graph& g, const std::string& id, const std::string& rel) {
  const graph::Node* found = g.find_node(id);
  if (!found || found->type != graph::kGroupType)
    return graph::node_error(id, "is not a group (any more)");
  const graph::Node old = *found;
  std::vector<graph::Link> links;
  for (const auto& l : g.links())
    if (l.from.node == id || l.to.node == id) links.push_back(l);
  std::vector<graph::ExposedParam> drivers;
  for (const auto& p : g.interface().params)
    for (const auto& t : p.targets)
      if (t.node == id) {
        drivers.push_back(p);
        break;
      }
  std::vector<graph::InterfacePort> inputs, outputs;
  for (int side = 0; side < 2; ++side)
    for (const auto& port : side ? g.interface().outputs : g.interface().inputs)
      for (const auto& e : port.bound)
        if (e.node == id) {
          (side ? outputs : inputs).push_back(port);
          break;
        }
  if (auto s = g.remove_node(id); !s) return s;
  auto composite = graph::make_composite(old.composite->body, graph::kSubgraphType, rel);
  if (auto s = g.add_composite_node(id, std::move(composite)); !s) return s;
  // Read back from the file, as a reopened document will: checks the path and the file.
  if (auto s = graph::set_subgraph_path(g, id, rel); !s) return s;
  for (const auto& [name, value] : old.params)
    if (name != "path" && g.decl(*g.find_node(id)).find_param(name))
      if (auto s = g.set_param(id, name, value); !s) return s;
  if (auto s = g.set_ui(id, old.ui); !s) return s;
  for (const auto& l : links)
    if (auto s = g.connect(l); !s) return s;
  for (auto& p : drivers)
    if (auto s = g.expose_param(std::move(p)); !s) return s;
  for (int side = 0; side < 2; ++side)
    for (auto& port : side ? outputs : inputs) {
      const auto& now = side ? g.interface().outputs : g.interface().inputs;
      for (const auto& existing : now)
        if (existing.name == port.name) {
          if (auto s = g.remove_interface_port(port.name); !s) return s;
          break;
        }
      if (auto s = side ? g.add_interface_output(port) : g.add_interface_input(port); !s) return s;
    }
  return graph::ok_status();
}

}  // namespace

graph::Expected<std::string> group_selection(Document& doc, const GroupPath& path,
                                             const std::vector<std::string>& ids) {
  const graph::Graph* at = graph_at(doc.graph(), path);
  if (!at) return graph::Error{"", "", "", "the group shown was removed; go back up"};
  const std::string id = unique_node_id(*at, "group");
  auto s = doc.apply_top("Group " + std::to_string(ids.size()) + " nodes", [&](graph::Graph& top) {
    return edit_at(top, path, [&](graph::Graph& g) { return graph::group_nodes(g, ids, id); });
  });
  if (!s) return s.error();
  doc.selection() = {id};
  return id;
}

graph::Status ungroup_node(Document& doc, const GroupPath& path, const std::string& id) {
  std::vector<std::string> restored;
  auto s = doc.apply_top("Ungroup " + id, [&](graph::Graph& top) {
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
  return doc.apply_top(is_bypassed ? "Bypass" : "Un-bypass", [&](graph::Graph& top) {
    return edit_at(top, path, [&](graph::Graph& g) -> graph::Status {
      for (const auto& id : ids)
        if (auto st = g.set_bypassed(id, is_bypassed); !st) return st;
      return graph::ok_status();
    });
  });
}

std::string bypass_refusal(const graph::NodeDecl& decl) {
  if (!decl.pass_through.empty()) return "";
  if (decl.is_composite)
    return "Groups and Subgraphs are not bypassed as a whole: enter the group and bypass the "
           "nodes inside";
  return decl.type_id +
         " cannot be bypassed: it has no input of the same type as an output to pass through";
}

graph::Expected<std::string> expose_param(Document& doc, const GroupPath& path,
                                          const std::string& node, const std::string& param,
                                          const std::string& name) {
  const graph::Graph* at = graph_at(doc.graph(), path);
  const graph::Node* n = at ? at->find_node(node) : nullptr;
  const graph::ParamDecl* decl = n ? at->decl(*n).find_param(param) : nullptr;
  if (!decl) return graph::param_error(node, param, "no such parameter to expose");
  if (const auto* driver = at->interface().driver_of(node, param))
    return graph::param_error(node, param, "is already exposed as \"" + driver->decl.name + "\"");
  std::string chosen = name;
  if (chosen.empty()) {
    chosen = free_exposed_name(at->interface(), param);
  } else if (!graph::is_snake_case(chosen) || chosen.size() > 64) {
    return graph::param_error(node, param,
                              "cannot be exposed as \"" + chosen.substr(0, 64) +
                                  "\": names are snake_case (a-z, 0-9, '_'), at most 64 "
                                  "characters");
  } else if (at->interface().find_param(chosen)) {
    return graph::param_error(
        node, param, "cannot be exposed as \"" + chosen + "\": that name is taken; choose another");
  }
  graph::ExposedParam exposed;
  exposed.decl = *decl;
  exposed.decl.name = chosen;
  exposed.decl.default_value = n->params.at(param);
  exposed.soft_min = decl->soft_min;
  exposed.soft_max = decl->soft_max;
  exposed.targets = {{node, param}};
  auto s = doc.apply_top("Expose " + node + "." + param, [&](graph::Graph& top) {
    return edit_at(top, path, [&](graph::Graph& g) { return g.expose_param(exposed); });
  });
  if (!s) return s.error();
  return chosen;
}

std::string free_exposed_name(const graph::Interface& iface, const std::string& param) {
  std::string name = param;
  for (int i = 2; iface.find_param(name); ++i) name = param + "_" + std::to_string(i);
  return name;
}

std::string exposed_name(const Document& doc, const GroupPath& path, const std::string& node,
                         const std::string& param) {
  const graph::Graph* at = graph_at(doc.graph(), path);
  const auto* driver = at ? at->interface().driver_of(node, param) : nullptr;
  return driver ? driver->decl.name : "";
}

graph::Status unexpose_param(Document& doc, const GroupPath& path, const std::string& node,
                             const std::string& param) {
  const std::string name = exposed_name(doc, path, node, param);
  if (name.empty()) return graph::param_error(node, param, "is not exposed");
  return doc.apply_top("Unexpose " + name, [&](graph::Graph& top) {
    return edit_at(top, path, [&](graph::Graph& g) { return g.unexpose_param(name); });
  });
}

graph::Status save_group_as_file(Document& doc, const GroupPath& path, const std::string& id,
                                 const std::string& file) {
  if (doc.path().empty())
    return graph::node_error(id,
                             "save the graph first: the subgraph's path is written "
                             "relative to the graph's file");
  const graph::Graph* at = graph_at(doc.graph(), path);
  const graph::Node* n = at ? at->find_node(id) : nullptr;
  if (!n || n->type != graph::kGroupType || !n->composite)
    return graph::node_error(id, "is not a group; only a group can be saved as a file");
  std::error_code ec;
  const fs::path doc_dir = fs::weakly_canonical(fs::absolute(doc.path()), ec).parent_path();
  const fs::path target = fs::weakly_canonical(fs::absolute(file), ec);
  if (target.empty() || target.filename().empty())
    return graph::node_error(id, "\"" + file + "\" is not a file name");
  const std::string rel = target.lexically_relative(doc_dir).generic_string();
  if (target == fs::weakly_canonical(fs::absolute(doc.path()), ec))
    return graph::node_error(id, "\"" + file + "\" is the graph's own file; choose another name");
  if (target.parent_path() != doc_dir && has_file_paths(*n->composite->body))
    return graph::node_error(id,
                             "holds file paths (LoadMesh or Subgraph) written relative to "
                             "this graph's folder; save the group's file in that folder");
  // Refused before writing anything when the Subgraph could not reach the file.
  auto reachable = graph::resolve_file_path(at->file_context(), at->file_context().dir, rel);
  if (!reachable)
    return graph::param_error(id, "path", "\"" + rel + "\": " + reachable.error().message);
  if (auto s = graph::write_file_atomic(target.string(), graph::save_graph(*n->composite->body));
      !s)
    return s;
  return doc.apply_top("Save " + id + " as " + rel, [&](graph::Graph& top) {
    return edit_at(top, path, [&](graph::Graph& g) { return replace_by_subgraph(g, id, rel); });
  });
}

}  // namespace grotto::editor
