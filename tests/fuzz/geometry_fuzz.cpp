// grotto-fuzz: the geometric fuzz harness (issue 11 item 4, docs/fuzz.md). Edits the shipped
// graphs as a designer would, evaluates each case with `grotto eval` in a child process under a
// time and a memory bound, and checks what comes back: a closed, 2-manifold cave (and free of
// self-intersections when an enabled Boolean made it), or a refusal whose message names a node
// and that left no output file. Anything else is a failure, kept with its graph and stderr.
//
//   grotto-fuzz --cases 300 --seed 1 --jobs 2 --failures fuzz-failures --report fuzz.json
//   grotto-fuzz --regressions tests/fuzz/regressions      (each file as it is, no edit)
//   grotto-fuzz check-glb CASE.glb --mesh-name cave [--boolean]   (the checker, run as a child)
//
// Exit status: 0 when every case passed, 1 when some failed, 2 for bad usage.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "nodes/kernels/boolean.hpp"
#include "nodes/kernels/gltf.hpp"
#include "nodes/kernels/math.hpp"
#include "tests/fuzz/child_process.hpp"
#include "tests/fuzz/mutate.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using namespace grotto;

namespace {

// What a case came to. Everything but kOk and kRefused is a failure.
enum class Verdict { kOk, kRefused, kCrash, kHang, kOutOfMemory, kInvalid };

const char* verdict_name(Verdict v) {
  switch (v) {
    case Verdict::kOk:
      return "ok";
    case Verdict::kRefused:
      return "refused";
    case Verdict::kCrash:
      return "crash";
    case Verdict::kHang:
      return "hang";
    case Verdict::kOutOfMemory:
      return "out_of_memory";
    case Verdict::kInvalid:
      return "invalid";
  }
  return "?";
}

bool is_failure(Verdict v) { return v != Verdict::kOk && v != Verdict::kRefused; }

struct Options {
  std::string grotto_path = GROTTO_CLI_PATH;
  std::vector<std::string> graphs;
  std::vector<std::string> regressions;  // files or folders of *.json, replayed unedited
  std::uint64_t case_count = 100;
  std::uint64_t seed = 1;
  std::uint64_t first_case = 0;
  int job_count = 2;
  int child_threads = 1;
  double time_bound_s = 10;
  double memory_gib = 4;
  std::string failure_dir = "fuzz-failures";
  std::string report_path;
  std::string work_dir;
  bool is_keeping_work = false;
  bool is_minimising = true;
  bool is_listing = false;
};

struct Case {
  std::uint64_t index = 0;
  std::string graph_name;  // stem of the source graph file
  json graph;
  std::vector<std::string> edits;
  std::vector<json> patches;  // one per edit (fuzz::FuzzCase::patches); empty for replays
  std::shared_ptr<const json> source;  // the unedited graph; null for replays
  std::string suffix;  // failure folder name suffix ("-edit2" for a minimised case)
};

struct CaseResult {
  Verdict verdict = Verdict::kInvalid;
  std::string detail;  // why, in one line
  int exit_code = -1;
  int signal = 0;
  double seconds = 0;
  double cpu_seconds = 0;
  std::string stderr_text;
  std::string minimised_edit;  // the one edit that fails alone, when a multi-edit case was cut down
};

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

std::string first_line(const std::string& text) {
  std::string line = text.substr(0, text.find('\n'));
  return line.size() > 300 ? line.substr(0, 300) + "..." : line;
}

std::string seconds_text(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", s);
  return buf;
}

std::string signal_name(int sig) {
  const char* name = sigabbrev_np(sig);
  return name ? std::string("SIG") + name : "signal " + std::to_string(sig);
}

// ---- check-glb: the checker, run in its own child so a bad mesh cannot take the harness down --

int check_glb(const std::string& path, const std::string& mesh_name, bool is_boolean) {
  const std::string bytes_text = read_text(path);
  const std::vector<std::uint8_t> bytes(bytes_text.begin(), bytes_text.end());
  if (bytes.empty()) {
    std::printf("the .glb is missing or empty\n");
    return 3;
  }
  auto scene = kernels::decode_glb(bytes);
  if (!scene.ok()) {
    std::printf("the .glb does not decode: %s\n", scene.error().message.c_str());
    return 3;
  }
  kernels::GltfScene cave;
  for (auto& entry : scene.value().meshes) {
    if (entry.name == mesh_name) cave.meshes.push_back(entry);
  }
  if (cave.meshes.empty()) {
    std::printf("the .glb has no mesh named \"%s\"\n", mesh_name.c_str());
    return 3;
  }
  auto mesh = kernels::merge_meshes(cave);
  if (!mesh.ok()) {
    std::printf("the cave meshes do not merge: %s\n", mesh.error().message.c_str());
    return 3;
  }
  for (const glm::vec3& p : mesh.value().positions) {
    if (!kernels::is_finite(p)) {
      std::printf("the cave has a non-finite position\n");
      return 3;
    }
  }
  const kernels::MeshDiagnosis d = kernels::diagnose_mesh(mesh.value());
  std::string problems;
  if (!d.is_polygon_mesh) problems += " not 2-manifold (or inconsistently oriented);";
  if (!d.is_closed) problems += " not closed;";
  if (is_boolean && d.has_self_intersections) problems += " self-intersecting;";
  std::printf("%zu triangles, %zu components, volume %.6g cm^3:%s\n", mesh.value().triangle_count(),
              d.component_count, d.volume, problems.empty() ? " valid" : problems.c_str());
  return problems.empty() ? 0 : 3;
}

// ---- one case ------------------------------------------------------------------------------

// The export node's mesh name, and whether its mesh input comes from an enabled Boolean.
struct ExportInfo {
  std::string mesh_name = "cave";
  bool is_from_boolean = false;
};

ExportInfo export_info(const json& graph) {
  ExportInfo info;
  const json& nodes = graph.at("nodes");
  for (const auto& [id, node] : nodes.items()) {
    if (node.at("type") != "ExportGltf") continue;
    const json params = node.value("params", json::object());
    info.mesh_name = params.value("mesh_name", std::string("cave"));
    for (const json& link : graph.at("links")) {
      if (link.at("to").get<std::string>() != id + ".mesh") continue;
      const std::string from = link.at("from").get<std::string>();
      const json& source = nodes.at(from.substr(0, from.find('.')));
      info.is_from_boolean = source.at("type") == "Boolean" &&
                             source.value("params", json::object()).value("enabled", true);
    }
  }
  return info;
}

class Runner {
 public:
  explicit Runner(const Options& o) : o_(o) {
    limits_.time_bound_s = o.time_bound_s;
    limits_.memory_bytes =
        static_cast<std::uint64_t>(o.memory_gib * double(std::uint64_t{1} << 30));
    checker_limits_ = limits_;
    checker_limits_.time_bound_s = std::max(60.0, 3 * o.time_bound_s);
    self_path_ = fs::read_symlink("/proc/self/exe").string();
  }

