// Boolean's first stage on tiny hand-made inputs (nodes/kernels/boolean/checks.hpp): the exact
// triangle test, the intersection marks and the cancellation of coincident faces (the manifold
// check is tests/kernels/topology_test.cpp's).
#include "nodes/kernels/boolean/checks.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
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

TEST(BooleanChecks, MarkingWithPartnersTestsOnlyPairsAcrossTheTwoSets) {
  // Triangles 0 and 1 cross, and 1 and 2 (a copy of 0 moved along z inside 1's span) cross.
  const std::vector<Point> p = {{0, 0, 0},      {1, 0, 0},     {0, 1, 0},
                                {0.2, 0.2, -1}, {0.2, 0.2, 1}, {0.3, 0.1, 0},
                                {0, 0, 0.5},    {1, 0, 0.5},   {0, 1, 0.5}};
  const std::vector<Tri> triangles = {{0, 1, 2}, {3, 4, 5}, {6, 7, 8}};
  std::vector<bool> marks;
  ASSERT_EQ(mark_intersecting(p, triangles, nullptr, marks), 3u);
  // Among 0 with partner 1: only 0 and 1 are tested, and marked.
  const std::vector<bool> among = {true, false, false}, partners = {false, true, false};
  EXPECT_EQ(mark_intersecting(p, triangles, &among, marks, &partners), 2u);
  EXPECT_EQ(marks, (std::vector<bool>{true, true, false}));
  // Among 0 with partner 2, which it does not cross: nothing, though 1 crosses both.
  const std::vector<bool> only_2 = {false, false, true};
  EXPECT_EQ(mark_intersecting(p, triangles, &among, marks, &only_2), 0u);
  EXPECT_EQ(marks, (std::vector<bool>{false, false, false}));
}

// A fan of triangles (0, i, i + 1) around point 0 through the rim points 1..m (closing back to
// 1 when `is_closed`), and the list of its triangles' indices.
struct Fan {
  std::vector<Point> points;
  std::vector<Tri> triangles;
  std::vector<std::uint32_t> around;
};
Fan make_fan(const std::vector<Point>& rim, bool is_closed = true) {
  Fan f;
  f.points.push_back(Point(0, 0, 0));
  f.points.insert(f.points.end(), rim.begin(), rim.end());
  const auto m = static_cast<std::uint32_t>(rim.size());
  for (std::uint32_t i = 1; i <= m; ++i) {
    if (!is_closed && i == m) break;
    f.triangles.push_back({0, i, i == m ? 1 : i + 1});
    f.around.push_back(static_cast<std::uint32_t>(f.triangles.size() - 1));
  }
  return f;
}
bool is_simple(const Fan& f) {
  return is_simple_umbrella(f.points, f.triangles, 0, f.around.data(), f.around.size());
}
// Rim points at the given angles (degrees) on the unit circle, at the given heights.
std::vector<Point> rim_at(const std::vector<double>& degrees, const std::vector<double>& heights) {
  std::vector<Point> rim;
  for (std::size_t i = 0; i < degrees.size(); ++i) {
    const double a = degrees[i] * 3.14159265358979323846 / 180.0;
    rim.emplace_back(std::cos(a), std::sin(a), heights[i]);
  }
  return rim;
}

TEST(BooleanChecks, SimpleUmbrellasAreFansThatTurnOnce) {
  const std::vector<double> hexagon = {0, 60, 120, 180, 240, 300};
  EXPECT_TRUE(is_simple(make_fan(rim_at(hexagon, {0, 0, 0, 0, 0, 0}))));  // flat
  EXPECT_TRUE(is_simple(make_fan(rim_at(hexagon, {-2, -2, -2, -2, -2, -2}))));  // a cone
  EXPECT_TRUE(is_simple(make_fan(rim_at(hexagon, {1, -1, 1, -1, 1, -1}))));  // a saddle
  // Seen along x instead of z: a fan standing upright.
  Fan upright = make_fan(rim_at(hexagon, {0, 0, 0, 0, 0, 0}));
  for (Point& q : upright.points) q = Point(q.z(), q.x(), q.y());
  EXPECT_TRUE(is_simple(upright));
  // Not simple: open (a border edge), winding twice (a pentagram: five sectors of 144 degrees),
  // one sector turning back, a pinched vertex (two fans), and too few triangles.
  EXPECT_FALSE(is_simple(make_fan(rim_at(hexagon, {0, 0, 0, 0, 0, 0}), false)));
  EXPECT_FALSE(is_simple(make_fan(rim_at({0, 144, 288, 72, 216}, {0, 0.1, 0.2, 0.3, 0.4}))));
  EXPECT_FALSE(is_simple(make_fan(rim_at({0, 60, 40, 180, 240, 300}, {0, 0, 0, 0, 0, 0}))));
  Fan pinched = make_fan(rim_at(hexagon, {0, 0, 0, 0, 0, 0}));
  const Fan second = make_fan(rim_at(hexagon, {3, 3, 3, 3, 3, 3}));
  for (std::size_t i = 1; i < second.points.size(); ++i) pinched.points.push_back(second.points[i]);
  for (Tri t : second.triangles) {
    for (std::uint32_t& v : t)
      if (v > 0) v += 6;
    pinched.triangles.push_back(t);
    pinched.around.push_back(static_cast<std::uint32_t>(pinched.triangles.size() - 1));
  }
  EXPECT_FALSE(is_simple(pinched));
  EXPECT_FALSE(is_simple(make_fan(rim_at({0, 120}, {0, 0}), false)));
}

