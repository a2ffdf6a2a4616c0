// Scatter on the shipped caves: Embree scene build plus two rays per candidate, with the cave and
// curve taken from the graph (evaluated once, up to Noise). Figures in docs/benchmarks.md.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "bench/bench_graphs.hpp"
#include "nodes/kernels/assets.hpp"
#include "nodes/kernels/scatter.hpp"
#include "nodes/port_types.hpp"
#include "nodes/register_all.hpp"

namespace {

using namespace grotto;

void scatter(benchmark::State& state, const char* name, double spacing, int candidates) {
  const auto c = bench::evaluate_shipped(name, {"noise"});
  const auto& mesh = c->output<kernels::Mesh>("noise", "mesh");
  const auto& curve = c->output<kernels::Curve>("spline", "curve");
  kernels::ScatterAssets assets;
  assets.floor = std::make_shared<const kernels::Mesh>(kernels::make_rock({}).value());
  assets.ceiling = std::make_shared<const kernels::Mesh>(kernels::make_stalactite({}).value());
  kernels::ScatterParams p;
  p.spacing = spacing;
  p.candidates = candidates;
  p.max_candidate_count = std::size_t{1} << 20;  // the dense case: 98,368 (the default cap 65,536)
  std::size_t rays = 0, instances = 0;
  for (auto _ : state) {
    auto r = kernels::scatter(mesh, curve, assets, p);
    if (!r.ok()) {
      state.SkipWithError(r.error().message.c_str());
      return;
    }
    rays = r.value().ray_count;
    instances = r.value().instances.transforms.size();
    benchmark::DoNotOptimize(r);
  }
  state.counters["triangles"] = static_cast<double>(mesh.triangle_count());
  state.counters["rays"] = static_cast<double>(rays);
  state.counters["instances"] = static_cast<double>(instances);
  state.counters["rays_per_s"] =
      benchmark::Counter(static_cast<double>(rays), benchmark::Counter::kIsIterationInvariantRate);
}

// Paper defaults (spacing 200, 4 candidates): dominated by the scene build.
BENCHMARK_CAPTURE(scatter, paper_default, "paper-default.json", 200.0, 4)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(scatter, long_cave_128, "long-cave-128.json", 200.0, 4)->Unit(benchmark::kMillisecond);
// Dense: spacing 10, 64 candidates, dominated by the rays.
BENCHMARK_CAPTURE(scatter, paper_default_dense, "paper-default.json", 10.0, 64)->Unit(benchmark::kMillisecond);

}  // namespace