  CaseResult run(const Case& c, const fs::path& dir) const {
    fs::create_directories(dir);
    const fs::path graph_path = dir / "graph.json";
    const fs::path glb_path = dir / "case.glb";
    const fs::path err_path = dir / "stderr.txt";
    write_text(graph_path, c.graph.dump(2) + "\n");
    const std::vector<std::string> argv = {o_.grotto_path,
                                           "--threads",
                                           std::to_string(o_.child_threads),
                                           "eval",
                                           graph_path.string(),
                                           "-o",
                                           glb_path.string(),
                                           "--quiet"};
    const fuzz::ChildOutcome out = fuzz::run_child(argv, "", err_path.string(), limits_);
    CaseResult r;
    r.exit_code = out.exit_code;
    r.signal = out.signal;
    r.seconds = out.seconds;
    r.cpu_seconds = out.cpu_seconds;
    r.stderr_text = read_text(err_path);
    classify(out, c, dir, r);
    return r;
  }

 private:
  void classify(const fuzz::ChildOutcome& out, const Case& c, const fs::path& dir,
                CaseResult& r) const {
    const bool says_oom = r.stderr_text.find("bad_alloc") != std::string::npos ||
                          r.stderr_text.find("out of memory") != std::string::npos ||
                          r.stderr_text.find("Cannot allocate memory") != std::string::npos;
    if (!out.is_started) {
      r.verdict = Verdict::kInvalid;
      r.detail = "could not start " + o_.grotto_path;
    } else if (out.is_timed_out) {
      r.verdict = Verdict::kHang;
      r.detail = "over the bound of " + seconds_text(o_.time_bound_s) + " s of CPU (" +
                 seconds_text(out.cpu_seconds) + " s CPU, " + seconds_text(out.seconds) +
                 " s wall)";
    } else if (out.signal != 0) {
      r.verdict = says_oom ? Verdict::kOutOfMemory : Verdict::kCrash;
      r.detail = "killed by " + signal_name(out.signal) + ": " + first_line(r.stderr_text);
    } else if (out.exit_code == 0) {
      check_output(c, dir, r);
    } else if (out.exit_code == 1 || out.exit_code == 2) {
      check_refusal(dir, r, says_oom);
    } else {
      r.verdict = Verdict::kCrash;
      r.detail = "exit " + std::to_string(out.exit_code) + ": " + first_line(r.stderr_text);
    }
  }

