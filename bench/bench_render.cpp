// Render (issue 6): a 640 x 360 inside picture of paper-default, primary rays + ambient
// occlusion + PNG encoding, on all cores; the scene (Embree BVH) is built in every iteration,
// as the Render node does. Target: under 300 ms on the 2-core reference machine.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "graph/evaluator.hpp"
#include "graph/serialize.hpp"
#include "nodes/kernels/png.hpp"
#include "nodes/kernels/render.hpp"
#include "nodes/port_types.hpp"
#include "nodes/register_all.hpp"

namespace {

using namespace grotto;

struct CaveInputs {
  graph::Graph graph;
  graph::EvalResult result;
  const kernels::Mesh* mesh = nullptr;
  const kernels::Curve* curve = nullptr;
};

CaveInputs cave(const char* name) {
  const char* dir = std::getenv("GROTTO_SOURCE_DIR");
  const std::string path = std::string(dir ? dir : GROTTO_SOURCE_DIR_DEFAULT) + "/graphs/" + name;
  auto g = graph::load_graph_file(path, nodes::builtin_registry());
  if (!g) {
    std::fprintf(stderr, "%s\n", g.error().to_string().c_str());
    std::abort();
  }
  CaveInputs c{std::move(g).value(), {}, nullptr, nullptr};
  graph::Cache cache;
  c.result = graph::evaluate(c.graph, cache);
  c.mesh = nodes::input_as<kernels::Mesh>(c.result.output("noise", "mesh", c.graph));
  c.curve = nodes::input_as<kernels::Curve>(c.result.output("spline", "curve", c.graph));
  if (!c.mesh || !c.curve) std::abort();
  return c;
}

void render_inside(benchmark::State& state, const char* name) {
  const CaveInputs c = cave(name);
  kernels::CameraParams cp;
  cp.aspect = 640.0 / 360.0;
  kernels::RenderParams rp;
  rp.width = 640;
  rp.height = 360;
  rp.camera = kernels::place_camera(*c.mesh, c.curve, cp).value();
  std::size_t png_bytes = 0;
  for (auto _ : state) {
    auto r = kernels::render_image({c.mesh, {}}, rp);
    auto png = kernels::encode_png(r.value().image);
    png_bytes = png.value().size();
    benchmark::DoNotOptimize(png_bytes);
  }
  state.counters["rays_per_s"] = benchmark::Counter(
      static_cast<double>(rp.width) * rp.height * (1 + rp.ao_samples) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate);
  state.counters["png_bytes"] = static_cast<double>(png_bytes);
}

}  // namespace

BENCHMARK_CAPTURE(render_inside, paper_default_640x360, "paper-default.json")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
