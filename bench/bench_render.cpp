// Render (issue 6): a 640 x 360 inside picture of paper-default, primary rays + ambient
// occlusion + PNG encoding, on all cores; the scene (Embree BVH) is built in every iteration,
// as the Render node does. Target: under 300 ms on the 2-core reference machine.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "bench/bench_graphs.hpp"
#include "nodes/kernels/png.hpp"
#include "nodes/kernels/render.hpp"
#include "nodes/port_types.hpp"
#include "nodes/register_all.hpp"

namespace {

using namespace grotto;

void render_inside(benchmark::State& state, const char* name) {
  const auto evaluated = bench::evaluate_shipped(name);
  const kernels::Mesh* mesh = &evaluated->output<kernels::Mesh>("noise", "mesh");
  const kernels::Curve* curve = &evaluated->output<kernels::Curve>("spline", "curve");
  kernels::CameraParams cp;
  cp.aspect = 640.0 / 360.0;
  kernels::RenderParams rp;
  rp.width = 640;
  rp.height = 360;
  rp.camera = kernels::place_camera(*mesh, curve, cp).value();
  std::size_t png_bytes = 0;
  for (auto _ : state) {
    auto r = kernels::render_image({mesh, {}}, rp);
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
