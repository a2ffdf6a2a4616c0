// Designer-like edits of a graph file for the geometry fuzz harness (issue 11 item 4): control
// points moved, swapped and sent far away, tangents and radius scales set, sliders pushed to
// their ends. Every edit stays inside the ranges `grotto nodes --json` declares, so each case is
// a graph an editor user can reach.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace grotto::fuzz {

// Deterministic generator (splitmix64): the same seed gives the same numbers on every platform,
// unlike the std:: distributions, whose results are implementation-defined.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next();
  double uniform();  // [0, 1)
  double uniform(double lo, double hi);  // [lo, hi)
  std::uint64_t below(std::uint64_t count);  // [0, count); count > 0
  bool chance(double p);  // true with probability p

 private:
  std::uint64_t state_;
};

// The parameter declarations of every node type: `grotto nodes --json`'s "nodes" array, keyed by
// type id, then by param name (each entry is that param's JSON object: type, min, max, choices...).
using NodeDecls = std::map<std::string, std::map<std::string, nlohmann::json>>;
NodeDecls parse_node_decls(const nlohmann::json& nodes_json);

struct FuzzCase {
  nlohmann::json graph;  // the edited graph, in the graph file format
  // One line per edit, e.g. `spline: points[3].position z 2400 -> 0`.
  std::vector<std::string> edits;
  // Per edit, its JSON patch (RFC 6902) against the graph as it was before that edit, so each
  // edit can be applied alone to the source graph to find which one fails.
  std::vector<nlohmann::json> patches;
};

// The graph with every Subgraph node replaced by a Group holding that file's graph (paths
// relative to `dir`, the graph's folder), so a case is one self-contained file that can be
// written anywhere and kept as a regression. Throws std::runtime_error for an unreadable file.
nlohmann::json inline_subgraphs(const nlohmann::json& graph, const std::string& dir, int depth = 0);

// Applies 1 to 3 edits (to nodes inside groups too; a param an exposed param drives is edited
// where its value lives) to `graph`, chosen from (seed, case_index) alone: the same three values
// always give the same case. Nodes whose types are missing from `decls` are left alone.
FuzzCase mutate_graph(const nlohmann::json& graph, const NodeDecls& decls, std::uint64_t seed,
                      std::uint64_t case_index);

}  // namespace grotto::fuzz
