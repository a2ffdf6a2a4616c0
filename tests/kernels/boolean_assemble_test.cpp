// Boolean's last stage on tiny inputs (nodes/kernels/boolean/assemble.hpp): attributes at
// carved points, and the output mesh from carved corners and copied triangles.
#include "nodes/kernels/boolean/assemble.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

namespace grotto::kernels::boolean_stages {
namespace {

// A tetrahedron, outward, with per-vertex normals pointing away from its centre.
Mesh tetrahedron(float size, glm::vec3 at) {
  Mesh m;
  for (const glm::vec3& p : {glm::vec3(0, 0, 0), glm::vec3(1, 0, 0), glm::vec3(0, 1, 0),
                             glm::vec3(0, 0, 1)}) {
    m.positions.push_back(at + size * p);
    m.normals.push_back(glm::normalize(p - glm::vec3(0.25f)));
  }
  m.indices = {0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2};
  return m;
}

TEST(BooleanAssemble, AttributesAtACornerAreTheVertexsOwnAndReversedNegatesTheNormal) {
  Mesh m = tetrahedron(1, glm::vec3(0));
  m.uvs = {{0, 0}, {1, 0}, {0, 1}, {1, 1}};
  const Attributes at_corner = interpolate(m, 1, Point(1, 0, 0), false);
  EXPECT_EQ(at_corner.normal, m.normals[1]);
  EXPECT_EQ(at_corner.uv, m.uvs[1]);
  EXPECT_EQ(interpolate(m, 1, Point(1, 0, 0), true).normal, -m.normals[1]);
  // Halfway along the edge 0-1 of triangle 1 (corners 0, 1, 3): the uv is the mean.
  const Attributes mid = interpolate(m, 1, Point(0.5, 0, 0), false);
  EXPECT_NEAR(mid.uv.x, 0.5f, 1e-6f);
  EXPECT_NEAR(mid.uv.y, 0.0f, 1e-6f);
  EXPECT_NEAR(glm::length(mid.normal), 1.0f, 1e-6f);
}

// Pieces of a copied tetrahedron (the solid's triangles 0..3) and a small carved one at `at`,
// its triangles in `order`, each rotated by `turn` corners.
Pieces pieces_of(const Mesh& small, const std::vector<int>& order, int turn) {
  Pieces p;
  p.copied = {0, 1, 2, 3};
  for (int t : order) {
    CornerTriangle tri;
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = small.indices[3 * static_cast<std::size_t>(t) + k];
      tri[static_cast<std::size_t>((k + turn) % 3)] =
          make_corner(small.positions[v], Attributes{small.normals[v], {}});
    }
    p.carved.push_back(tri);
  }
  return p;
}

// finish() on a copied tetrahedron of size 10 at the origin and `small`'s triangles carved, in
// `order`, each rotated by `turn`, with Pieces::is_changed set to `is_changed`.
KernelResult<BooleanResult> finish_with(const Mesh& small, const std::vector<int>& order, int turn,
                                        double min_fragment, std::vector<char> is_changed = {}) {
  const Mesh solid = tetrahedron(10, glm::vec3(0));
  const Combined c = combine(solid, Mesh{});
  BooleanParams params;
  params.min_fragment = min_fragment;
  Pieces p = pieces_of(small, order, turn);
  p.is_changed = std::move(is_changed);
  return finish(p, solid, c, false, params, {});
}

TEST(BooleanAssemble, BitsIndexKeepsTheFirstIdOfEachKeyThroughGrowth) {
  // Sized for 2 keys and given 5,000: it grows many times, and keys that differ in one word
  // only (the hash's last input) must stay apart.
  BitsIndex<3> index(2);
  for (std::uint32_t i = 0; i < 5000; ++i) {
    const auto [id, is_new] = index.try_emplace({7, 9, i}, 100 + i);
    EXPECT_TRUE(is_new);
    EXPECT_EQ(id, 100 + i);
  }
  for (std::uint32_t i = 0; i < 5000; i += 499) {
    const auto [id, is_new] = index.try_emplace({7, 9, i}, 1);  // an id offered again is ignored
    EXPECT_FALSE(is_new);
    EXPECT_EQ(id, 100 + i);
  }
  const auto [id, is_new] = index.try_emplace({9, 7, 0}, 42);  // the words in another order
  EXPECT_TRUE(is_new);
  EXPECT_EQ(id, 42u);
}

TEST(BooleanAssemble, FinishKeepsCopiedTrianglesAndGivesOneOrderForAnyCarvedOrder) {
  const Mesh solid = tetrahedron(10, glm::vec3(0));
  const Mesh small = tetrahedron(1, glm::vec3(20, 0, 0));
  auto a = finish_with(small, {0, 1, 2, 3}, 0, 0);
  auto b = finish_with(small, {3, 1, 0, 2}, 2, 0);
  ASSERT_TRUE(a.ok()) << a.error().message;
  ASSERT_TRUE(b.ok()) << b.error().message;
  EXPECT_EQ(a.value().mesh.triangle_count(), 8u);
  EXPECT_EQ(a.value().stats.component_count, 2u);
  EXPECT_EQ(a.value().mesh.indices, b.value().mesh.indices);
  EXPECT_EQ(a.value().mesh.positions, b.value().mesh.positions);
  // Copied triangles come last, in input order, with the solid's own vertices.
  const Mesh& out = a.value().mesh;
  for (std::size_t k = 0; k < 12; ++k)
    EXPECT_EQ(out.positions[out.indices[12 + k]], solid.positions[solid.indices[k]]);
}

TEST(BooleanAssemble, PiecesBelowMinFragmentAreRemovedAndCounted) {
  // min_fragment 10 cm²: the small piece has ~2.4, the big one ~237.
  auto r = finish_with(tetrahedron(1, glm::vec3(20, 0, 0)), {0, 1, 2, 3}, 0, 10);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r.value().mesh.triangle_count(), 4u);
  EXPECT_EQ(r.value().stats.removed_fragment_count, 1u);
  EXPECT_EQ(r.value().stats.component_count, 1u);
  EXPECT_EQ(r.value().mesh.vertex_count(), 4u);
}

