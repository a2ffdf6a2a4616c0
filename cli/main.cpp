// `grotto`: headless evaluation of graph files. Talks to graph/ and the registry only.
// Exit codes: 0 success, 1 evaluation failure, 2 bad graph or usage.
#include <tbb/global_control.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cli/progress.hpp"
#include "cli/render_command.hpp"
#include "graph/evaluator.hpp"
#include "graph/memory.hpp"
#include "graph/serialize.hpp"
#include "nodes/register_all.hpp"

namespace {

using namespace grotto;
using nlohmann::json;

constexpr int kExitOk = 0;
constexpr int kExitEvalFailed = 1;
constexpr int kExitBadInput = 2;

int report_error(const std::string& where, const graph::Error& e) {
  std::cerr << "error: " << where << ": " << e.to_string() << "\n";
  return kExitBadInput;
}

// Applies `NODE.PARAM=VALUE` overrides through the same checks as the loader.
graph::Status apply_sets(graph::Graph& g, const std::vector<std::string>& sets) {
  for (const auto& s : sets) {
    const auto eq = s.find('=');
    const auto dot = s.find('.');
    if (eq == std::string::npos || dot == std::string::npos || dot > eq || dot == 0 || dot + 1 == eq)
      return graph::Error{"", "", "", "--set \"" + s + "\" must look like NODE.PARAM=VALUE"};
    const std::string node = s.substr(0, dot), param = s.substr(dot + 1, eq - dot - 1);
    const graph::Node* n = g.find_node(node);
    if (!n) return graph::node_error(node, "--set names a node that is not in the graph");
    const graph::ParamDecl* p = g.decl(*n).find_param(param);
    if (!p) return g.set_param(node, param, false);  // reports the unknown param with the list
    auto value = graph::param_from_text(*p, s.substr(eq + 1));
    if (!value) return graph::param_error(node, param, value.error().message);
    if (auto st = g.set_param(node, param, std::move(value).value()); !st) return st;
  }
  return graph::ok_status();
}

std::optional<graph::Graph> load(const std::string& path, const std::vector<std::string>& sets,
                                 int& exit_code) {
  auto g = graph::load_graph_file(path, nodes::builtin_registry());
  if (!g) {
    exit_code = report_error(path, g.error());
    return std::nullopt;
  }
  if (auto s = apply_sets(g.value(), sets); !s) {
    exit_code = report_error(path, s.error());
    return std::nullopt;
  }
  if (auto s = g.value().validate(); !s) {
    exit_code = report_error(path, s.error());
    return std::nullopt;
  }
  return std::move(g).value();
}

// The output ports whose values are files (e.g. ExportGltf.glb), as "node.port".
std::vector<graph::Endpoint> file_outputs(const graph::Graph& g) {
  std::vector<graph::Endpoint> out;
  for (const auto& [id, node] : g.nodes())
    for (const auto& port : g.decl(node).outputs) {
      const auto* type = g.registry().find_port_type(port.type);
      if (type && type->file_bytes) out.push_back({id, port.name});
    }
  return out;
}

std::string counts_text(const graph::PortSummary& s) {
  std::string out = s.port + ":";
  for (const auto& [name, count] : s.counts) out += " " + std::to_string(count) + " " + name;
  return out;
}

std::int64_t count_of(const graph::NodeReport* r, const std::string& port, const std::string& name) {
  if (!r) return 0;
  for (const auto& s : r->outputs)
    if (s.port == port)
      for (const auto& [n, c] : s.counts)
        if (n == name) return c;
  return 0;
}

json stats_json(const graph::Graph& g, const graph::EvalResult& r, const graph::CacheStats& cache,
                const std::string& graph_path, const std::string& out_path, std::int64_t vertices,
                std::int64_t triangles, std::size_t bytes) {
  json nodes = json::array();
  for (const auto& n : r.nodes) {
    json outputs = json::object();
    for (const auto& s : n.outputs) {
      json counts = json::object();
      for (const auto& [name, c] : s.counts) counts[name] = c;
      outputs[s.port] = std::move(counts);
    }
    json j = {{"id", n.id},           {"type", n.type},
              {"status", graph::node_status_name(n.status)},
              {"ms", n.ms},           {"cache_hit", n.status == graph::NodeStatus::kCached},
              {"key", n.key.hex()},   {"outputs", std::move(outputs)}};
    if (n.status == graph::NodeStatus::kFailed || n.status == graph::NodeStatus::kUpstreamFailed)
      j["error"] = n.error.to_string();
    nodes.push_back(std::move(j));
  }
  (void)g;
  return json{{"graph", graph_path},    {"output", out_path},
              {"ok", r.ok()},           {"total_ms", r.total_ms},
              {"nodes", std::move(nodes)},
              {"cache", {{"hits", cache.hits}, {"misses", cache.misses}}},
              {"vertices", vertices},   {"triangles", triangles},
              {"bytes", bytes}};
}

int run_eval(const std::string& graph_path, const std::string& out_path,
             const std::vector<std::string>& sets, const std::string& node_id, bool is_stats,
             bool is_quiet) {
  int code = kExitOk;
  auto g = load(graph_path, sets, code);
  if (!g) return code;
  const auto outputs = file_outputs(*g);
  std::optional<graph::Endpoint> target;
  for (const auto& e : outputs)
    if (node_id.empty() || e.node == node_id) {
      if (target && target->node != e.node)
        return report_error(graph_path, graph::Error{"", "", "", "the graph has several export nodes ("
                                                     + target->node + ", " + e.node + "); choose one with --node"});
      target = e;
    }
  if (!target)
    return report_error(graph_path, graph::Error{node_id, "", "",
                                                 node_id.empty() ? "the graph has no export node; add an ExportGltf node"
                                                                 : "is not an export node"});

  graph::Cache cache;
  graph::EvalOptions options;
  options.targets = {target->node};
  cli::Progress progress(cli::Progress::should_show(is_quiet));
  progress.attach(options);
  const graph::EvalResult result = graph::evaluate(*g, cache, options);

  if (!result.ok()) {
    for (const auto& n : result.nodes)
      if (n.status == graph::NodeStatus::kFailed)
        std::cerr << "error: " << graph_path << ": " << n.error.to_string() << "\n";
    for (const auto& n : result.nodes)
      if (n.status == graph::NodeStatus::kUpstreamFailed)
        std::cerr << "  skipped \"" << n.id << "\": an upstream node failed\n";
    if (is_stats) std::cout << stats_json(*g, result, cache.stats(), graph_path, out_path, 0, 0, 0).dump(2) << "\n";
    return result.has_bad_input() ? kExitBadInput : kExitEvalFailed;
  }

  const graph::Value file = result.output(target->node, target->port, *g);
  const std::string_view bytes = file.type->file_bytes(file.data.get());
  std::error_code ec;
  const auto parent = std::filesystem::path(out_path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  if (auto s = graph::write_file_atomic(out_path, bytes); !s) {
    std::cerr << "error: " << s.error().to_string() << "\n";
    return kExitEvalFailed;
  }

  // Mesh counts of what was exported: the sums over the export node's inputs.
  std::int64_t vertices = 0, triangles = 0;
  for (const auto& l : g->links())
    if (l.to.node == target->node) {
      vertices += count_of(result.report(l.from.node), l.from.port, "vertices");
      triangles += count_of(result.report(l.from.node), l.from.port, "triangles");
    }
  if (is_stats) {
    std::cout << stats_json(*g, result, cache.stats(), graph_path, out_path, vertices, triangles,
                            bytes.size()).dump(2) << "\n";
    return kExitOk;
  }
  std::printf("grotto eval %s -> %s\n", graph_path.c_str(), out_path.c_str());
  std::printf("  %-16s %-12s %-9s %9s  %s\n", "node", "type", "status", "ms", "outputs");
  int computed = 0;
  for (const auto& n : result.nodes) {
    std::string outs;
    for (const auto& s : n.outputs) outs += (outs.empty() ? "" : "; ") + counts_text(s);
    computed += n.status == graph::NodeStatus::kComputed;
    std::printf("  %-16s %-12s %-9s %9.3f  %s\n", n.id.c_str(), n.type.c_str(),
                graph::node_status_name(n.status), n.ms, outs.c_str());
  }
  std::printf("  %zu nodes evaluated (%d computed) in %.2f ms; wrote %lld vertices, %lld triangles, "
              "%zu bytes\n",
              result.nodes.size(), computed, result.total_ms, static_cast<long long>(vertices),
              static_cast<long long>(triangles), bytes.size());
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

int run_nodes(bool is_json) {
  const auto& registry = nodes::builtin_registry();
  if (is_json) {
    std::cout << graph::registry_json(registry);
    return kExitOk;
  }
  for (const auto* d : registry.nodes()) {
    std::printf("%s (%s, v%d): %s\n", d->type_id.c_str(), d->category.c_str(), d->version, d->doc.c_str());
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
      std::printf("  param %-12s %-6s = %s%s%s%s: %s\n", p.name.c_str(), graph::param_type_name(p.type),
                  graph::param_to_text(p, p.default_value).c_str(), range.c_str(),
                  p.unit.empty() ? "" : " ", p.unit.c_str(), p.doc.c_str());
    }
    std::printf("\n");
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  graph::keep_freed_memory_for_reuse();
  CLI::App app{"Grotto: procedural 3D caves from node graphs"};
  app.set_version_flag("--version", std::string(GROTTO_VERSION));
  app.require_subcommand(1);
  int threads = 0;
  app.add_option("--threads", threads, "Worker threads (default: all cores)")->check(CLI::Range(1, 256));

  std::string graph_path, out_path, node_id;
  std::vector<std::string> sets;
  bool is_stats = false, is_json = false, is_quiet = false;

  auto* eval = app.add_subcommand("eval", "Evaluate a graph and write its .glb");
  eval->add_option("graph", graph_path, "Graph file (.json)")->required();
  eval->add_option("-o,--output", out_path, "Output .glb path")->required();
  eval->add_option("--set", sets, "Override a parameter: NODE.PARAM=VALUE (repeatable)");
  eval->add_option("--node", node_id, "Export node to write, when the graph has several");
  eval->add_flag("--stats", is_stats, "Print JSON stats (per-node ms, cache hits, counts)");
  eval->add_flag("--quiet", is_quiet, "No progress on stderr");

  cli::RenderArgs render_args;
  auto* render = cli::add_render_command(app, render_args);

  auto* validate = app.add_subcommand("validate", "Check a graph without evaluating it");
  validate->add_option("graph", graph_path, "Graph file (.json)")->required();
  validate->add_option("--set", sets, "Override a parameter: NODE.PARAM=VALUE (repeatable)");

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
  try {
    if (*eval) return run_eval(graph_path, out_path, sets, node_id, is_stats, is_quiet);
    if (*render) return cli::run_render(render_args, load);
    if (*validate) return run_validate(graph_path, sets);
    if (*list) return run_nodes(is_json);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitEvalFailed;
  }
  return kExitBadInput;
}
