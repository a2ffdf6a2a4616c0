#include "graph/graph.hpp"

#include <algorithm>
#include <cassert>
#include <set>

namespace grotto::graph {
namespace {

// Drops the interface targets and bound ports of node `id` that it no longer has: all of them
// when it was removed (`d` null), else those its declaration `d` lacks.
void drop_bindings(Interface& iface, const std::string& id, const NodeDecl* d) {
  for (auto& p : iface.params)
    std::erase_if(p.targets, [&](const ParamTarget& t) {
      return t.node == id && (!d || !d->find_param(t.param));
    });
  std::erase_if(iface.params, [](const ExposedParam& p) { return p.targets.empty(); });
  for (auto* ports : {&iface.inputs, &iface.outputs}) {
    const bool is_input = ports == &iface.inputs;
    for (auto& port : *ports)
      std::erase_if(port.bound, [&](const Endpoint& e) {
        if (e.node != id) return false;
        const PortDecl* p = !d         ? nullptr
                            : is_input ? d->find_input(e.port)
                                       : d->find_output(e.port);
        return !p || p->type != port.type;
      });
    std::erase_if(*ports, [](const InterfacePort& port) { return port.bound.empty(); });
  }
}

}  // namespace

bool is_valid_node_id(std::string_view id) {
  if (id.empty() || id.size() > 64) return false;
  for (char c : id)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
          c == '-'))
      return false;
  return true;
}

bool is_valid_node_path(std::string_view id) {
  if (id.empty() || id.size() > 1024) return false;
  std::size_t start = 0;
  while (true) {
    const auto slash = id.find('/', start);
    if (!is_valid_node_id(id.substr(start, slash - start))) return false;
    if (slash == std::string_view::npos) return true;
    start = slash + 1;
  }
}

const Node* Graph::find_node(std::string_view id) const {
  auto it = nodes_.find(std::string(id));
  return it == nodes_.end() ? nullptr : &it->second;
}

const NodeDecl& Graph::decl(const Node& node) const {
  if (node.composite) return node.composite->decl;
  const NodeDecl* d = registry_->find_node(node.type);
  assert(d && "Graph::decl: node of an unregistered type");
  return *d;
}

Status Graph::check_new_id(const std::string& id) const {
  if (!is_valid_node_path(id))
    return node_error(id.substr(0, 64),
                      "node ids are 1-64 characters of letters, digits, '_' or '-'");
  if (nodes_.count(id)) return node_error(id, "a node with this id already exists");
  if (nodes_.size() >= kMaxNodes)
    return node_error(
        id, "the graph already has the maximum of " + std::to_string(kMaxNodes) + " nodes");
  return ok_status();
}

Status Graph::add_node(const std::string& id, const std::string& type) {
  if (auto s = check_new_id(id); !s) return s;
  const NodeDecl* d = registry_->find_node(type);
  if (!d) {
    std::string known;
    for (const auto* n : registry_->nodes()) known += (known.empty() ? "" : ", ") + n->type_id;
    return node_error(id,
                      "unknown node type \"" + type.substr(0, 64) + "\" (known: " + known + ")");
  }
  if (d->is_composite)
    return node_error(id, "a " + type +
                              " node is made from the graph inside it (a file or a "
                              "selection to group), not added empty");
  Node node{id, type, {}, {}, false, nullptr};
  for (const auto& p : d->params) node.params[p.name] = p.default_value;
  nodes_.emplace(id, std::move(node));
  return ok_status();
}

Status Graph::add_composite_node(const std::string& id,
                                 std::shared_ptr<const Composite> composite) {
  assert(composite && composite->body && "add_composite_node: no composite");
  if (auto s = check_new_id(id); !s) return s;
  Node node{id, composite->decl.type_id, {}, {}, false, nullptr};
  for (const auto& p : composite->decl.params) node.params[p.name] = p.default_value;
  node.composite = std::move(composite);
  nodes_.emplace(id, std::move(node));
  return ok_status();
}

Status Graph::replace_composite(const std::string& id, std::shared_ptr<const Composite> composite) {
  assert(composite && composite->body && "replace_composite: no composite");
  auto it = nodes_.find(id);
  if (it == nodes_.end() || !it->second.composite)
    return node_error(id, "is not a Subgraph or Group node");
  Node& node = it->second;
  std::map<std::string, ParamValue> params;
  for (const auto& p : composite->decl.params) {
    auto old = node.params.find(p.name);
    const bool is_file = p.name == "path" && composite->decl.type_id == "Subgraph";
    const bool keeps = !is_file && old != node.params.end() && !check_param_value(p, old->second);
    params[p.name] = keeps ? old->second : p.default_value;
  }
  node.params = std::move(params);
  node.composite = std::move(composite);
  if (node.is_bypassed && node.composite->decl.pass_through.empty()) node.is_bypassed = false;
  drop_bindings(interface_, id, &node.composite->decl);
  const NodeDecl& d = node.composite->decl;
  std::erase_if(links_, [&](const Link& l) {
    if (l.from.node == id) {
      const PortDecl* out = d.find_output(l.from.port);
      const Node& dst = nodes_.at(l.to.node);
      return !out || out->type != decl(dst).find_input(l.to.port)->type;
    }
    if (l.to.node == id) {
      const PortDecl* in = d.find_input(l.to.port);
      const Node& src = nodes_.at(l.from.node);
      return !in || in->type != decl(src).find_output(l.from.port)->type;
    }
    return false;
  });
  return ok_status();
}