TEST(BooleanAssemble, TheRoundingCheckTestsTheChangedCarvedTrianglesAgainstAllOthers) {
  // A small carved tetrahedron pokes through a face of the copied one: its corner (3, 3, 3) is
  // inside, the other three outside, so its three triangles at that corner cross the face.
  const Mesh small = tetrahedron(2, glm::vec3(3, 3, 3));
  auto with = [&](std::vector<char> is_changed) {
    return finish_with(small, {0, 1, 2, 3}, 0, 0, std::move(is_changed));
  };
  // All tested (no flags): the three crossing triangles and the face they cross. One flagged:
  // it and the face.
  const std::pair<std::vector<char>, const char*> cases[] = {
      {{}, "made 4 triangles intersect"},
      {{1, 0, 0, 0}, "made 2 triangles intersect"},
      {{0, 0, 0, 1}, "made 2 triangles intersect"}};
  for (const auto& [flags, message] : cases) {
    auto r = with(flags);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find(message), std::string::npos) << r.error().message;
  }
  // Triangle 2 (corners 1, 2, 3) lies outside the copied one: only it is tested, and what is
  // not tested is taken to be an input triangle that meets nothing.
  auto r = with({0, 0, 1, 0});
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r.value().mesh.triangle_count(), 8u);
}

// The rounding check boxes only the triangles near a tested one, on cells twice the tested
// boxes' size: a copied triangle thousands of cells wide still counts as near.
TEST(BooleanAssemble, TheRoundingCheckFindsALargeCopiedTriangleThatASmallCarvedOneCrosses) {
  const Mesh solid = tetrahedron(20000, glm::vec3(0));
  const Combined c = combine(solid, Mesh{});
  BooleanParams params;
  params.min_fragment = 0;
  // A carved tetrahedron of size 2 poking through the big one's face x + y + z = 20000.
  for (const glm::vec3 at : {glm::vec3(6666, 6666, 6666), glm::vec3(9000, 9000, 1999)}) {
    Pieces p = pieces_of(tetrahedron(2, at), {0, 1, 2, 3}, 0);
    auto r = finish(p, solid, c, false, params, {});
    ASSERT_FALSE(r.ok()) << at.x;
    EXPECT_NE(r.error().message.find("triangles intersect"), std::string::npos)
        << r.error().message;
  }
}

