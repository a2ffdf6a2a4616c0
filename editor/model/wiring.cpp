#include "editor/model/wiring.hpp"

#include <algorithm>

#include "editor/model/commands.hpp"

namespace grotto::editor {
namespace {

std::vector<const graph::PortDecl*> of_type(const std::vector<graph::PortDecl>& ports,
                                            const std::string& type) {
  std::vector<const graph::PortDecl*> out;
  for (const auto& p : ports)
    if (p.type == type) out.push_back(&p);
  return out;
}

// Pairs outputs with inputs: same names first, then the rest in declaration order into the
// required inputs left (an optional input, such as ExportGltf's navmesh, is fed by name only).
std::vector<std::pair<const graph::PortDecl*, const graph::PortDecl*>> pair_ports(
    std::vector<const graph::PortDecl*> outs, std::vector<const graph::PortDecl*> ins) {
  std::vector<std::pair<const graph::PortDecl*, const graph::PortDecl*>> pairs;
  for (auto o = outs.begin(); o != outs.end();) {
    const auto i = std::find_if(ins.begin(), ins.end(),
                                [&](const graph::PortDecl* p) { return p->name == (*o)->name; });
    if (i == ins.end()) {
      ++o;
      continue;
    }
    pairs.emplace_back(*o, *i);
    ins.erase(i);
    o = outs.erase(o);
  }
  std::erase_if(ins, [](const graph::PortDecl* p) { return !p->is_required; });
  for (std::size_t k = 0; k < std::min(outs.size(), ins.size()); ++k)
    pairs.emplace_back(outs[k], ins[k]);
  return pairs;
}

}  // namespace

std::vector<std::string> types_taking(const graph::Registry& registry,
                                      const std::string& port_type) {
  std::vector<std::string> out;
  for (const auto* d : registry.nodes())
    if (!d->is_composite && !of_type(d->inputs, port_type).empty()) out.push_back(d->type_id);
  return out;
}

std::vector<graph::Link> links_for_drop(const graph::Graph& graph, const graph::Endpoint& from,
                                        const graph::NodeDecl& decl, const std::string& new_id) {
  const auto* source = graph.find_node(from.node);
  if (!source) return {};
  const auto& source_decl = graph.decl(*source);
  const auto* dragged = source_decl.find_output(from.port);
  if (!dragged) return {};
  const auto ins = of_type(decl.inputs, dragged->type);
  if (ins.empty()) return {};
  const auto outs = of_type(source_decl.outputs, dragged->type);
  std::vector<graph::Link> links;
  if (outs.size() > 1 && ins.size() > 1) {
    for (const auto& [o, i] : pair_ports(outs, ins))
      links.push_back({{from.node, o->name}, {new_id, i->name}});
    if (std::any_of(links.begin(), links.end(),
                    [&](const graph::Link& l) { return l.from == from; }))
      return links;
    links.clear();
  }
  const auto same_name = std::find_if(
      ins.begin(), ins.end(), [&](const graph::PortDecl* p) { return p->name == from.port; });
  links.push_back({from, {new_id, (same_name != ins.end() ? *same_name : ins.front())->name}});
  return links;
}

graph::Expected<std::string> add_node_connected(Document& doc, const std::string& type, double x,
                                                double y, const graph::Endpoint& from) {
  const auto* decl = doc.registry().find_node(type);
  if (!decl) return graph::Error{"", "", "", "unknown node type \"" + type + "\""};
  const std::string id = unique_node_id(doc.shown(), id_base_for_type(type));
  const auto links = links_for_drop(doc.shown(), from, *decl, id);
  auto s =
      doc.apply("Add " + type + " from " + from.to_string(), [&](graph::Graph& g) -> graph::Status {
        if (auto st = g.add_node(id, type); !st) return st;
        if (auto st = g.set_ui(id, {x, y}); !st) return st;
        for (const auto& l : links)
          if (auto st = g.connect(l); !st) return st;
        return graph::ok_status();
      });
  if (!s) return s.error();
  return id;
}

}  // namespace grotto::editor
