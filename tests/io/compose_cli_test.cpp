// The composition features from the command line: exposed params (--set NAME=, --wedge NAME=),
// `grotto interface`, Subgraph ids in --stats, file cycles, asset roots, provenance.
#include <gtest/gtest.h>

#include <cstring>
#include <nlohmann/json.hpp>
#include <set>

#include "tests/io/cli_runner.hpp"

using namespace grotto;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

json glb_json(const std::string& bytes) {
  std::uint32_t size = 0;
  if (bytes.size() < 20) return json();
  std::memcpy(&size, bytes.data() + 12, 4);
  return json::parse(bytes.substr(20, size));
}

std::string glb_binary(const std::string& bytes) {
  std::uint32_t size = 0;
  if (bytes.size() < 20) return "";
  std::memcpy(&size, bytes.data() + 12, 4);
  return bytes.substr(20 + size);
}

}  // namespace

TEST(ComposeCli, InterfaceListsExposedParamsAsAJsonArray) {
  const auto r = tests::run_grotto("interface graphs/lib/passage.json --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_TRUE(j["params"].is_array());
  std::set<std::string> names;
  for (const auto& p : j["params"]) names.insert(p["name"].get<std::string>());
  for (const char* n : {"points", "outer_radius", "inner_radius", "amplitude", "seed"})
    EXPECT_TRUE(names.count(n)) << n;
  std::set<std::string> outputs;
  for (const auto& p : j["outputs"]) outputs.insert(p["name"].get<std::string>());
  EXPECT_EQ(outputs, (std::set<std::string>{"curve", "tube", "tunnel"}));
  const auto text = tests::run_grotto("interface graphs/branching.json");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("param seed"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("passage_main.seed"), std::string::npos) << text.out;
}

TEST(ComposeCli, EveryShippedTopLevelGraphExposesSeed) {
  for (const char* g :
       {"branching", "long-cave-128", "paper-default", "paper-table2", "self-crossing"}) {
    const auto r = tests::run_grotto(std::string("interface graphs/") + g + ".json --json");
    ASSERT_EQ(r.exit_code, 0) << g << ": " << r.err;
    bool has_seed = false;
    const json listing = json::parse(r.out);
    for (const auto& p : listing["params"]) has_seed = has_seed || p["name"] == "seed";
    EXPECT_TRUE(has_seed) << g;
  }
}

TEST(ComposeCli, SetSeedWithoutADotIsTheExposedParamAndIsRecorded) {
  const auto dir = tests::scratch_dir("compose_seed");
  const std::string a = (dir / "a.glb").string(), b = (dir / "b.glb").string();
  ASSERT_EQ(tests::run_grotto("eval graphs/paper-table2.json --quiet --set seed=7 -o '" + a + "'")
                .exit_code,
            0);
  ASSERT_EQ(
      tests::run_grotto("eval graphs/paper-table2.json --quiet --set noise.seed=7 -o '" + b + "'")
          .exit_code,
      0);
  const std::string a_bytes = tests::read_text(a);
  ASSERT_FALSE(a_bytes.empty());
  EXPECT_TRUE(glb_binary(a_bytes) == glb_binary(tests::read_text(b)));  // the same cave
  const json p = glb_json(a_bytes)["asset"]["extras"]["grotto"];
  EXPECT_EQ(p["exposed"]["seed"], 7);
  EXPECT_EQ(p["overrides"]["seed"], "7");
  EXPECT_EQ(p["seeds"]["noise.seed"], 7);
  const auto bad = tests::run_grotto("eval graphs/paper-table2.json --set colour=7 -o '" + a + "'");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("exposes no parameter \"colour\" (exposed: seed)"), std::string::npos)
      << bad.err;
  fs::remove_all(dir);
}

TEST(ComposeCli, WedgeOverAnExposedParam) {
  const auto dir = tests::scratch_dir("compose_wedge");
  // paper-table2's noise has scale 0 (no variation): paper-default's seed changes the cave.
  const auto r = tests::run_grotto(
      "eval graphs/paper-default.json --quiet --set sweep.resolution=8 "
      "--wedge seed=0..1 -o '" +
      (dir / "c_{seed}.glb").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string zero = tests::read_text(dir / "c_0.glb"),
                    one = tests::read_text(dir / "c_1.glb");
  ASSERT_FALSE(zero.empty());
  EXPECT_FALSE(glb_binary(zero) == glb_binary(one));  // (no dump of megabytes on failure)
  fs::remove_all(dir);
}

TEST(ComposeCli, StatsShowInnerNodesAsOuterSlashInner) {
  const auto dir = tests::scratch_dir("compose_stats");
  const auto r = tests::run_grotto("eval graphs/branching.json --stats --quiet -o '" +
                                   (dir / "b.glb").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::set<std::string> ids;
  const json stats = json::parse(r.out);
  for (const auto& n : stats["nodes"]) ids.insert(n["id"].get<std::string>());
  for (const char* id :
       {"passage_main/spline", "passage_north/sweep", "passage_south/noise", "boolean"})
    EXPECT_TRUE(ids.count(id)) << id;
  fs::remove_all(dir);
}

TEST(ComposeCli, ACycleOfFilesExitsTwoNamingTheChain) {
  const auto dir = tests::scratch_dir("compose_cycle");
  std::ofstream(dir / "a.json") << R"({"format": "grotto-graph", "version": 2, "links": [],
    "nodes": {"p": {"type": "Subgraph", "params": {"path": "b.json"}}}})";
  std::ofstream(dir / "b.json") << R"({"format": "grotto-graph", "version": 2, "links": [],
    "nodes": {"q": {"type": "Subgraph", "params": {"path": "a.json"}}}})";
  const auto r = tests::run_grotto("validate '" + (dir / "a.json").string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("cycle: a.json -> b.json -> a.json"), std::string::npos) << r.err;
  fs::remove_all(dir);
}

