#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include <nlohmann/json.hpp>

#include "nodes/kernels/gltf.hpp"
#include "tests/nodes/node_test_util.hpp"

using namespace grotto;

namespace {

// Spline -> Sweep -> Noise -> Scatter (Rock, Stalactite) -> ExportGltf, with Scatter's params
// and ExportGltf's params as JSON text.
std::string scatter_json(const std::string& scatter_params = "{}",
                         const std::string& export_params = "{}") {
  return R"({"format": "grotto-graph", "version": 1, "nodes": {
    "spline": {"type": "Spline", "params": )" + std::string(tests::kThreePoints) + R"(},
    "sweep": {"type": "Sweep", "params": {"resolution": 16}},
    "noise": {"type": "Noise", "params": {"amplitude": 20, "scale": 0.004}},
    "rock": {"type": "Rock", "params": {"subdivisions": 1}},
    "stalactite": {"type": "Stalactite", "params": {"rings": 3, "radial_segments": 6}},
    "scatter": {"type": "Scatter", "params": )" + scatter_params + R"(},
    "export": {"type": "ExportGltf", "params": )" + export_params + R"(}},
    "links": [{"from": "spline.curve", "to": "sweep.curve"}, {"from": "sweep.tube", "to": "noise.mesh"},
              {"from": "noise.mesh", "to": "export.mesh"}, {"from": "noise.mesh", "to": "scatter.cave"},
              {"from": "spline.curve", "to": "scatter.curve"}, {"from": "rock.mesh", "to": "scatter.floor_asset"},
              {"from": "stalactite.mesh", "to": "scatter.ceiling_asset"},
              {"from": "scatter.instances", "to": "export.instances"},
              {"from": "scatter.rays", "to": "export.debug_rays"}]})";
}

void dump(const kernels::GlbDocument& glb, const std::string& name) {
  if (const char* dir = std::getenv("GROTTO_TEST_DUMP")) {
    std::ofstream(std::string(dir) + "/" + name, std::ios::binary)
        .write(reinterpret_cast<const char*>(glb.bytes.data()),
               static_cast<std::streamsize>(glb.bytes.size()));
  }
}

}  // namespace

TEST(ScatterNode, DeclarationHasThePaperDefaultsAndRoundTrips) {
  const auto* d = nodes::builtin_registry().find_node("Scatter");
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(std::get<double>(d->find_param("spacing")->default_value), 200.0);
  EXPECT_EQ(std::get<graph::Range>(d->find_param("floor_scale")->default_value), (graph::Range{0.8, 1.5}));
  EXPECT_EQ(std::get<graph::Range>(d->find_param("ceiling_scale")->default_value), (graph::Range{0.8, 1.5}));
  EXPECT_EQ(d->find_input("cave")->type, nodes::kMeshType);
  EXPECT_EQ(d->find_output("instances")->type, nodes::kInstancesType);
  EXPECT_EQ(d->find_output("rays")->type, nodes::kLinesType);
  auto g = tests::load_or_die(scatter_json(R"({"spacing": 150, "seed": 3})"));
  auto again = graph::load_graph(graph::save_graph(g), nodes::builtin_registry());
  ASSERT_TRUE(again);
  EXPECT_EQ(graph::save_graph(again.value()), graph::save_graph(g));
}

TEST(ScatterNode, ExportHoldsCaveAndOneNodePerInstanceOnTheSurface) {
  auto g = tests::load_or_die(scatter_json(R"({"floor_density": 1, "ceiling_density": 1})"));
  graph::Cache cache;
  auto r = graph::evaluate(g, cache);
  ASSERT_TRUE(r.ok()) << r.report("scatter")->error.to_string();
  const auto* in = tests::output_of<kernels::Instances>(r, g, "scatter", "instances");
  const auto* glb = tests::output_of<kernels::GlbDocument>(r, g, "export", "glb");
  ASSERT_TRUE(in && glb);
  ASSERT_GT(in->transforms.size(), 10u);
  EXPECT_EQ(in->asset_names, (std::vector<std::string>{"scatter.floor", "scatter.ceiling"}));
  dump(*glb, "scatter_node.glb");
  auto decoded = kernels::decode_glb(glb->bytes);
  ASSERT_TRUE(decoded.ok()) << decoded.error().message;
  const kernels::GltfScene& s = decoded.value();
  ASSERT_EQ(s.nodes.size(), 1 + in->transforms.size());
  EXPECT_EQ(s.nodes[0].mesh_name, "cave");
  for (std::size_t i = 0; i < in->transforms.size(); ++i) {
    EXPECT_EQ(s.nodes[1 + i].mesh_name, in->asset_names[in->asset_index[i]]);
    EXPECT_EQ(s.nodes[1 + i].world, in->transforms[i]);
  }
}

