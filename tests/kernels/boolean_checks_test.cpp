// Boolean's first stage on tiny hand-made inputs (nodes/kernels/boolean/checks.hpp): the exact
// triangle test, the intersection marks and the cancellation of coincident faces (the manifold
// check is tests/kernels/topology_test.cpp's).
#include "nodes/kernels/boolean/checks.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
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

TEST(BooleanChecks, PlaneSideAgreesWithTheExactOrientationNextToThePlane) {
  // Points on a tilted plane far from the origin, rounded to doubles: each lies within a few
  // ulps of the plane on either side or exactly on it, where the filter's bound must not be
  // trusted and the exact predicate decides. Also points exactly on it and far off it.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> along(-3.0, 3.0);
  const Point p(52341.125, -8123.75, 611.5), q(52391.3, -8090.1, 640.7), r(52310.9, -8050.6, 590.2);
  const PlaneSide side(p, q, r);
  int coplanar = 0, positive = 0, negative = 0;
  for (int i = 0; i < 20000; ++i) {
    const double a = along(rng), b = along(rng);
    const Point s(p.x() + a * (q.x() - p.x()) + b * (r.x() - p.x()),
                  p.y() + a * (q.y() - p.y()) + b * (r.y() - p.y()),
                  p.z() + a * (q.z() - p.z()) + b * (r.z() - p.z()));
    const CGAL::Orientation expected = CGAL::orientation(p, q, r, s);
    ASSERT_EQ(side.of(s), expected) << i;
    coplanar += expected == CGAL::COPLANAR ? 1 : 0;
    positive += expected == CGAL::POSITIVE ? 1 : 0;
    negative += expected == CGAL::NEGATIVE ? 1 : 0;
  }
  EXPECT_GT(positive, 1000);  // the rounded points fall on both sides
  EXPECT_GT(negative, 1000);
  for (const Point& s :
       {p, q, r, Point(p.x() + (q.x() - p.x()), p.y() + (q.y() - p.y()), p.z() + (q.z() - p.z()))})
    EXPECT_EQ(side.of(s), CGAL::COPLANAR);
  const Point up(52341.125, -8123.75, 611.5 + 1e-9), down(52341.125, -8123.75, 611.5 - 1e-9);
  EXPECT_EQ(side.of(up), CGAL::orientation(p, q, r, up));
  EXPECT_EQ(side.of(down), CGAL::orientation(p, q, r, down));
  EXPECT_NE(side.of(up), side.of(down));
  (void)coplanar;
}

TEST(BooleanChecks, CoplanarTrianglesAreTestedExactly) {
  // In one plane, so no side test can separate them: apart by a hair, touching at a corner of
  // one inside the other's edge, and overlapping.
  const std::vector<Point> p = {{0, 0, 0}, {1, 0, 0},   {0, 1, 0},     {0.5000001, 0.5, 0},
                                {1, 1, 0}, {2, 0.5, 0}, {0.5, 0.5, 0}, {0.2, 0.2, 0}};
  EXPECT_FALSE(do_triangles_intersect(p, {0, 1, 2}, {3, 4, 5}));  // apart by 1e-7
  EXPECT_TRUE(do_triangles_intersect(p, {0, 1, 2}, {6, 4, 5}));  // (0.5, 0.5) on the edge
  EXPECT_TRUE(do_triangles_intersect(p, {0, 1, 2}, {7, 4, 5}));  // overlapping
}

// 2,000 small tetrahedra side by side, closed and outward, except that those in `flat` have
// one face split at an edge's midpoint and closed by the flat triangle (corner, midpoint,
// corner): still a closed 2-manifold, with a degenerate triangle.
Mesh tetrahedra(const std::vector<int>& flat) {
  Mesh m;
  for (int k = 0; k < 2000; ++k) {
    const auto base = static_cast<std::uint32_t>(m.positions.size());
    const float x = 10.0f * static_cast<float>(k);
    m.positions.insert(m.positions.end(),
                       {{x, 0, 0}, {x + 2, 0, 0}, {x, 2, 0}, {x, 0, 2}, {x + 1, 0, 0}});
    const bool is_flat = std::find(flat.begin(), flat.end(), k) != flat.end();
    const std::vector<Tri> faces =
        is_flat ? std::vector<Tri>{{0, 2, 1}, {0, 4, 3}, {4, 1, 3}, {1, 2, 3}, {0, 3, 2}, {1, 4, 0}}
                : std::vector<Tri>{{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
    for (const Tri& f : faces)
      for (std::uint32_t v : f) m.indices.push_back(base + v);
  }
  return m;
}

TEST(BooleanChecks, ValidationNamesTheFirstBadTriangle) {
  const Mesh empty;
  const Mesh good = tetrahedra({});
  EXPECT_FALSE(validate(good, combine(good, empty), false, "solid"));
  // Flat triangles in tetrahedra 300 and 1700: the first is triangle 300 * 4 + 5.
  const Mesh flat = tetrahedra({300, 1700});
  const auto error = validate(flat, combine(flat, empty), false, "solid");
  ASSERT_TRUE(error);
  EXPECT_NE(error->message.find("triangle 1205 is degenerate"), std::string::npos)
      << error->message;
  // Two corners at one position in triangles 4000 and 7000: the first is named.
  Mesh repeated = good;
  repeated.indices[3 * 7000 + 1] = repeated.indices[3 * 7000];
  repeated.indices[3 * 4000 + 2] = repeated.indices[3 * 4000];
  const auto twice = validate(repeated, combine(repeated, empty), false, "solid");
  ASSERT_TRUE(twice);
  EXPECT_NE(twice->message.find("triangle 4000 has two corners"), std::string::npos)
      << twice->message;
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