TEST(ComposeCli, LoadMeshOutsideTheGraphsFolderNeedsAnAssetRoot) {
  const auto dir = tests::scratch_dir("compose_roots");
  const auto assets = tests::scratch_dir("compose_roots_assets");
  // A mesh to load: the export of a small cave.
  ASSERT_EQ(
      tests::run_grotto("eval graphs/paper-table2.json --quiet --set sweep.resolution=8 -o '" +
                        (assets / "rock.glb").string() + "'")
          .exit_code,
      0);
  const std::string graph = R"({"format": "grotto-graph", "version": 2,
    "nodes": {"load": {"type": "LoadMesh", "params": {"path": "PATH"}},
              "export": {"type": "ExportGltf"}},
    "links": [{"from": "load.mesh", "to": "export.mesh"}]})";
  auto write_with = [&](const std::string& path) {
    std::string text = graph;
    text.replace(text.find("PATH"), 4, path);
    std::ofstream(dir / "g.json") << text;
  };
  const std::string out = " -o '" + (dir / "out.glb").string() + "' --quiet";
  write_with((assets / "rock.glb").string());
  auto r = tests::run_grotto("eval '" + (dir / "g.json").string() + "'" + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("node \"load\", param \"path\""), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("is an absolute path"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out.glb"));
  r = tests::run_grotto("eval '" + (dir / "g.json").string() + "'" + out + " --asset-root '" +
                        assets.string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  // Relative paths start from the graph's folder, not the working directory.
  fs::copy_file(assets / "rock.glb", dir / "rock.glb");
  write_with("rock.glb");
  r = tests::run_grotto("eval '" + (dir / "g.json").string() + "'" + out);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  write_with("../" + assets.filename().string() + "/rock.glb");
  r = tests::run_grotto("eval '" + (dir / "g.json").string() + "'" + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("leads outside the graph's folder"), std::string::npos) << r.err;
  fs::remove_all(dir);
  fs::remove_all(assets);
}

TEST(ComposeCli, ALibraryGraphWithInputsIsNotEvaluatedAlone) {
  const auto r = tests::run_grotto("validate graphs/lib/dressing.json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("interface input \"cave\" (Mesh) that nothing feeds"), std::string::npos)
      << r.err;
}

TEST(ComposeCli, DressingLibraryPlacesRocksAndStalactitesInACave) {
  const auto dir = tests::scratch_dir("compose_dressing");
  const std::string lib = tests::source_dir() + "/graphs/lib/dressing.json";
  std::ofstream(dir / "g.json") << R"({"format": "grotto-graph", "version": 2,
    "nodes": {"spline": {"type": "Spline"}, "sweep": {"type": "Sweep"}, "noise": {"type": "Noise"},
              "dressing": {"type": "Subgraph", "params": {"path": ")" +
                                       lib + R"(", "spacing": 150}},
              "export": {"type": "ExportGltf"}},
    "links": [{"from": "spline.curve", "to": "sweep.curve"}, {"from": "sweep.tube", "to": "noise.mesh"},
              {"from": "noise.mesh", "to": "export.mesh"}, {"from": "noise.mesh", "to": "dressing.cave"},
              {"from": "spline.curve", "to": "dressing.curve"},
              {"from": "dressing.instances", "to": "export.instances"}]})";
  const std::string args = "eval '" + (dir / "g.json").string() + "' --stats --quiet -o '" +
                           (dir / "g.glb").string() + "' --asset-root '" + tests::source_dir() +
                           "/graphs'";
  auto r = tests::run_grotto(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json stats = json::parse(r.out);
  EXPECT_GT(stats["instances"].get<int>(), 0);
  bool has_inner_rock = false;
  for (const auto& n : stats["nodes"])
    has_inner_rock = has_inner_rock || n["id"] == "dressing/rock";
  EXPECT_TRUE(has_inner_rock);
  r = tests::run_grotto(args + " --set dressing.floor_density=0 --set dressing.ceiling_density=0");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["instances"].get<int>(), 0);
  fs::remove_all(dir);
}
