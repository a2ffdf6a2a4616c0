#include "graph/compose.hpp"

#include <algorithm>
#include <cassert>
#include <filesystem>
#include <map>
#include <set>
#include <system_error>

namespace grotto::graph {
namespace {

namespace fs = std::filesystem;

ParamDecl path_param() {
  ParamDecl p = string_param("path", "", 4096,
                             "The graph file this node runs, relative to the file that uses it");
  p.is_file_path = true;
  return p;
}

NodeDecl base_decl(const std::string& type) {
  NodeDecl d;
  d.type_id = type;
  d.category = "Graph";
  d.is_composite = true;
  if (type == kSubgraphType) {
    d.doc = "Runs another graph file as one node; its ports and params are that graph's interface";
    d.params = {path_param()};
  } else {
    d.doc = "A group of nodes stored in this file; its ports and params are the group's interface";
  }
  // Never run: flatten() replaces composite nodes by their inner nodes before evaluation.
  d.execute = [](ExecContext& ctx) {
    assert(false && "a composite node reached the evaluator: flatten the graph first");
    ctx.fail("internal error: the graph was not flattened before evaluation");
  };
  return d;
}

fs::path absolute_normal(const fs::path& p) {
  std::error_code ec;
  fs::path abs = fs::absolute(p, ec);
  if (ec) abs = p;
  fs::path canonical = fs::weakly_canonical(abs, ec);
  return (ec ? abs : canonical).lexically_normal();
}

bool is_inside(const fs::path& path, const fs::path& folder) {
  auto p = path.begin();
  for (auto f = folder.begin(); f != folder.end(); ++f, ++p) {
    if (f->empty()) continue;  // a trailing separator
    if (p == path.end() || *p != *f) return false;
  }
  return true;
}

// Exposed-param targets and interface ports of an expanded graph, in flat ids.
struct FlatPorts {
  std::map<std::string, std::vector<Endpoint>> inputs;
  std::map<std::string, Endpoint> outputs;
  std::map<std::string, std::vector<ParamTarget>> params;
};

struct Flattener {
  const FileContext& top;
  Graph& out;

  Expected<FlatPorts> expand(const Graph& g, const std::string& prefix, std::size_t depth) {
    if (depth > kMaxNestingDepth)
      return Error{prefix, "", "",
                   "groups and subgraphs are nested more than " + std::to_string(kMaxNestingDepth) +
                       " deep"};
    std::map<std::string, FlatPorts> inner;
    for (const auto& [id, node] : g.nodes()) {
      const std::string flat_id = prefix + id;
      if (node.composite) {
        Graph body = *node.composite->body;
        for (const auto& p : body.interface().params)
          if (auto s = body.set_exposed_value(p.decl.name, node.params.at(p.decl.name)); !s)
            return param_error(flat_id, p.decl.name, s.error().to_string());
        auto ports = expand(body, flat_id + "/", depth + 1);
        if (!ports) return ports.error();
        inner.emplace(id, std::move(ports).value());
        continue;
      }
      if (auto s = out.add_node(flat_id, node.type); !s) return s.error();
      const NodeDecl& decl = g.decl(node);
      for (const auto& p : decl.params) {
        ParamValue value = node.params.at(p.name);
        if (p.is_file_path && !std::get<std::string>(value).empty()) {
          auto resolved =
              resolve_file_path(top, g.file_context().dir, std::get<std::string>(value));
          if (!resolved) return param_error(flat_id, p.name, resolved.error().message);
          value = relative_to_top(resolved.value());
        }
        if (auto s = out.set_param(flat_id, p.name, std::move(value)); !s) return s.error();
      }
      out.set_ui(flat_id, node.ui);
      if (node.is_bypassed)
        if (auto s = out.set_bypassed(flat_id, true); !s) return s.error();
    }
    auto source = [&](const Endpoint& e) {
      auto it = inner.find(e.node);
      return it == inner.end() ? Endpoint{prefix + e.node, e.port} : it->second.outputs.at(e.port);
    };
    auto sinks = [&](const Endpoint& e) {
      auto it = inner.find(e.node);
      if (it == inner.end()) return std::vector<Endpoint>{{prefix + e.node, e.port}};
      auto ports = it->second.inputs.find(e.port);
      return ports == it->second.inputs.end() ? std::vector<Endpoint>{} : ports->second;
    };
    for (const auto& l : g.links())
      for (const auto& to : sinks(l.to))
        if (auto s = out.connect(Link{source(l.from), to}); !s) return s.error();
    FlatPorts mine;
    for (const auto& port : g.interface().inputs)
      for (const auto& e : port.bound)
        for (const auto& to : sinks(e)) mine.inputs[port.name].push_back(to);
    for (const auto& port : g.interface().outputs)
      mine.outputs[port.name] = source(port.bound.front());
    for (const auto& p : g.interface().params)
      for (const auto& t : p.targets) {
        auto it = inner.find(t.node);
        if (it == inner.end()) {
          mine.params[p.decl.name].push_back({prefix + t.node, t.param});
        } else {
          const auto& deeper = it->second.params.at(t.param);
          mine.params[p.decl.name].insert(mine.params[p.decl.name].end(), deeper.begin(),
                                          deeper.end());
        }
      }
    return mine;
  }

