// Boolean's first stage on tiny hand-made inputs (nodes/kernels/boolean/checks.hpp): the exact
// triangle test, the intersection marks and the cancellation of coincident faces (the manifold
// check is tests/kernels/topology_test.cpp's).
#include "nodes/kernels/boolean/checks.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace grotto::kernels::boolean_stages {
namespace {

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
