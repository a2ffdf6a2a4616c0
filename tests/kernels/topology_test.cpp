// Mesh topology on plain index arrays (nodes/kernels/topology.hpp): buckets and the manifold
// check, on tiny hand-made inputs.
#include "nodes/kernels/topology.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace grotto::kernels {
namespace {

TEST(Topology, BucketsHoldEveryItemOnceInItemOrder) {
  const std::vector<std::uint32_t> key = {2, 0, 2, 1, 0, 2};
  const Buckets b = bucket_by(4, key.size(), [&](std::size_t i) { return key[i]; });
  ASSERT_EQ(b.bucket_count(), 4u);
  EXPECT_EQ(b.offsets, (std::vector<std::uint32_t>{0, 2, 3, 6, 6}));
  EXPECT_EQ(b.items, (std::vector<std::uint32_t>{1, 4, 3, 0, 2, 5}));
  EXPECT_EQ(b.begin(3), b.end(3));  // an empty bucket
  EXPECT_EQ(*b.begin(1), 3u);
  const Buckets none = bucket_by(0, 0, [](std::size_t) { return 0u; });
  EXPECT_EQ(none.bucket_count(), 0u);
  EXPECT_TRUE(none.items.empty());
}

// A tetrahedron, outward: four triangles on vertices 0..3.
const std::vector<Triangle> kTetrahedron = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};

TEST(Topology, ATetrahedronIsAClosedOrientedManifold) {
  EdgeTable table;
  EXPECT_EQ(manifold_problem(kTetrahedron, 4, table), "");
  ASSERT_EQ(table.twin.size(), 12u);
  for (std::uint32_t c = 0; c < 12; ++c) EXPECT_EQ(table.twin[table.twin[c]], c);
}

TEST(Topology, AHoleAFlippedFaceAndTwoSheetsAreNamed) {
  EdgeTable table;
  std::vector<Triangle> open(kTetrahedron.begin(), kTetrahedron.end() - 1);
  EXPECT_NE(manifold_problem(open, 4, table).find("open"), std::string::npos);
  std::vector<Triangle> flipped = kTetrahedron;
  flipped[2] = {1, 3, 2};
  EXPECT_NE(manifold_problem(flipped, 4, table).find("consistently oriented"), std::string::npos);
  // Two tetrahedra sharing only vertex 0: closed and oriented, but not a 2-manifold there.
  std::vector<Triangle> two = kTetrahedron;
  for (const Triangle& t : kTetrahedron)
    two.push_back(
        {t[0] == 0 ? 0u : t[0] + 3, t[1] == 0 ? 0u : t[1] + 3, t[2] == 0 ? 0u : t[2] + 3});
  EXPECT_NE(manifold_problem(two, 7, table).find("two sheets"), std::string::npos);
}

TEST(Topology, OfSeveralProblemsTheFirstInVertexOrderIsNamed) {
  // 2,000 tetrahedra on their own vertices, checked in parallel ranges: a hole in one near the
  // start and a flipped face in one near the end, then the other way round. The message must
  // name the problem at the lower vertex, whatever the ranges.
  auto tetrahedra = [](std::size_t open, std::size_t flipped) {
    std::vector<Triangle> out;
    for (std::uint32_t k = 0; k < 2000; ++k) {
      for (std::size_t f = 0; f < kTetrahedron.size(); ++f) {
        if (k == open && f == 3) continue;
        Triangle t = kTetrahedron[f];
        if (k == flipped && f == 2) t = {1, 3, 2};
        out.push_back({t[0] + 4 * k, t[1] + 4 * k, t[2] + 4 * k});
      }
    }
    return out;
  };
  EdgeTable table;
  EXPECT_NE(manifold_problem(tetrahedra(150, 1900), 8000, table).find("open"), std::string::npos);
  EXPECT_NE(manifold_problem(tetrahedra(1900, 150), 8000, table).find("consistently oriented"),
            std::string::npos);
  EXPECT_EQ(manifold_problem(tetrahedra(2000, 2000), 8000, table), "");
}

}  // namespace
}  // namespace grotto::kernels
