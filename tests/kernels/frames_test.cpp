#include "nodes/kernels/frames.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include <glm/geometric.hpp>

#include "nodes/kernels/spline.hpp"

using grotto::kernels::rotation_minimising_frames;

namespace {

constexpr double kPi = std::numbers::pi;

struct Polyline {
  std::vector<glm::dvec3> positions;
  std::vector<glm::dvec3> tangents;
};

glm::dvec3 axis(const glm::quat& q, int local_axis) {
  glm::vec3 local(0.0f);
  local[local_axis] = 1.0f;
  return glm::dvec3(q * local);
}
glm::dvec3 normal_of(const glm::quat& q) { return axis(q, 0); }
glm::dvec3 binormal_of(const glm::quat& q) { return axis(q, 1); }
glm::dvec3 tangent_of(const glm::quat& q) { return axis(q, 2); }

double angle_between(const glm::dvec3& a, const glm::dvec3& b) {
  return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

// A vertical loop-de-loop: travels along +X, climbs, goes over the top upside down and comes
// back down, drifting sideways in Z by `drift` cm per radian. The tangent is (nearly) vertical
// twice, where any frame built from a world up vector flips.
Polyline loop_de_loop(int n, double radius, double drift) {
  Polyline p;
  for (int i = 0; i <= n; ++i) {
    const double a = 2.0 * kPi * i / n;
    p.positions.emplace_back(radius * std::sin(a), radius * (1.0 - std::cos(a)), drift * a);
    p.tangents.push_back(
        glm::normalize(glm::dvec3(radius * std::cos(a), radius * std::sin(a), drift)));
  }
  return p;
}

// A helix about the vertical axis: constant curvature and torsion, so the exact rotation-
// minimising frame is known (it turns against the Frenet frame at the torsion rate).
Polyline helix(int n, double turns, double radius, double rise_per_radian) {
  Polyline p;
  for (int i = 0; i <= n; ++i) {
    const double a = 2.0 * kPi * turns * i / n;
    p.positions.emplace_back(radius * std::cos(a), rise_per_radian * a, radius * std::sin(a));
    p.tangents.push_back(
        glm::normalize(glm::dvec3(-radius * std::sin(a), rise_per_radian, radius * std::cos(a))));
  }
  return p;
}

::testing::AssertionResult orthonormal_and_on_tangent(const std::vector<glm::quat>& frames,
                                                      const Polyline& p) {
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const double q_len = glm::length(frames[i]);
    const double along = glm::dot(normal_of(frames[i]), p.tangents[i]);
    const double off = glm::length(tangent_of(frames[i]) - p.tangents[i]);
    if (std::abs(q_len - 1.0) > 1e-6 || std::abs(along) > 1e-5 || off > 1e-5) {
      return ::testing::AssertionFailure() << "frame " << i << ": |q| = " << q_len
                                           << ", N.T = " << along << ", |Z - T| = " << off;
    }
  }
  return ::testing::AssertionSuccess();
}

// The normal may turn between samples by no more than the tangent does (a rotation-minimising
// frame only turns to follow the tangent), and never by a flip.
::testing::AssertionResult continuous(const std::vector<glm::quat>& frames, const Polyline& p) {
  for (std::size_t i = 1; i < frames.size(); ++i) {
    const double normal_turn = angle_between(normal_of(frames[i - 1]), normal_of(frames[i]));
    const double tangent_turn = angle_between(p.tangents[i - 1], p.tangents[i]);
    if (normal_turn > tangent_turn * 1.01 + 1e-5) {
      return ::testing::AssertionFailure()
             << "normal turns " << normal_turn << " rad between " << i - 1 << " and " << i
             << ", the tangent only " << tangent_turn;
    }
  }
  return ::testing::AssertionSuccess();
}

}  // namespace

TEST(Frames, FirstNormalIsTheInitialNormalMadeOrthogonal) {
  // The initial normal leans 45 degrees into the tangent: it must be projected, not used.
  const Polyline p{{{0, 0, 0}, {1, 0, 0}}, {{1, 0, 0}, {1, 0, 0}}};
  const auto frames = rotation_minimising_frames(p.positions, p.tangents, {1, -1, 0});
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_NEAR(glm::length(normal_of(frames[0]) - glm::dvec3(0, -1, 0)), 0.0, 1e-6);
  EXPECT_NEAR(glm::length(binormal_of(frames[0]) - glm::dvec3(0, 0, -1)), 0.0, 1e-6);
  EXPECT_TRUE(orthonormal_and_on_tangent(frames, p));
}

TEST(Frames, StraightVerticalStretchDoesNotSpin) {
  // The curve starts straight up, parallel to the initial normal: any perpendicular is chosen,
  // and from then on the frame must stay exactly where it is.
  Polyline p;
  for (int i = 0; i < 50; ++i) {
    p.positions.emplace_back(0, 10.0 * i, 0);
    p.tangents.emplace_back(0, 1, 0);
  }
  const auto frames = rotation_minimising_frames(p.positions, p.tangents, {0, -1, 0});
  EXPECT_TRUE(orthonormal_and_on_tangent(frames, p));
  for (std::size_t i = 1; i < frames.size(); ++i) {
    EXPECT_LT(glm::length(normal_of(frames[i]) - normal_of(frames[0])), 1e-6) << "frame " << i;
  }
}

