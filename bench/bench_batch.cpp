// A 100-variant seed wedge of paper-default (issue 7): the variants share one in-memory cache
// (Spline, Sweep, Rock, Stalactite run once), each writes its .glb; and the same wedge again
// against a warm disk cache (a fresh process's view: a new memory cache over the same folder).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "cli/wedge.hpp"
#include "nodes/register_all.hpp"

namespace {

using namespace grotto;
namespace fs = std::filesystem;

std::string source_graph() {
  const char* dir = std::getenv("GROTTO_SOURCE_DIR");
  return std::string(dir ? dir : GROTTO_SOURCE_DIR_DEFAULT) + "/graphs/paper-default.json";
}

std::vector<cli::Variant> seed_wedge(const fs::path& out) {
  auto wedge = cli::parse_wedge("noise.seed=0..99");
  return cli::expand_wedges({wedge.value()}, (out / "cave_{noise.seed}.glb").string(), cli::Shard{})
      .value();
}

void run_variants(const std::vector<cli::Variant>& variants, graph::Cache& cache, benchmark::State& state) {
  for (const auto& v : variants) {
    cli::Job job;
    job.graph_path = source_graph();
    job.overrides = v.overrides;
    job.output_path = v.output_path;
    job.cache = &cache;
    if (cli::run_job(job).exit_code != 0) state.SkipWithError("a variant failed");
  }
}

void wedge_100_seeds(benchmark::State& state) {
  const fs::path out = fs::temp_directory_path() / "grotto_bench_wedge";
  const auto variants = seed_wedge(out);
  for (auto _ : state) {
    graph::Cache cache;
    run_variants(variants, cache, state);
  }
  fs::remove_all(out);
  state.counters["variants"] = static_cast<double>(variants.size());
}

void wedge_100_seeds_warm_disk_cache(benchmark::State& state) {
  const fs::path out = fs::temp_directory_path() / "grotto_bench_wedge_warm";
  const fs::path dir = fs::temp_directory_path() / "grotto_bench_cache";
  fs::remove_all(dir);
  const auto variants = seed_wedge(out);
  auto disk = graph::DiskCache::open(dir.string(), nodes::builtin_registry()).value();
  {
    graph::Cache warm_up;
    warm_up.attach_disk(disk);
    run_variants(variants, warm_up, state);
  }
  for (auto _ : state) {
    graph::Cache cache;
    cache.attach_disk(disk);
    run_variants(variants, cache, state);
  }
  fs::remove_all(out);
  fs::remove_all(dir);
}

}  // namespace

BENCHMARK(wedge_100_seeds)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(wedge_100_seeds_warm_disk_cache)->Unit(benchmark::kMillisecond)->Iterations(3);