  void check_output(const Case& c, const fs::path& dir, CaseResult& r) const {
    const fs::path glb = dir / "case.glb";
    if (!fs::exists(glb)) {
      r.verdict = Verdict::kInvalid;
      r.detail = "exit 0 but no .glb written";
      return;
    }
    const ExportInfo info = export_info(c.graph);
    std::vector<std::string> argv = {self_path_, "check-glb", glb.string(), "--mesh-name",
                                     info.mesh_name};
    if (info.is_from_boolean) argv.push_back("--boolean");
    const fs::path report = dir / "check.txt";
    const fuzz::ChildOutcome chk = fuzz::run_child(argv, report.string(), "", checker_limits_);
    const std::string said = first_line(read_text(report));
    if (chk.exit_code == 0) {
      r.verdict = Verdict::kOk;
      r.detail = said;
    } else {
      r.verdict = Verdict::kInvalid;
      r.detail = chk.exit_code == 3
                     ? "invalid cave: " + said
                     : "the mesh checker failed (" +
                           (chk.is_timed_out ? std::string("timeout") : signal_name(chk.signal)) +
                           ") on the .glb";
    }
    fs::remove(report);
  }

  void check_refusal(const fs::path& dir, CaseResult& r, bool says_oom) const {
    std::vector<std::string> leftovers;
    for (const auto& entry : fs::directory_iterator(dir)) {
      const std::string name = entry.path().filename().string();
      if (name != "graph.json" && name != "stderr.txt") leftovers.push_back(name);
    }
    std::sort(leftovers.begin(), leftovers.end());
    const bool names_node = r.stderr_text.find("node \"") != std::string::npos;
    if (!leftovers.empty()) {
      r.verdict = Verdict::kInvalid;
      r.detail = "exit " + std::to_string(r.exit_code) + " left " + leftovers.front() + " behind";
    } else if (!names_node) {
      r.verdict = says_oom ? Verdict::kOutOfMemory : Verdict::kInvalid;
      r.detail = "exit " + std::to_string(r.exit_code) +
                 " without a message naming a node: " + first_line(r.stderr_text);
    } else {
      r.verdict = Verdict::kRefused;
      r.detail = first_line(r.stderr_text);
    }
  }

