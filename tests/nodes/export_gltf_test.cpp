#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "nodes/kernels/gltf.hpp"
#include "tests/nodes/node_test_util.hpp"

using namespace grotto;

TEST(ExportGltfNode, DeclarationHasOneMeshInAndGlbOut) {
  const auto* d = nodes::builtin_registry().find_node("ExportGltf");
  ASSERT_NE(d, nullptr);
  ASSERT_EQ(d->inputs.size(), 4u);
  EXPECT_EQ(d->inputs[0].type, nodes::kMeshType);
  EXPECT_TRUE(d->inputs[0].is_required);
  // Scatter's outputs: optional, instances from any number of Scatter nodes.
  EXPECT_EQ(d->find_input("instances")->type, nodes::kInstancesType);
  EXPECT_TRUE(d->find_input("instances")->is_multi);
  EXPECT_FALSE(d->find_input("debug_rays")->is_required);
  // Navigation's navmesh: optional, written as a mesh of its own.
  EXPECT_EQ(d->find_input("navmesh")->type, nodes::kMeshType);
  EXPECT_FALSE(d->find_input("navmesh")->is_required);
  EXPECT_EQ(d->outputs[0].type, nodes::kGltfType);
  EXPECT_TRUE(nodes::builtin_registry().find_port_type(nodes::kGltfType)->file_bytes);
}

TEST(ExportGltfNode, GlbDecodesToTheCaveMesh) {
  auto g = tests::load_or_die(tests::pipeline_json(tests::kThreePoints, "{}", R"({"amplitude": 30})"));
  graph::Cache cache;
  auto r = graph::evaluate(g, cache);
  ASSERT_TRUE(r.ok());
  const auto* mesh = tests::output_of<kernels::Mesh>(r, g, "noise", "mesh");
  const auto* glb = tests::output_of<kernels::GlbDocument>(r, g, "export", "glb");
  ASSERT_TRUE(mesh && glb);
  if (const char* dump = std::getenv("GROTTO_TEST_DUMP")) {
    std::ofstream(std::string(dump) + "/export_node.glb", std::ios::binary)
        .write(reinterpret_cast<const char*>(glb->bytes.data()), static_cast<std::streamsize>(glb->bytes.size()));
  }
  auto decoded = kernels::decode_glb(glb->bytes);
  ASSERT_TRUE(decoded.ok()) << decoded.error().message;
  ASSERT_EQ(decoded.value().meshes.size(), 1u);
  const auto& back = decoded.value().meshes[0];
  EXPECT_EQ(back.name, "cave");
  EXPECT_EQ(back.mesh.positions, mesh->positions);
  EXPECT_EQ(back.mesh.indices, mesh->indices);
  EXPECT_EQ(back.mesh.uvs.size(), mesh->uvs.size());
}

TEST(ExportGltfNode, SameGraphGivesSameBytes) {
  auto g = tests::load_or_die(tests::pipeline_json(tests::kThreePoints, "{}", R"({"amplitude": 30, "seed": 9})"));
  graph::Cache a, b;
  auto ra = graph::evaluate(g, a);
  graph::EvalOptions serial;
  serial.is_parallel = false;
  auto rb = graph::evaluate(g, b, serial);
  ASSERT_TRUE(ra.ok());
  ASSERT_TRUE(rb.ok());
  const auto* glb_a = tests::output_of<kernels::GlbDocument>(ra, g, "export", "glb");
  const auto* glb_b = tests::output_of<kernels::GlbDocument>(rb, g, "export", "glb");
  ASSERT_TRUE(glb_a && glb_b) << "the export node gave no .glb";
  ASSERT_FALSE(glb_a->bytes.empty());
  EXPECT_EQ(glb_a->bytes, glb_b->bytes);
}

TEST(ExportGltfNode, UnconnectedMeshNamesThePort) {
  graph::Graph g(nodes::builtin_registry());
  ASSERT_TRUE(g.add_node("out", "ExportGltf"));
  auto s = g.validate();
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().to_string(), "node \"out\", port \"mesh\": required input is not connected (expects Mesh)");
}

TEST(ExportGltfNode, OverlongMeshNameNamesTheParam) {
  graph::Graph g(nodes::builtin_registry());
  ASSERT_TRUE(g.add_node("out", "ExportGltf"));
  auto s = g.set_param("out", "mesh_name", std::string(500, 'x'));
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().param, "mesh_name");
}
