// `grotto check`: exit codes, the JSON report, wedges with passable/clearance metrics.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/io/cli_runner.hpp"

using namespace grotto;
using nlohmann::json;

namespace {

// Spline -> Sweep -> ExportGltf along `points` (JSON text of the Spline's points).
std::string passage_graph(const std::string& points) {
  return R"({"format": "grotto-graph", "version": 1, "nodes": {
    "spline": {"type": "Spline", "params": {"points": )" +
         points + R"(, "subdivisions": 16}},
    "sweep": {"type": "Sweep", "params": {"resolution": 24}},
    "export": {"type": "ExportGltf"}},
    "links": [{"from": "spline.curve", "to": "sweep.curve"}, {"from": "sweep.tube", "to": "export.mesh"}]})";
}

const char* kStraight =
    R"([{"position": [0, 0, 0]}, {"position": [2000, 0, 0]}, {"position": [4000, 0, 0]}])";
// The middle control point narrows the passage to 25 cm (radius scale 0.1 of 250 cm) at x = 2000.
const char* kNarrow = R"([{"position": [0, 0, 0]}, {"position": [1000, 0, 0]},
  {"position": [2000, 0, 0], "radius_scale": 0.1}, {"position": [3000, 0, 0]}, {"position": [4000, 0, 0]}])";

std::string write_graph(const std::string& name, const std::string& text) {
  const auto dir = tests::scratch_dir("check_" + name);
  const auto path = dir / (name + ".json");
  std::ofstream(path) << text;
  return path.string();
}

json parse_or_die(const std::string& text) {
  auto j = json::parse(text, nullptr, false);
  EXPECT_TRUE(j.is_object()) << text;
  return j;
}

}  // namespace

TEST(CheckCli, StraightPassageIsPassable) {
  const std::string path = write_graph("straight", passage_graph(kStraight));
  auto run = tests::run_grotto("check '" + path + "' --json --quiet");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const json r = parse_or_die(run.out);
  EXPECT_TRUE(r["passable"].get<bool>());
  EXPECT_NEAR(r["path_length_cm"].get<double>(), 4000.0, 300.0);
  EXPECT_GT(r["clearance_min_cm"].get<double>(), 100.0);
  EXPECT_TRUE(r["blocked_at"].is_null());
  // The summary says so in words.
  auto text = tests::run_grotto("check '" + path + "' --quiet");
  EXPECT_EQ(text.exit_code, 0);
  EXPECT_NE(text.out.find("passable"), std::string::npos) << text.out;
}

TEST(CheckCli, NarrowPointBlocksTheAgentAndSaysWhere) {
  const std::string path = write_graph("narrow", passage_graph(kNarrow));
  auto run = tests::run_grotto("check '" + path + "' --json --quiet");
  ASSERT_EQ(run.exit_code, 1) << run.err;
  const json r = parse_or_die(run.out);
  EXPECT_FALSE(r["passable"].get<bool>());
  ASSERT_TRUE(r["blocked_at"].is_object());
  EXPECT_NEAR(r["blocked_at"]["arc_length_cm"].get<double>(), 2000.0, 800.0);
  EXPECT_NEAR(r["blocked_at"]["position"][0].get<double>(), 2000.0, 800.0);
  EXPECT_EQ(r["blocked_at"]["spline"], "spline");
  EXPECT_EQ(r["clearance_min_cm"].get<double>(), 0.0);
  // A thinner agent does not fit through 25 cm either; a bad flag is bad input.
  EXPECT_EQ(tests::run_grotto("check '" + path + "' --agent-radius 25 --quiet").exit_code, 1);
  auto bad = tests::run_grotto("check '" + path + "' --agent-radius -5 --quiet");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--agent-radius"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("agent_radius"), std::string::npos) << bad.err;
}

