#include "cli/eval_core.hpp"

#include <chrono>
#include <filesystem>

#include "graph/compose.hpp"
#include "graph/provenance.hpp"
#include "graph/serialize.hpp"
#include "nodes/register_all.hpp"

namespace grotto::cli {
namespace {

using nlohmann::json;

graph::Error usage(std::string message) { return graph::Error{"", "", "", std::move(message)}; }

std::int64_t count_of(const std::vector<graph::PortSummary>& outputs, const std::string& port,
                      const std::string& name) {
  for (const auto& s : outputs)
    if (s.port == port)
      for (const auto& [n, c] : s.counts)
        if (n == name) return c;
  return 0;
}

}  // namespace

graph::Expected<Override> parse_override(const std::string& text) {
  const auto eq = text.find('=');
  const auto dot = text.find('.');
  if (eq == std::string::npos || eq == 0 || dot == 0 || dot + 1 == eq)
    return usage("\"" + text +
                 "\" must look like NODE.PARAM=VALUE or NAME=VALUE (a param the "
                 "graph exposes)");
  if (dot == std::string::npos || dot > eq)
    return Override{"", text.substr(0, eq), text.substr(eq + 1)};
  return Override{text.substr(0, dot), text.substr(dot + 1, eq - dot - 1), text.substr(eq + 1)};
}

graph::Expected<std::vector<Override>> parse_overrides(const std::vector<std::string>& texts) {
  std::vector<Override> out;
  for (const auto& text : texts) {
    auto o = parse_override(text);
    if (!o) return usage("--set " + o.error().message);
    out.push_back(std::move(o).value());
  }
  return out;
}

graph::Expected<std::shared_ptr<graph::DiskCache>> attach_disk_cache(graph::Cache& cache,
                                                                     const std::string& dir) {
  if (dir.empty()) return std::shared_ptr<graph::DiskCache>();
  auto disk = graph::DiskCache::open(dir, nodes::builtin_registry());
  if (!disk) return usage("--cache: " + disk.error().message);
  cache.attach_disk(disk.value());
  return disk.value();
}

graph::Status apply_overrides(graph::Graph& g, const std::vector<Override>& overrides) {
  for (const auto& o : overrides) {
    if (o.node.empty()) {
      const graph::ExposedParam* p = g.interface().find_param(o.param);
      if (!p) return g.set_exposed_value(o.param, false);  // reports the exposed names
      auto value = graph::param_from_text(p->decl, o.value);
      if (!value)
        return graph::Error{"", "", "",
                            "exposed param \"" + o.param + "\": " + value.error().message};
      if (auto s = g.set_exposed_value(o.param, std::move(value).value()); !s) return s;
      continue;
    }
    const graph::Node* n = g.find_node(o.node);
    if (!n)
      return graph::node_error(o.node, "is not in the graph (from override " + o.text() + ")");
    const graph::ParamDecl* p = g.decl(*n).find_param(o.param);
    if (!p) return g.set_param(o.node, o.param, false);  // reports the unknown param with the list
    if (n->composite && n->type == graph::kSubgraphType && o.param == "path") {
      if (auto s = graph::set_subgraph_path(g, o.node, o.value); !s) return s;
      continue;
    }
    auto value = graph::param_from_text(*p, o.value);
    if (!value) return graph::param_error(o.node, o.param, value.error().message);
    if (auto s = g.set_param(o.node, o.param, std::move(value).value()); !s) return s;
  }
  return graph::ok_status();
}

std::vector<std::string>& asset_roots() {
  static std::vector<std::string> roots;
  return roots;
}

graph::Expected<graph::Graph> load_with_overrides(const std::string& path,
                                                  const std::vector<Override>& overrides) {
  graph::LoadOptions options;
  options.asset_roots = asset_roots();
  auto g = graph::load_graph_file(path, nodes::builtin_registry(), options);
  if (!g) return g.error();
  if (auto s = apply_overrides(g.value(), overrides); !s) return s.error();
  if (auto s = g.value().validate(); !s) return s.error();
  return std::move(g).value();
}

graph::Expected<graph::Graph> load_for_eval(const std::string& path,
                                            const std::vector<Override>& overrides) {
  auto g = load_with_overrides(path, overrides);
  if (!g) return g.error();
  for (const auto& port : g.value().interface().inputs)
    return graph::Error{"", "", "",
                        "the graph has an interface input \"" + port.name + "\" (" + port.type +
                            ") that nothing feeds: it is a library graph; "
                            "use it through a Subgraph node"};
  auto flat = graph::flatten(g.value());
  if (!flat) return flat.error();
  if (auto s = flat.value().validate(); !s) return s.error();
  return std::move(flat).value();
}

graph::Expected<graph::Endpoint> find_file_output(const graph::Graph& g,
                                                  const std::string& node_id) {
  std::optional<graph::Endpoint> target;
  for (const auto& [id, node] : g.nodes()) {
    if (!node_id.empty() && id != node_id) continue;
    for (const auto& port : g.decl(node).outputs) {
      const auto* type = g.registry().find_port_type(port.type);
      if (!type || !type->file_bytes) continue;
      if (target && target->node != id)
        return usage("the graph has several export nodes (" + target->node + ", " + id +
                     "); choose one with --node");
      target = graph::Endpoint{id, port.name};
    }
  }
  if (!target)
    return node_id.empty() ? usage("the graph has no export node; add an ExportGltf node")
                           : graph::node_error(node_id, "is not an export node of this graph");
  return *target;
}

Outcome run_job(const Job& job) {
  const auto start = std::chrono::steady_clock::now();
  Outcome out;
  auto finish = [&](int code) {
    out.exit_code = code;
    out.ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return out;
  };
  try {
    auto g = load_for_eval(job.graph_path, job.overrides);
    if (!g) {
      out.errors.push_back(g.error());
      return finish(kExitBadInput);
    }
    auto target = find_file_output(g.value(), job.node_id);
    if (!target) {
      out.errors.push_back(target.error());
      return finish(kExitBadInput);
    }
    std::map<std::string, std::string> overrides;
    for (const auto& o : job.overrides) overrides[o.key()] = o.value;
    auto hash = graph::stamp_provenance(g.value(), target.value().node, overrides);
    if (!hash) {
      out.errors.push_back(hash.error());
      return finish(kExitBadInput);
    }
    out.graph_hash = hash.value();
    graph::EvalOptions options = job.options;
    options.targets = {target.value().node};
    out.result = graph::evaluate(g.value(), *job.cache, options);
    if (!out.result->ok()) {
      for (const auto& n : out.result->nodes)
        if (n.status == graph::NodeStatus::kFailed) out.errors.push_back(n.error);
      return finish(out.result->has_bad_input() ? kExitBadInput : kExitEvalFailed);
    }
    const graph::Value file =
        out.result->output(target.value().node, target.value().port, g.value());
    const std::string_view bytes = file.type->file_bytes(file.data.get());
    std::error_code ec;
    const auto parent = std::filesystem::path(job.output_path).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent, ec);
    if (auto s = graph::write_file_atomic(job.output_path, bytes); !s) {
      out.errors.push_back(s.error());
      return finish(kExitEvalFailed);
    }
    out.output_path = job.output_path;
    out.bytes = bytes.size();
    for (const auto& n : out.result->nodes)
      if (n.id == target.value().node) {
        out.vertices = count_of(n.outputs, target.value().port, "vertices");
        out.triangles = count_of(n.outputs, target.value().port, "triangles");
        out.nodes = count_of(n.outputs, target.value().port, "nodes");
        out.instances = count_of(n.outputs, target.value().port, "instances");
        out.volume_l = count_of(n.outputs, target.value().port, "volume_l");
      }
    return finish(kExitOk);
  } catch (const std::exception& e) {
    out.errors.push_back(usage(std::string("internal error: ") + e.what()));
    return finish(kExitEvalFailed);
  }
}

