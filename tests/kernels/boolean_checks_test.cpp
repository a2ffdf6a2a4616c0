// Boolean's first stage on tiny hand-made inputs (nodes/kernels/boolean/checks.hpp): the
// manifold check, the exact triangle test and the cancellation of coincident faces.
#include "nodes/kernels/boolean/checks.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace grotto::kernels::boolean_stages {
namespace {

// A tetrahedron, outward: four triangles on vertices 0..3.
const std::vector<Tri> kTetrahedron = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};

TEST(BooleanChecks, ATetrahedronIsAClosedOrientedManifold) {
  EdgeTable table;
  EXPECT_EQ(manifold_problem(kTetrahedron, 4, table), "");
  ASSERT_EQ(table.twin.size(), 12u);
  for (std::uint32_t c = 0; c < 12; ++c) EXPECT_EQ(table.twin[table.twin[c]], c);
}

TEST(BooleanChecks, AHoleAFlippedFaceAndTwoSheetsAreNamed) {
  EdgeTable table;
  std::vector<Tri> open(kTetrahedron.begin(), kTetrahedron.end() - 1);
  EXPECT_NE(manifold_problem(open, 4, table).find("open"), std::string::npos);
  std::vector<Tri> flipped = kTetrahedron;
  flipped[2] = {1, 3, 2};
  EXPECT_NE(manifold_problem(flipped, 4, table).find("consistently oriented"), std::string::npos);
  // Two tetrahedra sharing only vertex 0: closed and oriented, but not a 2-manifold there.
  std::vector<Tri> two = kTetrahedron;
  for (const Tri& t : kTetrahedron)
    two.push_back({t[0] == 0 ? 0u : t[0] + 3, t[1] == 0 ? 0u : t[1] + 3, t[2] == 0 ? 0u : t[2] + 3});
  EXPECT_NE(manifold_problem(two, 7, table).find("two sheets"), std::string::npos);
}

TEST(BooleanChecks, TrianglesMeetingOnlyAtSharedCornersDoNotIntersect) {
  const std::vector<Point> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1},
                                {0.2, 0.2, -1}, {0.2, 0.2, 1}, {1, 1, 0}};
  EXPECT_FALSE(do_triangles_intersect(p, {0, 1, 2}, {0, 1, 3}));  // a shared edge, folded 90°
  EXPECT_FALSE(do_triangles_intersect(p, {0, 1, 2}, {1, 6, 2}));  // a shared edge, flat
  EXPECT_TRUE(do_triangles_intersect(p, {0, 1, 2}, {3, 4, 5}));  // pierced through the middle
  EXPECT_TRUE(do_triangles_intersect(p, {0, 1, 2}, {0, 1, 2}));  // the same triangle twice
}

TEST(BooleanChecks, MarkingFindsExactlyTheTrianglesThatCross) {
  const std::vector<Point> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.2, 0.2, -1},
                                {0.2, 0.2, 1}, {0.3, 0.1, 0}, {5, 5, 5}, {6, 5, 5}, {5, 6, 5}};
  const std::vector<Tri> triangles = {{0, 1, 2}, {3, 4, 5}, {6, 7, 8}};
  std::vector<bool> marks;
  EXPECT_EQ(mark_intersecting(p, triangles, nullptr, marks), 2u);
  EXPECT_EQ(marks, (std::vector<bool>{true, true, false}));
}

TEST(BooleanChecks, ACutTriangleThatIsASolidTriangleReversedCancels) {
  Mesh solid, cut;
  solid.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  solid.indices = {0, 2, 1, 0, 1, 3};
  cut.positions = {{0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {5, 5, 5}};  // its own copies of the corners
  cut.indices = {1, 0, 2, 0, 1, 3};  // triangle 0 is solid's 0 reversed; triangle 1 is not
  const Combined c = combine(solid, cut);
  EXPECT_EQ(c.weld.group_count, 5u);  // the three shared corners welded
  EXPECT_EQ(c.cancelled, 1u);
  EXPECT_EQ(c.partner, (std::vector<std::int64_t>{0, -1}));
  EXPECT_EQ(c.solid_gone, (std::vector<bool>{true, false}));
}

}  // namespace
}  // namespace grotto::kernels::boolean_stages
