// Headless evaluation at scale: batch reports, wedges and shards, the disk cache (issue 7).
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>

#include "tests/io/cli_runner.hpp"

using namespace grotto;
using nlohmann::json;
namespace fs = std::filesystem;


TEST(Batch, KeepsGoingPastABrokenGraphAndReportsWhichParam) {
  const auto dir = tests::scratch_dir("batch");
  fs::create_directories(dir / "in");
  fs::copy_file(tests::source_dir() + "/graphs/paper-table2.json", dir / "in" / "good.json");
  fs::copy_file(tests::source_dir() + "/tests/io/corpus/inner-above-outer.json", dir / "in" / "broken.json");
  const auto r = tests::run_grotto("batch '" + (dir / "in").string() + "' -o '" + (dir / "out").string() +
                                   "' --report '" + (dir / "report.json").string() + "' --junit '" +
                                   (dir / "junit.xml").string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(fs::exists(dir / "out" / "good.glb"));
  EXPECT_FALSE(fs::exists(dir / "out" / "broken.glb"));
  const json report = json::parse(tests::read_text(dir / "report.json"));
  ASSERT_EQ(report["graphs"].size(), 2u);
  const json& broken = report["graphs"][0];  // sorted by file name
  EXPECT_EQ(broken["status"], "bad_input");
  EXPECT_EQ(broken["error"]["node"], "sweep");
  EXPECT_EQ(broken["error"]["param"], "inner_radius");
  EXPECT_EQ(report["graphs"][1]["status"], "ok");
  EXPECT_GT(report["graphs"][1]["triangles"].get<int>(), 1000);
  EXPECT_EQ(report["summary"]["failed"], 1);
  const std::string junit = tests::read_text(dir / "junit.xml");
  EXPECT_NE(junit.find("tests=\"2\" failures=\"1\""), std::string::npos) << junit;
  EXPECT_NE(junit.find("node &quot;sweep&quot;, param &quot;inner_radius&quot;"), std::string::npos);
  fs::remove_all(dir);
}

TEST(Wedge, ShardsTogetherProduceEveryVariantExactlyOnce) {
  const auto dir = tests::scratch_dir("shards");
  const std::string common = "eval graphs/paper-table2.json --wedge noise.seed=0..2 "
                             "--wedge sweep.outer_radius=300,320 -o '" + dir.string() +
                             "/s{index}/cave_{noise.seed}_{sweep.outer_radius}.glb'";
  std::multiset<std::string> all;
  for (int i = 0; i < 4; ++i) {
    const auto r = tests::run_grotto(common + " --shard " + std::to_string(i) + "/4");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().extension() == ".glb") all.insert(e.path().filename().string());
  EXPECT_EQ(all.size(), 6u);
  EXPECT_EQ(std::set<std::string>(all.begin(), all.end()).size(), 6u);
  EXPECT_EQ(all.count("cave_2_320.glb"), 1u);
  fs::remove_all(dir);
}

TEST(Wedge, AVariantHasTheSameBytesAloneInAWedgeInAShardAndWithOneThread) {
  const auto dir = tests::scratch_dir("same");
  ASSERT_EQ(tests::run_grotto("eval graphs/paper-default.json --set noise.seed=2 --set sweep.outer_radius=320 -o '" +
                              (dir / "alone.glb").string() + "'").exit_code, 0);
  ASSERT_EQ(tests::run_grotto("eval graphs/paper-default.json --wedge noise.seed=0..2 --wedge "
                              "sweep.outer_radius=300,320 -o '" + dir.string() + "/w_{index}.glb'").exit_code, 0);
  ASSERT_EQ(tests::run_grotto("--threads 1 eval graphs/paper-default.json --wedge noise.seed=0..2 --wedge "
                              "sweep.outer_radius=300,320 --shard 1/2 -o '" + dir.string() + "/s_{index}.glb'").exit_code, 0);
  const std::string alone = tests::read_text(dir / "alone.glb");
  EXPECT_EQ(tests::read_text(dir / "w_5.glb"), alone);  // seed 2 x 320 is the last of 3 x 2
  EXPECT_EQ(tests::read_text(dir / "s_5.glb"), alone);  // 5 % 2 == 1
  EXPECT_NE(tests::read_text(dir / "w_4.glb"), alone);
  fs::remove_all(dir);
}

TEST(Wedge, MetricsListEveryVariant) {
  const auto dir = tests::scratch_dir("metrics");
  const auto r = tests::run_grotto("eval graphs/paper-table2.json --wedge noise.seed=0,5 -o '" + dir.string() +
                                   "/c_{noise.seed}.glb' --metrics '" + (dir / "m.json").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json m = json::parse(tests::read_text(dir / "m.json"));
  ASSERT_EQ(m["variants"].size(), 2u);
  EXPECT_EQ(m["variants"][1]["params"]["noise.seed"], "5");
  EXPECT_GT(m["variants"][1]["triangles"].get<int>(), 0);
  // The passage is a 10-point tube of ~154 m at 250-300 cm radius: the wall solid encloses
  // pi (300^2 - 250^2) L, about 13 000 litres per metre.
  const auto litres = m["variants"][1]["volume_l"].get<long long>();
  EXPECT_GT(litres, 1000000);
  EXPECT_EQ(m["variants"][1]["instances"].get<int>(), 0);  // Table 2's graph scatters nothing
  EXPECT_LT(litres, 4000000);
  fs::remove_all(dir);
}

TEST(Wedge, BadWedgesAndShardsAreExit2) {
  for (const char* args : {"--wedge noise.seed=5..1 -o 'x_{noise.seed}.glb'",
                           "--wedge noise.seed=0..3 -o 'x.glb'",
                           "--wedge noise.octaves=1..20 -o 'x_{noise.octaves}.glb'",
                           "--wedge ghost.seed=1,2 -o 'x_{ghost.seed}.glb'",
                           "--wedge noise.seed=0,1 --shard 3/2 -o 'x_{noise.seed}.glb'",
                           "--wedge noise.seed=0..99999999 -o 'x_{noise.seed}.glb'"}) {
    const auto r = tests::run_grotto(std::string("eval graphs/paper-table2.json ") + args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_NE(r.err.find("error:"), std::string::npos) << args;
  }
}

TEST(DiskCache, SecondRunDoesNoGeometryWorkAndCorruptionIsRecomputed) {
  const auto dir = tests::scratch_dir("diskcache");
  const std::string cmd = "eval graphs/paper-default.json --stats --cache '" + (dir / "cache").string() + "' -o ";
  const auto first = tests::run_grotto(cmd + "'" + (dir / "a.glb").string() + "'");
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const auto second = tests::run_grotto(cmd + "'" + (dir / "b.glb").string() + "'");
  ASSERT_EQ(second.exit_code, 0) << second.err;
  const json stats = json::parse(second.out);
  for (const auto& n : stats["nodes"]) EXPECT_NE(n["status"], "computed") << n["id"];
  EXPECT_EQ(tests::read_text(dir / "a.glb"), tests::read_text(dir / "b.glb"));

  for (const auto& e : fs::directory_iterator(dir / "cache")) {  // damage every entry
    fs::resize_file(e.path(), fs::file_size(e.path()) - 3);
  }
  const auto third = tests::run_grotto(cmd + "'" + (dir / "c.glb").string() + "'");
  ASSERT_EQ(third.exit_code, 0) << third.err;
  const json again = json::parse(third.out);
  int computed = 0;
  for (const auto& n : again["nodes"]) computed += n["status"] == "computed";
  EXPECT_GT(computed, 0);
  EXPECT_EQ(tests::read_text(dir / "a.glb"), tests::read_text(dir / "c.glb"));
  fs::remove_all(dir);
}

TEST(Provenance, GlbCarriesGraphHashVersionSeedsAndOverrides) {
  const auto dir = tests::scratch_dir("provenance");
  ASSERT_EQ(tests::run_grotto("eval graphs/paper-table2.json -o '" + (dir / "a.glb").string() +
                              "' --set noise.seed=7 --set sweep.resolution=12").exit_code, 0);
  ASSERT_EQ(tests::run_grotto("eval graphs/paper-table2.json -o '" + (dir / "b.glb").string() +
                              "' --set sweep.resolution=12 --set noise.seed=7").exit_code, 0);
  ASSERT_EQ(tests::run_grotto("eval graphs/paper-table2.json -o '" + (dir / "c.glb").string() +
                              "' --set noise.seed=8 --set sweep.resolution=12").exit_code, 0);
  const std::string a = tests::read_text(dir / "a.glb");
  EXPECT_EQ(a, tests::read_text(dir / "b.glb"));  // override order does not matter
  std::uint32_t json_size = 0;
  std::memcpy(&json_size, a.data() + 12, 4);
  const json doc = json::parse(a.substr(20, json_size));
  const json& p = doc["asset"]["extras"]["grotto"];
  EXPECT_EQ(p["overrides"]["noise.seed"], "7");
  EXPECT_EQ(p["overrides"]["sweep.resolution"], "12");
  EXPECT_EQ(p["seeds"]["noise.seed"], 7);
  EXPECT_FALSE(p["version"].get<std::string>().empty());
  EXPECT_EQ(p["graph_hash"].get<std::string>().size(), 32u);
  const std::string c = tests::read_text(dir / "c.glb");
  std::memcpy(&json_size, c.data() + 12, 4);
  EXPECT_NE(json::parse(c.substr(20, json_size))["asset"]["extras"]["grotto"]["graph_hash"], p["graph_hash"]);
  fs::remove_all(dir);
}

TEST(Wedge, ContactSheetTilesTheVariants) {
  const auto dir = tests::scratch_dir("wedge_sheet");
  const auto sheet = dir / "sheet.png";
  const auto r = tests::run_grotto("eval graphs/paper-table2.json --wedge sweep.outer_radius=280,340 -o '" +
                                   dir.string() + "/c_{sweep.outer_radius}.glb' --contact-sheet '" +
                                   sheet.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string png = tests::read_text(sheet);
  ASSERT_GT(png.size(), 24u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  auto be32 = [&](std::size_t at) {
    return (static_cast<unsigned char>(png[at]) << 24) | (static_cast<unsigned char>(png[at + 1]) << 16) |
           (static_cast<unsigned char>(png[at + 2]) << 8) | static_cast<unsigned char>(png[at + 3]);
  };
  EXPECT_GT(be32(16), 320u);  // IHDR width: two 320-pixel tiles side by side
  EXPECT_GE(be32(20), 180u);
  fs::remove_all(dir);
}
