#include "nodes/kernels/spline.hpp"

#include <gtest/gtest.h>

#include <climits>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

using grotto::kernels::ControlPoint;
using grotto::kernels::Curve;
using grotto::kernels::KernelErrc;
using grotto::kernels::SplineParams;
using grotto::kernels::TangentMode;

namespace {

const glm::dvec3 kP0(1.0, 2.0, 3.0);
const glm::dvec3 kT0(4.0, 0.0, -2.0);
const glm::dvec3 kP1(7.0, -1.0, 5.0);
const glm::dvec3 kT1(0.0, 3.0, 1.0);

void expect_near(const glm::dvec3& actual, const glm::dvec3& expected, double tolerance) {
  EXPECT_NEAR(actual.x, expected.x, tolerance);
  EXPECT_NEAR(actual.y, expected.y, tolerance);
  EXPECT_NEAR(actual.z, expected.z, tolerance);
}

std::vector<ControlPoint> points_at(const std::vector<glm::dvec3>& positions) {
  std::vector<ControlPoint> points;
  for (const glm::dvec3& p : positions) points.push_back(ControlPoint{p, std::nullopt, 1.0});
  return points;
}

glm::dvec3 rotated(const glm::quat& q, const glm::vec3& local) { return glm::dvec3(q * local); }

}  // namespace

TEST(HermiteBasis, InterpolatesTheEndpoints) {
  // Non-zero tangents pull the curve away from the chord: only exact basis values at the
  // ends still land on the points.
  EXPECT_EQ(grotto::kernels::hermite_point(kP0, kT0, kP1, kT1, 0.0), kP0);
  EXPECT_EQ(grotto::kernels::hermite_point(kP0, kT0, kP1, kT1, 1.0), kP1);
}

TEST(HermiteBasis, DerivativeAtTheEndsIsTheTangent) {
  // Tangents of different lengths and directions at each end, none along the chord.
  EXPECT_EQ(grotto::kernels::hermite_derivative(kP0, kT0, kP1, kT1, 0.0), kT0);
  EXPECT_EQ(grotto::kernels::hermite_derivative(kP0, kT0, kP1, kT1, 1.0), kT1);
}

TEST(HermiteBasis, MidpointMatchesHandComputedWeights) {
  // Eq. (2) at t = 1/2: h00 = 1 - 3/4 + 1/4, h10 = 1/8 - 1/2 + 1/2, h01 = -1/4 + 3/4,
  // h11 = 1/8 - 1/4.
  const auto h = grotto::kernels::hermite_basis(0.5);
  EXPECT_DOUBLE_EQ(h.h00, 0.5);
  EXPECT_DOUBLE_EQ(h.h10, 0.125);
  EXPECT_DOUBLE_EQ(h.h01, 0.5);
  EXPECT_DOUBLE_EQ(h.h11, -0.125);
  // 0.5 (1,2,3) + 0.125 (4,0,-2) + 0.5 (7,-1,5) - 0.125 (0,3,1)
  expect_near(grotto::kernels::hermite_point(kP0, kT0, kP1, kT1, 0.5),
              glm::dvec3(4.5, 0.125, 3.625), 1e-12);
}

TEST(HermiteBasis, PositionWeightsAreAPartitionOfUnity) {
  // Checked on a fine grid including both ends, where rounding in h00 and h01 is worst.
  for (int i = 0; i <= 64; ++i) {
    const double t = i / 64.0;
    const auto h = grotto::kernels::hermite_basis(t);
    EXPECT_NEAR(h.h00 + h.h01, 1.0, 1e-15) << "t = " << t;
    // Translating both points translates the curve: the tangent weights carry no position.
    const glm::dvec3 shift(10.0, -20.0, 30.0);
    expect_near(grotto::kernels::hermite_point(kP0 + shift, kT0, kP1 + shift, kT1, t),
                grotto::kernels::hermite_point(kP0, kT0, kP1, kT1, t) + shift, 1e-12);
  }
}

