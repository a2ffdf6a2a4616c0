// What `eval`, `batch` and wedges share: load a graph with overrides, evaluate its export node,
// write the file atomically, and describe the outcome. Talks to graph/ and the registry only.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "graph/disk_cache.hpp"
#include "graph/evaluator.hpp"
#include "graph/graph.hpp"

namespace grotto::cli {

constexpr int kExitOk = 0;
constexpr int kExitEvalFailed = 1;
constexpr int kExitBadInput = 2;

// A `NODE.PARAM=VALUE` override, or `NAME=VALUE` for a param the graph exposes (node "").
struct Override {
  std::string node, param, value;
  std::string key() const { return node.empty() ? param : node + "." + param; }
  std::string text() const { return key() + "=" + value; }
};
graph::Expected<Override> parse_override(const std::string& text);

// Parses every `--set` text; the first malformed one is the error.
graph::Expected<std::vector<Override>> parse_overrides(const std::vector<std::string>& texts);

// Backs `cache` with the disk cache in `dir` ("" = none, returns nullptr); the error names --cache.
graph::Expected<std::shared_ptr<graph::DiskCache>> attach_disk_cache(graph::Cache& cache,
                                                                     const std::string& dir);

// Applies overrides through the same checks as the loader. A NAME=VALUE sets the exposed param
// (and so every param it drives); a Subgraph's NODE.path=FILE reloads it from that file.
graph::Status apply_overrides(graph::Graph& graph, const std::vector<Override>& overrides);

// Folders outside the graph's own that Subgraph and LoadMesh paths may reach (--asset-root),
// for every load of this process. Set once by main before any command runs.
std::vector<std::string>& asset_roots();

// Loads (with asset_roots()), applies overrides and validates; composite nodes kept.
graph::Expected<graph::Graph> load_with_overrides(const std::string& path,
                                                  const std::vector<Override>& overrides);

// load_with_overrides, then flattened (graph/compose.hpp) and validated again: what is
// evaluated. Inner nodes have ids "outer/inner". Errors name the node and param; all are bad
// input.
graph::Expected<graph::Graph> load_for_eval(const std::string& path,
                                            const std::vector<Override>& overrides);

// The output port holding the file to write (e.g. ExportGltf.glb): the only one, or that of
// `node_id`. Errors (none, several, unknown) are bad input.
graph::Expected<graph::Endpoint> find_file_output(const graph::Graph& graph,
                                                  const std::string& node_id);

struct Outcome {
  int exit_code = kExitOk;
  std::vector<graph::Error> errors;  // the failing nodes' errors, or the load error
  std::optional<graph::EvalResult> result;
  std::string output_path;  // written file, when exit_code == 0
  std::int64_t vertices = 0, triangles = 0, nodes = 0;  // from the written file's summary
  std::int64_t instances = 0, volume_l = 0;  // placed assets; the cave's enclosed litres
  std::size_t bytes = 0;
  double ms = 0;  // wall time of load + evaluation + write
  std::string graph_hash;
};

struct Job {
  std::string graph_path;
  std::vector<Override> overrides;
  std::string node_id;  // export node, "" = the only one
  std::string output_path;  // parent folders are created
  graph::Cache* cache = nullptr;  // shared across jobs of one run; required
  graph::EvalOptions options;  // targets are set by run_job
};

// Never throws; prints nothing.
Outcome run_job(const Job& job);

// `--stats`-style JSON of one outcome.
nlohmann::json outcome_json(const Outcome& outcome, const graph::CacheStats& cache,
                            const graph::DiskCache* disk);

}  // namespace grotto::cli
