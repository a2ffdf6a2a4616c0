// Spline -> Sweep -> Noise -> ExportGltf on the shipped graphs: whole evaluations (cold cache)
// and each stage's kernel alone, with the stage inputs taken from the same graph.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "graph/evaluator.hpp"
#include "graph/memory.hpp"
#include "graph/serialize.hpp"
#include "nodes/kernels/gltf.hpp"
#include "nodes/kernels/noise.hpp"
#include "nodes/kernels/spline.hpp"
#include "nodes/kernels/sweep.hpp"
#include "nodes/port_types.hpp"
#include "nodes/register_all.hpp"

namespace {

using namespace grotto;

std::string graph_path(const char* name) {
  const char* dir = std::getenv("GROTTO_SOURCE_DIR");
  return std::string(dir ? dir : GROTTO_SOURCE_DIR_DEFAULT) + "/graphs/" + name;
}

graph::Graph load(const char* name) {
  auto g = graph::load_graph_file(graph_path(name), nodes::builtin_registry());
  if (!g) {
    std::fprintf(stderr, "%s\n", g.error().to_string().c_str());
    std::abort();
  }
  return std::move(g).value();
}

// Stage inputs of a graph, evaluated once.
struct Stages {
  graph::Graph graph;
  graph::EvalResult result;
  const kernels::Curve* curve;
  const kernels::Mesh* tube;
  const kernels::Mesh* displaced;
};

Stages stages(const char* name) {
  Stages s{load(name), {}, nullptr, nullptr, nullptr};
  graph::Cache cache;
  s.result = graph::evaluate(s.graph, cache);
  s.curve = nodes::input_as<kernels::Curve>(s.result.output("spline", "curve", s.graph));
  s.tube = nodes::input_as<kernels::Mesh>(s.result.output("sweep", "tube", s.graph));
  s.displaced = nodes::input_as<kernels::Mesh>(s.result.output("noise", "mesh", s.graph));
  return s;
}

void full_eval(benchmark::State& state, const char* name) {
  graph::Graph g = load(name);
  std::int64_t vertices = 0;
  for (auto _ : state) {
    graph::Cache cache;  // cold: every node runs
    auto r = graph::evaluate(g, cache);
    if (!r.ok()) state.SkipWithError("evaluation failed");
    vertices = static_cast<std::int64_t>(
        nodes::input_as<kernels::Mesh>(r.output("noise", "mesh", g))->vertex_count());
  }
  state.counters["vertices"] = static_cast<double>(vertices);
  state.counters["vertices/s"] =
      benchmark::Counter(static_cast<double>(vertices), benchmark::Counter::kIsIterationInvariantRate);
}

// Issue 2's pipeline alone: the same graph without its Scatter stage and asset nodes.
void core_eval(benchmark::State& state, const char* name) {
  graph::Graph g = load(name);
  std::vector<std::string> extra;
  for (const auto& [id, node] : g.nodes())
    if (node.type == "Scatter" || node.type == "Rock" || node.type == "Stalactite") extra.push_back(id);
  for (const auto& id : extra) g.remove_node(id);
  for (auto _ : state) {
    graph::Cache cache;
    auto r = graph::evaluate(g, cache);
    if (!r.ok()) state.SkipWithError("evaluation failed");
  }
}

void stage_spline(benchmark::State& state, const char* name) {
  graph::Graph g = load(name);
  const auto& spline = *g.find_node("spline");
  const graph::ParamSet ps(g.decl(spline).params, spline.params);
  kernels::SplineParams p;
  for (const auto& row : ps.get_table("points").rows)
    p.points.push_back({nodes::to_glm(std::get<graph::Vec3>(row[0])), std::nullopt, std::get<double>(row[2])});
  p.subdivisions = static_cast<int>(ps.get_int("subdivisions"));
  for (auto _ : state) benchmark::DoNotOptimize(kernels::sample_spline(p));
}

void stage_sweep(benchmark::State& state, const char* name) {
  const Stages s = stages(name);
  kernels::SweepParams p;
  p.resolution = static_cast<int>(state.range(0));
  std::size_t vertices = 0;
  for (auto _ : state) {
    auto r = kernels::sweep_annulus(*s.curve, p);
    vertices = r.value().tube.vertex_count() + r.value().tunnel.vertex_count();
    benchmark::DoNotOptimize(r);
  }
  state.counters["vertices/s"] =
      benchmark::Counter(static_cast<double>(vertices), benchmark::Counter::kIsIterationInvariantRate);
}

void stage_noise(benchmark::State& state, const char* name) {
  const Stages s = stages(name);
  kernels::NoiseParams p;
  p.amplitude = 40;
  p.scale = 0.004;
  p.octaves = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(kernels::displace_mesh(*s.tube, p));
  state.counters["vertices/s"] = benchmark::Counter(static_cast<double>(s.tube->vertex_count()),
                                                    benchmark::Counter::kIsIterationInvariantRate);
}

// Encodes the cave moved by `offset`: far out (~10 km on x and z), the automatic rule writes it
// in spatial chunks, and the difference is the cost of cutting it up (docs/scaling.md).
void export_at(benchmark::State& state, const char* name, glm::vec3 offset) {
  const Stages s = stages(name);
  kernels::GltfScene scene;
  scene.meshes.push_back({"cave", *s.displaced});
  if (offset != glm::vec3(0.0f)) {
    for (glm::vec3& p : scene.meshes[0].mesh.positions) p += offset;
  }
  std::size_t bytes = 0;
  for (auto _ : state) {
    auto r = kernels::encode_glb(scene);
    bytes = r.value().bytes.size();
    benchmark::DoNotOptimize(r);
  }
  state.counters["MB"] = static_cast<double>(bytes) / 1e6;
}

void stage_export(benchmark::State& state, const char* name) {
  export_at(state, name, glm::vec3(0.0f));
}
void stage_export_far(benchmark::State& state, const char* name) {
  export_at(state, name, glm::vec3(1.0e6f, 0.0f, -1.0e6f));
}

}  // namespace

BENCHMARK_CAPTURE(full_eval, paper_default, "paper-default.json")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(full_eval, long_cave_128, "long-cave-128.json")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(core_eval, paper_default, "paper-default.json")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(core_eval, long_cave_128, "long-cave-128.json")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(stage_spline, paper_default, "paper-default.json")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(stage_spline, long_cave_128, "long-cave-128.json")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(stage_sweep, paper_default, "paper-default.json")->Arg(32)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(stage_sweep, long_cave_128, "long-cave-128.json")
    ->Arg(16)->Arg(32)->Arg(64)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(stage_noise, paper_default, "paper-default.json")->Arg(3)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(stage_noise, long_cave_128, "long-cave-128.json")
    ->Arg(1)->Arg(3)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(stage_export, paper_default, "paper-default.json")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(stage_export, long_cave_128, "long-cave-128.json")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(stage_export_far, long_cave_128, "long-cave-128.json")
    ->Unit(benchmark::kMicrosecond);

int main(int argc, char** argv) {
  // As the CLI and the editor do: freed buffers stay in the process for the next evaluation.
  // Without it every iteration also measures this VM's page faults (docs/benchmarks.md).
  if (!std::getenv("GROTTO_BENCH_DEFAULT_MALLOC")) grotto::graph::keep_freed_memory_for_reuse();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
