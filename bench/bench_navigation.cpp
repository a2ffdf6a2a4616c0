// Navigation (Recast navmesh + Detour routes and clearance) on the shipped caves, with the cave,
// curve and Scatter's rocks taken from the graph (evaluated once). Tiles are built on every core;
// the CPU column is the whole process's, and the `threads1` cases pin TBB to one thread.
// Figures in docs/benchmarks.md.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <memory>
#include <vector>

#include "bench/bench_graphs.hpp"
#include "nodes/kernels/navigation.hpp"

namespace {

using namespace grotto;

void navigation(benchmark::State& state, const char* name, bool has_rocks, int threads = 0) {
  const auto limit = threads > 0 ? std::make_unique<tbb::global_control>(
                                       tbb::global_control::max_allowed_parallelism,
                                       static_cast<std::size_t>(threads))
                                 : nullptr;
  const auto in = bench::evaluate_shipped(name, {"scatter"});
  const auto& mesh = in->output<kernels::Mesh>("noise", "mesh");
  const auto& curve = in->output<kernels::Curve>("spline", "curve");
  const auto& rocks = in->output<kernels::Instances>("scatter", "instances");
  std::vector<const kernels::Instances*> obstacles;
  if (has_rocks) obstacles.push_back(&rocks);
  kernels::NavigationReport report;
  for (auto _ : state) {
    auto r = kernels::navigate(mesh, obstacles, {&curve}, kernels::NavigationParams{});
    if (!r.ok()) {
      state.SkipWithError(r.error().message.c_str());
      return;
    }
    report = r.value().report;
    benchmark::DoNotOptimize(r);
  }
  state.counters["triangles"] = static_cast<double>(mesh.triangle_count());
  state.counters["obstacles"] = has_rocks ? static_cast<double>(rocks.transforms.size()) : 0.0;
  state.counters["polygons"] = static_cast<double>(report.polygon_count);
  state.counters["passable"] = report.is_passable ? 1.0 : 0.0;
}

BENCHMARK_CAPTURE(navigation, paper_default_bare, "paper-default.json", false)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();
// Target: <= 500 ms (issue 15).
BENCHMARK_CAPTURE(navigation, long_cave_128_bare, "long-cave-128.json", false)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5)
    ->MeasureProcessCPUTime()
    ->UseRealTime();
BENCHMARK_CAPTURE(navigation, long_cave_128_rocks, "long-cave-128.json", true)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5)
    ->MeasureProcessCPUTime()
    ->UseRealTime();
BENCHMARK_CAPTURE(navigation, long_cave_128_rocks_threads1, "long-cave-128.json", true, 1)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

}  // namespace
