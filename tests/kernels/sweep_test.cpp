#include "nodes/kernels/sweep.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <climits>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include <glm/geometric.hpp>

#include "nodes/kernels/spline.hpp"
#include "tests/common/mesh_checks.hpp"

using grotto::kernels::Curve;
using grotto::kernels::KernelErrc;
using grotto::kernels::Mesh;
using grotto::kernels::SweepParams;
using grotto::kernels::SweepResult;
using grotto::tests::is_closed_manifold;
using grotto::tests::signed_volume;

namespace {

constexpr double kPi = std::numbers::pi;

// Samples along +Z with the identity frame (normal +X, binormal +Y), evenly spaced.
Curve straight_curve(std::size_t samples, float length) {
  Curve c;
  for (std::size_t i = 0; i < samples; ++i) {
    const float z = length * static_cast<float>(i) / static_cast<float>(samples - 1);
    c.positions.emplace_back(0.0f, 0.0f, z);
    c.rotations.emplace_back(1.0f, 0.0f, 0.0f, 0.0f);
    c.scales.push_back(1.0f);
    c.arc_lengths.push_back(z);
  }
  return c;
}

// A climbing S-bend with a loop-like turn and a radius that swells to 1.6 and shrinks to 0.7:
// rings tilt, scale and twist the way real caves do.
Curve curved_curve(int subdivisions = 12) {
  grotto::kernels::SplineParams p;
  p.points = {{{0, 0, 0}, std::nullopt, 1.0},
              {{800, 200, 0}, std::nullopt, 1.6},
              {{1200, 900, 600}, std::nullopt, 0.7},
              {{600, 1500, 1200}, std::nullopt, 1.0},
              {{-200, 1600, 1000}, std::nullopt, 1.2}};
  p.subdivisions = subdivisions;
  auto result = grotto::kernels::sample_spline(p);
  EXPECT_TRUE(result.ok());
  return std::move(result).value();
}

SweepResult sweep(const Curve& c, const SweepParams& p) {
  auto result = grotto::kernels::sweep_annulus(c, p);
  EXPECT_TRUE(result.ok()) << (result.ok() ? "" : result.error().message);
  return std::move(result).value();
}

double polygon_area(int resolution, double radius) {
  return 0.5 * resolution * radius * radius * std::sin(2.0 * kPi / resolution);
}

bool bit_equal(const glm::vec3& a, const glm::vec3& b) {
  return std::bit_cast<std::array<std::uint32_t, 3>>(a) ==
         std::bit_cast<std::array<std::uint32_t, 3>>(b);
}

}  // namespace

TEST(Sweep, SmallestTubeHasExactCounts) {
  // 2 samples and a triangle profile: the cap loops wrap after 3 vertices and the seam copy is
  // the 4th vertex of each ring, the smallest case where an off-by-one shows.
  SweepParams p;
  p.resolution = 3;
  const SweepResult r = sweep(straight_curve(2, 100.0f), p);
  // Tube: 2 walls x 2 rings x 4, plus 2 caps x 2 rims x 3. Walls 2 x 3 quads, caps 2 x 6 tris.
  EXPECT_EQ(r.tube.vertex_count(), 28u);
  EXPECT_EQ(r.tube.triangle_count(), 24u);
  EXPECT_EQ(r.tube.normals.size(), 28u);
  EXPECT_EQ(r.tube.uvs.size(), 28u);
  // Tunnel: 2 rings x 4, plus 2 discs of centre + 3. Wall 3 quads, discs 2 x 3 tris.
  EXPECT_EQ(r.tunnel.vertex_count(), 16u);
  EXPECT_EQ(r.tunnel.triangle_count(), 12u);
  EXPECT_TRUE(grotto::tests::is_well_formed(r.tube));
  EXPECT_TRUE(grotto::tests::is_well_formed(r.tunnel));
  EXPECT_TRUE(is_closed_manifold(r.tube));
  EXPECT_TRUE(is_closed_manifold(r.tunnel));
}