TEST(ScatterNode, GpuInstancingWritesTheExtensionAndReadsBackTheSameTransforms) {
  auto g = tests::load_or_die(scatter_json("{}", R"({"gpu_instancing": true})"));
  graph::Cache cache;
  auto r = graph::evaluate(g, cache);
  ASSERT_TRUE(r.ok());
  const auto* in = tests::output_of<kernels::Instances>(r, g, "scatter", "instances");
  const auto* glb = tests::output_of<kernels::GlbDocument>(r, g, "export", "glb");
  ASSERT_TRUE(in && glb);
  dump(*glb, "scatter_gpu_instancing.glb");
  const std::string text(glb->bytes.begin(), glb->bytes.end());
  EXPECT_NE(text.find("\"extensionsUsed\":[\"EXT_mesh_gpu_instancing\"]"), std::string::npos);
  auto decoded = kernels::decode_glb(glb->bytes);
  ASSERT_TRUE(decoded.ok()) << decoded.error().message;
  std::size_t placed = 0;
  for (const auto& node : decoded.value().nodes) {
    if (node.mesh_name == "cave") continue;
    ++placed;
    // Find the instance it came from: TRS round trip within float precision.
    bool is_found = false;
    for (const glm::mat4& m : in->transforms) {
      float err = 0;
      for (int c = 0; c < 4; ++c)
        for (int k = 0; k < 4; ++k) err = std::max(err, std::abs(m[c][k] - node.world[c][k]));
      is_found = is_found || err < 1e-2f;
    }
    EXPECT_TRUE(is_found) << node.name;
  }
  EXPECT_EQ(placed, in->transforms.size());
}

TEST(ScatterNode, ChangingOnlyScatterParamsReusesTheMeshStages) {
  auto g = tests::load_or_die(scatter_json());
  graph::Cache cache;
  ASSERT_TRUE(graph::evaluate(g, cache).ok());
  ASSERT_TRUE(g.set_param("scatter", "spacing", 120.0));
  ASSERT_TRUE(g.set_param("scatter", "seed", std::int64_t{5}));
  auto r = graph::evaluate(g, cache);
  ASSERT_TRUE(r.ok());
  // Scatter's inputs come from the cache; what only feeds them is not even loaded.
  for (const char* id : {"spline", "noise", "rock", "stalactite"}) {
    EXPECT_EQ(r.report(id)->status, graph::NodeStatus::kCached) << id;
  }
  EXPECT_EQ(r.report("sweep")->status, graph::NodeStatus::kNotNeeded);
  EXPECT_EQ(r.report("scatter")->status, graph::NodeStatus::kComputed);
  EXPECT_EQ(r.report("export")->status, graph::NodeStatus::kComputed);
}

TEST(ScatterNode, SameGraphGivesTheSameBytes) {
  tests::expect_same_glb_twice(scatter_json());
}

TEST(ScatterNode, BadInputNamesTheNodeAndParam) {
  // min above max is caught when the file is loaded.
  auto loaded = graph::load_graph(scatter_json(R"({"floor_scale": [1.5, 0.8]})"), nodes::builtin_registry());
  ASSERT_FALSE(loaded);
  EXPECT_EQ(loaded.error().node, "scatter");
  EXPECT_EQ(loaded.error().param, "floor_scale");

  // An absurdly small spacing is refused before any ray is cast.
  auto g = tests::load_or_die(scatter_json(R"({"spacing": 0.01, "candidates": 64})"));
  graph::Cache cache;
  auto r = graph::evaluate(g, cache);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.report("scatter")->error.param, "spacing");
  EXPECT_NE(r.report("scatter")->error.to_string().find("scatter"), std::string::npos);
  EXPECT_TRUE(r.has_bad_input());

  auto zero = graph::load_graph(scatter_json(R"({"spacing": 0})"), nodes::builtin_registry());
  ASSERT_FALSE(zero);
  EXPECT_EQ(zero.error().param, "spacing");
}

TEST(ScatterNode, NoAssetConnectedNamesTheAssetPort) {
  auto g = tests::load_or_die(R"({"format": "grotto-graph", "version": 1, "nodes": {
    "spline": {"type": "Spline", "params": )" + std::string(tests::kThreePoints) + R"(},
    "sweep": {"type": "Sweep"}, "scatter": {"type": "Scatter"}},
    "links": [{"from": "spline.curve", "to": "sweep.curve"}, {"from": "sweep.tube", "to": "scatter.cave"},
              {"from": "spline.curve", "to": "scatter.curve"}]})");
  graph::Cache cache;
  auto r = graph::evaluate(g, cache);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.report("scatter")->error.node, "scatter");
  EXPECT_EQ(r.report("scatter")->error.port, "floor_asset");
}