TEST(BooleanChecks, NoTwoTrianglesOfASimpleUmbrellaIntersect) {
  // Random fans, from smooth to crumpled: rim angles jittered so that sectors sometimes turn back
  // or wrap around twice, heights from flat to steep. Wherever the umbrella is called simple, no
  // pair of its triangles may intersect; and both verdicts must occur, with intersections among
  // the fans that are not simple.
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> size(3, 12);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int simple = 0, crossing = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const int m = size(rng);
    const double jitter = 360.0 / m * (trial % 4) * 0.6, steep = 3.0 * unit(rng);
    std::vector<double> degrees, heights;
    for (int i = 0; i < m; ++i) {
      degrees.push_back(360.0 * i / m + jitter * (unit(rng) - 0.5) * 2.0);
      heights.push_back(steep * (unit(rng) - 0.5));
    }
    const Fan f = make_fan(rim_at(degrees, heights));
    bool is_crossing = false;
    for (std::size_t i = 0; i < f.triangles.size(); ++i)
      for (std::size_t j = i + 1; j < f.triangles.size(); ++j)
        is_crossing = is_crossing || do_triangles_intersect(f.points, f.triangles[i], f.triangles[j]);
    if (is_simple(f)) {
      ++simple;
      ASSERT_FALSE(is_crossing) << "trial " << trial << ": a simple umbrella whose triangles meet";
    } else if (is_crossing) {
      ++crossing;
    }
  }
  EXPECT_GT(simple, 1000);
  EXPECT_GT(crossing, 100);
}

TEST(BooleanChecks, MarkingSkipsOnlyPairsThatCannotIntersect) {
  // A crumpled closed surface (a sphere with jittered vertices): its marks must be those of
  // testing every pair, with the umbrella certificates in play.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> jitter(-0.12, 0.12);
  std::vector<Point> p;
  std::vector<Tri> triangles;
  const int rings = 10, segments = 16;
  p.emplace_back(0, 0, 1);
  for (int r = 1; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const double theta = 3.14159265358979323846 * r / rings, phi = 2 * 3.14159265358979323846 * s / segments;
      p.emplace_back(std::sin(theta) * std::cos(phi) + jitter(rng),
                     std::sin(theta) * std::sin(phi) + jitter(rng), std::cos(theta) + jitter(rng));
    }
  p.emplace_back(0, 0, -1);
  auto at = [&](int r, int s) { return static_cast<std::uint32_t>(1 + (r - 1) * segments + (s % segments)); };
  const auto south = static_cast<std::uint32_t>(p.size() - 1);
  for (int s = 0; s < segments; ++s) {
    triangles.push_back({0, at(1, s), at(1, s + 1)});
    triangles.push_back({south, at(rings - 1, s + 1), at(rings - 1, s)});
    for (int r = 1; r + 1 < rings; ++r) {
      triangles.push_back({at(r, s), at(r + 1, s), at(r + 1, s + 1)});
      triangles.push_back({at(r, s), at(r + 1, s + 1), at(r, s + 1)});
    }
  }
  std::vector<bool> expected(triangles.size(), false);
  for (std::size_t i = 0; i < triangles.size(); ++i)
    for (std::size_t j = i + 1; j < triangles.size(); ++j)
      if (do_triangles_intersect(p, triangles[i], triangles[j])) expected[i] = expected[j] = true;
  ASSERT_GT(std::count(expected.begin(), expected.end(), true), 0);
  std::vector<bool> marks;
  mark_intersecting(p, triangles, nullptr, marks);
  EXPECT_EQ(marks, expected);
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