TEST(Sweep, LargerTubeHasExactCounts) {
  // More than 2 rings and a non-prime resolution, so interior wall quads are counted too.
  SweepParams p;
  p.resolution = 8;
  const SweepResult r = sweep(straight_curve(5, 400.0f), p);
  EXPECT_EQ(r.tube.vertex_count(), 2u * 5 * 9 + 4 * 8);  // 122
  EXPECT_EQ(r.tube.triangle_count(), 4u * 8 * 5);  // 160
  EXPECT_EQ(r.tunnel.vertex_count(), 7u * 9);  // 63
  EXPECT_EQ(r.tunnel.triangle_count(), 2u * 8 * 5);  // 80
}

TEST(Sweep, WallsSitAtTheScaledRadii) {
  // Rings tilt with the curve and scale between 0.7 and 1.6: a ring built in world axes or
  // with the nominal radius misses. Radii well inside the bends, so no ring is eased.
  const Curve c = curved_curve();
  SweepParams p;
  p.resolution = 12;
  p.outer_radius = 120;
  p.inner_radius = 100;
  const SweepResult r = sweep(c, p);
  const std::size_t ring = 13, s = c.positions.size();
  for (std::size_t i = 0; i < s; ++i) {
    const glm::dvec3 centre(c.positions[i]);
    const glm::dvec3 tangent(c.rotations[i] * glm::vec3(0, 0, 1));
    for (std::size_t j = 0; j < ring; ++j) {
      const glm::dvec3 outer = glm::dvec3(r.tube.positions[i * ring + j]) - centre;
      const glm::dvec3 inner = glm::dvec3(r.tube.positions[s * ring + i * ring + j]) - centre;
      EXPECT_NEAR(glm::length(outer), p.outer_radius * c.scales[i], 1e-3 * p.outer_radius);
      EXPECT_NEAR(glm::length(inner), p.inner_radius * c.scales[i], 1e-3 * p.inner_radius);
      EXPECT_NEAR(glm::dot(outer, tangent), 0.0, 1e-3 * p.outer_radius) << "ring plane";
    }
  }
}

TEST(Sweep, StraightTubeIsClosedWithTheAnnulusVolume) {
  // The exact volume of a polygonal annulus: a wrong winding gives a negative value, a missing
  // cap or an inverted inner wall gives the wrong magnitude.
  SweepParams p;
  p.resolution = 16;
  const float length = 1000.0f;
  const SweepResult r = sweep(straight_curve(6, length), p);
  EXPECT_TRUE(is_closed_manifold(r.tube));
  EXPECT_FALSE(grotto::tests::has_degenerate_triangles(r.tube));
  const double expected =
      (polygon_area(16, p.outer_radius) - polygon_area(16, p.inner_radius)) * length;
  EXPECT_NEAR(signed_volume(r.tube), expected, 1e-5 * expected);
}

TEST(Sweep, TunnelIsClosedWithThePolygonVolume) {
  SweepParams p;
  p.resolution = 7;  // odd: no vertex pair is symmetric about the axis
  const float length = 750.0f;
  const SweepResult r = sweep(straight_curve(4, length), p);
  EXPECT_TRUE(is_closed_manifold(r.tunnel));
  EXPECT_FALSE(grotto::tests::has_degenerate_triangles(r.tunnel));
  const double expected = polygon_area(7, p.inner_radius) * length;
  EXPECT_NEAR(signed_volume(r.tunnel), expected, 1e-5 * expected);
}

TEST(Sweep, CurvedTubeAndTunnelAreClosedAndClean) {
  // Tight turns and radius changes at the paper's resolution: the whole pipeline on one curve.
  const SweepResult r = sweep(curved_curve(), SweepParams{});
  for (const Mesh* m : {&r.tube, &r.tunnel}) {
    EXPECT_TRUE(is_closed_manifold(*m));
    EXPECT_TRUE(grotto::tests::all_finite(*m));
    EXPECT_TRUE(grotto::tests::normals_are_unit(*m));
    EXPECT_FALSE(grotto::tests::has_degenerate_triangles(*m));
    EXPECT_GT(signed_volume(*m), 0.0);
  }
}

