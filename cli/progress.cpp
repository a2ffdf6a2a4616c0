#include "cli/progress.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <mutex>
#include <string>

namespace grotto::cli {
namespace {

using Clock = std::chrono::steady_clock;
constexpr int kBarWidth = 24;
constexpr auto kRedrawInterval = std::chrono::milliseconds(80);

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

struct Progress::State {
  bool is_enabled = false;
  std::mutex mutex;
  struct Running {
    std::string type;
    Clock::time_point start;
    double fraction = -1;  // < 0: the node has not reported progress
  };
  std::map<std::string, Running> running;
  Clock::time_point last_draw{};

  // One status line, redrawn in place: "\r" + clear to end of line.
  void draw_line(const std::string& id, const Running& r) {
    std::string bar;
    if (r.fraction >= 0) {
      const int filled = static_cast<int>(r.fraction * kBarWidth + 0.5);
      bar = " [" + std::string(static_cast<std::size_t>(filled), '#') +
            std::string(static_cast<std::size_t>(kBarWidth - filled), '-') + "] " +
            std::to_string(static_cast<int>(r.fraction * 100 + 0.5)) + "%";
    }
    std::fprintf(stderr, "\r\033[K  %-16s %-12s %6.1f s%s", id.c_str(), r.type.c_str(),
                 seconds_since(r.start), bar.c_str());
    std::fflush(stderr);
    last_draw = Clock::now();
  }
};

Progress::Progress(bool is_enabled) : state_(std::make_unique<State>()) {
  state_->is_enabled = is_enabled;
}

Progress::~Progress() = default;

bool Progress::should_show(bool is_quiet) { return !is_quiet && ::isatty(STDERR_FILENO) == 1; }

void Progress::attach(graph::EvalOptions& options) {
  if (!state_->is_enabled) return;
  State* s = state_.get();
  options.on_node_start = [s](const std::string& id, const std::string& type) {
    std::lock_guard lock(s->mutex);
    auto& r = s->running[id];
    r = {type, Clock::now(), -1};
    s->draw_line(id, r);
  };
  options.on_progress = [s](const std::string& id, double fraction) {
    std::lock_guard lock(s->mutex);
    const auto it = s->running.find(id);
    if (it == s->running.end()) return;
    it->second.fraction = fraction;
    if (Clock::now() - s->last_draw >= kRedrawInterval || fraction >= 1) s->draw_line(id, it->second);
  };
  auto previous = std::move(options.on_node_done);
  options.on_node_done = [s, previous](const graph::NodeReport& report) {
    if (previous) previous(report);
    std::lock_guard lock(s->mutex);
    const auto it = s->running.find(report.id);
    if (it == s->running.end()) return;  // cached or not run: nothing was drawn for it
    std::fprintf(stderr, "\r\033[K  %-16s %-12s %6.1f s  %s\n", report.id.c_str(), report.type.c_str(),
                 report.ms / 1000.0, graph::node_status_name(report.status));
    std::fflush(stderr);
    s->running.erase(it);
    if (!s->running.empty()) s->draw_line(s->running.begin()->first, s->running.begin()->second);
  };
}

}  // namespace grotto::cli
