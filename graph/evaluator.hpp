// Evaluates a graph: one evaluator for the CLI and the editor. Evaluation is demand-driven from
// the targets: a node whose cache key is known is not re-run and does not ask for its inputs; a
// failure is recorded on its node, its dependents are marked as such, and independent branches
// still finish.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "graph/cache.hpp"
#include "graph/graph.hpp"

namespace grotto::graph {

enum class NodeStatus {
  kComputed,        // executed this run
  kCached,          // output reused from the cache
  kFailed,          // the node itself failed (see error)
  kUpstreamFailed,  // not run: an input's node failed
  kCancelled,       // not run: the evaluation was cancelled
  kNotNeeded,       // not run or loaded: everything it feeds was already cached
};
const char* node_status_name(NodeStatus status);

struct PortSummary {
  std::string port, type;
  std::vector<std::pair<std::string, std::int64_t>> counts;  // from PortTypeInfo::summarize
};

struct NodeReport {
  std::string id, type;
  NodeStatus status = NodeStatus::kComputed;
  double ms = 0;        // wall time of execute (0 when cached or not run)
  Error error;          // set when kFailed / kUpstreamFailed
  Hash128 key;          // cache key
  std::vector<PortSummary> outputs;
  std::vector<std::string> warnings;  // ExecContext::warn, also on a cache hit
  bool is_bypassed = false;  // passed its input through (status kComputed, ms 0)
};

struct EvalOptions {
  // Evaluate these and what feeds them; empty = every node. Every target's outputs are in the
  // result (cached or computed), even when a target it feeds is a cache hit.
  std::vector<std::string> targets;
  bool is_parallel = true;           // run independent nodes concurrently
  const std::atomic<bool>* cancel = nullptr;  // checked between nodes and by nodes that poll
  // Called once per node as it finishes (possibly from a worker thread, never concurrently).
  std::function<void(const NodeReport&)> on_node_done;
  // Called once per node just before it starts executing (not for cache hits).
  std::function<void(const std::string& id, const std::string& type)> on_node_start;
  // Called when an executing node reports progress (0..1), possibly from worker threads.
  std::function<void(const std::string& id, double fraction)> on_progress;
  // Drop each node's outputs, from the result and from the memory cache (a disk cache keeps
  // its copy), once every node of the evaluated set that reads them has run; the targets'
  // outputs stay. For one-shot runs (`grotto eval`): a later stage then reuses the memory an
  // earlier one freed instead of touching new pages, which cost ~8 us each on the development
  // VM, and the peak is lower.
  bool is_releasing_read_outputs = false;
};

struct EvalResult {
  std::vector<NodeReport> nodes;  // every node of the evaluated set, in topological order
  std::map<std::string, std::shared_ptr<const CachedOutputs>> outputs;  // per node that produced
  double total_ms = 0;

  bool ok() const;               // every node computed or cached
  bool has_bad_input() const;    // a failure was caused by parameter values (CLI exit 2)
  const NodeReport* report(const std::string& id) const;
  Value output(const std::string& node, const std::string& port, const Graph& graph) const;
};

// Cache key of every node of `graph` (type, version, params, input keys), without evaluating.
std::map<std::string, Hash128> cache_keys(const Graph& graph);

EvalResult evaluate(const Graph& graph, Cache& cache, const EvalOptions& options = {});

}  // namespace grotto::graph