TEST(Sweep, InnerWallFacesThePassage) {
  // Every ring of a curved, scaled tube, so a frame or winding mix-up on any ring shows.
  const Curve c = curved_curve();
  const SweepResult r = sweep(c, SweepParams{});
  const std::size_t ring = 33, s = c.positions.size();
  for (std::size_t i = 0; i < s; ++i) {
    for (std::size_t j = 0; j < ring; ++j) {
      const std::size_t outer = i * ring + j, inner = s * ring + outer;
      const glm::vec3 centre = c.positions[i];
      EXPECT_GT(glm::dot(r.tube.normals[outer], r.tube.positions[outer] - centre), 0.0f);
      EXPECT_GT(glm::dot(r.tube.normals[inner], centre - r.tube.positions[inner]), 0.0f);
    }
  }
}

TEST(Sweep, TunnelWallIsTheInnerWallBitForBitWithNegatedNormals) {
  // Bit equality, not closeness: Boolean relies on the two surfaces being exactly one.
  const Curve c = curved_curve();
  const SweepResult r = sweep(c, SweepParams{});
  const std::size_t wall = c.positions.size() * 33;
  for (std::size_t v = 0; v < wall; ++v) {
    ASSERT_TRUE(bit_equal(r.tunnel.positions[v], r.tube.positions[wall + v])) << "vertex " << v;
    ASSERT_TRUE(bit_equal(r.tunnel.normals[v], -r.tube.normals[wall + v])) << "vertex " << v;
  }
}

TEST(Sweep, CapsFaceOutOfTheEnds) {
  // The end tangents of a curved spline point in unrelated directions.
  const Curve c = curved_curve();
  SweepParams p;
  p.resolution = 10;
  const SweepResult r = sweep(c, p);
  const glm::vec3 start = c.rotations.front() * glm::vec3(0, 0, -1);
  const glm::vec3 end = c.rotations.back() * glm::vec3(0, 0, 1);
  const std::size_t caps = 2 * c.positions.size() * 11;
  for (std::size_t k = 0; k < 20; ++k) {
    EXPECT_EQ(r.tube.normals[caps + k], start);
    EXPECT_EQ(r.tube.normals[caps + 20 + k], end);
  }
  const std::size_t discs = c.positions.size() * 11;
  for (std::size_t k = 0; k < 11; ++k) {
    EXPECT_EQ(r.tunnel.normals[discs + k], start);
    EXPECT_EQ(r.tunnel.normals[discs + 11 + k], end);
  }
}

TEST(Sweep, SeamCopiesMeetAtAWholeNumberOfRepeats) {
  SweepParams p;  // 2 pi 300 / 200 = 9.42 -> 9 repeats outside; 2 pi 250 / 200 = 7.85 -> 8
  const Curve c = curved_curve(4);
  const SweepResult r = sweep(c, p);
  const std::size_t ring = 33, s = c.positions.size();
  for (std::size_t i = 0; i < s; ++i) {
    for (const auto& [block, repeats] : {std::pair{0ul, 9.0f}, std::pair{s * ring, 8.0f}}) {
      const std::size_t first = block + i * ring, seam = first + 32;
      EXPECT_TRUE(bit_equal(r.tube.positions[first], r.tube.positions[seam])) << "ring " << i;
      EXPECT_TRUE(bit_equal(r.tube.normals[first], r.tube.normals[seam])) << "ring " << i;
      EXPECT_EQ(r.tube.uvs[first].y, 0.0f);
      EXPECT_EQ(r.tube.uvs[seam].y, repeats);
      EXPECT_EQ(r.tube.uvs[first].x, r.tube.uvs[seam].x);
    }
  }
}

