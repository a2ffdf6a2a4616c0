#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "tests/common/mesh_checks.hpp"
#include "tests/nodes/node_test_util.hpp"

using namespace grotto;

namespace {

// Two sweeps of different curves merged into one mesh.
const char* kTwoSweeps = R"({"format": "grotto-graph", "version": 1, "nodes": {
  "a": {"type": "Spline", "params": {"points": [{"position": [0, 0, 0]}, {"position": [1000, 0, 0]}], "subdivisions": 4}},
  "b": {"type": "Spline", "params": {"points": [{"position": [0, 0, 2000]}, {"position": [0, 800, 3000]}], "subdivisions": 6}},
  "sa": {"type": "Sweep", "params": {"resolution": 8}},
  "sb": {"type": "Sweep", "params": {"resolution": 12}},
  "merge": {"type": "Merge"}},
  "links": [{"from": "a.curve", "to": "sa.curve"}, {"from": "b.curve", "to": "sb.curve"},
            {"from": "sa.tube", "to": "merge.meshes"}, {"from": "sb.tube", "to": "merge.meshes"}]})";

}  // namespace

TEST(MergeNode, DeclarationIsValidWithOneMultiInput) {
  const auto& r = nodes::builtin_registry();
  const auto* d = r.find_node("Merge");
  ASSERT_NE(d, nullptr);
  EXPECT_TRUE(graph::declaration_problems(*d, r).empty());
  ASSERT_EQ(d->inputs.size(), 1u);
  EXPECT_TRUE(d->inputs[0].is_multi);
  auto g = tests::load_or_die(kTwoSweeps);
  auto again = graph::load_graph(graph::save_graph(g), r);
  ASSERT_TRUE(again);
  EXPECT_EQ(graph::save_graph(again.value()), graph::save_graph(g));
}

TEST(MergeNode, MergedMeshHoldsEveryInputClosed) {
  auto g = tests::load_or_die(kTwoSweeps);
  graph::Cache cache;
  auto r = graph::evaluate(g, cache);
  ASSERT_TRUE(r.ok());
  const auto* a = tests::output_of<kernels::Mesh>(r, g, "sa", "tube");
  const auto* b = tests::output_of<kernels::Mesh>(r, g, "sb", "tube");
  const auto* m = tests::output_of<kernels::Mesh>(r, g, "merge", "mesh");
  ASSERT_TRUE(a && b && m);
  EXPECT_EQ(m->vertex_count(), a->vertex_count() + b->vertex_count());
  EXPECT_EQ(m->triangle_count(), a->triangle_count() + b->triangle_count());
  EXPECT_EQ(m->uvs.size(), m->vertex_count());
  EXPECT_EQ(m->normals.size(), m->vertex_count());
  // Cross-sections survive the merge, so Boolean can still carve span by span.
  ASSERT_EQ(m->sections.size(), m->vertex_count());
  EXPECT_TRUE(std::equal(a->sections.begin(), a->sections.end(), m->sections.begin()));
  EXPECT_TRUE(tests::is_closed_manifold(*m));
  EXPECT_NEAR(tests::signed_volume(*m), tests::signed_volume(*a) + tests::signed_volume(*b),
              1e-6 * tests::signed_volume(*m));
}

TEST(MergeNode, NothingConnectedNamesTheNodeAndPort) {
  auto g = tests::load_or_die(kTwoSweeps);
  ASSERT_TRUE(g.disconnect(graph::Link{{"sa", "tube"}, {"merge", "meshes"}}));
  ASSERT_TRUE(g.disconnect(graph::Link{{"sb", "tube"}, {"merge", "meshes"}}));
  graph::Cache cache;
  auto r = graph::evaluate(g, cache);
  ASSERT_FALSE(r.ok());
  const std::string message = r.report("merge")->error.to_string();
  EXPECT_NE(message.find("merge"), std::string::npos) << message;
  EXPECT_NE(message.find("meshes"), std::string::npos) << message;
}

TEST(MeshCodec, DiskCacheKeepsCrossSections) {
  // A Mesh read back from the disk cache must still carry its sections, or Boolean would fall
  // back to carving whole meshes after a warm start.
  auto g = tests::load_or_die(kTwoSweeps);
  graph::Cache cache;
  auto r = graph::evaluate(g, cache);
  ASSERT_TRUE(r.ok());
  const auto* m = tests::output_of<kernels::Mesh>(r, g, "merge", "mesh");
  ASSERT_TRUE(m);
  const graph::PortTypeInfo* type = nodes::builtin_registry().find_port_type(nodes::kMeshType);
  ASSERT_TRUE(type && type->serialize && type->deserialize);
  const std::string bytes = type->serialize(m);
  auto back = std::static_pointer_cast<const kernels::Mesh>(type->deserialize(bytes));
  ASSERT_TRUE(back);
  EXPECT_EQ(back->sections, m->sections);
  EXPECT_EQ(back->indices, m->indices);
  // A truncated entry is refused, not half-read.
  EXPECT_FALSE(type->deserialize(std::string_view(bytes).substr(0, bytes.size() - 2)));
}
