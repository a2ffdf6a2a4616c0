#include "graph/provenance.hpp"

#include <nlohmann/json.hpp>

#include "graph/hash.hpp"
#include "graph/serialize.hpp"

namespace grotto::graph {

const char* grotto_version() { return GROTTO_VERSION; }

std::string graph_content_hash(const Graph& g) {
  Graph copy = g;
  for (const auto& [id, node] : g.nodes()) copy.set_ui(id, NodeUi{});
  return Hasher().add(save_graph(copy)).digest().hex();
}

Expected<std::string> stamp_provenance(Graph& g, const std::string& export_node,
                                       const std::map<std::string, std::string>& overrides) {
  using nlohmann::json;
  const std::string hash = graph_content_hash(g);
  const Node* node = g.find_node(export_node);
  const ParamDecl* p = node ? g.decl(*node).find_param("asset_extras") : nullptr;
  if (!p || p->type != ParamType::kString) return hash;
  json extras = json::parse(std::get<std::string>(node->params.at("asset_extras")), nullptr, false);
  if (!extras.is_object()) extras = json::object();  // the node reports a malformed value itself
  json seeds = json::object();
  for (const auto& [id, n] : g.nodes())
    if (auto it = n.params.find("seed"); it != n.params.end() && std::holds_alternative<std::int64_t>(it->second))
      seeds[id + ".seed"] = std::get<std::int64_t>(it->second);
  json exposed = json::object();
  for (const auto& e : g.interface().params)
    exposed[e.decl.name] = param_to_json(e.decl, e.decl.default_value);
  extras["grotto"] = {{"graph_hash", hash}, {"version", grotto_version()},
                      {"seeds", std::move(seeds)}, {"overrides", json(overrides)}};
  if (!exposed.empty()) extras["grotto"]["exposed"] = std::move(exposed);
  if (auto s = g.set_param(export_node, "asset_extras", extras.dump()); !s) return s.error();
  return hash;
}

}  // namespace grotto::graph