TEST(Sweep, SmallProfileStillGetsOneRepeat) {
  // Rounding the repeats to the nearest whole number would give 0 here.
  SweepParams p;
  p.inner_radius = 1.0;
  p.outer_radius = 2.0;  // circumference 12.6 cm against a 200 cm texture
  const SweepResult r = sweep(straight_curve(2, 10.0f), p);
  EXPECT_EQ(r.tube.uvs[32].y, 1.0f);
  EXPECT_EQ(r.tube.uvs[2 * 33 + 32].y, 1.0f);
}

TEST(Sweep, UGrowsWithArcLength) {
  // Unevenly spaced samples: u must follow arc length, not the sample index.
  const Curve c = curved_curve();
  SweepParams p;
  const SweepResult r = sweep(c, p);
  for (std::size_t i = 0; i < c.positions.size(); ++i) {
    EXPECT_FLOAT_EQ(r.tube.uvs[i * 33 + 5].x, c.arc_lengths[i] / 200.0f);
    if (i > 0) {
      EXPECT_GT(r.tube.uvs[i * 33].x, r.tube.uvs[(i - 1) * 33].x) << "ring " << i;
    }
  }
}

TEST(Sweep, ParallelRingsMatchSerialRings) {
  // 2048 samples x 33 is above the parallel threshold; a 2-sample slice of the same curve is
  // below it. Each ring must come out bit-identical either way.
  const Curve big = curved_curve(512);
  const SweepResult all = sweep(big, SweepParams{});
  for (std::size_t i : {0ul, 1ul, 1000ul, 1500ul, 2046ul}) {
    Curve slice;
    for (std::size_t k = i; k < i + 2; ++k) {
      slice.positions.push_back(big.positions[k]);
      slice.rotations.push_back(big.rotations[k]);
      slice.scales.push_back(big.scales[k]);
      slice.arc_lengths.push_back(big.arc_lengths[k]);
    }
    const SweepResult part = sweep(slice, SweepParams{});
    for (std::size_t j = 0; j < 66; ++j) {
      ASSERT_TRUE(bit_equal(all.tube.positions[i * 33 + j], part.tube.positions[j]));
      ASSERT_TRUE(bit_equal(all.tube.normals[i * 33 + j], part.tube.normals[j]));
      ASSERT_EQ(all.tube.uvs[i * 33 + j], part.tube.uvs[j]);
    }
  }
}

