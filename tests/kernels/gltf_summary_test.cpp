// summarize_glb: the counts and cave volume read back from an encoded .glb's chunks.
#include "nodes/kernels/gltf.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <vector>

namespace grotto::kernels {
namespace {

// A closed axis-aligned box from `lo` to `hi`, 8 shared corners, outward counter-clockwise faces.
Mesh make_box(glm::vec3 lo, glm::vec3 hi) {
  Mesh m;
  for (int i = 0; i < 8; ++i) {
    m.positions.push_back({i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z});
  }
  m.indices = {0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4,
               2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};
  return m;
}

// A 100 cm box is 1000 litres; one asset placed twice.
struct Fixture {
  Mesh cave = make_box({0, 0, 0}, {100, 100, 100});
  Instances rocks;
  Fixture() {
    rocks.assets = {std::make_shared<const Mesh>(make_box({0, 0, 0}, {1, 1, 1}))};
    rocks.asset_names = {"rock"};
    rocks.asset_index = {0, 0};
    rocks.transforms = {glm::mat4(1.0f), glm::mat4(1.0f)};
    rocks.transforms[1][3] = glm::vec4(10, 0, 0, 1);
  }
  GltfExport scene(bool is_gpu) const {
    GltfExport s;
    s.meshes = {{"cave", &cave, ""}};
    s.instances = {&rocks};
    s.use_gpu_instancing = is_gpu;
    return s;
  }
};

TEST(GltfSummary, CountsEachMeshOnceAndEveryInstance) {
  const Fixture f;
  for (const bool is_gpu : {false, true}) {
    auto glb = encode_glb(f.scene(is_gpu));
    ASSERT_TRUE(glb.ok()) << glb.error().message;
    auto summary = summarize_glb(glb.value().bytes);
    ASSERT_TRUE(summary.ok()) << summary.error().message;
    const GlbSummary& s = summary.value();
    EXPECT_EQ(s.vertex_count, 16) << "the cave and the rock, each once";
    EXPECT_EQ(s.triangle_count, 24);
    EXPECT_EQ(s.instance_count, 2);
    // cave + instances_0 + two instance nodes, or cave + one instancing node
    EXPECT_EQ(s.node_count, is_gpu ? 2 : 4);
    EXPECT_NEAR(s.volume_l, 1000.0, 1e-9) << "the cave only, not the rocks";
  }
}

TEST(GltfSummary, DamagedFileIsAnErrorNamingTheGlb) {
  const Fixture f;
  std::vector<std::uint8_t> bytes = encode_glb(f.scene(false)).value().bytes;
  bytes.resize(bytes.size() - 4);
  auto summary = summarize_glb(bytes);
  ASSERT_FALSE(summary.ok());
  EXPECT_EQ(summary.error().field, "glb");
}

}  // namespace
}  // namespace grotto::kernels
