#include <gtest/gtest.h>

#include "tests/common/mesh_checks.hpp"
#include "tests/nodes/node_test_util.hpp"

using namespace grotto;

namespace {
std::string rock_json(const std::string& params) {
  return R"({"format": "grotto-graph", "version": 1, "nodes": {"rock": {"type": "Rock", "params": )" +
         params + "}}, \"links\": []}";
}
}  // namespace

TEST(RockNode, DeclarationIsAnAssetWithOneMeshOutput) {
  const auto* d = nodes::builtin_registry().find_node("Rock");
  ASSERT_NE(d, nullptr);
  EXPECT_TRUE(d->inputs.empty());
  ASSERT_EQ(d->outputs.size(), 1u);
  EXPECT_EQ(d->outputs[0].type, nodes::kMeshType);
  EXPECT_EQ(d->find_param("shape")->choices, (std::vector<std::string>{"boulder", "slab", "shard"}));
  auto g = tests::load_or_die(rock_json(R"({"shape": "slab", "seed": 4})"));
  EXPECT_EQ(graph::save_graph(graph::load_graph(graph::save_graph(g), nodes::builtin_registry()).value()),
            graph::save_graph(g));
}

TEST(RockNode, EvaluatesToAClosedRockSittingOnTheOrigin) {
  auto g = tests::load_or_die(rock_json(R"({"subdivisions": 2, "shape": "shard", "embed": 0.1})"));
  graph::Cache cache;
  auto r = graph::evaluate(g, cache);
  ASSERT_TRUE(r.ok());
  const auto* m = tests::output_of<kernels::Mesh>(r, g, "rock", "mesh");
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->triangle_count(), 320u);
  EXPECT_TRUE(tests::is_closed_manifold(*m));
  EXPECT_GT(tests::signed_volume(*m), 0.0);
  const tests::Bounds b = tests::bounds(*m);
  EXPECT_NEAR(-b.min.y / b.size().y, 0.1, 1e-4);
  EXPECT_GT(b.size().y, b.size().x);  // a shard is taller than wide
}

TEST(RockNode, BadParamNamesNodeAndParam) {
  auto loaded = graph::load_graph(rock_json(R"({"subdivisions": 9})"), nodes::builtin_registry());
  ASSERT_FALSE(loaded);
  EXPECT_EQ(loaded.error().node, "rock");
  EXPECT_EQ(loaded.error().param, "subdivisions");
  auto shape = graph::load_graph(rock_json(R"({"shape": "cube"})"), nodes::builtin_registry());
  ASSERT_FALSE(shape);
  EXPECT_EQ(shape.error().param, "shape");
}