TEST(Sweep, BadParamsNameTheField) {
  // One case per rule; the NaN and below-float cases pass a naive "<= 0" check.
  const Curve good = straight_curve(3, 100.0f);
  struct Bad {
    const char* why;
    SweepParams params;
    Curve curve;
    std::string field;
  };
  std::vector<Bad> cases;
  const auto add = [&](const char* why, std::string field, auto edit) {
    Bad b{why, SweepParams{}, good, std::move(field)};
    edit(b.params, b.curve);
    cases.push_back(std::move(b));
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  add("resolution 2", "resolution", [](SweepParams& p, Curve&) { p.resolution = 2; });
  add("negative resolution", "resolution", [](SweepParams& p, Curve&) { p.resolution = -5; });
  add("zero inner radius", "inner_radius", [](SweepParams& p, Curve&) { p.inner_radius = 0; });
  add("nan inner radius", "inner_radius", [&](SweepParams& p, Curve&) { p.inner_radius = nan; });
  add("inner radius below float", "inner_radius",
      [](SweepParams& p, Curve&) { p.inner_radius = 1e-60; });
  add("outer equal to inner", "inner_radius",
      [](SweepParams& p, Curve&) { p.outer_radius = p.inner_radius; });
  add("outer below inner", "inner_radius", [](SweepParams& p, Curve&) { p.outer_radius = 100; });
  add("infinite outer", "outer_radius", [](SweepParams& p, Curve&) { p.outer_radius = 1e300; });
  add("zero texture size", "texture_size", [](SweepParams& p, Curve&) { p.texture_size = 0; });
  add("negative texture size", "texture_size",
      [](SweepParams& p, Curve&) { p.texture_size = -200; });
  add("texture size too small for whole-number seams", "texture_size",
      [](SweepParams& p, Curve&) { p.texture_size = 1e-5; });
  add("one sample", "samples", [](SweepParams&, Curve& c) {
    c.positions.resize(1);
    c.rotations.resize(1);
    c.scales.resize(1);
    c.arc_lengths.resize(1);
  });
  add("mismatched arrays", "samples", [](SweepParams&, Curve& c) { c.scales.pop_back(); });
  add("zero scale", "samples", [](SweepParams&, Curve& c) { c.scales[1] = 0.0f; });
  add("nan position", "samples", [](SweepParams&, Curve& c) { c.positions[2].x = NAN; });
  add("non-unit rotation", "samples",
      [](SweepParams&, Curve& c) { c.rotations[0] = glm::quat(2, 0, 0, 0); });
  for (const Bad& b : cases) {
    const auto result = grotto::kernels::sweep_annulus(b.curve, b.params);
    ASSERT_FALSE(result.ok()) << b.why;
    EXPECT_EQ(result.error().code, KernelErrc::kInvalidInput) << b.why;
    EXPECT_EQ(result.error().field, b.field) << b.why;
    // The load-time check finds the same problem when it lies in the params alone.
    const auto checked = grotto::kernels::check_sweep_params(b.params);
    EXPECT_EQ(checked.has_value(), b.field != "samples") << b.why;
    if (checked) {
      EXPECT_EQ(checked->field, b.field) << b.why;
    }
  }
}

TEST(Sweep, HugeMeshIsRefusedBeforeAllocating) {
  // INT_MAX x 1000 samples would be 4.3e12 vertices (about 140 TB): only refusing before
  // allocating lets this test finish at all.
  SweepParams p;
  p.resolution = INT_MAX;
  auto result = grotto::kernels::sweep_annulus(straight_curve(1000, 100.0f), p);
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().code, KernelErrc::kTooLarge);
  EXPECT_EQ(result.error().field, "resolution");
  // Without a budget, 32-bit indices still bound the mesh: 2 x 2 x 2^30 + 4 x 2^30 > 2^32.
  p.resolution = 1 << 30;
  p.max_vertex_count = std::numeric_limits<std::size_t>::max();
  result = grotto::kernels::sweep_annulus(straight_curve(2, 100.0f), p);
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().code, KernelErrc::kTooLarge);
}

TEST(Sweep, VertexBudgetIsExact) {
  // The budget boundary: exactly the tube's vertex count passes, one less is refused.
  SweepParams p;
  p.resolution = 8;
  p.max_vertex_count = 122;  // the tube of 5 samples, see LargerTubeHasExactCounts
  EXPECT_TRUE(grotto::kernels::sweep_annulus(straight_curve(5, 100.0f), p).ok());
  p.max_vertex_count = 121;
  const auto result = grotto::kernels::sweep_annulus(straight_curve(5, 100.0f), p);
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().code, KernelErrc::kTooLarge);
}

TEST(MeshChecks, CatchAFlippedFaceAndAHole) {
  // The checkers guard every other test, so they must fail on broken input too.
  SweepParams p;
  p.resolution = 5;
  const Mesh good = sweep(straight_curve(3, 100.0f), p).tube;
  ASSERT_TRUE(is_closed_manifold(good));
  Mesh flipped = good;
  std::swap(flipped.indices[7], flipped.indices[8]);
  EXPECT_FALSE(is_closed_manifold(flipped));
  Mesh holed = good;
  holed.indices.resize(holed.indices.size() - 3);
  EXPECT_FALSE(is_closed_manifold(holed));
  Mesh moved = good;
  moved.positions[5] += glm::vec3(0.0f, 0.0f, 1e-3f);  // a seam copy no longer identical
  EXPECT_FALSE(is_closed_manifold(moved));
  Mesh squashed = good;
  squashed.positions[squashed.indices[1]] = squashed.positions[squashed.indices[0]];
  EXPECT_TRUE(grotto::tests::has_degenerate_triangles(squashed));
  EXPECT_LT(signed_volume(good) * signed_volume([&] {
              Mesh inverted = good;
              for (std::size_t t = 0; t < inverted.indices.size(); t += 3) {
                std::swap(inverted.indices[t + 1], inverted.indices[t + 2]);
              }
              return inverted;
            }()),
            0.0);
}

