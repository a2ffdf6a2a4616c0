// `grotto`: headless evaluation of graph files. Talks to graph/ and the registry only.
// Exit codes: 0 success, 1 evaluation failure, 2 bad graph or usage.
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "cli/batch_command.hpp"
#include "cli/check_command.hpp"
#include "cli/progress.hpp"
#include "cli/render_command.hpp"
#include "cli/thread_placement.hpp"
#include "cli/wedge.hpp"
#include "graph/evaluator.hpp"
#include "graph/memory.hpp"
#include "graph/serialize.hpp"
#include "nodes/register_all.hpp"

namespace {

using namespace grotto;
using nlohmann::json;

using cli::kExitBadInput;
using cli::kExitEvalFailed;
using cli::kExitOk;

int report_error(const std::string& where, const graph::Error& e) {
  std::cerr << "error: " << where << ": " << e.to_string() << "\n";
  return kExitBadInput;
}

// Loads, applies `NODE.PARAM=VALUE` overrides and validates; prints the error on failure.
std::optional<graph::Graph> load(const std::string& path, const std::vector<std::string>& sets,
                                 int& exit_code) {
  auto overrides = cli::parse_overrides(sets);
  if (!overrides) {
    exit_code = report_error(path, overrides.error());
    return std::nullopt;
  }
  auto g = cli::load_for_eval(path, overrides.value());
  if (!g) {
    exit_code = report_error(path, g.error());
    return std::nullopt;
  }
  return std::move(g).value();
}

std::string counts_text(const graph::PortSummary& s) {
  std::string out = s.port + ":";
  for (const auto& [name, count] : s.counts) out += " " + std::to_string(count) + " " + name;
  return out;
}

int run_eval(const std::string& graph_path, const std::string& out_path,
             const std::vector<std::string>& sets, const std::string& node_id, bool is_stats,
             bool is_quiet, const std::string& cache_dir) {
  cli::Job job;
  job.graph_path = graph_path;
  job.node_id = node_id;
  job.output_path = out_path;
  auto overrides = cli::parse_overrides(sets);
  if (!overrides) return report_error(graph_path, overrides.error());
  job.overrides = std::move(overrides).value();
  graph::Cache cache;
  auto attached = cli::attach_disk_cache(cache, cache_dir);
  if (!attached) return report_error(graph_path, attached.error());
  const std::shared_ptr<graph::DiskCache> disk = attached.value();
  job.cache = &cache;
  job.options.is_releasing_read_outputs = true;  // one graph, one run: nothing reads them again
  cli::Progress progress(cli::Progress::should_show(is_quiet));
  progress.attach(job.options);
  const cli::Outcome o = cli::run_job(job);

  if (is_stats) std::cout << cli::outcome_json(o, cache.stats(), disk.get()).dump(2) << "\n";
  if (o.exit_code != kExitOk) {
    for (const auto& e : o.errors)
      std::cerr << "error: " << graph_path << ": " << e.to_string() << "\n";
    if (o.result)
      for (const auto& n : o.result->nodes)
        if (n.status == graph::NodeStatus::kUpstreamFailed)
          std::cerr << "  skipped \"" << n.id << "\": an upstream node failed\n";
    return o.exit_code;
  }
  if (is_stats) return kExitOk;
  std::printf("grotto eval %s -> %s\n", graph_path.c_str(), out_path.c_str());
  std::printf("  %-16s %-12s %-10s %9s  %s\n", "node", "type", "status", "ms", "outputs");
  int computed = 0;
  for (const auto& n : o.result->nodes) {
    std::string outs;
    for (const auto& s : n.outputs) outs += (outs.empty() ? "" : "; ") + counts_text(s);
    computed += n.status == graph::NodeStatus::kComputed;
    std::printf("  %-16s %-12s %-10s %9.3f  %s\n", n.id.c_str(), n.type.c_str(),
                graph::node_status_name(n.status), n.ms, outs.c_str());
  }
  for (const auto& n : o.result->nodes)
    for (const auto& w : n.warnings)
      std::printf("  warning: node \"%s\": %s\n", n.id.c_str(), w.c_str());
  std::printf(
      "  %zu nodes evaluated (%d computed) in %.2f ms; wrote %lld vertices, %lld triangles, "
      "%lld glTF nodes, %zu bytes\n",
      o.result->nodes.size(), computed, o.ms, static_cast<long long>(o.vertices),
      static_cast<long long>(o.triangles), static_cast<long long>(o.nodes), o.bytes);
  return kExitOk;
}

int run_validate(const std::string& graph_path, const std::vector<std::string>& sets) {
  int code = kExitOk;
  auto g = load(graph_path, sets, code);
  if (!g) return code;
  std::printf("ok: %s: %zu nodes, %zu links\n", graph_path.c_str(), g->nodes().size(),
              g->links().size());
  return kExitOk;
}

// `grotto interface G [--json]`: what the graph offers when used as a Subgraph, and what
// `--set NAME=VALUE` accepts.
int run_interface(const std::string& graph_path, bool is_json) {
  graph::LoadOptions options;
  options.asset_roots = cli::asset_roots();
  auto g = graph::load_graph_file(graph_path, nodes::builtin_registry(), options);
  if (!g) return report_error(graph_path, g.error());
  const graph::Interface& iface = g.value().interface();
  auto bound = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  json params = json::array();
  for (const auto& p : iface.params) {
    json drives = json::array();
    for (const auto& t : p.targets) drives.push_back(t.to_string());
    json j = {{"name", p.decl.name},
              {"type", graph::param_type_name(p.decl.type)},
              {"default", graph::param_to_json(p.decl, p.decl.default_value)},
              {"min", bound(p.decl.min)},
              {"max", bound(p.decl.max)},
              {"soft_min", bound(p.soft_min)},
              {"soft_max", bound(p.soft_max)},
              {"unit", p.decl.unit},
              {"doc", p.decl.doc},
              {"drives", std::move(drives)}};
    if (p.decl.type == graph::ParamType::kEnum) j["choices"] = p.decl.choices;
    params.push_back(std::move(j));
  }
  auto ports = [](const std::vector<graph::InterfacePort>& list) {
    json out = json::array();
    for (const auto& port : list) {
      json bound_to = json::array();
      for (const auto& e : port.bound) bound_to.push_back(e.to_string());
      out.push_back(
          {{"name", port.name}, {"type", port.type}, {"doc", port.doc}, {"bound", bound_to}});
    }
    return out;
  };
  if (is_json) {
    std::cout << json{{"graph", graph_path},
                      {"params", std::move(params)},
                      {"inputs", ports(iface.inputs)},
                      {"outputs", ports(iface.outputs)}}
                     .dump(2)
              << "\n";
    return kExitOk;
  }
  std::printf("%s: %zu exposed params, %zu inputs, %zu outputs\n", graph_path.c_str(),
              iface.params.size(), iface.inputs.size(), iface.outputs.size());
  for (const auto& p : iface.params) {
    std::string drives;
    for (const auto& t : p.targets) drives += (drives.empty() ? "" : ", ") + t.to_string();
    std::printf("  param %-14s %-6s = %s%s%s: %s (drives %s)\n", p.decl.name.c_str(),
                graph::param_type_name(p.decl.type),
                graph::param_to_text(p.decl, p.decl.default_value).c_str(),
                p.decl.unit.empty() ? "" : " ", p.decl.unit.c_str(), p.decl.doc.c_str(),
                drives.c_str());
  }
  for (const auto* list : {&iface.inputs, &iface.outputs})
    for (const auto& port : *list) {
      std::string bound_to;
      for (const auto& e : port.bound) bound_to += (bound_to.empty() ? "" : ", ") + e.to_string();
      std::printf("  %s %-14s %-8s %s (%s)\n", list == &iface.inputs ? "in " : "out",
                  port.name.c_str(), port.type.c_str(), port.doc.c_str(), bound_to.c_str());
    }
  return kExitOk;
}

int run_nodes(bool is_json) {
  const auto& registry = nodes::builtin_registry();
  if (is_json) {
    std::cout << graph::registry_json(registry);
    return kExitOk;
  }
  for (const auto* d : registry.nodes()) {
    std::printf("%s (%s, v%d): %s\n", d->type_id.c_str(), d->category.c_str(), d->version,
                d->doc.c_str());
    for (const auto& p : d->inputs)
      std::printf("  in  %-14s %-8s %s%s\n", p.name.c_str(), p.type.c_str(),
                  p.is_required ? "" : "(optional) ", p.doc.c_str());
    for (const auto& p : d->outputs)
      std::printf("  out %-14s %-8s %s\n", p.name.c_str(), p.type.c_str(), p.doc.c_str());
    for (const auto& p : d->params) {
      std::string range;
      if (p.type == graph::ParamType::kInt || p.type == graph::ParamType::kFloat ||
          p.type == graph::ParamType::kRange || p.type == graph::ParamType::kVec3)
        range = " [" + json(p.min).dump() + ", " + json(p.max).dump() + "]";
      std::printf("  param %-12s %-6s = %s%s%s%s: %s\n", p.name.c_str(),
                  graph::param_type_name(p.type), graph::param_to_text(p, p.default_value).c_str(),
                  range.c_str(), p.unit.empty() ? "" : " ", p.unit.c_str(), p.doc.c_str());
    }
    std::printf("\n");
  }
  return kExitOk;
}

// TBB starts its worker threads on first use, and on the development VM the first wake of a
// thread on a core that has been idle takes milliseconds: an N = 8 looping cave run after a few
// idle seconds took a median of 48 ms, against 40 ms just after another run. So a helper thread
// starts TBB (its libraries' loading, its first arena and worker) while the main thread runs the
// static constructors, parses the arguments and loads the graph. The arena outlives the helper:
// with none left, TBB shuts its worker down when the helper exits (an eval held while it read its
// graph had one thread), and the main thread's first task waited for a new one. 30 alternated N = 8
// runs, 3 s apart: median 38.0 ms when the helper started after parsing with an arena of its own,
// 37.4 from the first constructor, 36.8 with the arena kept (third quartile 39.6, 40.3, 38.8).
//
// The helper starts on a CPU other than the main thread's, and once TBB's worker is up it gives
// the main thread and each worker a CPU of their own (cli/thread_placement.hpp): 16 alternated
// N = 8 runs, median 33.7 ms left to the kernel against 31.3 ms placed (slowest 42.9 and 37.2);
// after a Blender run, 46.7 against 42.6 ms (slowest 47.7 and 43.7; docs/benchmarks.md).
struct Placement {
  cli::PlacementMode mode = cli::PlacementMode::kAuto;
  std::vector<int> cpus;  // the process's, as it started
  int main_cpu = -1;
  pid_t main_thread = 0;
  bool is_helper_narrowed = false;
};
Placement& placement() {
  static Placement p;
  return p;
}

// Set once the libraries' constructors have run (say_libraries_ready): TBB may be used.
std::atomic<bool> are_libraries_ready{false};

// One turn of a spin-wait loop.
inline void spin_pause() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#else
  std::this_thread::yield();
#endif
}