  // Inside the top folder: relative to it (so the same checkout in another folder gives the same
  // cache keys and provenance); else (an asset root) absolute.
  std::string relative_to_top(const std::string& resolved) const {
    const fs::path top_abs =
        absolute_normal(top.top_dir.empty() ? fs::path(".") : fs::path(top.top_dir));
    const fs::path p(resolved);
    if (is_inside(p, top_abs)) return p.lexically_relative(top_abs).generic_string();
    return resolved;
  }
};

}  // namespace

void register_composite_types(Registry& registry) {
  registry.add_node(base_decl(kGroupType));
  registry.add_node(base_decl(kSubgraphType));
}

std::shared_ptr<const Composite> make_composite(std::shared_ptr<const Graph> body,
                                                const std::string& type, std::string path) {
  assert(body && (type == kSubgraphType || type == kGroupType) && "make_composite: bad input");
  auto c = std::make_shared<Composite>();
  c->decl = base_decl(type);
  if (type == kSubgraphType) c->decl.doc = "Runs the graph file \"" + path + "\"";
  c->path = std::move(path);
  const Interface& iface = body->interface();
  for (const auto& port : iface.inputs) {
    bool is_required = false;
    for (const auto& e : port.bound) {
      const Node* n = body->find_node(e.node);
      const PortDecl* in = n ? body->decl(*n).find_input(e.port) : nullptr;
      is_required = is_required || (in && in->is_required);
    }
    c->decl.inputs.push_back({port.name, port.type, is_required, false,
                              port.doc.empty() ? "interface input" : port.doc});
  }
  for (const auto& port : iface.outputs)
    c->decl.outputs.push_back(
        {port.name, port.type, true, false, port.doc.empty() ? "interface output" : port.doc});
  for (const auto& p : iface.params) c->decl.params.push_back(p.decl);
  if (type == kSubgraphType) c->decl.params.front().default_value = c->path;
  c->body = std::move(body);
  return c;
}

Expected<std::string> resolve_file_path(const FileContext& files, const std::string& dir,
                                        const std::string& raw) {
  const fs::path p(raw);
  auto refusal = [&](const std::string& why) {
    return Error{"", "", "", "\"" + raw.substr(0, 256) + "\" " + why};
  };
  std::vector<fs::path> roots;
  for (const auto& r : files.asset_roots) roots.push_back(absolute_normal(r));
  const fs::path top =
      absolute_normal(files.top_dir.empty() ? fs::path(".") : fs::path(files.top_dir));
  const fs::path resolved =
      absolute_normal(p.is_absolute() ? p : (dir.empty() ? fs::path(".") : fs::path(dir)) / p);
  for (const auto& r : roots)
    if (is_inside(resolved, r)) return resolved.string();
  if (p.is_absolute())
    return refusal(
        "is an absolute path; a graph names files relative to itself (or name the "
        "folder holding it with --asset-root DIR)");
  if (!is_inside(resolved, top))
    return refusal("leads outside the graph's folder " + top.string() +
                   "; keep the file there, or name its folder with --asset-root DIR");
  return resolved.string();
}

bool has_composites(const Graph& graph) {
  for (const auto& [id, node] : graph.nodes())
    if (node.composite) return true;
  return false;
}

Expected<Graph> flatten(const Graph& graph) {
  FileContext files = graph.file_context();
  files.dir = files.top_dir;
  Graph out(graph.registry());
  out.set_file_context(files);
  Flattener f{graph.file_context(), out};
  auto ports = f.expand(graph, "", 0);
  if (!ports) return ports.error();
  for (const auto& p : graph.interface().params) {
    ExposedParam flat = p;
    flat.targets = ports.value().params.at(p.decl.name);
    if (auto s = out.expose_param(std::move(flat)); !s) return s.error();
  }
  return out;
}

namespace {

std::string unique_name(const std::string& base, const std::set<std::string>& taken) {
  if (!taken.count(base)) return base;
  for (int i = 2;; ++i)
    if (!taken.count(base + "_" + std::to_string(i))) return base + "_" + std::to_string(i);
}

// Copies node `id` of `from` into `to` as `new_id`: type (or composite), params, ui, bypass.
Status copy_node(const Graph& from, const std::string& id, Graph& to, const std::string& new_id) {
  const Node& node = *from.find_node(id);
  Status s = node.composite ? to.add_composite_node(new_id, node.composite)
                            : to.add_node(new_id, node.type);
  if (!s) return s;
  for (const auto& [name, value] : node.params) {
    if (node.composite && node.type == kSubgraphType && name == "path") continue;
    if (auto w = to.set_param(new_id, name, value); !w) return w;
  }
  to.set_ui(new_id, node.ui);
  return to.set_bypassed(new_id, node.is_bypassed);
}

}  // namespace

Status group_nodes(Graph& graph, const std::vector<std::string>& ids, const std::string& group_id) {
  const std::set<std::string> chosen(ids.begin(), ids.end());
  if (chosen.empty()) return Error{"", "", "", "select the nodes to group first"};
  for (const auto& id : chosen)
    if (!graph.find_node(id)) return node_error(id, "no such node");
  if (graph.find_node(group_id)) return node_error(group_id, "a node with this id already exists");
  Graph body(graph.registry());
  body.set_file_context(graph.file_context());
  double x = 1e18, y = 1e18;
  for (const auto& id : chosen) {
    if (auto s = copy_node(graph, id, body, id); !s) return s;
    x = std::min(x, graph.find_node(id)->ui.x);
    y = std::min(y, graph.find_node(id)->ui.y);
  }
  // Cut links: inputs keyed by the outside source, outputs by the inner source.
  std::map<Endpoint, InterfacePort> inputs, outputs;
  std::set<std::string> names;
  std::vector<Link> outer;
  for (const auto& l : graph.links()) {
    const bool from_in = chosen.count(l.from.node) > 0, to_in = chosen.count(l.to.node) > 0;
    if (from_in && to_in) {
      if (auto s = body.connect(l); !s) return s;
    } else if (to_in) {
      auto [it, is_new] = inputs.try_emplace(l.from);
      if (is_new) {
        const Node& n = *graph.find_node(l.to.node);
        it->second = InterfacePort{
            unique_name(l.to.port, names), graph.decl(n).find_input(l.to.port)->type, "", {}};
        names.insert(it->second.name);
        outer.push_back({l.from, {group_id, it->second.name}});
      }
      it->second.bound.push_back(l.to);
    } else if (from_in) {
      auto [it, is_new] = outputs.try_emplace(l.from);
      if (is_new) {
        const Node& n = *graph.find_node(l.from.node);
        it->second = InterfacePort{unique_name(l.from.port, names),
                                   graph.decl(n).find_output(l.from.port)->type,
                                   "",
                                   {l.from}};
        names.insert(it->second.name);
      }
      outer.push_back({{group_id, it->second.name}, l.to});
    }
  }
  for (auto& [from, port] : inputs)
    if (auto s = body.add_interface_input(port); !s) return s;
  for (auto& [from, port] : outputs)
    if (auto s = body.add_interface_output(port); !s) return s;
  // Exposed params of the graph that drove chosen nodes drive the group's params instead.
  std::vector<ExposedParam> outer_params;
  for (const auto& p : graph.interface().params) {
    ExposedParam inner = p, kept = p;
    inner.targets.clear();
    kept.targets.clear();
    for (const auto& t : p.targets) (chosen.count(t.node) ? inner : kept).targets.push_back(t);
    if (!inner.targets.empty()) {
      if (auto s = body.expose_param(inner); !s) return s;
      kept.targets.push_back({group_id, p.decl.name});
    }
    outer_params.push_back(std::move(kept));
  }
  Graph out = graph;
  for (const auto& id : chosen) out.remove_node(id);
  for (const auto& p : graph.interface().params) out.unexpose_param(p.decl.name);
  auto composite = make_composite(std::make_shared<const Graph>(std::move(body)), kGroupType, "");
  if (auto s = out.add_composite_node(group_id, std::move(composite)); !s) return s;
  out.set_ui(group_id, NodeUi{x, y});
  for (const auto& l : outer)
    if (auto s = out.connect(l); !s) return s;
  for (auto& p : outer_params)
    if (auto s = out.expose_param(std::move(p)); !s) return s;
  graph = std::move(out);
  return ok_status();
}

Expected<std::vector<std::string>> ungroup(Graph& graph, const std::string& id) {
  const Node* node = graph.find_node(id);
  if (!node || !node->composite || node->type != kGroupType)
    return node_error(id, "is not a group");
  Graph body = *node->composite->body;
  for (const auto& p : body.interface().params)
    if (auto s = body.set_exposed_value(p.decl.name, node->params.at(p.decl.name)); !s)
      return s.error();
  Graph out = graph;
  out.remove_node(id);
  for (const auto& p : graph.interface().params) out.unexpose_param(p.decl.name);
  std::set<std::string> taken;
  for (const auto& [other, n] : out.nodes()) taken.insert(other);
  std::map<std::string, std::string> renamed;
  std::vector<std::string> added;
  for (const auto& [inner, n] : body.nodes()) {
    const std::string new_id = unique_name(taken.count(inner) ? id + "_" + inner : inner, taken);
    taken.insert(new_id);
    renamed[inner] = new_id;
    added.push_back(new_id);
    if (auto s = copy_node(body, inner, out, new_id); !s) return s.error();
  }
  auto moved = [&](const Endpoint& e) { return Endpoint{renamed.at(e.node), e.port}; };
  for (const auto& l : body.links())
    if (auto s = out.connect({moved(l.from), moved(l.to)}); !s) return s.error();
  for (const auto& l : graph.links()) {
    if (l.to.node == id) {
      for (const auto& port : body.interface().inputs)
        if (port.name == l.to.port)
          for (const auto& b : port.bound)
            if (auto s = out.connect({l.from, moved(b)}); !s) return s.error();
    } else if (l.from.node == id) {
      for (const auto& port : body.interface().outputs)
        if (port.name == l.from.port)
          if (auto s = out.connect({moved(port.bound.front()), l.to}); !s) return s.error();
    }
  }
  for (ExposedParam p : graph.interface().params) {
    std::vector<ParamTarget> targets;
    for (const auto& t : p.targets) {
      if (t.node != id) {
        targets.push_back(t);
        continue;
      }
      if (const ExposedParam* inner = body.interface().find_param(t.param))
        for (const auto& it : inner->targets) targets.push_back({renamed.at(it.node), it.param});
    }
    p.targets = std::move(targets);
    if (!p.targets.empty())
      if (auto s = out.expose_param(std::move(p)); !s) return s.error();
  }
  graph = std::move(out);
  return added;
}

}  // namespace grotto::graph