// Pieces::cluster_ends: pairs within one cluster were tested when it was rounded, so finish
// tests a carved triangle only against copied ones, unless two clusters' boxes meet.
TEST(BooleanAssemble, TheRoundingCheckTrustsEachClusterButNotClustersThatMeet) {
  const Mesh solid = tetrahedron(10, glm::vec3(0));
  const Combined c = combine(solid, Mesh{});
  BooleanParams params;
  params.min_fragment = 0;
  // Two small tetrahedra far from the copied one, crossing each other: A's corner (20.5, 0.5,
  // 0.5) lies inside B, whose corner (21, 0.2, 0.2) lies inside A.
  const Mesh a = tetrahedron(2, glm::vec3(20, 0, 0));
  const Mesh b = tetrahedron(1, glm::vec3(20.5f, 0.5f, 0.5f));
  auto carve = [&](std::vector<std::uint32_t> cluster_ends) {
    Pieces p = pieces_of(a, {0, 1, 2, 3}, 0);
    const Pieces q = pieces_of(b, {0, 1, 2, 3}, 0);
    p.carved.insert(p.carved.end(), q.carved.begin(), q.carved.end());
    p.cluster_ends = std::move(cluster_ends);
    return finish(p, solid, c, false, params, {});
  };
  // Untold, or told they are two clusters (whose boxes meet): the crossing is found.
  for (const auto& ends : {std::vector<std::uint32_t>{}, std::vector<std::uint32_t>{4, 8}}) {
    auto r = carve(ends);
    ASSERT_FALSE(r.ok()) << ends.size() << " clusters";
    EXPECT_NE(r.error().message.find("triangles intersect"), std::string::npos)
        << r.error().message;
  }
  // Told they are one cluster, checked whole before: not tested again.
  auto r = carve({8});
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r.value().mesh.triangle_count(), 12u);
  // A cluster poking through the copied tetrahedron's face is still found.
  Pieces p = pieces_of(tetrahedron(2, glm::vec3(3, 3, 3)), {0, 1, 2, 3}, 0);
  p.cluster_ends = {4};
  auto poking = finish(p, solid, c, false, params, {});
  ASSERT_FALSE(poking.ok());
  EXPECT_NE(poking.error().message.find("made 4 triangles intersect"), std::string::npos)
      << poking.error().message;
}

TEST(BooleanAssemble, CopiedVerticesShareAnOutputVertexExactlyWhereTheirCornersAreEqual) {
  auto vertex_count = [](const Mesh& solid, const Pieces& pieces) -> std::size_t {
    const Combined c = combine(solid, Mesh{});
    BooleanParams params;
    params.min_fragment = 0;  // the tetrahedron's ~237 cm^2 stay
    auto r = finish(pieces, solid, c, false, params, {});
    EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
    return r.ok() ? r.value().mesh.vertex_count() : 0;
  };
  Pieces all_copied;
  all_copied.copied = {0, 1, 2, 3};
  // One corner given twice: the same position and normal merge into one output vertex...
  Mesh twice = tetrahedron(10, glm::vec3(0));
  twice.positions.push_back(twice.positions[0]);
  twice.normals.push_back(twice.normals[0]);
  twice.indices[9] = 4;  // triangle 3 (0, 3, 2) takes the copy
  EXPECT_EQ(vertex_count(twice, all_copied), 4u);
  // ...and stay two with another normal (a hard edge).
  twice.normals[4] = -twice.normals[0];
  EXPECT_EQ(vertex_count(twice, all_copied), 5u);
  // A carved triangle whose corners equal the copied ones (the seam): they share vertices.
  const Mesh solid = tetrahedron(10, glm::vec3(0));
  Pieces seamed;
  seamed.copied = {0, 1, 2};
  CornerTriangle carved;
  for (int k = 0; k < 3; ++k) {
    const std::uint32_t v = solid.indices[9 + static_cast<std::size_t>(k)];
    carved[static_cast<std::size_t>(k)] =
        make_corner(solid.positions[v], Attributes{solid.normals[v], {}});
    seamed.seam.push_back(v);  // one weld group per corner of this solid, in vertex order
  }
  seamed.carved = {carved};
  EXPECT_EQ(vertex_count(solid, seamed), 4u);
}

TEST(BooleanAssemble, AnOpenResultIsRefused) {
  const Mesh solid = tetrahedron(10, glm::vec3(0));
  const Combined c = combine(solid, Mesh{});
  Pieces open;
  open.copied = {0, 1, 2};  // one face missing
  auto r = finish(open, solid, c, false, BooleanParams{}, {});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("not a closed surface"), std::string::npos) << r.error().message;
}

}  // namespace
}  // namespace grotto::kernels::boolean_stages