  const Options& o_;
  fuzz::ChildLimits limits_;
  fuzz::ChildLimits checker_limits_;
  std::string self_path_;
};

// ---- the run -------------------------------------------------------------------------------

json load_json(const std::string& path) {
  return json::parse(read_text(path));  // throws json::exception with a position
}

std::vector<std::string> regression_files(const std::vector<std::string>& inputs) {
  std::vector<std::string> files;
  for (const std::string& in : inputs) {
    if (!fs::is_directory(in)) {
      files.push_back(in);
      continue;
    }
    std::vector<std::string> found;
    for (const auto& e : fs::directory_iterator(in)) {
      if (e.path().extension() == ".json") found.push_back(e.path().string());
    }
    std::sort(found.begin(), found.end());
    files.insert(files.end(), found.begin(), found.end());
  }
  return files;
}

std::vector<Case> make_cases(const Options& o, const fuzz::NodeDecls& decls) {
  std::vector<Case> cases;
  if (!o.regressions.empty()) {
    std::uint64_t i = 0;
    for (const std::string& f : regression_files(o.regressions)) {
      Case c;
      c.index = i++;
      c.graph_name = fs::path(f).stem().string();
      c.graph = load_json(f);
      c.edits = {"as stored in " + f};
      cases.push_back(std::move(c));
    }
    return cases;
  }
  std::vector<std::pair<std::string, std::shared_ptr<const json>>> sources;
  for (const std::string& g : o.graphs)
    sources.emplace_back(fs::path(g).stem().string(),
                         std::make_shared<const json>(fuzz::inline_subgraphs(
                             load_json(g), fs::path(g).parent_path().string())));
  for (std::uint64_t i = o.first_case; i < o.first_case + o.case_count; ++i) {
    const auto& [name, graph] = sources[i % sources.size()];
    fuzz::FuzzCase fc = fuzz::mutate_graph(*graph, decls, o.seed, i);
    cases.push_back(
        {i, name, std::move(fc.graph), std::move(fc.edits), std::move(fc.patches), graph, ""});
  }
  return cases;
}

std::string edits_line(const Case& c) {
  std::string s;
  for (const std::string& e : c.edits) s += (s.empty() ? "" : "; ") + e;
  return s;
}

void keep_failure(const Options& o, const Case& c, const CaseResult& r) {
  const std::string name =
      c.graph_name +
      (o.regressions.empty() ? "-s" + std::to_string(o.seed) + "-c" + std::to_string(c.index)
                             : "") +
      "-" + verdict_name(r.verdict) + c.suffix;
  const fs::path dir = fs::path(o.failure_dir) / name;
  fs::create_directories(dir);
  write_text(dir / "graph.json", c.graph.dump(2) + "\n");
  write_text(dir / "stderr.txt", r.stderr_text);
  write_text(dir / "case.txt", std::string(verdict_name(r.verdict)) + ": " + r.detail +
                                   "\nedit: " + edits_line(c) + "\nsource: graphs/" + c.graph_name +
                                   ".json, seed " + std::to_string(o.seed) + ", case " +
                                   std::to_string(c.index) + "\n");
}

// A failing case with several edits: each edit alone on the source graph, in order, until one
// fails too. That case is kept beside the whole one, and its edit is returned ("" if none fails).
std::string minimise(const Options& o, const Runner& runner, const Case& c, const fs::path& dir) {
  if (!c.source || c.patches.size() < 2) return "";
  for (std::size_t k = 0; k < c.patches.size(); ++k) {
    Case single = c;
    try {
      single.graph = c.source->patch(c.patches[k]);
    } catch (const json::exception&) {
      continue;  // the edit needs an earlier one (e.g. clearing a tangent that edit set)
    }
    single.edits = {c.edits[k]};
    single.patches = {c.patches[k]};
    single.suffix = "-edit" + std::to_string(k);
    const CaseResult r = runner.run(single, dir / ("edit-" + std::to_string(k)));
    if (is_failure(r.verdict)) {
      keep_failure(o, single, r);
      return c.edits[k] + " (" + verdict_name(r.verdict) + " alone)";
    }
  }
  return "";
}

json case_json(const Options& o, const Case& c, const CaseResult& r) {
  json j = {{"index", c.index},
            {"graph", c.graph_name},
            {"edits", c.edits},
            {"verdict", verdict_name(r.verdict)},
            {"detail", r.detail},
            {"exit_code", r.exit_code},
            {"signal", r.signal},
            {"seconds", r.seconds},
            {"cpu_seconds", r.cpu_seconds}};
  if (!o.regressions.empty()) j.erase("index");
  if (!r.minimised_edit.empty()) j["minimised_to"] = r.minimised_edit;
  return j;
}

fuzz::NodeDecls node_decls(const Options& o, const fs::path& work) {
  const fs::path out = work / "nodes.json";
  const fuzz::ChildOutcome r =
      fuzz::run_child({o.grotto_path, "nodes", "--json"}, out.string(), "", fuzz::ChildLimits{});
  if (r.exit_code != 0) throw std::runtime_error("`" + o.grotto_path + " nodes --json` failed");
  return fuzz::parse_node_decls(json::parse(read_text(out)));
}

int run(const Options& o) {
  const fs::path work =
      o.work_dir.empty() ? fs::temp_directory_path() / ("grotto-fuzz-" + std::to_string(::getpid()))
                         : fs::path(o.work_dir);
  fs::create_directories(work);
  const std::vector<Case> cases = make_cases(o, node_decls(o, work));
  if (o.is_listing) {
    for (const Case& c : cases)
      std::printf("%llu %s: %s\n", static_cast<unsigned long long>(c.index), c.graph_name.c_str(),
                  edits_line(c).c_str());
    if (!o.is_keeping_work) fs::remove_all(work);
    return 0;
  }
  const Runner runner(o);
  std::vector<CaseResult> results(cases.size());
  std::atomic<std::size_t> next{0};
  std::mutex mu;
  std::size_t done = 0;
  std::size_t counts[6] = {};
  const auto start = std::chrono::steady_clock::now();
  auto last_progress = start;
  std::fprintf(stderr, "grotto-fuzz: %zu cases, seed %llu, %d jobs, %g s, %g GiB, work in %s\n",
               cases.size(), static_cast<unsigned long long>(o.seed), o.job_count, o.time_bound_s,
               o.memory_gib, work.c_str());
  auto worker = [&] {
    for (std::size_t k = next++; k < cases.size(); k = next++) {
      const Case& c = cases[k];
      const fs::path dir = work / ("case-" + std::to_string(k));
      CaseResult r = runner.run(c, dir);
      if (is_failure(r.verdict)) {
        keep_failure(o, c, r);
        if (o.is_minimising) r.minimised_edit = minimise(o, runner, c, dir);
      }
      if (!o.is_keeping_work) fs::remove_all(dir);
      std::lock_guard<std::mutex> lock(mu);
      ++done;
      ++counts[static_cast<int>(r.verdict)];
      if (is_failure(r.verdict)) {
        std::fprintf(stderr, "  %-8s %s case %llu (%.1f s): %s\n           edit: %s\n",
                     verdict_name(r.verdict), c.graph_name.c_str(),
                     static_cast<unsigned long long>(c.index), r.seconds, r.detail.c_str(),
                     edits_line(c).c_str());
      }
      const auto now = std::chrono::steady_clock::now();
      if (now - last_progress > std::chrono::seconds(5) || done == cases.size()) {
        last_progress = now;
        std::fprintf(
            stderr, "[%zu/%zu] ok %zu, refused %zu, crash %zu, hang %zu, oom %zu, invalid %zu\n",
            done, cases.size(), counts[0], counts[1], counts[2], counts[3], counts[4], counts[5]);
      }
      results[k] = std::move(r);
    }
  };
  std::vector<std::thread> threads;
  for (int j = 0; j < std::max(1, o.job_count); ++j) threads.emplace_back(worker);
  for (std::thread& t : threads) t.join();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!o.is_keeping_work) fs::remove_all(work);