TEST(Sweep, EveryVertexKnowsItsCrossSection) {
  // Boolean confines its work to spans of cross-sections, so every vertex carries the index of
  // the curve sample it was swept from; the caps and discs take their end's index.
  const Curve c = curved_curve();
  const SweepResult r = sweep(c, SweepParams{});
  ASSERT_EQ(r.tube.sections.size(), r.tube.vertex_count());
  ASSERT_EQ(r.tunnel.sections.size(), r.tunnel.vertex_count());
  const std::size_t ring = 33;  // default resolution 32 plus the seam copy
  const std::size_t s = c.positions.size();
  for (std::size_t i = 0; i < s; ++i) {
    for (std::size_t j = 0; j < ring; ++j) {
      EXPECT_EQ(r.tube.sections[i * ring + j], i);
      EXPECT_EQ(r.tube.sections[s * ring + i * ring + j], i);
      EXPECT_EQ(r.tunnel.sections[i * ring + j], i);
    }
  }
  // Each triangle spans at most one step of sections.
  for (const Mesh* m : {&r.tube, &r.tunnel}) {
    for (std::size_t t = 0; t < m->triangle_count(); ++t) {
      std::uint32_t lo = UINT32_MAX, hi = 0;
      for (int k = 0; k < 3; ++k) {
        lo = std::min(lo, m->sections[m->indices[3 * t + k]]);
        hi = std::max(hi, m->sections[m->indices[3 * t + k]]);
      }
      EXPECT_LE(hi - lo, 1u) << "triangle " << t;
    }
  }
  // The caps: the last 4R tube vertices and 2(R+1) tunnel vertices sit at the two ends.
  EXPECT_EQ(r.tube.sections.back(), s - 1);
  EXPECT_EQ(r.tunnel.sections.back(), s - 1);
}

TEST(Sweep, SealedEndsGiveAnOuterSkinAndACavity) {
  // Straight 1000 cm tube, 50 cm wall: the cavity stops at the first and last samples at least
  // 50 cm in from the ends; the tunnel is that cavity, bit for bit.
  SweepParams p;
  p.is_sealed = true;
  p.resolution = 16;
  const Curve c = straight_curve(41, 1000.0f);  // a sample every 25 cm
  const SweepResult r = sweep(c, p);
  EXPECT_TRUE(is_closed_manifold(r.tube));
  EXPECT_TRUE(is_closed_manifold(r.tunnel));
  ASSERT_EQ(r.tube.sections.size(), r.tube.vertex_count());
  ASSERT_EQ(r.tunnel.sections.size(), r.tunnel.vertex_count());
  // The tunnel spans samples 2..38 (z = 50 .. 950).
  float z_min = 1e9f, z_max = -1e9f;
  for (const auto& q : r.tunnel.positions) {
    z_min = std::min(z_min, q.z);
    z_max = std::max(z_max, q.z);
  }
  EXPECT_FLOAT_EQ(z_min, 50.0f);
  EXPECT_FLOAT_EQ(z_max, 950.0f);
  // Volumes: tube = outer cylinder - cavity; every tunnel triangle is a tube triangle reversed.
  const double outer = polygon_area(16, p.outer_radius) * 1000.0;
  const double cavity = polygon_area(16, p.inner_radius) * 900.0;
  EXPECT_NEAR(signed_volume(r.tunnel), cavity, 1e-4 * cavity);
  EXPECT_NEAR(signed_volume(r.tube), outer - cavity, 1e-4 * outer);
  std::set<std::array<std::uint32_t, 9>> tube_triangles;
  auto key = [](const Mesh& m, std::size_t t, bool reverse) {
    std::array<glm::vec3, 3> q = {m.positions[m.indices[3 * t]], m.positions[m.indices[3 * t + 1]],
                                  m.positions[m.indices[3 * t + 2]]};
    if (reverse) std::swap(q[1], q[2]);
    std::rotate(q.begin(),
                std::min_element(q.begin(), q.end(),
                                 [](const glm::vec3& a, const glm::vec3& b) {
                                   return std::tie(a.x, a.y, a.z) < std::tie(b.x, b.y, b.z);
                                 }),
                q.end());
    return std::bit_cast<std::array<std::uint32_t, 9>>(q);
  };
  for (std::size_t t = 0; t < r.tube.triangle_count(); ++t)
    tube_triangles.insert(key(r.tube, t, false));
  for (std::size_t t = 0; t < r.tunnel.triangle_count(); ++t)
    EXPECT_TRUE(tube_triangles.count(key(r.tunnel, t, true))) << "tunnel triangle " << t;
}