Status Graph::remove_node(const std::string& id) {
  if (!nodes_.erase(id)) return node_error(id, "no such node");
  std::erase_if(links_, [&](const Link& l) { return l.from.node == id || l.to.node == id; });
  drop_bindings(interface_, id, nullptr);
  return ok_status();
}

Status Graph::set_bypassed(const std::string& id, bool is_bypassed) {
  auto it = nodes_.find(id);
  if (it == nodes_.end()) return node_error(id, "no such node");
  if (is_bypassed && decl(it->second).pass_through.empty())
    return node_error(id, it->second.type +
                              " cannot be bypassed: it has no input of the same type as an "
                              "output to pass through");
  it->second.is_bypassed = is_bypassed;
  return ok_status();
}

Status Graph::set_param(const std::string& id, const std::string& param, ParamValue value) {
  // A driven param follows its exposed param: setting it sets that one, and so all it drives.
  if (const ExposedParam* driver = interface_.driver_of(id, param)) {
    const std::string name = driver->decl.name;
    if (auto s = set_exposed_value(name, std::move(value)); !s)
      return param_error(id, param,
                         "(driven by the exposed param \"" + name + "\"): " + s.error().message);
    return ok_status();
  }
  auto it = nodes_.find(id);
  if (it != nodes_.end() && it->second.composite && it->second.type == "Subgraph" &&
      param == "path")
    return param_error(id, param,
                       "a Subgraph's file is changed by reloading it (graph::set_subgraph_path)");
  return write_param(id, param, std::move(value));
}

Status Graph::write_param(const std::string& id, const std::string& param, ParamValue value) {
  auto it = nodes_.find(id);
  if (it == nodes_.end()) return node_error(id, "no such node");
  const ParamDecl* p = decl(it->second).find_param(param);
  if (!p) {
    std::string known;
    for (const auto& q : decl(it->second).params) known += (known.empty() ? "" : ", ") + q.name;
    return param_error(id, param.substr(0, 64),
                       "node type " + it->second.type + " has no such parameter (known: " +
                           (known.empty() ? "none" : known) + ")");
  }
  // Ints are accepted where floats are declared, so callers need not care about literals.
  if (p->type == ParamType::kFloat && std::holds_alternative<std::int64_t>(value))
    value = static_cast<double>(std::get<std::int64_t>(value));
  if (auto e = check_param_value(*p, value)) return param_error(id, param, *e);
  it->second.params[param] = std::move(value);
  return ok_status();
}

Status Graph::set_ui(const std::string& id, NodeUi ui) {
  auto it = nodes_.find(id);
  if (it == nodes_.end()) return node_error(id, "no such node");
  it->second.ui = ui;
  return ok_status();
}

std::vector<Link> Graph::links_into(const std::string& node, const std::string& port) const {
  std::vector<Link> out;
  for (const auto& l : links_)
    if (l.to.node == node && l.to.port == port) out.push_back(l);
  return out;
}

std::map<std::string, std::vector<std::string>> Graph::successors() const {
  std::map<std::string, std::vector<std::string>> next;
  for (const auto& l : links_) next[l.from.node].push_back(l.to.node);
  return next;
}

std::vector<std::string> Graph::find_path(const std::string& from, const std::string& to) const {
  // Depth-first search with an explicit stack; parents reconstruct the path.
  std::map<std::string, std::string> parent;
  const auto next = successors();
  std::vector<std::string> stack{from};
  parent[from] = "";
  while (!stack.empty()) {
    std::string at = stack.back();
    stack.pop_back();
    if (at == to) {
      std::vector<std::string> path;
      for (std::string n = to; !n.empty(); n = parent[n]) path.push_back(n);
      std::reverse(path.begin(), path.end());
      return path;
    }
    auto it = next.find(at);
    if (it == next.end()) continue;
    for (const auto& n : it->second)
      if (!parent.count(n)) {
        parent[n] = at;
        stack.push_back(n);
      }
  }
  return {};
}

