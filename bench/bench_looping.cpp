// Issue 14's benchmark cave, the one Blender runs beside Grotto (bench/compare-blender.sh):
// graphs/looping-128.json with its spline replaced by N control points of the same looping
// trochoid (N / 8 loops, one crossing each). Whole evaluations with a cold cache, all five
// stages and the export; `cpu/wall` is the process's CPU time over wall time (2.0: both cores
// busy throughout).
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <numbers>

#include "bench/bench_graphs.hpp"
#include "nodes/kernels/types.hpp"

namespace {

using namespace grotto;

// The path of scripts/make-example-graphs.py's looping_points, in glTF's Y-up axes.
graph::Table looping_points(int count) {
  graph::Table table;
  for (int i = 0; i < count; ++i) {
    const double t = -std::numbers::pi +
                     i * 2.0 * std::numbers::pi * (count / 8.0) / static_cast<double>(count - 1);
    const double x = 800.0 * t - 2400.0 * std::sin(t);
    const double y = 2400.0 * std::cos(t);
    const double z = 500.0 * std::cos(t) - 30.0 * t;
    table.rows.push_back({graph::Vec3{x, z, -y}, std::monostate{}, 1.0});
  }
  return table;
}

double process_cpu_seconds() {
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

void looping_cave(benchmark::State& state) {
  graph::Graph g = bench::load_shipped("looping-128.json");
  const int count = static_cast<int>(state.range(0));
  if (!g.set_param("spline", "points", looping_points(count)).ok()) {
    state.SkipWithError("cannot set spline.points");
    return;
  }
  // N = 2048 has 6.3 M input triangles, past Boolean's default limit of 4,194,304.
  if (count > 1024 && !g.set_param("boolean", "max_triangles", std::int64_t{1} << 24).ok()) {
    state.SkipWithError("cannot set boolean.max_triangles");
    return;
  }
  double cpu = 0, wall = 0;
  std::size_t triangles = 0;
  for (auto _ : state) {
    const double cpu0 = process_cpu_seconds();
    const auto t0 = std::chrono::steady_clock::now();
    graph::Cache cache;  // cold: every node runs
    auto r = graph::evaluate(g, cache);
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    cpu += process_cpu_seconds() - cpu0;
    if (!r.ok()) {
      state.SkipWithError("evaluation failed");
      return;
    }
    triangles = nodes::input_as<kernels::Mesh>(r.output("boolean", "mesh", g))->triangle_count();
  }
  state.counters["crossings"] = count / 8.0;
  state.counters["triangles"] = static_cast<double>(triangles);
  state.counters["cpu/wall"] = wall > 0 ? cpu / wall : 0;
}

}  // namespace

BENCHMARK(looping_cave)
    ->ArgName("N")
    ->Arg(8)
    ->Arg(128)
    ->Arg(512)
    ->Arg(2048)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();
