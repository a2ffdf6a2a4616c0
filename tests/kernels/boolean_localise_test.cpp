// Boolean's second stage on tiny inputs (nodes/kernels/boolean/localise.hpp): spans around the
// dirty triangles of a short straight tube, cone caps on an open box, clusters and their parts.
#include "nodes/kernels/boolean/localise.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "nodes/kernels/sweep.hpp"

namespace grotto::kernels::boolean_stages {
namespace {

// A straight tube along +Z with one cross-section every 10 cm (stations 0..count-1).
SweepResult straight_tube(int count) {
  Curve curve;
  for (int i = 0; i < count; ++i) {
    curve.positions.emplace_back(0.0f, 0.0f, 10.0f * static_cast<float>(i));
    curve.rotations.emplace_back(1.0f, 0.0f, 0.0f, 0.0f);  // local +Z is the tangent, +Z
    curve.scales.push_back(1.0f);
    curve.arc_lengths.push_back(10.0f * static_cast<float>(i));
  }
  SweepParams params;
  params.resolution = 4;
  params.outer_radius = 3;
  params.inner_radius = 2;
  auto s = sweep_annulus(curve, params);
  EXPECT_TRUE(s.ok()) << (s.ok() ? "" : s.error().message);
  return s.ok() ? std::move(s).value() : SweepResult{};
}

// The lowest and highest station of a triangle's corners.
std::pair<std::uint32_t, std::uint32_t> stations(const Mesh& m, std::size_t t) {
  const std::uint32_t a = m.sections[m.indices[3 * t]], b = m.sections[m.indices[3 * t + 1]],
                      c = m.sections[m.indices[3 * t + 2]];
  return {std::min({a, b, c}), std::max({a, b, c})};
}

// The triangles of `m` between stations s and s + 1, for each s in `firsts`.
std::vector<bool> dirty_between(const Mesh& m, const std::vector<std::uint32_t>& firsts) {
  std::vector<bool> dirty(m.triangle_count(), false);
  for (std::size_t t = 0; t < m.triangle_count(); ++t)
    for (std::uint32_t s : firsts) dirty[t] = dirty[t] || stations(m, t) == std::pair{s, s + 1};
  return dirty;
}

TEST(BooleanLocalise, SpansCoverTheDirtyTrianglesPlusTheMarginAndNothingElse) {
  const SweepResult tube = straight_tube(12);
  ASSERT_FALSE(tube.tube.indices.empty());
  const Combined c = combine(tube.tube, tube.tunnel);
  std::vector<bool> solid_dirty(tube.tube.triangle_count(), false);
  const std::vector<bool> cut_dirty(tube.tunnel.triangle_count(), false);
  std::size_t dirty = 0;
  for (std::size_t t = 0; t < tube.tube.triangle_count(); ++t)
    if (stations(tube.tube, t) == std::pair<std::uint32_t, std::uint32_t>{5, 6})
      solid_dirty[t] = true, ++dirty;
  ASSERT_GT(dirty, 0u);
  const auto spans = find_spans(tube.tube, tube.tunnel, c, solid_dirty, cut_dirty, 2);
  ASSERT_TRUE(spans.has_value());
  EXPECT_EQ(spans->span_count, 1u);
  std::size_t inside = 0;
  for (std::size_t t = 0; t < tube.tube.triangle_count(); ++t) {
    const auto [lo, hi] = stations(tube.tube, t);
    const bool is_in_span = lo >= 3 && hi <= 8;  // stations 5..6 widened by 2 on each side
    EXPECT_EQ(spans->solid_span[t], is_in_span ? 0 : -1) << "triangle " << t;
    inside += is_in_span;
  }
  EXPECT_GT(inside, dirty);
  EXPECT_LT(inside, tube.tube.triangle_count());
}

TEST(BooleanLocalise, FarApartDirtyPlacesGiveSpansNumberedAlongTheTube) {
  const SweepResult tube = straight_tube(14);
  ASSERT_FALSE(tube.tube.indices.empty());
  const Combined c = combine(tube.tube, tube.tunnel);
  const std::vector<bool> solid_dirty = dirty_between(tube.tube, {2, 10});
  const std::vector<bool> cut_dirty(tube.tunnel.triangle_count(), false);
  const auto spans = find_spans(tube.tube, tube.tunnel, c, solid_dirty, cut_dirty, 1);
  ASSERT_TRUE(spans.has_value());
  ASSERT_EQ(spans->span_count, 2u);
  for (std::size_t t = 0; t < tube.tube.triangle_count(); ++t) {
    const auto [lo, hi] = stations(tube.tube, t);
    const std::int32_t expected = lo >= 1 && hi <= 4 ? 0 : lo >= 9 && hi <= 12 ? 1 : -1;
    EXPECT_EQ(spans->solid_span[t], expected) << "triangle " << t;
  }
  // Margins wide enough to make the two intervals touch merge them into one span.
  const auto merged = find_spans(tube.tube, tube.tunnel, c, solid_dirty, cut_dirty, 4);
  ASSERT_TRUE(merged.has_value());
  EXPECT_EQ(merged->span_count, 1u);
}

TEST(BooleanLocalise, EachTriangleFindsItsSpanAmongManyAlongOneTube) {
  // Five dirty places along one tube: the spans are searched by station, so a triangle before
  // the first, between two, inside each and after the last must each find the right answer.
  const SweepResult tube = straight_tube(52);
  ASSERT_FALSE(tube.tube.indices.empty());
  const Combined c = combine(tube.tube, tube.tunnel);
  const std::vector<std::uint32_t> dirty_at = {4, 14, 24, 34, 44};  // dirty from s to s + 1
  const std::vector<bool> solid_dirty = dirty_between(tube.tube, dirty_at);
  const std::vector<bool> cut_dirty(tube.tunnel.triangle_count(), false);
  const auto spans = find_spans(tube.tube, tube.tunnel, c, solid_dirty, cut_dirty, 2);
  ASSERT_TRUE(spans.has_value());
  ASSERT_EQ(spans->span_count, 5u);
  std::vector<std::size_t> per_span(5, 0);
  std::size_t outside = 0;
  for (std::size_t t = 0; t < tube.tube.triangle_count(); ++t) {
    const auto [lo, hi] = stations(tube.tube, t);
    std::int32_t expected = -1;
    for (std::int32_t k = 0; k < 5; ++k)
      if (lo + 2 >= dirty_at[k] && hi <= dirty_at[k] + 3) expected = k;  // widened by 2
    EXPECT_EQ(spans->solid_span[t], expected)
        << "triangle " << t << " stations " << lo << "-" << hi;
    if (expected < 0)
      ++outside;
    else
      ++per_span[static_cast<std::size_t>(expected)];
  }
  EXPECT_GT(outside, 0u);
  for (std::size_t n : per_span) EXPECT_GT(n, 0u);
}

TEST(BooleanLocalise, EachDirtyTriangleWidensByItsOwnMargin) {
  // Two dirty places: the first without a margin, the second widened by 3. Each span spans its
  // own margin, and reports the widest margin of its dirty triangles.
  const SweepResult tube = straight_tube(30);
  ASSERT_FALSE(tube.tube.indices.empty());
  const Combined c = combine(tube.tube, tube.tunnel);
  const auto stations_found = find_stations(tube.tube, tube.tunnel, c);
  ASSERT_TRUE(stations_found.has_value());
  const std::vector<bool> solid_dirty = dirty_between(tube.tube, {5, 20});
  const std::vector<bool> cut_dirty(tube.tunnel.triangle_count(), false);
  const auto spans = find_spans(tube.tube, tube.tunnel, c, *stations_found, solid_dirty, cut_dirty,
                                [&](bool is_cut, std::size_t t) -> std::uint32_t {
                                  EXPECT_FALSE(is_cut);
                                  return stations(tube.tube, t).first < 10 ? 0 : 3;
                                });
  ASSERT_TRUE(spans.has_value());
  ASSERT_EQ(spans->span_count, 2u);
  EXPECT_EQ(spans->margins, (std::vector<std::uint32_t>{0, 3}));
  for (std::size_t t = 0; t < tube.tube.triangle_count(); ++t) {
    const auto [lo, hi] = stations(tube.tube, t);
    const std::int32_t expected = lo >= 5 && hi <= 6 ? 0 : lo >= 17 && hi <= 24 ? 1 : -1;
    EXPECT_EQ(spans->solid_span[t], expected) << "triangle " << t;
  }
}

TEST(BooleanLocalise, SectionsThatDisagreeAtAWeldedPointGiveNoSpans) {
  SweepResult tube = straight_tube(6);
  ASSERT_FALSE(tube.tube.indices.empty());
  // The tunnel's wall shares the tube's inner wall positions: give one of them another station.
  tube.tunnel.sections[0] += 3;
  const Combined c = combine(tube.tube, tube.tunnel);
  const std::vector<bool> solid_dirty(tube.tube.triangle_count(), true);
  const std::vector<bool> cut_dirty(tube.tunnel.triangle_count(), false);
  EXPECT_FALSE(find_spans(tube.tube, tube.tunnel, c, solid_dirty, cut_dirty, 1).has_value());
}

// A unit cube without its top face (z = 1), outward: ten triangles on the eight corners.
Soup open_box() {
  Soup s;
  for (int i = 0; i < 8; ++i) {
    s.points.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
    s.keys.push_back(static_cast<std::uint32_t>(i));
  }
  s.triangles = {{0, 2, 1}, {1, 2, 3},  // bottom, facing -z
                 {0, 1, 5}, {0, 5, 4},  // y = 0, facing -y
                 {2, 6, 7}, {2, 7, 3},  // y = 1, facing +y
                 {0, 4, 6}, {0, 6, 2},  // x = 0, facing -x
                 {1, 3, 7}, {1, 7, 5}};  // x = 1, facing +x
  s.origins.assign(s.triangles.size(), 0);
  s.spans.assign(s.triangles.size(), 0);
  return s;
}

TEST(BooleanLocalise, ACapClosesTheOpenBoxWithAnApexOutsideForABulge) {
  for (const bool is_bulge : {true, false}) {
    Soup box = open_box();
    EdgeTable table;
    ASSERT_NE(manifold_problem(box.triangles, 8, table), "");  // open before
    std::uint32_t next_key = 100;
    const auto closed = close_with_caps(box, is_bulge, next_key);
    ASSERT_TRUE(closed.has_value());
    EXPECT_EQ(closed->size(), 4u);  // the top square's four edges
    EXPECT_EQ(next_key, 101u);
    ASSERT_EQ(box.points.size(), 9u);
    EXPECT_EQ(box.keys.back(), 100u);
    EXPECT_EQ(manifold_problem(box.triangles, 9, table), "") << "closed and oriented after";
    EXPECT_EQ(std::count(box.origins.begin(), box.origins.end(), kCapOrigin), 4);
    const Point& apex = box.points.back();
    EXPECT_DOUBLE_EQ(apex.x(), 0.5);
    EXPECT_DOUBLE_EQ(apex.y(), 0.5);
    if (is_bulge) EXPECT_GT(apex.z(), 1.0);
    else EXPECT_LT(apex.z(), 1.0);
  }
}

TEST(BooleanLocalise, ABorderThatIsNotASimpleLoopGetsNoCap) {
  Soup bow;  // two triangles touching at point 0 only: two border edges leave it
  for (const auto& p : {Point(0, 0, 0), Point(1, 0, 0), Point(1, 1, 0), Point(-1, 0, 0),
                        Point(-1, -1, 0)}) {
    bow.points.push_back(p);
    bow.keys.push_back(static_cast<std::uint32_t>(bow.keys.size()));
  }
  bow.triangles = {{0, 1, 2}, {0, 3, 4}};
  bow.origins = {0, 0};
  bow.spans = {0, 0};
  std::uint32_t next_key = 10;
  EXPECT_FALSE(close_with_caps(bow, true, next_key).has_value());
}

// Appends a triangle on three new points (keys from 200 up) to `soup`, in `span`.
void add_triangle(Soup& soup, const Point& a, const Point& b, const Point& c, std::int32_t span) {
  const auto first = static_cast<std::uint32_t>(soup.points.size());
  for (const Point& p : {a, b, c}) {
    soup.points.push_back(p);
    soup.keys.push_back(200 + static_cast<std::uint32_t>(soup.keys.size()));
  }
  soup.triangles.push_back({first, first + 1, first + 2});
  soup.origins.push_back(0);
  soup.spans.push_back(span);
}

TEST(BooleanLocalise, OnlyTheSpanOfACapThatATriangleCrossesIsReported) {
  Soup hull = open_box();
  hull.spans.assign(hull.triangles.size(), 3);  // the box is span 3; its cap takes that span
  std::uint32_t next_key = 100;
  ASSERT_TRUE(close_with_caps(hull, true, next_key).has_value());
  Soup cut;  // a triangle well inside the box (span 5), then one piercing the cap (span 7)
  add_triangle(cut, Point(0.4, 0.4, 0.2), Point(0.6, 0.4, 0.2), Point(0.5, 0.6, 0.2), 5);
  EXPECT_TRUE(spans_with_touching_caps(hull, cut).empty());
  add_triangle(cut, Point(0.45, 0.45, 0.9), Point(0.55, 0.45, 0.9), Point(0.5, 0.5, 1.6), 7);
  // The cap's span widens; the triangle that crosses it is no cap, and its span stays.
  EXPECT_EQ(spans_with_touching_caps(hull, cut), std::vector<std::int32_t>{3});
  // On a later try, with only some spans changed: a change near the box (span 7, which
  // crosses it) tests the box's cap; a change far away (span 6, a triangle at 100 cm) tests
  // only the caps it can reach, none, and the box's cap is taken to be as clear as before.
  add_triangle(cut, Point(100, 100, 100), Point(101, 100, 100), Point(100, 101, 100), 6);
  std::vector<char> changed(8, 0);
  changed[7] = 1;
  EXPECT_EQ(spans_with_touching_caps(hull, cut, &changed), std::vector<std::int32_t>{3});
  changed[7] = 0;
  changed[6] = 1;
  EXPECT_TRUE(spans_with_touching_caps(hull, cut, &changed).empty());
}

TEST(BooleanLocalise, ASpanIsCleanUnlessItsDirtyTrianglesMeetOrACapIsFlat) {
  // Input triangles 0 and 1 (origins 0 and 4) pierce each other; triangle 2 (origin 8) lies
  // apart; then a cap. Only triangles whose origin is dirty are tested against each other.
  Soup span;
  for (const auto& p : {Point(0, 0, 0), Point(1, 0, 0), Point(0, 1, 0), Point(0.2, 0.2, -1),
                        Point(0.2, 0.2, 1), Point(0.3, 0.1, 0), Point(5, 5, 5), Point(6, 5, 5),
                        Point(5, 6, 5), Point(5, 5, 6)}) {
    span.points.push_back(p);
    span.keys.push_back(static_cast<std::uint32_t>(span.keys.size()));
  }
  span.triangles = {{0, 1, 2}, {3, 4, 5}, {6, 7, 8}, {6, 8, 9}};
  span.origins = {0, 4, 8, kCapOrigin};
  span.spans = {0, 0, 0, 0};
  auto all = [](std::int64_t) { return true; };
  auto none = [](std::int64_t) { return false; };
  auto one = [](std::int64_t o) { return o == 0 || o == 8; };
  EXPECT_FALSE(is_clean_span(span, all));
  EXPECT_FALSE(is_clean_span(span, [](std::int64_t o) { return o == 0 || o == 4; }));
  // Pairs with a triangle that touches nothing in the input are not tested (find_dirty said so).
  EXPECT_TRUE(is_clean_span(span, none));
  EXPECT_TRUE(is_clean_span(span, one));
  // A flat cap is never clean.
  span.points[9] = Point(5, 7, 5);  // 6, 8 and 9 on one line
  EXPECT_FALSE(is_clean_span(span, none));
}

TEST(BooleanLocalise, SpansWithOverlappingBoxesShareAClusterAndSplitOnTheirOwnNumbering) {
  Soup hull;
  auto add = [&](Point a, Point b, Point p, std::int32_t span) {
    const auto base = static_cast<std::uint32_t>(hull.points.size());
    for (const Point& q : {a, b, p}) {
      hull.points.push_back(q);
      hull.keys.push_back(1000 + static_cast<std::uint32_t>(hull.keys.size()));
    }
    hull.triangles.push_back({base, base + 1, base + 2});
    hull.origins.push_back(span);
    hull.spans.push_back(span);
  };
  add({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 0);
  add({100, 0, 0}, {101, 0, 0}, {100, 1, 0}, 1);  // far from the others
  add({0.5, 0.5, -1}, {0.5, 0.5, 1}, {2, 2, 0}, 2);  // its box overlaps span 0's
  const Soup cut;
  const auto cluster = cluster_spans(hull, cut, 3);
  EXPECT_EQ(cluster, (std::vector<std::int32_t>{0, 1, 0}));
  std::vector<Soup> parts;
  split_by_cluster(hull, cluster, parts);
  ASSERT_EQ(parts.size(), 2u);
  EXPECT_EQ(parts[0].triangles, (std::vector<Tri>{{0, 1, 2}, {3, 4, 5}}));
  EXPECT_EQ(parts[0].spans, (std::vector<std::int32_t>{0, 2}));
  EXPECT_EQ(parts[0].keys, (std::vector<std::uint32_t>{1000, 1001, 1002, 1006, 1007, 1008}));
  EXPECT_EQ(parts[1].triangles, (std::vector<Tri>{{0, 1, 2}}));
  EXPECT_EQ(parts[1].points.size(), 3u);
  EXPECT_EQ(parts[1].keys.front(), 1003u);
}

}  // namespace
}  // namespace grotto::kernels::boolean_stages