Status Graph::connect(const Link& link) {
  const std::string text = link.from.to_string() + " -> " + link.to.to_string();
  const Node* src = find_node(link.from.node);
  const Node* dst = find_node(link.to.node);
  if (!src)
    return node_error(link.from.node, "link " + text + " starts at a node that does not exist");
  if (!dst) return node_error(link.to.node, "link " + text + " ends at a node that does not exist");
  const PortDecl* out = decl(*src).find_output(link.from.port);
  if (!out) {
    if (decl(*src).find_input(link.from.port))
      return port_error(src->id, link.from.port, "is an input; links start at an output");
    return port_error(src->id, link.from.port, src->type + " has no such output");
  }
  const PortDecl* in = decl(*dst).find_input(link.to.port);
  if (!in) {
    if (decl(*dst).find_output(link.to.port))
      return port_error(dst->id, link.to.port, "is an output; links end at an input");
    return port_error(dst->id, link.to.port, dst->type + " has no such input");
  }
  if (out->type != in->type)
    return port_error(
        dst->id, link.to.port,
        "expects " + in->type + " but " + link.from.to_string() + " gives " + out->type);
  if (std::binary_search(links_.begin(), links_.end(), link))
    return port_error(dst->id, link.to.port, "link " + text + " already exists");
  if (!in->is_multi) {
    for (const auto& l : links_)
      if (l.to == link.to)
        return port_error(dst->id, link.to.port,
                          "already connected to " + l.from.to_string() +
                              "; disconnect it first (this input takes one link)");
    if (const InterfacePort* port = interface_input_at(link.to))
      return port_error(dst->id, link.to.port,
                        "is fed by the graph's interface input \"" + port->name +
                            "\"; this input takes one link");
  }
  if (links_.size() >= kMaxLinks) return node_error(dst->id, "the graph has too many links");
  if (link.from.node == link.to.node)
    return node_error(dst->id, "link " + text + " would connect the node to itself (a cycle)");
  if (auto path = find_path(link.to.node, link.from.node); !path.empty()) {
    std::string cycle;
    for (const auto& n : path) cycle += n + " -> ";
    return node_error(dst->id, "link " + text + " would create a cycle: " + cycle + path.front());
  }
  links_.insert(std::upper_bound(links_.begin(), links_.end(), link), link);
  return ok_status();
}

Status Graph::disconnect(const Link& link) {
  auto it = std::lower_bound(links_.begin(), links_.end(), link);
  if (it == links_.end() || !(*it == link))
    return port_error(link.to.node, link.to.port, "no link from " + link.from.to_string());
  links_.erase(it);
  return ok_status();
}

Status Graph::validate_node(const std::string& id) const {
  const Node* node = find_node(id);
  if (!node) return node_error(id, "no such node");
  const NodeDecl& d = decl(*node);
  for (const auto& in : d.inputs) {
    if (!in.is_required || !links_into(id, in.name).empty()) continue;
    if (interface_input_at(Endpoint{id, in.name})) continue;  // fed from outside
    if (node->is_bypassed && !d.pass_through.empty() && d.pass_through.front().input != in.name)
      continue;
    return port_error(id, in.name, "required input is not connected (expects " + in.type + ")");
  }
  if (d.validate) {
    if (auto issue = d.validate(ParamSet(d.params, node->params)))
      return param_error(id, issue->param, issue->message);
  }
  return ok_status();
}

Status Graph::validate() const {
  for (const auto& [id, node] : nodes_)
    if (auto s = validate_node(id); !s) return s;
  return ok_status();
}

std::vector<std::string> Graph::topological_order() const {
  // Kahn's algorithm with an ordered ready set: deterministic for the same graph.
  std::map<std::string, int> pending;
  for (const auto& [id, node] : nodes_) pending[id] = 0;
  for (const auto& l : links_) ++pending[l.to.node];
  const auto next = successors();
  std::set<std::string> ready;
  for (const auto& [id, count] : pending)
    if (count == 0) ready.insert(id);
  std::vector<std::string> order;
  while (!ready.empty()) {
    std::string id = *ready.begin();
    ready.erase(ready.begin());
    order.push_back(id);
    if (auto it = next.find(id); it != next.end())
      for (const auto& n : it->second)
        if (--pending[n] == 0) ready.insert(n);
  }
  assert(order.size() == nodes_.size() && "Graph invariant broken: a cycle slipped in");
  return order;
}

std::vector<std::string> Graph::upstream_closure(const std::vector<std::string>& targets) const {
  std::map<std::string, std::vector<std::string>> prev;
  for (const auto& l : links_) prev[l.to.node].push_back(l.from.node);
  std::set<std::string> needed;
  std::vector<std::string> stack;
  for (const auto& t : targets)
    if (nodes_.count(t) && needed.insert(t).second) stack.push_back(t);
  while (!stack.empty()) {
    std::string at = stack.back();
    stack.pop_back();
    if (auto it = prev.find(at); it != prev.end())
      for (const auto& n : it->second)
        if (needed.insert(n).second) stack.push_back(n);
  }
  std::vector<std::string> out;
  for (const auto& id : topological_order())
    if (needed.count(id)) out.push_back(id);
  return out;
}

}  // namespace grotto::graph