TEST(HermiteBasis, DerivativeMatchesFiniteDifferences) {
  // Interior t only (central differences), including the midpoint where h10' and h11' cross.
  const double h = 1e-6;
  for (double t : {0.1, 0.37, 0.5, 0.83}) {
    const glm::dvec3 numeric = (grotto::kernels::hermite_point(kP0, kT0, kP1, kT1, t + h) -
                                grotto::kernels::hermite_point(kP0, kT0, kP1, kT1, t - h)) /
                               (2 * h);
    expect_near(grotto::kernels::hermite_derivative(kP0, kT0, kP1, kT1, t), numeric, 1e-6);
  }
}

TEST(SplineTangents, CatmullRomUsesHalfTheNeighbourChordAndOneSidedEnds) {
  // Uneven spacing and a turn: each interior tangent differs from both adjacent chords.
  const auto points = points_at({{0, 0, 0}, {1, 0, 0}, {3, 2, 0}, {3, 5, 0}});
  const auto t = grotto::kernels::segment_tangents(points, TangentMode::kCatmullRom);
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[0].start, glm::dvec3(1, 0, 0));
  EXPECT_EQ(t[0].end, glm::dvec3(1.5, 1, 0));
  EXPECT_EQ(t[1].start, glm::dvec3(1.5, 1, 0));
  EXPECT_EQ(t[1].end, glm::dvec3(1, 2.5, 0));
  EXPECT_EQ(t[2].start, glm::dvec3(1, 2.5, 0));
  EXPECT_EQ(t[2].end, glm::dvec3(0, 3, 0));
}

TEST(SplineTangents, FiniteDifferenceScalesByEachSegmentsOwnChord) {
  // A right angle between a 1 cm and a 4 cm chord: the shared direction is the average of the
  // unit chords, and each side gets its own length so the short segment does not overshoot.
  const auto points = points_at({{0, 0, 0}, {1, 0, 0}, {1, 4, 0}});
  const auto t = grotto::kernels::segment_tangents(points, TangentMode::kFiniteDifference);
  ASSERT_EQ(t.size(), 2u);
  expect_near(t[0].start, {1, 0, 0}, 1e-15);
  expect_near(t[0].end, {0.5, 0.5, 0}, 1e-15);
  expect_near(t[1].start, {2, 2, 0}, 1e-15);
  expect_near(t[1].end, {0, 4, 0}, 1e-15);
}

TEST(SplineTangents, ExplicitTangentIsUsedOnBothSegments) {
  // The explicit tangent at the middle point is out of the curve's plane, so a derived one can
  // never equal it by accident.
  auto points = points_at({{0, 0, 0}, {2, 0, 0}, {4, 2, 0}});
  points[1].tangent = glm::dvec3(0, 0, 7);
  for (TangentMode mode : {TangentMode::kCatmullRom, TangentMode::kFiniteDifference}) {
    const auto t = grotto::kernels::segment_tangents(points, mode);
    EXPECT_EQ(t[0].end, glm::dvec3(0, 0, 7));
    EXPECT_EQ(t[1].start, glm::dvec3(0, 0, 7));
  }
  const auto t = grotto::kernels::segment_tangents(points, TangentMode::kCatmullRom);
  EXPECT_EQ(t[0].start, glm::dvec3(2, 0, 0));
  EXPECT_EQ(t[1].end, glm::dvec3(2, 2, 0));
}

