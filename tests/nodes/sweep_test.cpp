#include <gtest/gtest.h>

#include "tests/common/mesh_checks.hpp"
#include "tests/nodes/node_test_util.hpp"

using namespace grotto;

TEST(SweepNode, DeclarationMatchesThePaperDefaults) {
  const auto* d = nodes::builtin_registry().find_node("Sweep");
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(std::get<std::int64_t>(d->find_param("resolution")->default_value), 32);
  EXPECT_EQ(std::get<double>(d->find_param("outer_radius")->default_value), 300.0);
  EXPECT_EQ(std::get<double>(d->find_param("inner_radius")->default_value), 250.0);
}

TEST(SweepNode, TubeAndTunnelAreClosedWithExpectedCounts) {
  auto g = tests::load_or_die(tests::pipeline_json(tests::kThreePoints, R"({"resolution": 12})"));
  graph::Cache cache;
  graph::EvalOptions options;
  options.targets = {"sweep"};
  auto r = graph::evaluate(g, cache, options);
  ASSERT_TRUE(r.ok()) << r.nodes.back().error.to_string();
  const auto* tube = tests::output_of<kernels::Mesh>(r, g, "sweep", "tube");
  const auto* tunnel = tests::output_of<kernels::Mesh>(r, g, "sweep", "tunnel");
  ASSERT_TRUE(tube && tunnel);
  // 17 samples x 12 around: two walls of 16x12 quads, two annular caps of 12 quads.
  EXPECT_EQ(tube->triangle_count(), 2u * 16u * 12u * 2u + 2u * 12u * 2u);
  EXPECT_EQ(tunnel->triangle_count(), 16u * 12u * 2u + 2u * 12u);
  EXPECT_TRUE(tests::is_closed_manifold(*tube));
  EXPECT_TRUE(tests::is_closed_manifold(*tunnel));
  EXPECT_GT(tests::signed_volume(*tube), 0.0);
  EXPECT_GT(tests::signed_volume(*tunnel), 0.0);
}

TEST(SweepNode, InnerRadiusNotBelowOuterNamesTheParam) {
  auto g = tests::load_or_die(tests::pipeline_json(tests::kThreePoints,
                                                   R"({"inner_radius": 300, "outer_radius": 300})"));
  auto s = g.validate();
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().node, "sweep");
  EXPECT_EQ(s.error().param, "inner_radius");
}

TEST(SweepNode, HugeResolutionTimesSamplesIsRefusedBeforeAllocating) {
  auto g = tests::load_or_die(tests::pipeline_json(R"({"subdivisions": 1024, "points": [
      {"position": [0,0,0]}, {"position": [1000,0,0]}, {"position": [2000,0,0]}, {"position": [3000,0,0]},
      {"position": [4000,0,0]}, {"position": [5000,0,0]}, {"position": [6000,0,0]}, {"position": [7000,0,0]},
      {"position": [8000,0,0]}, {"position": [9000,0,0]}, {"position": [10000,0,0]}, {"position": [11000,0,0]},
      {"position": [12000,0,0]}, {"position": [13000,0,0]}, {"position": [14000,0,0]}, {"position": [15000,0,0]},
      {"position": [16000,0,0]}, {"position": [17000,0,0]}, {"position": [18000,0,0]}, {"position": [19000,0,0]},
      {"position": [20000,0,0]}, {"position": [21000,0,0]}, {"position": [22000,0,0]}, {"position": [23000,0,0]},
      {"position": [24000,0,0]}, {"position": [25000,0,0]}, {"position": [26000,0,0]}, {"position": [27000,0,0]},
      {"position": [28000,0,0]}, {"position": [29000,0,0]}, {"position": [30000,0,0]}, {"position": [31000,0,0]},
      {"position": [32000,0,0]}, {"position": [33000,0,0]}, {"position": [34000,0,0]}, {"position": [35000,0,0]}]})",
                                                   R"({"resolution": 1024})"));
  graph::Cache cache;
  auto r = graph::evaluate(g, cache);
  ASSERT_FALSE(r.ok());
  const auto* rep = r.report("sweep");
  EXPECT_EQ(rep->status, graph::NodeStatus::kFailed);
  EXPECT_EQ(rep->error.param, "resolution");
  EXPECT_TRUE(rep->error.is_bad_input);
}
