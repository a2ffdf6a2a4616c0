// Scatter on the shipped caves: Embree scene build plus two rays per candidate, with the cave and
// curve taken from the graph (evaluated once, up to Noise). Figures in docs/benchmarks.md.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "graph/evaluator.hpp"
#include "graph/serialize.hpp"
#include "nodes/kernels/assets.hpp"
#include "nodes/kernels/scatter.hpp"
#include "nodes/port_types.hpp"
#include "nodes/register_all.hpp"

namespace {

using namespace grotto;

struct Cave {
  graph::Graph graph;
  graph::EvalResult result;
  const kernels::Curve* curve = nullptr;
  const kernels::Mesh* mesh = nullptr;
};

std::unique_ptr<Cave> cave(const char* name) {
  const char* dir = std::getenv("GROTTO_SOURCE_DIR");
  const std::string path = std::string(dir ? dir : GROTTO_SOURCE_DIR_DEFAULT) + "/graphs/" + name;
  auto g = graph::load_graph_file(path, nodes::builtin_registry());
  if (!g) {
    std::fprintf(stderr, "%s\n", g.error().to_string().c_str());
    std::abort();
  }
  auto c = std::make_unique<Cave>(Cave{std::move(g).value(), {}, nullptr, nullptr});
  graph::Cache cache;
  graph::EvalOptions options;
  options.targets = {"noise"};
  c->result = graph::evaluate(c->graph, cache, options);
  c->curve = nodes::input_as<kernels::Curve>(c->result.output("spline", "curve", c->graph));
  c->mesh = nodes::input_as<kernels::Mesh>(c->result.output("noise", "mesh", c->graph));
  if (!c->curve || !c->mesh) std::abort();
  return c;
}

void scatter(benchmark::State& state, const char* name, double spacing, int candidates) {
  const auto c = cave(name);
  kernels::ScatterAssets assets;
  assets.floor = std::make_shared<const kernels::Mesh>(kernels::make_rock({}).value());
  assets.ceiling = std::make_shared<const kernels::Mesh>(kernels::make_stalactite({}).value());
  kernels::ScatterParams p;
  p.spacing = spacing;
  p.candidates = candidates;
  std::size_t rays = 0, instances = 0;
  for (auto _ : state) {
    auto r = kernels::scatter(*c->mesh, *c->curve, assets, p);
    if (!r.ok()) {
      state.SkipWithError(r.error().message.c_str());
      return;
    }
    rays = r.value().ray_count;
    instances = r.value().instances.transforms.size();
    benchmark::DoNotOptimize(r);
  }
  state.counters["triangles"] = static_cast<double>(c->mesh->triangle_count());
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