TEST(Spline, SampleCountIsSegmentsTimesSubdivisionsPlusOne) {
  // Three segments of different lengths that turn in all three axes: the sample index to
  // segment mapping and the final t = 1 sample are where off-by-ones hide.
  SplineParams params;
  params.points = points_at({{0, 0, 0}, {100, 0, 0}, {200, 50, 0}, {250, 50, 80}});
  params.subdivisions = 5;
  const auto result = grotto::kernels::sample_spline(params);
  ASSERT_TRUE(result.ok()) << result.error().message;
  const Curve& c = result.value();
  ASSERT_EQ(c.positions.size(), 16u);
  EXPECT_EQ(c.rotations.size(), 16u);
  EXPECT_EQ(c.scales.size(), 16u);
  EXPECT_EQ(c.arc_lengths.size(), 16u);
  // Samples at t = 0 of each segment and the final t = 1 are exactly the control points.
  for (std::size_t k = 0; k < params.points.size(); ++k) {
    EXPECT_EQ(c.positions[5 * k], glm::vec3(params.points[k].position)) << "point " << k;
  }
  EXPECT_EQ(c.arc_lengths.front(), 0.0f);
  for (std::size_t i = 1; i < c.arc_lengths.size(); ++i) {
    const float chord = glm::length(c.positions[i] - c.positions[i - 1]);
    EXPECT_NEAR(c.arc_lengths[i] - c.arc_lengths[i - 1], chord, 1e-3f) << "sample " << i;
    EXPECT_GT(c.arc_lengths[i], c.arc_lengths[i - 1]);
  }
}

TEST(Spline, SubdivisionOneGivesOneSamplePerControlPoint) {
  // The smallest spline: every sample is a segment start or the final point.
  SplineParams params;
  params.points = points_at({{0, 0, 0}, {10, 0, 0}});
  params.subdivisions = 1;
  const auto result = grotto::kernels::sample_spline(params);
  ASSERT_TRUE(result.ok());
  ASSERT_EQ(result.value().positions.size(), 2u);
  EXPECT_EQ(result.value().positions[1], glm::vec3(10, 0, 0));
  EXPECT_FLOAT_EQ(result.value().arc_lengths[1], 10.0f);
}

TEST(Spline, RadiusScaleInterpolatesWithSmoothstep) {
  // The scale rises then falls below its start, so a linear or one-sided blend shows.
  SplineParams params;
  params.points = points_at({{0, 0, 0}, {100, 0, 0}, {200, 0, 0}});
  params.points[0].radius_scale = 1.0;
  params.points[1].radius_scale = 3.0;
  params.points[2].radius_scale = 0.5;
  params.subdivisions = 4;
  const auto result = grotto::kernels::sample_spline(params);
  ASSERT_TRUE(result.ok());
  const auto& s = result.value().scales;
  ASSERT_EQ(s.size(), 9u);
  EXPECT_EQ(s[0], 1.0f);
  EXPECT_EQ(s[4], 3.0f);
  EXPECT_EQ(s[8], 0.5f);
  EXPECT_FLOAT_EQ(s[2], 2.0f);  // h01(1/2) = 1/2
  EXPECT_FLOAT_EQ(s[1], 1.0f + 2.0f * 0.15625f);  // h01(1/4) = 5/32
  EXPECT_FLOAT_EQ(s[6], 3.0f - 2.5f * 0.5f);
}

TEST(Spline, SampleFramesFollowTheAnalyticTangent) {
  // Uneven, non-planar segments: chord directions differ from the true tangent.
  SplineParams params;
  params.points = points_at({{0, 0, 0}, {300, 100, 0}, {500, 400, 200}});
  params.subdivisions = 8;
  const auto result = grotto::kernels::sample_spline(params);
  ASSERT_TRUE(result.ok());
  const auto tangents = grotto::kernels::segment_tangents(params.points, TangentMode::kCatmullRom);
  const Curve& c = result.value();
  for (std::size_t i = 0; i < c.positions.size(); ++i) {
    const std::size_t k = std::min<std::size_t>(i / 8, 1);
    const double t = (i - 8.0 * k) / 8.0;
    const glm::dvec3 expected = glm::normalize(
        grotto::kernels::hermite_derivative(params.points[k].position, tangents[k].start,
                                            params.points[k + 1].position, tangents[k].end, t));
    expect_near(rotated(c.rotations[i], {0, 0, 1}), expected, 1e-5);
  }
}

