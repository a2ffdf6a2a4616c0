#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include "tests/common/mesh_checks.hpp"
#include "tests/nodes/node_test_util.hpp"

using namespace grotto;

TEST(NoiseNode, DeclarationDocumentsTheScaleDeviation) {
  const auto* d = nodes::builtin_registry().find_node("Noise");
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(std::get<double>(d->find_param("amplitude")->default_value), 1.0);  // paper Table 2
  EXPECT_NE(d->find_param("scale")->doc.find("paper"), std::string::npos);
}

TEST(NoiseNode, DisplacementIsBoundedByAmplitudeAndKeepsTheTubeClosed) {
  auto g = tests::load_or_die(tests::pipeline_json(tests::kThreePoints, "{}",
                                                   R"({"amplitude": 80, "scale": 0.01, "octaves": 3})"));
  graph::Cache cache;
  auto r = graph::evaluate(g, cache);
  ASSERT_TRUE(r.ok());
  const auto* before = tests::output_of<kernels::Mesh>(r, g, "sweep", "tube");
  const auto* after = tests::output_of<kernels::Mesh>(r, g, "noise", "mesh");
  ASSERT_EQ(before->vertex_count(), after->vertex_count());
  float largest = 0;
  for (std::size_t i = 0; i < before->vertex_count(); ++i)
    largest = std::max(largest, glm::length(after->positions[i] - before->positions[i]));
  EXPECT_LE(largest, 80.0f * 1.0001f);
  EXPECT_GT(largest, 10.0f);  // it did displace
  EXPECT_TRUE(tests::is_closed_manifold(*after));
  ASSERT_NE(tests::output_of<kernels::Mesh>(r, g, "noise", "tunnel"), nullptr);
}

TEST(NoiseNode, ChangingAmplitudeDoesNotRerunSplineOrSweep) {
  auto g = tests::load_or_die(tests::pipeline_json(tests::kThreePoints));
  graph::Cache cache;
  graph::evaluate(g, cache);
  ASSERT_TRUE(g.set_param("noise", "amplitude", 25.0));
  auto r = graph::evaluate(g, cache);
  ASSERT_TRUE(r.ok());
  EXPECT_NE(r.report("spline")->status, graph::NodeStatus::kComputed);
  EXPECT_EQ(r.report("sweep")->status, graph::NodeStatus::kCached);
  EXPECT_EQ(r.report("noise")->status, graph::NodeStatus::kComputed);
  EXPECT_EQ(r.report("export")->status, graph::NodeStatus::kComputed);
}

TEST(NoiseNode, OutOfRangeOctavesNameTheParam) {
  auto loaded = graph::load_graph(tests::pipeline_json(tests::kThreePoints, "{}", R"({"octaves": 12})"),
                                  nodes::builtin_registry());
  ASSERT_FALSE(loaded);
  EXPECT_EQ(loaded.error().to_string(), "node \"noise\", param \"octaves\": 12 is above max 8");
}

TEST(NoiseNode, UnconnectedTunnelProducesNothingAndSaysSo) {
  auto g = tests::load_or_die(tests::pipeline_json(tests::kThreePoints));
  ASSERT_TRUE(g.disconnect(graph::Link{{"sweep", "tunnel"}, {"noise", "tunnel"}}));
  ASSERT_TRUE(g.add_node("export2", "ExportGltf"));
  ASSERT_TRUE(g.connect(graph::Link{{"noise", "tunnel"}, {"export2", "mesh"}}));
  graph::Cache cache;
  auto r = graph::evaluate(g, cache);
  EXPECT_EQ(r.report("export")->status, graph::NodeStatus::kComputed);
  EXPECT_EQ(r.report("export2")->status, graph::NodeStatus::kFailed);
  EXPECT_EQ(r.report("export2")->error.port, "mesh");
  EXPECT_NE(r.report("export2")->error.message.find("noise.tunnel produced nothing"), std::string::npos);
}
