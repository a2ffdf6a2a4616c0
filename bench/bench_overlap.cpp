// The broad phase alone (nodes/kernels/overlap.hpp) on a shipped cave's Noise output, tube and
// tunnel together: the boxes Boolean's intersection tests start from.
#include <benchmark/benchmark.h>

#include <atomic>

#include <glm/common.hpp>

#include "bench/bench_graphs.hpp"
#include "nodes/kernels/overlap.hpp"
#include "nodes/kernels/types.hpp"

namespace {

using namespace grotto;

std::vector<kernels::Box3> triangle_boxes(const char* name) {
  const auto e = bench::evaluate_shipped(name, {"noise"});
  std::vector<kernels::Box3> boxes;
  for (const char* port : {"mesh", "tunnel"}) {
    const auto& m = e->output<kernels::Mesh>("noise", port);
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
      const glm::vec3& a = m.positions[m.indices[3 * t]];
      const glm::vec3& b = m.positions[m.indices[3 * t + 1]];
      const glm::vec3& c = m.positions[m.indices[3 * t + 2]];
      boxes.push_back({glm::min(a, glm::min(b, c)), glm::max(a, glm::max(b, c))});
    }
  }
  return boxes;
}

void broad_phase(benchmark::State& state, const char* name) {
  const auto boxes = triangle_boxes(name);
  std::uint64_t pairs = 0;
  for (auto _ : state) {
    std::atomic<std::uint64_t> total{0};
    auto done = kernels::for_each_overlapping_pair(
        boxes, nullptr, [&](const kernels::BoxPair*, std::size_t n) {
          total.fetch_add(n, std::memory_order_relaxed);  // once a batch: uncontended
        });
    pairs = total.load();
    if (!done.ok()) {
      state.SkipWithError(done.error().message.c_str());
      return;
    }
  }
  state.counters["boxes"] = static_cast<double>(boxes.size());
  state.counters["pairs"] = static_cast<double>(pairs);
  state.counters["boxes_per_s"] =
      benchmark::Counter(static_cast<double>(boxes.size()), benchmark::Counter::kIsIterationInvariantRate);
}

}  // namespace

BENCHMARK_CAPTURE(broad_phase, paper_default, "paper-default.json")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(broad_phase, looping_128, "looping-128.json")->Unit(benchmark::kMillisecond)->UseRealTime();