TEST(Spline, FirstNormalPointsDownSoTheSeamIsOnTheFloor) {
  // The first tangent climbs at 45 degrees: the normal is -up made orthogonal to it.
  SplineParams params;
  params.points = points_at({{0, 0, 0}, {100, 100, 0}});
  const auto result = grotto::kernels::sample_spline(params);
  ASSERT_TRUE(result.ok());
  const double r = std::sqrt(0.5);
  expect_near(rotated(result.value().rotations[0], {1, 0, 0}), {r, -r, 0}, 1e-6);
}

TEST(Spline, CuspFallsBackToTheChordDirection) {
  // Explicit tangents 3 at both ends of a unit segment give x(t) = 4t^3 - 6t^2 + 3t, whose
  // derivative 3 (2t - 1)^2 vanishes exactly at the middle sample.
  SplineParams params;
  params.points = points_at({{0, 0, 0}, {1, 0, 0}});
  params.points[0].tangent = glm::dvec3(3, 0, 0);
  params.points[1].tangent = glm::dvec3(3, 0, 0);
  params.subdivisions = 2;
  const auto result = grotto::kernels::sample_spline(params);
  ASSERT_TRUE(result.ok());
  const glm::quat q = result.value().rotations[1];
  EXPECT_NEAR(glm::length(q), 1.0f, 1e-6f);
  expect_near(rotated(q, {0, 0, 1}), {1, 0, 0}, 1e-6);
}

namespace {

struct BadSpline {
  const char* why;
  SplineParams params;
  KernelErrc code;
  std::string field;
};

SplineParams three_points() {
  SplineParams p;
  p.points = points_at({{0, 0, 0}, {100, 0, 0}, {200, 100, 0}});
  p.subdivisions = 4;
  return p;
}

std::vector<BadSpline> bad_splines() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<BadSpline> cases;
  const auto add = [&](const char* why, KernelErrc code, std::string field, auto edit) {
    SplineParams p = three_points();
    edit(p);
    cases.push_back({why, p, code, std::move(field)});
  };
  const auto invalid = KernelErrc::kInvalidInput;
  add("one point", invalid, "points", [](SplineParams& p) { p.points.resize(1); });
  add("no points", invalid, "points", [](SplineParams& p) { p.points.clear(); });
  add("nan position", invalid, "points[1].position",
      [&](SplineParams& p) { p.points[1].position.y = nan; });
  add("infinite position", invalid, "points[2].position",
      [&](SplineParams& p) { p.points[2].position.z = inf; });
  add("position beyond float range", invalid, "points[0].position",
      [&](SplineParams& p) { p.points[0].position.x = 1e300; });
  add("coincident points", invalid, "points[2].position",
      [](SplineParams& p) { p.points[2].position = p.points[1].position; });
  add("points a rounding error apart", invalid, "points[1].position", [](SplineParams& p) {
    p.points[1].position = p.points[0].position + glm::dvec3(0, 1e-300, 0);
  });
  add("zero tangent", invalid, "points[0].tangent",
      [](SplineParams& p) { p.points[0].tangent = glm::dvec3(0.0); });
  add("nan tangent", invalid, "points[1].tangent",
      [&](SplineParams& p) { p.points[1].tangent = glm::dvec3(1, nan, 0); });
  add("zero radius scale", invalid, "points[1].radius_scale",
      [](SplineParams& p) { p.points[1].radius_scale = 0.0; });
  add("negative radius scale", invalid, "points[2].radius_scale",
      [](SplineParams& p) { p.points[2].radius_scale = -1.0; });
  add("nan radius scale", invalid, "points[0].radius_scale",
      [&](SplineParams& p) { p.points[0].radius_scale = nan; });
  add("infinite radius scale", invalid, "points[0].radius_scale",
      [&](SplineParams& p) { p.points[0].radius_scale = inf; });
  add("zero subdivisions", invalid, "subdivisions", [](SplineParams& p) { p.subdivisions = 0; });
  add("negative subdivisions", invalid, "subdivisions",
      [](SplineParams& p) { p.subdivisions = -3; });
  add("zero up", invalid, "up", [](SplineParams& p) { p.up = glm::dvec3(0.0); });
  add("one sample over the limit", KernelErrc::kTooLarge, "subdivisions",
      [](SplineParams& p) { p.max_sample_count = 8; });  // needs 2 * 4 + 1 = 9
  add("limit of zero", KernelErrc::kTooLarge, "subdivisions",
      [](SplineParams& p) { p.max_sample_count = 0; });
  // INT_MAX subdivisions over 2 segments would need 4 billion samples (about 200 GB).
  add("huge subdivisions", KernelErrc::kTooLarge, "subdivisions",
      [](SplineParams& p) { p.subdivisions = INT_MAX; });
  add("one sample over a limit in the billions", KernelErrc::kTooLarge, "subdivisions",
      [](SplineParams& p) {
        p.points.push_back(ControlPoint{{300, 100, 0}, std::nullopt, 1.0});
        p.subdivisions = INT_MAX;
        p.max_sample_count = std::size_t{3} * INT_MAX;  // needs 3 * INT_MAX + 1
      });
  return cases;
}

}  // namespace

