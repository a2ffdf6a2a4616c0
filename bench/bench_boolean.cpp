// Boolean (CGAL self-union + difference) on the shipped caves: the self-crossing paper-default
// cave and the 128-point cave. Inputs are the graph's tube and tunnel after the same Noise.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "graph/evaluator.hpp"
#include "graph/serialize.hpp"
#include "nodes/kernels/boolean.hpp"
#include "nodes/kernels/noise.hpp"
#include "nodes/kernels/spline.hpp"
#include "nodes/kernels/sweep.hpp"
#include "nodes/port_types.hpp"
#include "nodes/register_all.hpp"

namespace {

using namespace grotto;

struct Inputs {
  kernels::Mesh tube, tunnel;
};

Inputs inputs(const char* name) {
  const char* dir = std::getenv("GROTTO_SOURCE_DIR");
  const std::string path = std::string(dir ? dir : GROTTO_SOURCE_DIR_DEFAULT) + "/graphs/" + name;
  auto loaded = graph::load_graph_file(path, nodes::builtin_registry());
  if (!loaded) {
    std::fprintf(stderr, "%s\n", loaded.error().to_string().c_str());
    std::abort();
  }
  graph::Graph g = std::move(loaded).value();
  graph::Cache cache;
  graph::EvalOptions options;
  options.targets = {"sweep"};
  auto r = graph::evaluate(g, cache, options);
  const auto* tube = nodes::input_as<kernels::Mesh>(r.output("sweep", "tube", g));
  const auto* tunnel = nodes::input_as<kernels::Mesh>(r.output("sweep", "tunnel", g));
  const auto& noise = g.nodes().at("noise").params;
  kernels::NoiseParams np;
  np.amplitude = std::get<double>(noise.at("amplitude"));
  np.scale = std::get<double>(noise.at("scale"));
  np.seed = static_cast<std::uint64_t>(std::get<std::int64_t>(noise.at("seed")));
  np.octaves = static_cast<int>(std::get<std::int64_t>(noise.at("octaves")));
  return {kernels::displace_mesh(*tube, np).value(), kernels::displace_mesh(*tunnel, np).value()};
}

// The kernel's own per-phase wall times of the last iteration, as counters (ms).
void add_timings(benchmark::State& state, const kernels::BooleanStats& stats) {
  state.counters["check_ms"] = stats.timings.check_ms;
  state.counters["broad_ms"] = stats.timings.broad_phase_ms;
  state.counters["localise_ms"] = stats.timings.localise_ms;
  state.counters["cgal_ms"] = stats.timings.carve_ms;
  state.counters["finish_ms"] = stats.timings.finish_ms;
  state.counters["clusters"] = static_cast<double>(stats.carved_clusters);
  state.counters["united"] = static_cast<double>(stats.united_clusters);
}

void carve(benchmark::State& state, const char* name, bool is_localised,
           bool is_united_by_span = true) {
  const Inputs in = inputs(name);
  kernels::BooleanParams params;
  params.is_localised = is_localised;
  params.is_united_by_span = is_united_by_span;
  std::size_t triangles = 0;
  kernels::BooleanStats stats;
  for (auto _ : state) {
    auto r = kernels::subtract_meshes(in.tube, in.tunnel, params);
    if (!r.ok()) {
      state.SkipWithError(r.error().message.c_str());
      return;
    }
    triangles = r.value().mesh.triangle_count();
    stats = r.value().stats;
    benchmark::DoNotOptimize(triangles);
  }
  state.counters["in_triangles"] = static_cast<double>(in.tube.triangle_count() + in.tunnel.triangle_count());
  state.counters["out_triangles"] = static_cast<double>(triangles);
  state.counters["spans"] = static_cast<double>(stats.localised_spans);
  state.counters["carved_triangles"] = static_cast<double>(stats.carved_input_triangles);
  state.counters["copied_triangles"] = static_cast<double>(stats.copied_triangles);
  state.counters["in_tri_per_s"] = benchmark::Counter(
      static_cast<double>(in.tube.triangle_count() + in.tunnel.triangle_count()),
      benchmark::Counter::kIsIterationInvariantRate);
  add_timings(state, stats);
}

// One crossing near the start, then a tail of `tail` 15 m segments that meets nothing: with the
// work confined to the crossing, the cost should grow with the tail only through the linear
// passes (validation, copying, checks), not through CGAL.
void carve_global(benchmark::State& state, const char* name, bool is_localised) {
  carve(state, name, is_localised);
}

void carve_one_crossing(benchmark::State& state) {
  kernels::SplineParams sp;
  for (const auto& p : std::vector<glm::dvec3>{{0, 0, 0}, {2000, 0, 0}, {2000, 20, 1500},
                                                {1000, 37, 1500}, {1000, 37, -1500}, {1000, 37, -3000}})
    sp.points.push_back({p, std::nullopt, 1.0});
  for (int k = 1; k <= state.range(0); ++k)
    sp.points.push_back({glm::dvec3(1000 + 1500.0 * k, 37, -3000 - 300.0 * (k % 2)), std::nullopt, 1.0});
  sp.subdivisions = 16;
  const auto swept = kernels::sweep_annulus(kernels::sample_spline(sp).value(), {}).value();
  kernels::BooleanStats stats;
  for (auto _ : state) {
    auto r = kernels::subtract_meshes(swept.tube, swept.tunnel, {});
    if (!r.ok()) {
      state.SkipWithError(r.error().message.c_str());
      return;
    }
    stats = r.value().stats;
    benchmark::DoNotOptimize(stats);
  }
  state.counters["in_triangles"] = static_cast<double>(swept.tube.triangle_count() + swept.tunnel.triangle_count());
  state.counters["carved_triangles"] = static_cast<double>(stats.carved_input_triangles);
  state.counters["spans"] = static_cast<double>(stats.localised_spans);
  add_timings(state, stats);
}

BENCHMARK(carve_one_crossing)->Arg(4)->Arg(16)->Arg(64)->Arg(256)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_CAPTURE(carve, paper_default, "paper-default.json", true)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(carve, self_crossing, "self-crossing.json", true)->Unit(benchmark::kMillisecond)->UseRealTime();
// The same with every cluster autorefined as one mesh (is_united_by_span off): what uniting the
// spans one by one saves.
BENCHMARK_CAPTURE(carve, self_crossing_autorefined, "self-crossing.json", true, false)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(carve, looping_128, "looping-128.json", true)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK_CAPTURE(carve, long_cave_128, "long-cave-128.json", true)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);
// The global route (every triangle through CGAL), for comparison.
BENCHMARK_CAPTURE(carve_global, paper_default, "paper-default.json", false)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(carve_global, long_cave_128, "long-cave-128.json", false)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

}  // namespace