TEST(Sweep, SealedEndsNeedRoomForTheWall) {
  SweepParams p;
  p.is_sealed = true;
  auto r = grotto::kernels::sweep_annulus(straight_curve(5, 80.0f), p);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().field, "ends");
}

TEST(Sweep, BendTighterThanTheTubeIsEasedSoNoRingCrossesItsNeighbour) {
  // A hairpin whose turn (about 200 cm) is tighter than the outer radius (300 cm): swept as is,
  // the inside of each ring would cross the next ring's plane and the wall would turn inside
  // out. Eased, every ring stays behind the next ring's plane and ahead of the previous one's.
  grotto::kernels::SplineParams sp;
  sp.points = {{{0, 0, 0}, std::nullopt, 1.0},
               {{1500, 0, 0}, std::nullopt, 1.0},
               {{2200, 0, 200}, std::nullopt, 1.0},
               {{1500, 0, 400}, std::nullopt, 1.0},
               {{0, 0, 400}, std::nullopt, 1.0}};
  sp.subdivisions = 8;
  auto sampled = grotto::kernels::sample_spline(sp);
  ASSERT_TRUE(sampled.ok());
  const Curve& c = sampled.value();
  SweepParams p;
  p.resolution = 16;
  const SweepResult r = sweep(c, p);
  EXPECT_GT(r.eased_section_count, 0u);
  EXPECT_GT(r.first_eased_arc_length, 0.0f);
  const std::size_t ring = 17, s = c.positions.size();
  auto plane_side = [&](std::size_t station, const glm::vec3& v) {
    const glm::dvec3 tangent(c.rotations[station] * glm::vec3(0, 0, 1));
    return glm::dot(glm::dvec3(v) - glm::dvec3(c.positions[station]), tangent);
  };
  for (std::size_t i = 0; i + 1 < s; ++i) {
    for (std::size_t j = 0; j < ring; ++j) {
      for (std::size_t wall : {std::size_t{0}, s * ring}) {
        EXPECT_LT(plane_side(i + 1, r.tube.positions[wall + i * ring + j]), 0.0) << i << " " << j;
        EXPECT_GT(plane_side(i, r.tube.positions[wall + (i + 1) * ring + j]), 0.0) << i << " " << j;
      }
    }
  }
  EXPECT_TRUE(is_closed_manifold(r.tube));
  EXPECT_TRUE(is_closed_manifold(r.tunnel));
}

TEST(Sweep, WideBendIsNotEased) {
  const Curve c = curved_curve();
  SweepParams p;
  p.outer_radius = 120;
  p.inner_radius = 100;
  EXPECT_EQ(sweep(c, p).eased_section_count, 0u);
}
