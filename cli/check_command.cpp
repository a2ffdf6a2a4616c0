#include "cli/check_command.hpp"

#include <cstdio>
#include <filesystem>
#include <iostream>

#include <nlohmann/json.hpp>

#include "cli/eval_core.hpp"
#include "cli/progress.hpp"
#include "cli/wedge.hpp"
#include "graph/evaluator.hpp"
#include "graph/serialize.hpp"

namespace grotto::cli {
namespace {

using nlohmann::json;

int usage_error(const std::string& where, const std::string& message) {
  std::cerr << "error: " << where << ": " << message << "\n";
  return kExitBadInput;
}

// Adds the Navigation node, wired and set from the flags; "" or the problem (bad input).
std::string add_navigation(graph::Graph& g, const std::string& id, const CheckArgs& args) {
  std::string problem;
  const auto s = find_sources(g, problem);
  if (!s) return problem;
  if (s->curves.empty())
    return "the graph has no Spline node; the check connects the ends of its curves";
  graph::Status st = g.add_node(id, "Navigation");
  if (st) st = g.connect({s->mesh, {id, "cave"}});
  for (const auto& from : s->instances)
    if (st) st = g.connect({from, {id, "instances"}});
  for (const auto& from : s->curves)
    if (st) st = g.connect({from, {id, "curves"}});
  if (!st) return st.error().to_string();
  const std::pair<const char*, const std::optional<double>*> flags[] = {
      {"agent_radius", &args.agent_radius},
      {"agent_height", &args.agent_height},
      {"max_slope_deg", &args.max_slope}};
  for (const auto& [param, value] : flags) {
    if (!value->has_value()) continue;
    if (auto set = g.set_param(id, param, **value); !set) {
      std::string flag = std::string("--") + param;
      for (char& c : flag) c = c == '_' ? '-' : c;
      if (flag == "--max-slope-deg") flag = "--max-slope";
      return flag + ": " + set.error().to_string();
    }
  }
  return "";
}

// The report as JSON, with curve indices replaced by the Spline ids.
json report_json(const graph::Value& value, const std::vector<std::string>& splines) {
  json j = json::parse(value.type->serialize(value.data.get()));
  auto name = [&](json& at) {
    if (at.is_object() && at.contains("curve")) {
      const auto i = at["curve"].get<std::size_t>();
      at["spline"] = i < splines.size() ? splines[i] : "";
      at.erase("curve");
    }
  };
  name(j["clearance_at"]);
  name(j["blocked_at"]);
  for (auto& e : j["ends"]) name(e);
  return j;
}

struct CheckOutcome {
  int exit_code = kExitOk;  // 0 passable, 1 not or failed, 2 bad input
  json report;  // null unless evaluated
  std::vector<std::string> errors;
  std::string output_path;  // written .glb, with --wedge -o
};

CheckOutcome check_graph(graph::Graph g, graph::Cache& cache, const CheckArgs& args,
                         const std::string& out_path) {
  CheckOutcome out;
  const std::string id = unused_id(g, "navigation");
  if (std::string problem = add_navigation(g, id, args); !problem.empty()) {
    out.errors.push_back(problem);
    out.exit_code = kExitBadInput;
    return out;
  }
  std::optional<graph::Endpoint> file;
  graph::EvalOptions options;
  options.targets = {id};
  if (!out_path.empty()) {
    auto target = find_file_output(g, "");
    if (!target) {
      out.errors.push_back(target.error().to_string());
      out.exit_code = kExitBadInput;
      return out;
    }
    file = target.value();
    options.targets.push_back(file->node);
  }
  Progress progress(Progress::should_show(args.is_quiet));
  progress.attach(options);
  const graph::EvalResult result = graph::evaluate(g, cache, options);
  if (!result.ok()) {
    for (const auto& n : result.nodes)
      if (n.status == graph::NodeStatus::kFailed) out.errors.push_back(n.error.to_string());
    out.exit_code = result.has_bad_input() ? kExitBadInput : kExitEvalFailed;
    return out;
  }
  std::vector<std::string> splines;
  for (const auto& l : g.links_into(id, "curves")) splines.push_back(l.from.node);
  out.report = report_json(result.output(id, "report", g), splines);
  if (file) {
    const graph::Value v = result.output(file->node, file->port, g);
    std::error_code ec;
    const auto parent = std::filesystem::path(out_path).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent, ec);
    if (auto s = graph::write_file_atomic(out_path, v.type->file_bytes(v.data.get())); !s) {
      out.errors.push_back(s.error().to_string());
      out.exit_code = kExitEvalFailed;
      return out;
    }
    out.output_path = out_path;
  }
  out.exit_code = out.report.value("passable", false) ? kExitOk : kExitEvalFailed;
  return out;
}

std::string position_text(const json& p) {
  char text[96];
  std::snprintf(text, sizeof text, "(%.0f, %.0f, %.0f)", p.at(0).get<double>(),
                p.at(1).get<double>(), p.at(2).get<double>());
  return text;
}

void print_summary(const std::string& graph_path, const json& r) {
  const bool passable = r["passable"].get<bool>();
  std::printf("grotto check %s: %s\n", graph_path.c_str(), passable ? "passable" : "NOT passable");
  std::printf("  path %.0f cm for %.0f cm of spline (ratio %.2f)\n",
              r["path_length_cm"].get<double>(), r["spline_length_cm"].get<double>(),
              r["length_ratio"].get<double>());
  const json& c = r["clearance_at"];
  if (passable)
    std::printf("  narrowest clearance %.0f cm at %.0f cm along %s, %s\n",
                r["clearance_min_cm"].get<double>(), c["arc_length_cm"].get<double>(),
                c["spline"].get<std::string>().c_str(), position_text(c["position"]).c_str());
  const json& b = r["blocked_at"];
  if (b.is_object())
    std::printf("  blocked at %.0f cm along %s, %s\n", b["arc_length_cm"].get<double>(),
                b["spline"].get<std::string>().c_str(), position_text(b["position"]).c_str());
  std::size_t reached = 0;
  for (const auto& rt : r["routes"]) reached += rt["reachable"].get<bool>();
  std::printf(
      "  %zu of %zu routes between %zu ends; walkable %.1f m2 in %zu island(s), %zu polygons\n",
      reached, r["routes"].size(), r["ends"].size(), r["walkable_area_m2"].get<double>(),
      r["islands"].get<std::size_t>(), r["polygons"].get<std::size_t>());
}

int run_check_wedge(const CheckArgs& args) {
  std::vector<Wedge> wedges;
  for (const auto& text : args.wedges) {
    auto w = parse_wedge(text);
    if (!w) return usage_error(args.graph_path, w.error().to_string());
    wedges.push_back(std::move(w).value());
  }
  auto sets = parse_overrides(args.sets);
  if (!sets) return usage_error(args.graph_path, sets.error().to_string());
  auto shard = parse_shard(args.shard);
  if (!shard) return usage_error(args.graph_path, shard.error().to_string());
  const std::string templ = args.output_template.empty() ? "{index}" : args.output_template;
  auto variants = expand_wedges(wedges, templ, shard.value());
  if (!variants) return usage_error(args.graph_path, variants.error().to_string());
  graph::Cache cache;
  auto attached = attach_disk_cache(cache, args.cache_dir);
  if (!attached) return usage_error(args.graph_path, attached.error().to_string());
  const std::shared_ptr<graph::DiskCache> disk = attached.value();

  int exit_code = kExitOk;
  json rows = json::array();
  for (const auto& v : variants.value()) {
    std::vector<Override> overrides = sets.value();
    overrides.insert(overrides.end(), v.overrides.begin(), v.overrides.end());
    std::string label;
    for (const auto& ov : v.overrides) label += (label.empty() ? "" : " ") + ov.text();
    CheckOutcome o;
    auto g = load_for_eval(args.graph_path, overrides);
    if (!g) {
      o.exit_code = kExitBadInput;
      o.errors.push_back(g.error().to_string());
    } else {
      o = check_graph(std::move(g).value(), cache, args,
                      args.output_template.empty() ? "" : v.output_path);
    }
    for (const auto& e : o.errors)
      std::cerr << "error: [" << v.index << "] " << label << ": " << e << "\n";
    exit_code = std::max(exit_code, o.exit_code);
    json row = {{"index", v.index}, {"output", o.output_path}, {"ok", !o.report.is_null()}};
    for (const auto& ov : v.overrides) row["params"][ov.key()] = ov.value;
    const json& r = o.report;
    row["passable"] = r.is_null() ? false : r["passable"].get<bool>();
    row["clearance"] = r.is_null() ? 0.0 : r["clearance_min_cm"].get<double>();
    row["path_length_cm"] = r.is_null() ? 0.0 : r["path_length_cm"].get<double>();
    row["blocked_arc_cm"] =
        r.is_null() || !r["blocked_at"].is_object() ? json() : r["blocked_at"]["arc_length_cm"];
    if (!o.errors.empty()) row["error"] = o.errors.front();
    std::printf("[%zu] %s: %s, clearance %.0f cm\n", v.index, label.c_str(),
                o.report.is_null()            ? "failed"
                : row["passable"].get<bool>() ? "passable"
                                              : "NOT passable",
                row["clearance"].get<double>());
    rows.push_back(std::move(row));
  }
  if (!args.metrics_path.empty()) {
    std::string text;
    const auto& path = args.metrics_path;
    if (path.size() >= 4 && path.substr(path.size() - 4) == ".csv") {
      text = "index,output,ok";
      for (const auto& w : wedges) text += "," + csv_field(w.key());
      text += ",passable,clearance,path_length_cm,blocked_arc_cm,error\n";
      for (const auto& row : rows) {
        text += std::to_string(row["index"].get<std::size_t>()) + "," +
                csv_field(row["output"].get<std::string>()) + "," +
                (row["ok"].get<bool>() ? "1" : "0");
        for (const auto& w : wedges)
          text += "," + csv_field(row["params"][w.key()].get<std::string>());
        char nums[128];
        std::snprintf(nums, sizeof nums, ",%d,%.1f,%.1f,", row["passable"].get<bool>() ? 1 : 0,
                      row["clearance"].get<double>(), row["path_length_cm"].get<double>());
        text += nums;
        if (row["blocked_arc_cm"].is_number()) {
          std::snprintf(nums, sizeof nums, "%.1f", row["blocked_arc_cm"].get<double>());
          text += nums;
        }
        text += "," + csv_field(row.value("error", std::string())) + "\n";
      }
    } else {
      text = json{{"graph", args.graph_path}, {"shard", args.shard}, {"variants", rows}}.dump(2) +
             "\n";
    }
    if (auto s = graph::write_file_atomic(path, text); !s) {
      std::cerr << "error: --metrics: " << s.error().to_string() << "\n";
      return kExitEvalFailed;
    }
  }
  return exit_code;
}

}  // namespace

