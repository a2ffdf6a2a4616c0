// Wedges: `eval GRAPH --wedge noise.seed=0..99 --wedge sweep.outer_radius=250,300,350
// -o 'out/cave_{noise.seed}_{sweep.outer_radius}.glb' [--shard I/N] [--metrics FILE]`
// evaluates the cartesian product of the wedged values, or a deterministic slice of it
// (docs/scaling.md).
#pragma once

#include <string>
#include <vector>

#include "cli/eval_core.hpp"

namespace grotto::cli {

// One wedged parameter and its values, in order.
struct Wedge {
  std::string node, param;
  std::vector<std::string> values;  // as text, parsed by the param's own rules later
  std::string key() const { return node.empty() ? param : node + "." + param; }
};

// "NODE.PARAM=A..B" or "NAME=A..B" for an exposed param (whole numbers, inclusive, optional
// ":STEP"), or "NODE.PARAM=V1,V2,..."
// (";" separates values of vec3 and range params, whose values contain commas). At most
// kMaxVariants values.
graph::Expected<Wedge> parse_wedge(const std::string& text);

struct Shard {
  int index = 0, count = 1;  // 0 <= index < count
};
graph::Expected<Shard> parse_shard(const std::string& text);  // "I/N"

struct Variant {
  std::size_t index = 0;  // position in the full cartesian product
  std::vector<Override> overrides;  // one per wedge, in wedge order
  std::string output_path;
};

constexpr std::size_t kMaxVariants = 100000;

// The cartesian product, first wedge varying slowest, filtered to the shard (index % N == I:
// round-robin, so every variant lands in exactly one shard and slices stay balanced). The
// template's {NODE.PARAM} placeholders take the variant's values and {index} its index; when
// there is more than one variant, every wedged param (or {index}) must appear in the template.
graph::Expected<std::vector<Variant>> expand_wedges(const std::vector<Wedge>& wedges,
                                                    const std::string& output_template,
                                                    const Shard& shard);

struct WedgeArgs {
  std::string graph_path, output_template, node_id, metrics_path, cache_dir;
  std::string contact_sheet_path;  // the first 16 variants of the shard, from outside
  std::vector<std::string> sets, wedges;
  std::string shard = "0/1";
  bool is_stats = false;
};

// A CSV field, quoted when it holds a comma, a quote or a newline.
std::string csv_field(const std::string& s);

// Runs every variant of the shard with one shared cache (a seed wedge re-runs only Noise and
// what follows it). Prints one line per variant; writes metrics (.csv or .json) if asked.
// Exit: 0 all written, 2 if any variant had bad input, else 1 if any failed.
int run_wedge(const WedgeArgs& args);

}  // namespace grotto::cli