TEST(CheckCli, BranchingEveryEndReachesEveryOther) {
  auto run = tests::run_grotto("check graphs/branching.json --json --quiet");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const json r = parse_or_die(run.out);
  ASSERT_EQ(r["ends"].size(), 6u);  // three splines, two ends each
  ASSERT_EQ(r["routes"].size(), 15u);
  for (const auto& route : r["routes"]) EXPECT_TRUE(route["reachable"].get<bool>()) << route.dump();
  EXPECT_EQ(r["islands"].get<int>(), 1);
}

// Every graph in graphs/ is passable, but for the ones named here with the reason; each of those
// must still be blocked (at the place given), so that the entry goes when the graph is fixed:
// - paper-table2 keeps the paper's Table 2, where Apply Intersections is off ("recommended only
//   after the cave geometry has been finalized"): its spline crosses itself and the crossing
//   tube's walls stand across the passage ~12 m in, as in the paper's own tool;
// - looping-128 is issue 14's benchmark path (the one Blender runs), not a walk: where its loops
//   cross, the two passes are 30 (t2 - t1) = 137 cm apart in height, so each carved crossing
//   joins two floors with a step far above the 40 cm climb; the first is ~183 m in.
TEST(CheckCli, EveryShippedGraphIsPassable) {
  const std::map<std::string, double> blocked_near_cm = {{"looping-128", 18345.0},
                                                         {"paper-table2", 1200.0}};
  int seen = 0;
  for (const auto& entry : std::filesystem::directory_iterator(tests::source_dir() + "/graphs")) {
    if (entry.path().extension() != ".json") continue;
    const std::string name = entry.path().stem().string();
    ++seen;
    auto run = tests::run_grotto("check 'graphs/" + name + ".json' --json --quiet");
    const json r = parse_or_die(run.out);
    const auto known = blocked_near_cm.find(name);
    if (known == blocked_near_cm.end()) {
      EXPECT_EQ(run.exit_code, 0) << name << " is not passable: " << run.out << run.err;
      EXPECT_TRUE(r["passable"].get<bool>()) << name;
      EXPECT_TRUE(r["blocked_at"].is_null()) << name;
      EXPECT_GT(r["clearance_min_cm"].get<double>(), 40.0) << name;  // the agent's radius
      continue;
    }
    EXPECT_EQ(run.exit_code, 1) << name << " is passable now: drop it from blocked_near_cm";
    ASSERT_TRUE(r["blocked_at"].is_object()) << name << ": " << run.out;
    EXPECT_NEAR(r["blocked_at"]["arc_length_cm"].get<double>(), known->second, 300.0) << name;
  }
  EXPECT_GE(seen, 5);
}

TEST(CheckCli, WedgeMetricsGainPassableAndClearanceColumns) {
  const std::string path = write_graph("wedge", passage_graph(kStraight));
  const auto dir = std::filesystem::path(path).parent_path();
  const std::string metrics = (dir / "metrics.csv").string();
  auto run = tests::run_grotto("check '" + path +
                               "' --quiet --wedge sweep.inner_radius=50,250 --metrics '" + metrics +
                               "' -o '" + (dir / "cave_{sweep.inner_radius}.glb").string() + "'");
  // The 50 cm passage is too low for the agent: one variant is not passable, so exit 1.
  EXPECT_EQ(run.exit_code, 1) << run.out << run.err;
  const std::string csv = tests::read_text(metrics);
  EXPECT_EQ(
      csv.substr(0, csv.find('\n')),
      "index,output,ok,sweep.inner_radius,passable,clearance,path_length_cm,blocked_arc_cm,error");
  EXPECT_NE(csv.find(",50,0,0.0,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",250,1,"), std::string::npos) << csv;
  EXPECT_TRUE(std::filesystem::exists(dir / "cave_250.glb"));
  // Sharded: the second of two shards holds only the 250 cm variant, which passes.
  auto shard = tests::run_grotto("check '" + path +
                                 "' --quiet --wedge sweep.inner_radius=50,250 --shard 1/2");
  EXPECT_EQ(shard.exit_code, 0) << shard.out << shard.err;
  EXPECT_EQ(tests::run_grotto("check '" + path + "' --metrics x.csv --quiet").exit_code, 2);
}
