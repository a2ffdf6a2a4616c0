// Spatial chunks in the glTF writer (GltfExport::chunk_size): layout, order, precision far from
// the origin, and reading a chunked file back as the cave it was written from.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "nodes/kernels/gltf.hpp"
#include "nodes/kernels/gltf/chunks.hpp"
#include "tests/common/mesh_checks.hpp"

namespace grotto::kernels {
namespace {

using nlohmann::json;

// A closed UV sphere of `radius` around `centre` (computed in double, stored as float32), with
// outward normals. Far from the origin its float32 positions are coarse; that is the input.
Mesh make_sphere(glm::dvec3 centre, double radius, std::uint32_t stacks, std::uint32_t slices) {
  Mesh m;
  const auto add = [&](glm::dvec3 dir) {
    m.positions.push_back(glm::vec3(centre + radius * dir));
    m.normals.push_back(glm::vec3(dir));
  };
  add({0, 1, 0});
  for (std::uint32_t k = 1; k < stacks; ++k) {
    const double phi = std::numbers::pi * k / stacks;
    for (std::uint32_t j = 0; j < slices; ++j) {
      const double theta = 2.0 * std::numbers::pi * j / slices;
      add({std::sin(phi) * std::cos(theta), std::cos(phi), std::sin(phi) * std::sin(theta)});
    }
  }
  add({0, -1, 0});
  const std::uint32_t bottom = static_cast<std::uint32_t>(m.positions.size() - 1);
  const auto ring = [&](std::uint32_t k, std::uint32_t j) {
    return 1 + (k - 1) * slices + j % slices;
  };
  for (std::uint32_t j = 0; j < slices; ++j) {
    m.indices.insert(m.indices.end(), {0, ring(1, j + 1), ring(1, j)});
    for (std::uint32_t k = 1; k + 1 < stacks; ++k) {
      const std::uint32_t a = ring(k, j), b = ring(k, j + 1), c = ring(k + 1, j),
                          d = ring(k + 1, j + 1);
      m.indices.insert(m.indices.end(), {a, b, d, a, d, c});
    }
    m.indices.insert(m.indices.end(), {bottom, ring(stacks - 1, j), ring(stacks - 1, j + 1)});
  }
  return m;
}

json json_of(const std::vector<std::uint8_t>& glb) {
  std::uint32_t length = 0;
  std::memcpy(&length, glb.data() + 12, sizeof length);
  return json::parse(glb.begin() + 20, glb.begin() + 20 + length);
}

std::vector<std::uint8_t> encode(const Mesh& mesh, double chunk_size) {
  GltfExport scene;
  scene.meshes = {{"cave", &mesh, ""}};
  scene.chunk_size = chunk_size;
  auto glb = encode_glb(scene);
  EXPECT_TRUE(glb.ok()) << (glb.ok() ? "" : glb.error().message);
  return glb.ok() ? glb.value().bytes : std::vector<std::uint8_t>{};
}

// A sphere around a point where 8 automatic cells meet, ~10 km from the origin: 31 * 2^15 cm.
constexpr double kFar = 31.0 * kAutoChunkSizeCm;

TEST(GltfChunks, FarCaveIsChunkedAndReadsBackExactlyAsTheSameClosedCave) {
  const Mesh cave = make_sphere({kFar, 0.0, -kFar}, 300.0, 12, 24);
  ASSERT_GT(tests::signed_volume(cave), 0.0) << "the test sphere must wind outward";
  const std::vector<std::uint8_t> glb = encode(cave, 0.0);  // automatic
  const json doc = json_of(glb);

  // One root "cave" with 8 chunk children, one per cell around the meeting point.
  ASSERT_EQ(doc["scenes"][0]["nodes"].size(), 1u);
  const json& root = doc["nodes"][doc["scenes"][0]["nodes"][0].get<std::size_t>()];
  EXPECT_EQ(root["name"], "cave");
  EXPECT_EQ(root["extras"]["grotto"]["chunk_size_cm"], kAutoChunkSizeCm);
  ASSERT_EQ(root["children"].size(), 8u);
  for (const json& child : root["children"]) {
    const json& node = doc["nodes"][child.get<std::size_t>()];
    EXPECT_EQ(node["name"].get<std::string>().rfind("cave.chunk_", 0), 0u);
    // Stored positions lie within a cell (plus a triangle) of their chunk's origin: float32
    // steps by 2^-8 cm or less there, against 2^-4 cm (0.0625) near 1e6 cm, unchunked.
    const json& accessor = doc["accessors"][doc["meshes"][node["mesh"].get<std::size_t>()]
                                               ["primitives"][0]["attributes"]["POSITION"]
                                                   .get<std::size_t>()];
    for (int a = 0; a < 3; ++a) {
      EXPECT_LE(std::abs(accessor["min"][a].get<double>()), kAutoChunkSizeCm + 300);
      EXPECT_LE(std::abs(accessor["max"][a].get<double>()), kAutoChunkSizeCm + 300);
    }
  }
  const float far = static_cast<float>(kFar);
  EXPECT_GE(std::nextafter(far, 2 * far) - far, 0.01f) << "the premise: float32 is coarse here";
  const float stored = static_cast<float>(kAutoChunkSizeCm + 300);
  EXPECT_LE(std::nextafter(stored, 2 * stored) - stored, 1.0f / 256);

  // Read back: every vertex at a position of the input (error 0 < 0.01 cm), closed as before.
  auto back = decode_glb(glb);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back.value().meshes.size(), 8u);
  auto merged = merge_meshes(back.value());
  ASSERT_TRUE(merged.ok());
  std::set<std::tuple<float, float, float>> input;
  for (const glm::vec3& p : cave.positions) input.insert({p.x, p.y, p.z});
  for (const glm::vec3& p : merged.value().positions) {
    ASSERT_TRUE(input.count({p.x, p.y, p.z})) << p.x << " " << p.y << " " << p.z;
  }
  EXPECT_GT(merged.value().positions.size(), cave.positions.size()) << "boundary copies";
  EXPECT_EQ(merged.value().indices.size(), cave.indices.size());
  EXPECT_TRUE(tests::is_closed_manifold(merged.value()));
  EXPECT_NEAR(tests::signed_volume(merged.value()), tests::signed_volume(cave),
              1e-6 * tests::signed_volume(cave));
}

// Four triangles, chunk size 100 cm. T3 lies in cell (0,-1,0); T1 in (0,0,0); T0 in (1,0,0);
// T2 shares an edge with T1 but its centroid (x = 106.7) is in (1,0,0): the shared vertices are
// copied into both chunks.
TEST(GltfChunks, TrianglesGoToTheirCentroidsCellInAscendingCellOrder) {
  Mesh m;
  m.positions = {{110, 10, 10}, {150, 10, 10}, {110, 50, 10},  // T0
                 {10, 10, 10},  {50, 10, 10},  {10, 50, 10},  // T1
                 {260, 30, 10},  // T2 = 4, 5, 6 (with T1's 4, 5)
                 {10, -50, 10}, {50, -50, 10}, {10, -10, 10}};  // T3
  m.indices = {0, 1, 2, 3, 4, 5, 4, 6, 5, 7, 8, 9};
  auto chunks = gltf::split_into_chunks(m, 100.0);
  ASSERT_TRUE(chunks.ok());
  const auto& c = chunks.value();
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0].cell, (std::array<std::int64_t, 3>{0, -1, 0}));
  EXPECT_EQ(c[1].cell, (std::array<std::int64_t, 3>{0, 0, 0}));
  EXPECT_EQ(c[2].cell, (std::array<std::int64_t, 3>{1, 0, 0}));
  EXPECT_EQ(c[0].origin, glm::dvec3(0, 0, 0)) << "cells 0 and -1 keep positions as they are";
  EXPECT_EQ(c[2].origin, glm::dvec3(100, 0, 0));
  EXPECT_EQ(c[0].mesh.positions.size(), 3u);
  EXPECT_EQ(c[1].mesh.positions.size(), 3u);
  EXPECT_EQ(c[2].mesh.positions.size(), 6u) << "T2's two vertices shared with T1 are copied";
  EXPECT_EQ(c[2].mesh.indices, (std::vector<std::uint32_t>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(c[2].mesh.positions[4], glm::vec3(160, 30, 10));  // (260, 30, 10) - origin

  const std::vector<std::uint8_t> glb = encode(m, 100.0);
  EXPECT_EQ(glb, encode(m, 100.0)) << "the same bytes every time";
  const json doc = json_of(glb);
  std::vector<std::string> names;
  for (const json& child : doc["nodes"].back()["children"]) {
    names.push_back(doc["nodes"][child.get<std::size_t>()]["name"]);
  }
  EXPECT_EQ(names, (std::vector<std::string>{"cave.chunk_0_-1_0", "cave.chunk_0_0_0",
                                             "cave.chunk_1_0_0"}));
  EXPECT_EQ(doc["nodes"][2]["translation"], json::array({100.0, 0.0, 0.0}));
}

TEST(GltfChunks, AutomaticRuleLeavesACaveNearerThan524288CmWhole) {
  const auto triangle_at = [](float x) {
    return Mesh{{{x, 0, 0}, {x + 1, 0, 0}, {x, 1, 0}}, {}, {}, {0, 1, 2}, {}};
  };
  const Mesh near = triangle_at(524286.0f);  // its far corner at 524287
  const json whole = json_of(encode(near, 0.0));
  ASSERT_EQ(whole["nodes"].size(), 1u);
  EXPECT_EQ(whole["nodes"][0]["name"], "cave");
  EXPECT_FALSE(whole["nodes"][0].contains("translation"));
  EXPECT_FALSE(whole["nodes"][0].contains("children"));
  const json chunked = json_of(encode(triangle_at(static_cast<float>(kAutoChunkFromCm)), 0.0));
  EXPECT_EQ(chunked["nodes"].size(), 2u) << "one chunk and its root";
}

TEST(GltfChunks, SummaryCountsAChunkedCaveWhole) {
  const Mesh cave = make_sphere({kFar, 0.0, -kFar}, 300.0, 12, 24);
  auto summary = summarize_glb(encode(cave, 0.0));
  ASSERT_TRUE(summary.ok());
  const double litres = tests::signed_volume(cave) / 1000.0;
  EXPECT_NEAR(summary.value().volume_l, litres, 1e-6 * litres);
  EXPECT_EQ(summary.value().triangle_count, static_cast<std::int64_t>(cave.triangle_count()));
}

TEST(GltfChunks, NegativeChunkSizeIsRefusedNamingIt) {
  const Mesh m{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {}, {}, {0, 1, 2}, {}};
  GltfExport scene;
  scene.meshes = {{"cave", &m, ""}};
  scene.chunk_size = -5.0;
  auto glb = encode_glb(scene);
  ASSERT_FALSE(glb.ok());
  EXPECT_EQ(glb.error().field, "chunk_size");
  EXPECT_NE(glb.error().message.find("-5 cm"), std::string::npos) << glb.error().message;
}

}  // namespace
}  // namespace grotto::kernels
