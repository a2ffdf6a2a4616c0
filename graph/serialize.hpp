// The graph file format (docs/graph-format.md): JSON with `format` and `version`, sorted keys,
// nodes keyed by id, links sorted, so files diff and merge cleanly. Graph files are shared
// between people and treated as untrusted input.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "graph/error.hpp"
#include "graph/graph.hpp"

namespace grotto::graph {

inline constexpr const char* kGraphFormat = "grotto-graph";
inline constexpr int kGraphVersion = 2;
inline constexpr std::size_t kMaxGraphFileBytes = 64u << 20;

// Parses and checks a graph. Every node, param and link goes through the same checks as an
// edit. Unconnected required inputs and cross-param rules are not load errors (the editor opens
// work in progress); run Graph::validate() before evaluating. Errors name the node, port or
// param; JSON syntax errors give the byte offset. Older versions are migrated on load.
//
// Subgraph and LoadMesh paths are relative to the file that names them and must stay inside the
// top-level graph's folder or an asset root (graph/compose.hpp). Subgraph files are read here;
// a cycle of files is refused with the chain named.
struct LoadOptions {
  std::string dir;  // load_graph only: the folder the text's paths start from ("" = working dir)
  std::vector<std::string> asset_roots;  // extra folders paths may reach (--asset-root)
};
Expected<Graph> load_graph(std::string_view json_text, const Registry& registry,
                           const LoadOptions& options = {});
Expected<Graph> load_graph_file(const std::string& path, const Registry& registry,
                                const LoadOptions& options = {});

// Points a Subgraph node at another file (relative to the graph's folder) and reloads it: the
// `--set NODE.path=` of a Subgraph, and the editor's path field.
Status set_subgraph_path(Graph& graph, const std::string& id, const std::string& path);

// Canonical text: 2-space indent, sorted keys, every param written (except those an exposed
// param drives: the interface holds their value), groups inline, trailing newline.
// load_graph(save_graph(g)) reproduces g exactly.
// `view_json`: the editor's layout (reroute dots, comment frames), the text of a JSON object
// written as the file's top-level "view" ("" or "{}" = none). View state only: load_graph checks
// that it is an object and otherwise ignores it, so it never reaches a Graph, a cache key or
// graph_content_hash.
std::string save_graph(const Graph& graph, const std::string& view_json = "");

// The top-level "view" object of a graph file as compact JSON text with sorted keys ("" when
// there is none or it is empty). What is inside is the editor's to check (editor/model/layout.hpp).
Expected<std::string> load_view(std::string_view json_text);

// Writes `bytes` to `path` atomically: a temporary file in the same folder, then rename.
// On failure nothing is left behind and the old file (if any) is untouched.
Status write_file_atomic(const std::string& path, std::string_view bytes);

}  // namespace grotto::graph