TEST(Frames, VerticalLoopDeLoopHasNoFlip) {
  // Planar: the exact frame keeps its binormal on the loop's axis the whole way round,
  // including upside down over the top, and closes up after the full loop.
  const Polyline p = loop_de_loop(400, 500.0, 0.0);
  const auto frames = rotation_minimising_frames(p.positions, p.tangents, {0, -1, 0});
  ASSERT_EQ(frames.size(), p.positions.size());
  EXPECT_TRUE(orthonormal_and_on_tangent(frames, p));
  EXPECT_TRUE(continuous(frames, p));
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_LT(binormal_of(frames[i]).z, -0.99999) << "frame " << i;  // +X cross -Y
  }
  EXPECT_GT(glm::dot(normal_of(frames.front()), normal_of(frames.back())), 0.99999);
}

TEST(Frames, DriftingLoopDeLoopTwistsOnlyByItsTorsion) {
  // With a sideways drift the loop is a helix about Z (radius R, rise d per radian): after one
  // loop the normal has turned by exactly 2 pi d / sqrt(R^2 + d^2), smoothly, never flipping.
  const double r = 500.0, d = 20.0;
  const Polyline p = loop_de_loop(400, r, d);
  const auto frames = rotation_minimising_frames(p.positions, p.tangents, {0, -1, 0});
  EXPECT_TRUE(orthonormal_and_on_tangent(frames, p));
  EXPECT_TRUE(continuous(frames, p));
  EXPECT_NEAR(angle_between(normal_of(frames.front()), normal_of(frames.back())),
              2.0 * kPi * d / std::sqrt(r * r + d * d), 1e-5);
}

TEST(Frames, HelixTwistMatchesTheTorsion) {
  // One turn of radius 200, rising 60 cm per radian along +Y while turning from +X to +Z: a
  // left-handed screw, torsion tau = -c / (r^2 + c^2). Relative to the Frenet frame the RMF
  // normal turns at -tau, by 2 pi c / sqrt(r^2 + c^2) over the turn.
  const double r = 200.0, c = 60.0;
  const Polyline p = helix(256, 1.0, r, c);
  const auto frames = rotation_minimising_frames(p.positions, p.tangents, {0, -1, 0});
  EXPECT_TRUE(orthonormal_and_on_tangent(frames, p));
  EXPECT_TRUE(continuous(frames, p));
  double turned = 0.0;
  double previous = 0.0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const double a = 2.0 * kPi * static_cast<double>(i) / 256.0;
    const glm::dvec3 frenet_normal(-std::cos(a), 0.0, -std::sin(a));
    const glm::dvec3 frenet_binormal = glm::cross(p.tangents[i], frenet_normal);
    const glm::dvec3 n = normal_of(frames[i]);
    const double phi = std::atan2(glm::dot(n, frenet_binormal), glm::dot(n, frenet_normal));
    if (i > 0) turned += std::remainder(phi - previous, 2.0 * kPi);
    previous = phi;
  }
  EXPECT_NEAR(turned, 2.0 * kPi * c / std::sqrt(r * r + c * c), 1e-6);
}

TEST(Frames, CoincidentPositionsKeepThePreviousFrame) {
  // A repeated sample has no chord to reflect in; the frame must neither jump nor go NaN.
  const Polyline p{{{0, 0, 0}, {10, 0, 0}, {10, 0, 0}, {20, 0, 0}},
                   {{1, 0, 0}, {1, 0, 0}, {1, 0, 0}, {1, 0, 0}}};
  const auto frames = rotation_minimising_frames(p.positions, p.tangents, {0, -1, 0});
  EXPECT_TRUE(orthonormal_and_on_tangent(frames, p));
  for (const glm::quat& q : frames) {
    EXPECT_LT(glm::length(normal_of(q) - glm::dvec3(0, -1, 0)), 1e-6);
  }
}

TEST(Frames, ConsecutiveQuaternionsShareAHemisphere) {
  // Three helix turns: quat_cast picks signs freely, so some frames would flip sign.
  const Polyline p = helix(100, 3.0, 100.0, 10.0);
  const auto frames = rotation_minimising_frames(p.positions, p.tangents, {0, -1, 0});
  for (std::size_t i = 1; i < frames.size(); ++i) {
    EXPECT_GT(glm::dot(frames[i - 1], frames[i]), 0.0f) << "frame " << i;
  }
}

TEST(Frames, SplineThroughAVerticalShaftStaysContinuous) {
  // Horizontal, then straight up a 10 m shaft, then horizontal again at the top: the tangent
  // passes through +Y, parallel to the up vector the first normal came from.
  grotto::kernels::SplineParams params;
  for (const glm::dvec3& pos :
       {glm::dvec3(0, 0, 0), glm::dvec3(400, 0, 0), glm::dvec3(500, 100, 0),
        glm::dvec3(500, 900, 0), glm::dvec3(600, 1000, 0), glm::dvec3(1000, 1000, 200)}) {
    params.points.push_back({pos, std::nullopt, 1.0});
  }
  params.subdivisions = 32;
  const auto result = grotto::kernels::sample_spline(params);
  ASSERT_TRUE(result.ok());
  const auto& q = result.value().rotations;
  Polyline p;
  for (const glm::quat& f : q) p.tangents.push_back(tangent_of(f));
  for (std::size_t i = 1; i < q.size(); ++i) {
    const double turn = angle_between(normal_of(q[i - 1]), normal_of(q[i]));
    EXPECT_LT(turn, angle_between(p.tangents[i - 1], p.tangents[i]) * 1.05 + 1e-4)
        << "sample " << i;
    EXPECT_NEAR(glm::dot(normal_of(q[i]), tangent_of(q[i])), 0.0, 1e-5);
  }
}