// Until the libraries are ready, on this CPU: spinning keeps it awake (a vCPU that halts takes
// up to 5 ms to wake here), for 50 ms at most, then sleeping between looks.
void wait_for_libraries() {
  const auto start = std::chrono::steady_clock::now();
  while (!are_libraries_ready.load(std::memory_order_acquire)) {
    if (std::chrono::steady_clock::now() - start < std::chrono::milliseconds(50))
      spin_pause();
    else
      std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
}

void start_tbb_workers() {
  const Placement& p = placement();
  // TBB counts the CPUs it may use from this thread's, which its creator narrowed to one.
  if (p.is_helper_narrowed) cli::set_thread_cpus(0, p.cpus);
  // The first of two looks at the machine; a busy program shows at both, ~3 ms apart, a kernel
  // thread's moment at one at most.
  const bool is_wanted_at_start = cli::is_placement_wanted(p.mode);
  // Started from the .preinit_array, this thread makes its malloc arena (a fresh huge page)
  // while the main thread runs the libraries' constructors, then waits for them.
  std::free(std::malloc(1));
  wait_for_libraries();
  static tbb::task_arena arena;  // destroyed at exit, after main() has joined the helper
  arena.initialize();
  // TBB's worker, idle until the evaluation's first parallel loop, faults in the main heap's
  // second huge page. An N = 8 cave first writes it in the Boolean's whole-cave test, ~3 ms
  // into the evaluation, and there the first write cost 3.3-3.7 ms when the host had taken the
  // memory back (after a Blender run; ~0.15 ms otherwise). It helps when it finishes first: a
  // write meanwhile clears a page of its own. After Blender, 8-10 alternated runs each, three
  // rounds: the Boolean's median 17.1 -> 14.0, 16.4 -> 14.9 ms; the process 43.1 -> 40.9,
  // 42.9 -> 42.2, 44.0 -> 42.3 ms (docs/benchmarks.md).
  arena.enqueue([] { graph::prefault_heap(graph::kHugePageBytes, graph::kHugePageBytes); });
  arena.execute([] { tbb::parallel_for(0, 2, [](int) {}); });
  if (p.main_cpu >= 0 && (is_wanted_at_start || cli::is_placement_wanted(p.mode)))
    cli::place_one_per_cpu(p.main_thread, p.main_cpu,
                           cli::threads_except({p.main_thread, cli::current_thread_id()}), p.cpus);
}

// The helper, started on a CPU other than the calling (main) thread's unless placement is off:
// left to the kernel, it would often wait behind the main thread. Whether the machine is free
// does not decide this (a first look sees a kernel thread running in about a third of the
// starts), and the helper takes the looks, off the main thread.
cli::PlacedThread start_helper(const char* pin_threads) {
  Placement& p = placement();
  p.cpus = cli::allowed_cpus();
  p.main_cpu = cli::current_cpu();
  p.main_thread = cli::current_thread_id();
  p.mode = cli::placement_mode(pin_threads);
  const int other = cli::other_cpu(p.cpus, p.main_cpu);
  p.is_helper_narrowed = p.mode != cli::PlacementMode::kOff && p.main_cpu >= 0 && other >= 0;
  return cli::PlacedThread(start_tbb_workers,
                           p.is_helper_narrowed ? std::vector<int>{other} : std::vector<int>{});
}

// The helper started before main() (start_early); EarlyWorkers takes it over.
cli::PlacedThread& early_helper() {
  static cli::PlacedThread helper;
  return helper;
}

// The commands that evaluate graphs, and so want TBB's worker early.
constexpr std::array<std::string_view, 4> kEvaluatingCommands = {"eval", "batch", "render",
                                                                 "check"};

// Whether the arguments name a command that evaluates graphs (any argument spelled so is
// enough: the helper only starts TBB) and leave the thread count to TBB: with --threads, main()
// starts the helper after setting the limit, or not at all for 1.
bool wants_early_workers(int argc, char** argv) {
  bool is_command = false;
  for (int i = 1; i < argc && argv[i]; ++i) {
    const std::string_view a(argv[i]);
    if (a == "--threads" || a.starts_with("--threads=")) return false;
    is_command = is_command || std::find(kEvaluatingCommands.begin(), kEvaluatingCommands.end(),
                                         a) != kEvaluatingCommands.end();
  }
  return is_command;
}

// The value of `name` in `envp` ("NAME=VALUE"), or null. Before the C library's own constructors
// have run (a .preinit_array entry), `environ` and getenv are not set up yet.
const char* env_value(char** envp, std::string_view name) {
  for (char** e = envp; e && *e; ++e) {
    const std::string_view entry(*e);
    if (entry.size() > name.size() && entry.starts_with(name) && entry[name.size()] == '=')
      return *e + name.size() + 1;
  }
  return nullptr;
}

// The restart for huge pages (graph/memory.hpp) runs from the executable's .preinit_array: after
// the shared libraries are mapped and relocated but before any of their constructors (Embree's,
// libstdc++'s, TBB's), so the first process does as little as it can before the exec: 5.7 ms
// instead of 8.8 ms from main(), of a ~90 ms N = 8 cave (docs/benchmarks.md). The `grotto`
// command (cli/launcher.cpp) starts this program with the huge-page tunable already set, so this
// restart only runs when the CLI is started directly.
// Then the helper starts, for the commands that evaluate graphs: its CPU wakes, and its malloc
// arena is made, while the main thread runs the libraries' constructors (the first of which
// cost ~4 ms after a Blender run: the main heap's first huge page, cold).
void start_early(int argc, char** argv, char** envp) {
  graph::align_heap_to_huge_pages();
  graph::restart_with_huge_pages(argv, envp);
  if (wants_early_workers(argc, argv))
    early_helper() = start_helper(env_value(envp, "GROTTO_PIN_THREADS"));
}
__attribute__((section(".preinit_array"), used)) void (*const kStartEarly)(int, char**,
                                                                           char**) = &start_early;

// A constructor of the first priority: it runs after the shared libraries' own (TBB's among
// them) and before this program's others, ~1 ms before main() reads the arguments (0.4 ms of
// static constructors, 0.5 ms of parsing).
__attribute__((constructor(101))) void say_libraries_ready() {
  are_libraries_ready.store(true, std::memory_order_release);
}

// Joins the helper on every way out of main(): the one start_early began, or one
// started by start() once the arguments are known.
class EarlyWorkers {
 public:
  EarlyWorkers() : helper_(std::move(early_helper())) {}
  void start(bool is_wanted) {
    if (is_wanted && !helper_.joinable()) helper_ = start_helper(std::getenv("GROTTO_PIN_THREADS"));
  }
  ~EarlyWorkers() {
    if (helper_.joinable()) helper_.join();
  }
  EarlyWorkers(const EarlyWorkers&) = delete;
  EarlyWorkers& operator=(const EarlyWorkers&) = delete;

 private:
  cli::PlacedThread helper_;
};

}  // namespace