  const std::size_t failures = counts[2] + counts[3] + counts[4] + counts[5];
  std::printf(
      "grotto-fuzz: %zu cases in %.1f s: %zu ok, %zu refused with a message, %zu crashes, "
      "%zu hangs, %zu out of memory, %zu invalid%s\n",
      cases.size(), seconds, counts[0], counts[1], counts[2], counts[3], counts[4], counts[5],
      failures ? (", failures kept in " + o.failure_dir).c_str() : "");
  if (!o.report_path.empty()) {
    json report = {{"seed", o.seed},
                   {"first_case", o.first_case},
                   {"graphs", o.graphs},
                   {"regressions", o.regressions},
                   {"jobs", o.job_count},
                   {"time_bound_s", o.time_bound_s},
                   {"memory_gib", o.memory_gib},
                   {"seconds", seconds},
                   {"summary",
                    {{"cases", cases.size()},
                     {"ok", counts[0]},
                     {"refused", counts[1]},
                     {"crash", counts[2]},
                     {"hang", counts[3]},
                     {"out_of_memory", counts[4]},
                     {"invalid", counts[5]}}},
                   {"cases", json::array()}};
    for (std::size_t k = 0; k < cases.size(); ++k)
      report["cases"].push_back(case_json(o, cases[k], results[k]));
    write_text(o.report_path, report.dump(2) + "\n");
  }
  return failures ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Geometric fuzz harness: designer edits of graphs, each evaluated by grotto eval "
      "in a child process and checked (docs/fuzz.md)"};
  Options o;
  const std::string source = GROTTO_SOURCE_DIR_DEFAULT;
  o.graphs = {source + "/graphs/self-crossing.json", source + "/graphs/branching.json",
              source + "/graphs/paper-default.json"};
  app.add_option("--grotto", o.grotto_path, "The grotto binary")->capture_default_str();
  app.add_option("--graphs", o.graphs, "Graphs to edit (cases go round-robin over them)")
      ->capture_default_str();
  app.add_option("--regressions", o.regressions,
                 "Replay these graph files or folders of *.json unedited, instead of fuzzing");
  app.add_option("-n,--cases", o.case_count, "Number of cases")->capture_default_str();
  app.add_option("--seed", o.seed, "Seed: the same seed gives the same cases")
      ->capture_default_str();
  app.add_option("--first-case", o.first_case, "Index of the first case (to resume or shard)")
      ->capture_default_str();
  app.add_option("-j,--jobs", o.job_count, "Cases evaluated at once")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  app.add_option("--child-threads", o.child_threads, "grotto --threads for each case")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  app.add_option(
         "--time-bound", o.time_bound_s,
         "CPU seconds (user + system) before a case counts as a hang; the wall-clock bound is 6x")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--memory-bound", o.memory_gib, "GiB of address space per case (0: none)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--failures", o.failure_dir, "Folder that keeps each failing case")
      ->capture_default_str();
  app.add_option("--report", o.report_path, "JSON report: settings, summary, every case");
  app.add_option("--work", o.work_dir, "Scratch folder (default: a new one under $TMPDIR)");
  app.add_flag("--list", o.is_listing, "Print each case's edits and exit, running nothing");
  app.add_flag("!--no-minimise", o.is_minimising,
               "Do not re-run each edit of a failing multi-edit case alone");
  app.add_flag("--keep-work", o.is_keeping_work, "Keep every case's folder in the scratch folder");

  auto* check = app.add_subcommand("check-glb", "Check one .glb's cave mesh (exit 0 valid, 3 not)");
  std::string glb_path, mesh_name = "cave";
  bool is_boolean = false;
  check->add_option("glb", glb_path, "The .glb")->required();
  check->add_option("--mesh-name", mesh_name, "The cave mesh's glTF name")->capture_default_str();
  check->add_flag("--boolean", is_boolean, "Also require no self-intersections");
  CLI11_PARSE(app, argc, argv);
  if (*check) return check_glb(glb_path, mesh_name, is_boolean);
  try {
    return run(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "grotto-fuzz: %s\n", e.what());
    return 2;
  }
}
