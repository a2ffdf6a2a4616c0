// `grotto render GRAPH -o OUT.png`: preview pictures of a graph's cave (issue 6). Talks to
// graph/ and the registry only: it adds a Render node (and for --contact-sheet a ContactSheet
// node) to the loaded graph, wired from the mesh feeding the export node and the first
// Spline's curve, sets its params through the same checks as --set, evaluates, and writes the
// picture atomically.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "graph/graph.hpp"

namespace grotto::cli {

struct RenderArgs {
  std::string graph_path, out_path;
  std::vector<std::string> sets;  // NODE.PARAM=VALUE
  int width = 0, height = 0;      // 0: the Render node's default
  std::string camera;             // "", "inside", "outside" or "along:T"
  int frame_count = 0;            // > 0: OUT_0000.png ... along the first spline
  std::string contact_sheet_path; // with frame_count: the frames tiled in one picture
  bool is_quiet = false;
};

// Where a preview or a check takes its inputs from: the sources of the export node's mesh (and
// instances) links, and the graph's Spline curves (in id order).
struct Sources {
  graph::Endpoint mesh;
  std::vector<graph::Endpoint> instances;
  std::optional<graph::Endpoint> curve;  // the first Spline's curve
  std::vector<graph::Endpoint> curves;   // every Spline's curve
};

// The sources, or nullopt with `problem` saying what is missing (no export node, nothing
// connected to its mesh).
std::optional<Sources> find_sources(const graph::Graph& g, std::string& problem);

// `base`, or `base_1`, `base_2`... : the first id not in the graph.
std::string unused_id(const graph::Graph& g, const std::string& base);

// Loads, applies --set overrides and validates a graph; on failure prints the error and sets
// `exit_code` (main.cpp's loader, so eval and render behave the same).
using LoadGraphFn = std::function<std::optional<graph::Graph>(
    const std::string& path, const std::vector<std::string>& sets, int& exit_code)>;

// Declares the `render` subcommand's arguments, bound to `args`.
CLI::App* add_render_command(CLI::App& app, RenderArgs& args);

// A wedge's contact sheet: each graph (a variant, loaded with its overrides) seen from outside,
// up to 16 tiled into one picture at `path`. The variants are copied into one evaluation graph
// under prefixed ids, so the content-addressed cache shares every stage they have in common.
int write_variant_sheet(const std::vector<graph::Graph>& variants, const std::string& path,
                        const RenderArgs& args);

// Exit codes: 0 written, 1 evaluation failure or write error, 2 bad graph or usage (no export
// node, bad --camera, --width out of range, ...), each with a message naming the flag or param.
int run_render(const RenderArgs& args, const LoadGraphFn& load);

}  // namespace grotto::cli
