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

// With `stride` > 0, only pairs with every stride-th box (`among`), as Boolean's overlap
// estimate samples them.
void run_broad_phase(benchmark::State& state, const char* name, std::uint32_t stride) {
  const auto boxes = triangle_boxes(name);
  std::vector<std::uint32_t> among;
  for (std::uint32_t i = 0; stride > 0 && i < boxes.size(); i += stride) among.push_back(i);
  std::uint64_t pairs = 0;
  for (auto _ : state) {
    std::atomic<std::uint64_t> total{0};
    auto done = kernels::for_each_overlapping_pair(
        boxes, stride > 0 ? &among : nullptr, [&](const kernels::BoxPair*, std::size_t n) {
          total.fetch_add(n, std::memory_order_relaxed);  // once a batch: uncontended
        });
    pairs = total.load();
    if (!done.ok()) {
      state.SkipWithError(done.error().message.c_str());
      return;
    }
  }
  state.counters["boxes"] = static_cast<double>(boxes.size());
  state.counters["among"] = static_cast<double>(among.size());
  state.counters["pairs"] = static_cast<double>(pairs);
  state.counters["boxes_per_s"] =
      benchmark::Counter(static_cast<double>(boxes.size()), benchmark::Counter::kIsIterationInvariantRate);
}

void broad_phase(benchmark::State& state, const char* name) { run_broad_phase(state, name, 0); }
void broad_phase_sampled(benchmark::State& state, const char* name) {
  run_broad_phase(state, name, 32);
}

}  // namespace

BENCHMARK_CAPTURE(broad_phase, paper_default, "paper-default.json")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(broad_phase, looping_128, "looping-128.json")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(broad_phase_sampled, paper_default, "paper-default.json")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(broad_phase_sampled, looping_128, "looping-128.json")->Unit(benchmark::kMillisecond)->UseRealTime();
