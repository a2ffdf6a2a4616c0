// Provenance for exported files, so a mesh in an engine can be traced back to its graph. Shared
// by `grotto eval` and the editor's export, so both write the same bytes for the same graph.
#pragma once

#include <map>
#include <string>

#include "graph/error.hpp"
#include "graph/graph.hpp"

namespace grotto::graph {

// This build's version (the CMake project version).
const char* grotto_version();

// Content hash of a graph as evaluated: its canonical text without editor view state.
std::string graph_content_hash(const Graph& graph);

// Sets `export_node`'s string param `asset_extras` (if it declares one) to its JSON object plus
// {"grotto": {graph_hash, version, seeds, overrides, exposed}} and returns the graph hash
// (computed before the stamp). Seeds are every whole-number param named "seed"; exposed holds
// the value of every param the graph's interface exposes (omitted when it exposes none). Deterministic: no dates or host
// names; overrides are keyed by "NODE.PARAM", so their order does not change the file.
Expected<std::string> stamp_provenance(Graph& graph, const std::string& export_node,
                                       const std::map<std::string, std::string>& overrides);

}  // namespace grotto::graph