TEST(Spline, EveryBadInputNamesItsField) {
  // One case per rule, each breaking a different point or field of an otherwise valid spline.
  for (const BadSpline& bad : bad_splines()) {
    const auto result = grotto::kernels::sample_spline(bad.params);
    ASSERT_FALSE(result.ok()) << bad.why;
    EXPECT_EQ(result.error().code, bad.code) << bad.why;
    EXPECT_EQ(result.error().field, bad.field) << bad.why;
    EXPECT_FALSE(result.error().message.empty()) << bad.why;
    const auto checked = grotto::kernels::check_spline_params(bad.params);
    ASSERT_TRUE(checked.has_value()) << bad.why;
    EXPECT_EQ(checked->field, bad.field) << bad.why;
  }
}

TEST(Spline, CoincidentPointsMessageNamesBothPoints) {
  // The designer has to find both points: the message must name them, 0-based.
  SplineParams p = three_points();
  p.points[2].position = p.points[1].position;
  const auto result = grotto::kernels::sample_spline(p);
  ASSERT_FALSE(result.ok());
  EXPECT_NE(result.error().message.find("points[1]"), std::string::npos) << result.error().message;
  EXPECT_NE(result.error().message.find("points[2]"), std::string::npos) << result.error().message;
}

TEST(Spline, ExactSampleLimitIsAccepted) {
  // The budget boundary itself: 2 segments x 4 + 1 = 9 samples against a limit of 9.
  SplineParams p = three_points();
  p.max_sample_count = 9;
  const auto result = grotto::kernels::sample_spline(p);
  ASSERT_TRUE(result.ok());
  EXPECT_EQ(result.value().positions.size(), 9u);
  EXPECT_FALSE(grotto::kernels::check_spline_params(p).has_value());
}

TEST(Spline, NearbyButDistinctPointsAreAccepted) {
  // 1 mm apart, 10 m from the origin: well above float resolution, so not a coincidence.
  // Evenly spaced, so the curve does not overshoot and turn back (a cusp, refused below).
  SplineParams p;
  p.points = points_at({{1000, 0, 0}, {1000.1, 0, 0}, {1000.2, 0, 0}});
  EXPECT_TRUE(grotto::kernels::sample_spline(p).ok());
}

TEST(Spline, CurveThatTurnsBackOnItselfIsRefusedNamingThePoint) {
  // Issue 11: point 2 dragged to x = 65536 gives point 1 a Catmull-Rom tangent 20 times the
  // first segment, and the curve runs backwards between points 0 and 1 (a cusp): a tube swept
  // along it would turn inside out.
  SplineParams p;
  p.points = points_at({{0, 0, 0}, {1500, 0, 0}, {65536, 100, 800}, {3300, 200, 2400}});
  const auto result = grotto::kernels::sample_spline(p);
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().field, "points[1].position");
  EXPECT_NE(result.error().message.find("turns back"), std::string::npos);
}
