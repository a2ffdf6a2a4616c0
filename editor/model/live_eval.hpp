// Live evaluation off the UI thread: one worker thread running the same evaluator and cache as
// the CLI. The UI submits a snapshot of the graph after every edit and never waits. A newer
// submission cancels the running evaluation (nodes poll the flag between and inside steps) and
// only the newest waiting snapshot is run, so a burst of slider edits costs one evaluation. A
// cancelled evaluation is discarded; the last finished one stays available for display.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "graph/disk_cache.hpp"
#include "graph/evaluator.hpp"

namespace grotto::editor {

// Background threads (the evaluation, TBB's threads helping it, the viewport's coarse meshes)
// run at a lower priority than the UI thread and the GL driver's threads, so that a frame never
// waits for the cores. At nice +10 the UI wins ~9 of 10 time slices it competes for; at +5 a
// frame orbiting long-cave-128 during an evaluation still reached 35-54 ms now and then (docs/
// benchmarks.md). An evaluation beside another busy program (a build) still gets a tenth of a
// core, where nice +19 or SCHED_IDLE would starve it. Lowers the calling thread; Linux sets nice
// per thread, elsewhere this does nothing.
constexpr int kBackgroundNice = 10;
void lower_this_thread_priority();

struct LiveResult {
  std::uint64_t revision = 0;  // the Document revision that was evaluated
  std::shared_ptr<const graph::Graph> graph;  // the snapshot that was evaluated
  graph::EvalResult result;
  double latency_ms = 0;  // from submit() to the result being available
};

struct LiveStatus {
  bool is_busy = false;  // an evaluation is running or waiting
  std::string running_node;  // the node executing now ("" if none)
  double fraction = 0;  // its reported progress, 0..1
  std::uint64_t evaluations = 0;  // finished (not cancelled) evaluations so far
  std::uint64_t cancelled = 0;  // evaluations cancelled or discarded as superseded
};

// `graph` with provenance stamped on its export nodes exactly as `grotto eval` stamps it (no
// overrides), so the editor's Export .glb and the CLI give the same bytes for the same file.
std::shared_ptr<const graph::Graph> with_provenance(const std::shared_ptr<const graph::Graph>& graph);

class LiveEvaluator {
 public:
  explicit LiveEvaluator(std::size_t cache_bytes = std::size_t{1} << 30);
  ~LiveEvaluator();  // cancels the running evaluation and joins the worker
  LiveEvaluator(const LiveEvaluator&) = delete;
  LiveEvaluator& operator=(const LiveEvaluator&) = delete;

  // Queues `graph` for evaluation of `targets` (empty = every node). A graph with groups or
  // Subgraphs is flattened first (graph/compose.hpp): the result and its `graph` use the inner
  // ids ("group/inner"), and a target group means all of its inner nodes. Returns false and does
  // nothing when the graph's cache keys and targets equal the last submission's: moving nodes
  // or selecting never re-evaluates. Never blocks on the evaluation.
  bool submit(std::shared_ptr<const graph::Graph> graph, std::uint64_t revision,
              std::vector<std::string> targets = {});
  // Backs the in-memory cache with a persistent one shared with `grotto eval --cache` (call
  // before the first submit).
  void attach_disk_cache(std::shared_ptr<graph::DiskCache> disk) { cache_.attach_disk(std::move(disk)); }
  // Called from the worker thread whenever status() or latest() changed, so an event-driven UI
  // can wake up: with is_finished false when a node started or made progress, true when an
  // evaluation finished or was discarded (show it at once). Must be thread-safe and quick (e.g.
  // glfwPostEmptyEvent). Set before the first submit.
  void set_on_change(std::function<void(bool is_finished)> on_change) {
    on_change_ = std::move(on_change);
  }
  // The last finished evaluation, or null before the first one. Cheap; call every frame.
  std::shared_ptr<const LiveResult> latest() const;
  LiveStatus status() const;
  // Blocks until no evaluation is running or waiting, or `timeout_s` passed. For tests and
  // `--screenshot`; the interactive UI never calls it. Returns true when idle.
  bool wait_idle(double timeout_s);

 private:
  struct Job {
    std::shared_ptr<const graph::Graph> graph;
    std::uint64_t revision = 0;
    std::vector<std::string> targets;
    std::shared_ptr<std::atomic<bool>> cancel;
    double submit_time_ms = 0;
  };
  void run();

  graph::Cache cache_;
  mutable std::mutex mutex_;
  std::condition_variable wake_, idle_;
  std::unique_ptr<Job> pending_;
  std::shared_ptr<std::atomic<bool>> running_cancel_;
  bool is_running_ = false, is_stopping_ = false;
  std::map<std::string, graph::Hash128> last_keys_;
  std::vector<std::string> last_targets_;
  bool has_submitted_ = false;
  std::shared_ptr<const LiveResult> latest_;
  LiveStatus status_;
  std::function<void(bool)> on_change_;
  // Runs the evaluations, below the UI's priority (and so do TBB's threads helping it).
  std::thread worker_;  // last: it starts running in the constructor
};

}  // namespace grotto::editor