CLI::App* add_check_command(CLI::App& app, CheckArgs& args) {
  auto* check = app.add_subcommand(
      "check", "Is the cave playable? Navigation check (exit 0 passable, 1 not)");
  check->add_option("graph", args.graph_path, "Graph file (.json)")->required();
  check->add_option("--set", args.sets, "Override a parameter: NODE.PARAM=VALUE (repeatable)");
  check->add_option("--agent-radius", args.agent_radius, "Agent radius, cm (default 40)");
  check->add_option("--agent-height", args.agent_height, "Agent height, cm (default 180)");
  check->add_option("--max-slope", args.max_slope, "Steepest walkable slope, degrees (default 45)");
  check->add_flag("--json", args.is_json, "Print the report as JSON");
  check->add_flag("--quiet", args.is_quiet, "No progress on stderr");
  check->add_option("--wedge", args.wedges,
                    "Check every value: NODE.PARAM=A..B[:STEP] or =V1,V2,... (repeatable)");
  check->add_option("--shard", args.shard,
                    "Only the I-th of N round-robin slices of the wedge: I/N");
  check->add_option(
      "--metrics", args.metrics_path,
      "With --wedge: per-variant metrics with passable and clearance (.csv or .json)");
  check->add_option("-o,--output", args.output_template,
                    "With --wedge: also write each variant's .glb (a template as in eval)");
  check->add_option("--cache", args.cache_dir, "Persistent cache folder shared between runs");
  return check;
}

int run_check(const CheckArgs& args, const LoadGraphFn& load) {
  if (!args.wedges.empty()) return run_check_wedge(args);
  if (!args.metrics_path.empty() || !args.output_template.empty() || args.shard != "0/1")
    return usage_error(args.graph_path, "--metrics, --shard and -o go with --wedge");
  int code = kExitOk;
  std::optional<graph::Graph> g = load(args.graph_path, args.sets, code);
  if (!g) return code;
  graph::Cache cache;
  auto attached = attach_disk_cache(cache, args.cache_dir);
  if (!attached) return usage_error(args.graph_path, attached.error().to_string());
  const std::shared_ptr<graph::DiskCache> disk = attached.value();
  const CheckOutcome o = check_graph(std::move(*g), cache, args, "");
  for (const auto& e : o.errors) std::cerr << "error: " << args.graph_path << ": " << e << "\n";
  if (o.report.is_null()) return o.exit_code;
  if (args.is_json) {
    json out = o.report;
    out["graph"] = args.graph_path;
    std::cout << out.dump(2) << "\n";
  } else {
    print_summary(args.graph_path, o.report);
  }
  return o.exit_code;
}

}  // namespace grotto::cli
