// `grotto check GRAPH [--agent-radius CM] [--agent-height CM] [--max-slope DEG] [--json]`: is
// the cave playable? (issue 15, docs/navigation.md). Talks to graph/ and the registry only: it
// adds a Navigation node to the loaded graph, fed by the mesh and instances going into the
// export node and every Spline's curve, evaluates it and prints its report.
// With --wedge (and --shard, --metrics, -o) it checks every variant of the wedge.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/render_command.hpp"

namespace grotto::cli {

struct CheckArgs {
  std::string graph_path;
  std::vector<std::string> sets;  // NODE.PARAM=VALUE
  std::optional<double> agent_radius, agent_height, max_slope;  // cm, cm, degrees
  bool is_json = false;
  bool is_quiet = false;
  std::vector<std::string> wedges;  // as eval's --wedge
  std::string shard = "0/1";
  std::string metrics_path;  // .csv or .json: one row per variant
  std::string output_template;  // with --wedge: also write each variant's .glb
  std::string cache_dir;
};

CLI::App* add_check_command(CLI::App& app, CheckArgs& args);

// Exit codes: 0 passable (every variant, with --wedge), 1 not passable or evaluation failure,
// 2 bad graph or usage, each with a message naming the flag, node or param.
int run_check(const CheckArgs& args, const LoadGraphFn& load);

}  // namespace grotto::cli
