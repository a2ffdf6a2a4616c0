#include "editor/model/live_eval.hpp"

#include "graph/compose.hpp"
#include "graph/provenance.hpp"

#include <chrono>

#include <tbb/task_scheduler_observer.h>

#if defined(__linux__)
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

namespace grotto::editor {
namespace {

double now_ms() {
  using namespace std::chrono;
  return duration<double, std::milli>(steady_clock::now().time_since_epoch()).count();
}

// TBB's worker threads run the evaluation's parallel loops: each is lowered when it joins the
// arena of the thread that creates this (an observer sees the arena of its creator's thread).
class WorkerPriority final : public tbb::task_scheduler_observer {
 public:
  WorkerPriority() { observe(true); }
  ~WorkerPriority() override { observe(false); }
  void on_scheduler_entry(bool is_worker) override {
    if (is_worker) lower_this_thread_priority();
  }
};

}  // namespace

void lower_this_thread_priority() {
#if defined(__linux__)
  (void)setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), kBackgroundNice);
#endif
}

std::shared_ptr<const graph::Graph> with_provenance(
    const std::shared_ptr<const graph::Graph>& graph) {
  auto stamped = std::make_shared<graph::Graph>(*graph);
  for (const auto& [id, node] : graph->nodes())
    for (const auto& port : graph->decl(node).outputs)
      if (const auto* type = graph->registry().find_port_type(port.type);
          type && type->file_bytes) {
        graph::stamp_provenance(*stamped, id, {});  // a node without asset_extras is left alone
        break;
      }
  return stamped;
}

LiveEvaluator::LiveEvaluator(std::size_t cache_bytes)
    : cache_(cache_bytes), worker_([this] {
        lower_this_thread_priority();
        const WorkerPriority helpers;  // for the evaluations this thread runs
        run();
      }) {}

LiveEvaluator::~LiveEvaluator() {
  {
    std::lock_guard lock(mutex_);
    is_stopping_ = true;
    pending_.reset();
    if (running_cancel_) running_cancel_->store(true);
  }
  wake_.notify_all();
  worker_.join();
}

bool LiveEvaluator::submit(std::shared_ptr<const graph::Graph> graph, std::uint64_t revision,
                           std::vector<std::string> targets) {
  if (graph::has_composites(*graph)) {
    // Groups and Subgraphs run as their inner nodes ("group/inner"), as in `grotto eval`; a
    // target group stands for all of its inner nodes. If the graph cannot be expanded, it is
    // evaluated as it is and its composite nodes report failure.
    if (auto flat = graph::flatten(*graph)) {
      std::vector<std::string> inner;
      for (const auto& t : targets) {
        if (flat.value().find_node(t)) inner.push_back(t);
        for (const auto& [id, node] : flat.value().nodes())
          if (id.rfind(t + "/", 0) == 0) inner.push_back(id);
      }
      targets = std::move(inner);
      graph = std::make_shared<const graph::Graph>(std::move(flat).value());
    }
  }
  auto keys = graph::cache_keys(*graph);
  std::lock_guard lock(mutex_);
  if (has_submitted_ && keys == last_keys_ && targets == last_targets_) return false;
  has_submitted_ = true;
  last_keys_ = std::move(keys);
  last_targets_ = targets;
  if (pending_) ++status_.cancelled;  // superseded before it started
  auto job = std::make_unique<Job>();
  job->graph = std::move(graph);
  job->revision = revision;
  job->targets = std::move(targets);
  job->cancel = std::make_shared<std::atomic<bool>>(false);
  job->submit_time_ms = now_ms();
  pending_ = std::move(job);
  if (running_cancel_) running_cancel_->store(true);
  status_.is_busy = true;
  wake_.notify_all();
  return true;
}

std::shared_ptr<const LiveResult> LiveEvaluator::latest() const {
  std::lock_guard lock(mutex_);
  return latest_;
}

LiveStatus LiveEvaluator::status() const {
  std::lock_guard lock(mutex_);
  return status_;
}

bool LiveEvaluator::wait_idle(double timeout_s) {
  std::unique_lock lock(mutex_);
  return idle_.wait_for(lock, std::chrono::duration<double>(timeout_s),
                        [this] { return !pending_ && !is_running_; });
}

void LiveEvaluator::run() {
  for (;;) {
    std::unique_ptr<Job> job;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [this] { return is_stopping_ || pending_; });
      if (is_stopping_) return;
      job = std::move(pending_);
      running_cancel_ = job->cancel;
      is_running_ = true;
    }
    graph::EvalOptions options;
    options.targets = job->targets;
    options.cancel = job->cancel.get();
    options.on_node_start = [this](const std::string& id, const std::string&) {
      {
        std::lock_guard lock(mutex_);
        status_.running_node = id;
        status_.fraction = 0;
      }
      if (on_change_) on_change_(false);
    };
    options.on_progress = [this](const std::string&, double fraction) {
      {
        std::lock_guard lock(mutex_);
        status_.fraction = fraction;
      }
      if (on_change_) on_change_(false);
    };
    auto result = std::make_shared<LiveResult>();
    result->revision = job->revision;
    result->graph = job->graph;
    result->result = graph::evaluate(*job->graph, cache_, options);
    bool is_cancelled = job->cancel->load();
    for (const auto& n : result->result.nodes)
      is_cancelled = is_cancelled || n.status == graph::NodeStatus::kCancelled;
    result->latency_ms = now_ms() - job->submit_time_ms;
    {
      std::lock_guard lock(mutex_);
      if (is_cancelled) {
        ++status_.cancelled;
      } else {
        latest_ = std::move(result);
        ++status_.evaluations;
      }
      running_cancel_.reset();
      is_running_ = false;
      status_.running_node.clear();
      status_.fraction = 0;
      status_.is_busy = pending_ != nullptr;
    }
    idle_.notify_all();
    if (on_change_) on_change_(true);
  }
}

}  // namespace grotto::editor
