#include <gtest/gtest.h>

#include "tests/common/mesh_checks.hpp"
#include "tests/nodes/node_test_util.hpp"

using namespace grotto;

namespace {
std::string stalactite_json(const std::string& params) {
  return R"({"format": "grotto-graph", "version": 1, "nodes": {"s": {"type": "Stalactite", "params": )" +
         params + "}}, \"links\": []}";
}
}  // namespace

TEST(StalactiteNode, DeclarationIsAnAssetWithOneMeshOutput) {
  const auto* d = nodes::builtin_registry().find_node("Stalactite");
  ASSERT_NE(d, nullptr);
  EXPECT_TRUE(d->inputs.empty());
  ASSERT_EQ(d->outputs.size(), 1u);
  EXPECT_EQ(d->outputs[0].type, nodes::kMeshType);
  EXPECT_EQ(d->find_param("length")->unit, "cm");
  auto g = tests::load_or_die(stalactite_json(R"({"length": 80, "seed": 2})"));
  EXPECT_EQ(graph::save_graph(graph::load_graph(graph::save_graph(g), nodes::builtin_registry()).value()),
            graph::save_graph(g));
}

TEST(StalactiteNode, EvaluatesToAClosedConeOfTheGivenLength) {
  auto g = tests::load_or_die(stalactite_json(R"({"length": 80, "radial_segments": 10, "rings": 5})"));
  graph::Cache cache;
  auto r = graph::evaluate(g, cache);
  ASSERT_TRUE(r.ok());
  const auto* m = tests::output_of<kernels::Mesh>(r, g, "s", "mesh");
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->triangle_count(), 4u * 10u * 2u + 10u + 10u);
  EXPECT_TRUE(tests::is_closed_manifold(*m));
  EXPECT_GT(tests::signed_volume(*m), 0.0);
  EXPECT_FLOAT_EQ(static_cast<float>(tests::bounds(*m).max.y), 80.0f);
}

TEST(StalactiteNode, BadParamNamesNodeAndParam) {
  auto loaded = graph::load_graph(stalactite_json(R"({"radial_segments": 2})"), nodes::builtin_registry());
  ASSERT_FALSE(loaded);
  EXPECT_EQ(loaded.error().node, "s");
  EXPECT_EQ(loaded.error().param, "radial_segments");
}