json outcome_json(const Outcome& o, const graph::CacheStats& cache, const graph::DiskCache* disk) {
  json nodes = json::array();
  if (o.result)
    for (const auto& n : o.result->nodes) {
      json outputs = json::object();
      for (const auto& s : n.outputs) {
        json counts = json::object();
        for (const auto& [name, c] : s.counts) counts[name] = c;
        outputs[s.port] = std::move(counts);
      }
      json j = {{"id", n.id},
                {"type", n.type},
                {"status", graph::node_status_name(n.status)},
                {"ms", n.ms},
                {"cache_hit", n.status == graph::NodeStatus::kCached},
                {"bypassed", n.is_bypassed},
                {"key", n.key.hex()},
                {"outputs", std::move(outputs)}};
      if (n.status == graph::NodeStatus::kFailed || n.status == graph::NodeStatus::kUpstreamFailed)
        j["error"] = n.error.to_string();
      if (!n.warnings.empty()) j["warnings"] = n.warnings;
      nodes.push_back(std::move(j));
    }
  json errors = json::array();
  for (const auto& e : o.errors)
    errors.push_back(
        {{"node", e.node}, {"port", e.port}, {"param", e.param}, {"message", e.to_string()}});
  json j = {{"ok", o.exit_code == kExitOk},
            {"exit_code", o.exit_code},
            {"output", o.output_path},
            {"total_ms", o.ms},
            {"nodes", std::move(nodes)},
            {"errors", std::move(errors)},
            {"vertices", o.vertices},
            {"triangles", o.triangles},
            {"bytes", o.bytes},
            {"instances", o.instances},
            {"volume_l", o.volume_l},
            {"graph_hash", o.graph_hash},
            {"cache", {{"hits", cache.hits}, {"misses", cache.misses}}}};
  if (disk) {
    const auto d = disk->stats();
    j["disk_cache"] = {{"dir", disk->dir()}, {"hits", d.hits},       {"misses", d.misses},
                       {"stores", d.stores}, {"corrupt", d.corrupt}, {"evicted", d.evicted}};
  }
  return j;
}

}  // namespace grotto::cli
