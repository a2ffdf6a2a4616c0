// The viewport's coarse pictures while the camera moves: how a scene's triangle budget is
// shared, what the simplified index buffers keep, and the background builder's hand-over.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include <glm/geometric.hpp>

#include "editor/viewport/coarse_mesh.hpp"
#include "nodes/kernels/types.hpp"

namespace grotto::editor {
namespace {

// A closed, wavy tube along x (no seams): `rings` cross-sections of `sides` vertices.
std::shared_ptr<kernels::Mesh> tube(int rings, int sides, float length = 20000,
                                    float radius = 300) {
  auto m = std::make_shared<kernels::Mesh>();
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < sides; ++j) {
      const float x = length * static_cast<float>(i) / static_cast<float>(rings - 1);
      const float a = 6.2831853f * static_cast<float>(j) / static_cast<float>(sides);
      const glm::vec3 ring{0, std::cos(a), std::sin(a)};
      m->positions.push_back(glm::vec3{x, 800 * std::sin(x / 3000), 0} + radius * ring);
      m->normals.push_back(ring);
    }
  for (int i = 0; i + 1 < rings; ++i)
    for (int j = 0; j < sides; ++j) {
      const auto a = static_cast<std::uint32_t>(i * sides + j);
      const auto b = static_cast<std::uint32_t>(i * sides + (j + 1) % sides);
      const auto c = a + static_cast<std::uint32_t>(sides);
      const auto d = b + static_cast<std::uint32_t>(sides);
      m->indices.insert(m->indices.end(), {a, b, d, a, d, c});
    }
  return m;
}

SceneMesh instanced(std::shared_ptr<const kernels::Mesh> mesh, int copies) {
  return {std::move(mesh), std::vector<float>(static_cast<std::size_t>(copies) * 16, 0.0f)};
}

TEST(CoarseMesh, ASceneWithinTheBudgetIsDrawnWhole) {
  Scene scene;
  scene.meshes.push_back({tube(100, 16), {}});  // 3,168 triangles
  scene.meshes.push_back(instanced(tube(10, 8), 20));  // 144 triangles, 20 times
  ASSERT_EQ(drawn_triangles(scene), 3168u + 20 * 144);
  EXPECT_TRUE(coarse_targets(scene, 10000).empty());
  EXPECT_FALSE(coarse_targets(scene, 5000).empty());
}

TEST(CoarseMesh, TheCaveAndTheInstancesShareTheBudget) {
  Scene scene;
  scene.meshes.push_back({tube(2000, 32), {}});  // 127,936 triangles
  scene.meshes.push_back(instanced(tube(40, 16), 500));  // 1,248 triangles, 500 times
  scene.meshes.push_back(instanced(tube(4, 4), 100));  // 24 triangles: keeps the minimum
  const auto targets = coarse_targets(scene, 40000);
  ASSERT_EQ(targets.size(), 3u);
  EXPECT_NEAR(static_cast<double>(targets[0]), 20000, 1);  // half of the budget
  EXPECT_EQ(targets[2], kMinCoarseTriangles);
  const std::size_t drawn = targets[0] + 500 * targets[1] + 100 * targets[2];
  EXPECT_GT(drawn, 36000u);
  EXPECT_LT(drawn, 44000u);
  // Instances that need less than their half leave the rest to the cave.
  Scene few;
  few.meshes.push_back({tube(2000, 32), {}});
  few.meshes.push_back(instanced(tube(4, 4), 10));  // 240 triangles in all
  const auto more = coarse_targets(few, 40000);
  ASSERT_EQ(more.size(), 2u);
  EXPECT_EQ(more[1], 24u);
  EXPECT_EQ(more[0], 40000u - 240u);
}

TEST(CoarseMesh, ABigMeshKeepsItsShapeWithAboutTheTargetsTriangles) {
  const auto mesh = tube(4000, 32);  // 255,936 triangles: vertex clustering
  for (const std::size_t target : {3000u, 20000u}) {
    const auto indices = coarse_indices(*mesh, target);
    ASSERT_EQ(indices.size() % 3, 0u);
    const std::size_t triangles = indices.size() / 3;
    EXPECT_GT(triangles, target / 2) << target;
    EXPECT_LE(triangles, 2 * target) << target;
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (std::size_t t = 0; t < indices.size(); t += 3) {
      for (int k = 0; k < 3; ++k) {
        ASSERT_LT(indices[t + k], mesh->positions.size());
        lo = glm::min(lo, mesh->positions[indices[t + k]]);
        hi = glm::max(hi, mesh->positions[indices[t + k]]);
      }
      EXPECT_NE(indices[t], indices[t + 1]);
      EXPECT_NE(indices[t + 1], indices[t + 2]);
      EXPECT_NE(indices[t], indices[t + 2]);
    }
    // It spans the whole tube, within a few of its coarse cells.
    EXPECT_LT(lo.x, 400.0f);
    EXPECT_GT(hi.x, 19600.0f);
    EXPECT_LT(lo.z, -250.0f);
    EXPECT_GT(hi.z, 250.0f);
  }
}

TEST(CoarseMesh, AnAssetIsSimplifiedByEdgeCollapseAndASmallOneKeptWhole) {
  const auto rock = tube(40, 16);  // 1,248 triangles: edge collapse
  ASSERT_LE(rock->triangle_count(), kEdgeCollapseTriangles);
  const auto indices = coarse_indices(*rock, 100);
  EXPECT_GT(indices.size() / 3, 20u);
  EXPECT_LE(indices.size() / 3, 200u);
  // Front faces stay outward: the mean of (centroid - axis) . normal over all triangles.
  double outward = 0;
  for (std::size_t t = 0; t < indices.size(); t += 3) {
    const glm::vec3 a = rock->positions[indices[t]], b = rock->positions[indices[t + 1]],
                    c = rock->positions[indices[t + 2]];
    const glm::vec3 centre = (a + b + c) / 3.0f;
    const glm::vec3 axis{centre.x, 800 * std::sin(centre.x / 3000), 0};
    outward += glm::dot(glm::cross(b - a, c - a), centre - axis);
  }
  EXPECT_GT(outward, 0);
  EXPECT_EQ(coarse_indices(*rock, 5000), rock->indices);
}

TEST(CoarseMesh, TheBuilderHandsOverOnlyTheNewestRequest) {
  Scene scene;
  scene.meshes.push_back({tube(2000, 32), {}});
  scene.meshes.push_back({nullptr, {}});
  CoarseBuilder builder;
  EXPECT_FALSE(builder.take().has_value());
  builder.request(scene, {5000, 0}, 1);
  builder.request(scene, {2000, 0}, 2);
  std::optional<CoarseScene> done;
  for (int i = 0; i < 2000 && !done; ++i) {
    done = builder.take();
    if (!done) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_TRUE(done.has_value()) << "no result within 10 s";
  EXPECT_EQ(done->generation, 2u);
  ASSERT_EQ(done->indices.size(), 2u);
  EXPECT_LE(done->indices[0].size() / 3, 4000u);
  EXPECT_GT(done->indices[0].size(), 0u);
  EXPECT_TRUE(done->indices[1].empty());
  EXPECT_FALSE(builder.take().has_value()) << "handed over once";
}

}  // namespace
}  // namespace grotto::editor