int main(int argc, char** argv) {
  EarlyWorkers workers;
  graph::keep_freed_memory_for_reuse();
  CLI::App app{"Grotto: procedural 3D caves from node graphs"};
  app.set_version_flag("--version", std::string(GROTTO_VERSION));
  app.require_subcommand(1);
  int threads = 0;
  app.add_option("--threads", threads, "Worker threads (default: all cores)")
      ->check(CLI::Range(1, 256));
  app.add_option("--asset-root", cli::asset_roots(),
                 "A folder outside the graph's own that Subgraph and LoadMesh paths may reach "
                 "(repeatable); before or after the command");
  app.fallthrough();  // the options above may also follow the subcommand

  std::string graph_path, out_path, node_id;
  std::vector<std::string> sets;
  bool is_stats = false, is_json = false, is_quiet = false;

  auto* eval = app.add_subcommand("eval", "Evaluate a graph and write its .glb");
  eval->add_option("graph", graph_path, "Graph file (.json)")->required();
  eval->add_option("-o,--output", out_path, "Output .glb path")->required();
  eval->add_option("--set", sets,
                   "Override a parameter: NODE.PARAM=VALUE, or NAME=VALUE for a param the graph "
                   "exposes (repeatable)");
  eval->add_option("--node", node_id, "Export node to write, when the graph has several");
  eval->add_flag("--stats", is_stats, "Print JSON stats (per-node ms, cache hits, counts)");
  eval->add_flag("--quiet", is_quiet, "No progress on stderr");
  cli::WedgeArgs wedge_args;
  eval->add_option("--wedge", wedge_args.wedges,
                   "Evaluate every value: NODE.PARAM=A..B[:STEP] or =V1,V2,... (repeatable; "
                   "the cartesian product; -o is then a template with {NODE.PARAM} or {index})");
  eval->add_option("--shard", wedge_args.shard,
                   "Only the I-th of N round-robin slices of the wedge: I/N");
  eval->add_option("--metrics", wedge_args.metrics_path,
                   "Per-variant metrics file (.csv or .json)");
  eval->add_option(
      "--contact-sheet", wedge_args.contact_sheet_path,
      "With --wedge: a .png tiling the first 16 variants of the shard, seen from outside");
  std::string cache_dir;
  eval->add_option("--cache", cache_dir,
                   "Persistent cache folder shared between runs (off by default)");

  cli::BatchArgs batch_args;
  auto* batch =
      app.add_subcommand("batch", "Evaluate every graph of folders or files; report per graph");
  batch->add_option("inputs", batch_args.inputs, "Folders (their *.json) and graph files")
      ->required();
  batch->add_option("-o,--output", batch_args.out_dir, "Output folder: one <name>.glb per graph")
      ->required();
  batch->add_option("--report", batch_args.report_path,
                    "JSON report: status, error, timings, counts");
  batch->add_option("--junit", batch_args.junit_path, "JUnit XML report, for CI systems");
  batch->add_option("--cache", batch_args.cache_dir, "Persistent cache folder shared between runs");
  batch->add_option("--set", batch_args.sets, "NODE.PARAM=VALUE for every graph that has NODE");

  cli::RenderArgs render_args;
  auto* render = cli::add_render_command(app, render_args);

  cli::CheckArgs check_args;
  auto* check = cli::add_check_command(app, check_args);

  auto* validate = app.add_subcommand("validate", "Check a graph without evaluating it");
  validate->add_option("graph", graph_path, "Graph file (.json)")->required();
  validate->add_option("--set", sets,
                       "Override a parameter: NODE.PARAM=VALUE or NAME=VALUE (repeatable)");

  auto* iface =
      app.add_subcommand("interface", "List a graph's exposed params and interface ports");
  iface->add_option("graph", graph_path, "Graph file (.json)")->required();
  iface->add_flag("--json", is_json,
                  "Machine-readable output (a \"params\" array, inputs, outputs)");

  auto* list = app.add_subcommand("nodes", "List every node type with its ports and parameters");
  list->add_flag("--json", is_json, "Machine-readable output");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  }
  std::optional<tbb::global_control> limit;
  if (threads > 0) limit.emplace(tbb::global_control::max_allowed_parallelism, threads);
  workers.start(threads != 1 && std::any_of(kEvaluatingCommands.begin(), kEvaluatingCommands.end(),
                                            [&](std::string_view name) {
                                              return app.got_subcommand(std::string(name));
                                            }));
  try {
    if (*eval && !wedge_args.wedges.empty()) {
      wedge_args.graph_path = graph_path;
      wedge_args.output_template = out_path;
      wedge_args.sets = sets;
      wedge_args.node_id = node_id;
      wedge_args.cache_dir = cache_dir;
      return cli::run_wedge(wedge_args);
    }
    if (*eval) return run_eval(graph_path, out_path, sets, node_id, is_stats, is_quiet, cache_dir);
    if (*batch) return cli::run_batch(batch_args);
    if (*render) return cli::run_render(render_args, load);
    if (*check) return cli::run_check(check_args, load);
    if (*validate) return run_validate(graph_path, sets);
    if (*list) return run_nodes(is_json);
    if (*iface) return run_interface(graph_path, is_json);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitEvalFailed;
  }
  return kExitBadInput;
}
