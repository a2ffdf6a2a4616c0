#include "nodes/kernels/noise.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "nodes/kernels/spline.hpp"
#include "nodes/kernels/sweep.hpp"
#include "nodes/kernels/weld.hpp"
#include "tests/common/mesh_checks.hpp"

using grotto::kernels::KernelErrc;
using grotto::kernels::Mesh;
using grotto::kernels::NoiseParams;
using grotto::kernels::PerlinNoise;

namespace {

// Deterministic test points without std distributions (their output varies by platform).
struct Lcg {
  std::uint64_t state;
  double next(double lo, double hi) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return lo + (hi - lo) * static_cast<double>(state >> 11) * 0x1.0p-53;
  }
  glm::dvec3 point(double lo, double hi) { return {next(lo, hi), next(lo, hi), next(lo, hi)}; }
};

bool bit_equal(const glm::vec3& a, const glm::vec3& b) {
  return std::bit_cast<std::array<std::uint32_t, 3>>(a) ==
         std::bit_cast<std::array<std::uint32_t, 3>>(b);
}

// A bending, swelling cave passage at the paper's default sizes.
grotto::kernels::SweepResult swept_cave(int resolution = 24) {
  grotto::kernels::SplineParams spline;
  spline.points = {{{0, 0, 0}, std::nullopt, 1.0},
                   {{900, 100, 300}, std::nullopt, 1.4},
                   {{1500, -200, 1200}, std::nullopt, 0.8},
                   {{1800, 300, 2000}, std::nullopt, 1.0}};
  spline.subdivisions = 10;
  auto curve = grotto::kernels::sample_spline(spline);
  EXPECT_TRUE(curve.ok());
  grotto::kernels::SweepParams sweep;
  sweep.resolution = resolution;
  auto result = grotto::kernels::sweep_annulus(curve.value(), sweep);
  EXPECT_TRUE(result.ok());
  return std::move(result).value();
}

NoiseParams strong_noise() {
  NoiseParams p;
  p.amplitude = 45.0;  // just under the 50 cm wall thickness
  p.scale = 0.004;
  p.seed = 1234;
  p.octaves = 4;
  return p;
}

Mesh displaced(const Mesh& mesh, const NoiseParams& p) {
  auto result = grotto::kernels::displace_mesh(mesh, p);
  EXPECT_TRUE(result.ok()) << (result.ok() ? "" : result.error().message);
  return std::move(result).value();
}

}  // namespace

TEST(PerlinNoise, IsZeroAtLatticePoints) {
  // Negative cells, cells past the 256 period and the origin, where index wrapping breaks.
  const PerlinNoise noise(7);
  for (int x = -300; x <= 300; x += 37) {
    for (int y = -5; y <= 5; ++y) {
      for (int z : {-257, -1, 0, 1, 255, 256, 1000}) {
        EXPECT_EQ(noise.at(glm::dvec3(x, y, z)), 0.0) << x << " " << y << " " << z;
      }
    }
  }
}

TEST(PerlinNoise, StaysInTheUnitRangeAndUsesIt) {
  // Random points across many periods, including negative cells.
  const PerlinNoise noise(99);
  Lcg rng{42};
  double lo = 0.0, hi = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const double v = noise.at(rng.point(-300.0, 300.0));
    ASSERT_GE(v, -1.0);
    ASSERT_LE(v, 1.0);
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  EXPECT_LT(lo, -0.6);  // a broken gradient table or fade would shrink the range
  EXPECT_GT(hi, 0.6);
}

TEST(PerlinNoise, SameSeedGivesSameValuesAndOtherSeedsDiffer) {
  // Seed 2024 against its neighbour 2025 and against 0: a PRNG that ignores the seed fails.
  const PerlinNoise a(2024), b(2024), c(2025), d(0);
  Lcg rng{1};
  int a_vs_c = 0, a_vs_d = 0;
  for (int i = 0; i < 1000; ++i) {
    const glm::dvec3 p = rng.point(-50.0, 50.0);
    ASSERT_EQ(a.at(p), b.at(p));
    a_vs_c += a.at(p) != c.at(p);
    a_vs_d += a.at(p) != d.at(p);
  }
  EXPECT_GT(a_vs_c, 990);
  EXPECT_GT(a_vs_d, 990);
}

TEST(PerlinNoise, MatchesAnIndependentReference) {
  // Values from a separate Python transcription of Perlin's 2002 reference code with the same
  // splitmix64 + Fisher-Yates permutation. Pins the field so a platform or refactor that
  // changes any cave's shape shows up here.
  EXPECT_NEAR(PerlinNoise(0).at({0.5, 0.5, 0.5}), -0.625, 1e-12);
  EXPECT_NEAR(PerlinNoise(0).at({1.25, -3.75, 10.1}), 0.3066643470153807, 1e-12);
  EXPECT_NEAR(PerlinNoise(1234).at({-7.3, 2.2, 0.9}), -0.4559056452261887, 1e-12);
}

TEST(PerlinNoise, RarePeaksBeyondOneAreClamped) {
  // Found by hill-climbing: the reference formula gives -1.0272 here (the independent Python
  // transcription agrees), just outside the documented range.
  EXPECT_EQ(PerlinNoise(0).at({157.6474141893282, 13.514899497169617, 190.50374108350718}), -1.0);
}

TEST(PerlinNoise, RepeatsEvery256Units) {
  // Shifts by +256, -512 and +2560 on different axes.
  const PerlinNoise noise(5);
  Lcg rng{3};
  for (int i = 0; i < 100; ++i) {
    const glm::dvec3 p = rng.point(0.0, 10.0);
    EXPECT_NEAR(noise.at(p), noise.at(p + glm::dvec3(256.0, -512.0, 2560.0)), 1e-9);
  }
}

TEST(PerlinNoise, IsContinuousAcrossCellBoundaries) {
  // Either side of a lattice plane the fractional parts jump from ~1 to ~0: a wrong cell index
  // or gradient offset shows as a step here.
  const PerlinNoise noise(11);
  for (double x : {-1.0, 0.0, 3.0, 255.0, 256.0}) {
    const glm::dvec3 p(x, 0.3, 0.7);
    EXPECT_NEAR(noise.at(p - glm::dvec3(1e-9, 0, 0)), noise.at(p + glm::dvec3(1e-9, 0, 0)), 1e-7);
  }
}

TEST(PerlinNoise, HugeAndNonFiniteInputsStayInRange) {
  // Beyond int range a plain floor-to-int conversion is undefined behaviour.
  const PerlinNoise noise(1);
  for (double big : {1e9, -3e12, 1e300}) {
    const double v = noise.at({big, 0.5, 0.25});
    EXPECT_TRUE(std::isfinite(v));
    EXPECT_LE(std::abs(v), 1.0);
  }
  EXPECT_EQ(noise.at({std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0}), 0.0);
}

TEST(DisplacementField, DependsOnlyOnTheNormalsLine) {
  // Random positions and normals, compared bit for bit, with 4 octaves of clamped fBm.
  const PerlinNoise noise(3);
  const NoiseParams params = strong_noise();
  Lcg rng{9};
  for (int i = 0; i < 1000; ++i) {
    const glm::dvec3 p = rng.point(-2000.0, 2000.0);
    const glm::dvec3 n = glm::normalize(rng.point(-1.0, 1.0));
    const glm::dvec3 d = grotto::kernels::displacement_at(noise, params, p, n);
    ASSERT_EQ(d, grotto::kernels::displacement_at(noise, params, p, -n));
    EXPECT_LE(glm::length(d), params.amplitude * (1 + 1e-12));
    EXPECT_LT(glm::length(glm::cross(d, n)), 1e-9);  // along the normal
  }
}

TEST(DisplacementField, ZeroScaleOrAmplitudeGivesNoDisplacement) {
  // With scale 0 every channel reads one constant point: not zero, so it needs its own rule.
  const PerlinNoise noise(3);
  NoiseParams p = strong_noise();
  p.scale = 0.0;  // D(p) would be a constant, non-zero vector without the special case
  EXPECT_EQ(grotto::kernels::displacement_at(noise, p, {10, 20, 30}, {0, 1, 0}), glm::dvec3(0));
  p = strong_noise();
  p.amplitude = 0.0;
  EXPECT_EQ(grotto::kernels::displacement_at(noise, p, {10, 20, 30}, {0, 1, 0}), glm::dvec3(0));
}

TEST(Displace, NoVertexMovesFartherThanTheAmplitude) {
  // A real swept tube, 4 octaves, amplitude just under the wall thickness.
  const Mesh tube = swept_cave().tube;
  const NoiseParams p = strong_noise();
  const Mesh out = displaced(tube, p);
  ASSERT_EQ(out.vertex_count(), tube.vertex_count());
  double largest = 0.0;
  for (std::size_t v = 0; v < tube.vertex_count(); ++v) {
    const double moved = glm::length(glm::dvec3(out.positions[v]) - glm::dvec3(tube.positions[v]));
    // Rounding to float at 2000 cm from the origin adds at most ~2e-4 cm.
    ASSERT_LE(moved, p.amplitude + 1e-3) << "vertex " << v;
    largest = std::max(largest, moved);
  }
  EXPECT_GT(largest, 0.3 * p.amplitude);  // and the noise really did something
  EXPECT_EQ(out.indices, tube.indices);
  EXPECT_EQ(out.uvs, tube.uvs);
}

TEST(Displace, SameInputGivesBitIdenticalOutput) {
  // Large enough to run in parallel, where scheduling could leak into the result.
  const Mesh tube = swept_cave().tube;
  const Mesh a = displaced(tube, strong_noise());
  const Mesh b = displaced(tube, strong_noise());
  ASSERT_EQ(a.vertex_count(), b.vertex_count());
  for (std::size_t v = 0; v < a.vertex_count(); ++v) {
    ASSERT_TRUE(bit_equal(a.positions[v], b.positions[v])) << "vertex " << v;
    ASSERT_TRUE(bit_equal(a.normals[v], b.normals[v])) << "vertex " << v;
  }
}

TEST(Displace, TubeInnerWallAndTunnelStayBitIdentical) {
  // The two meshes share the wall positions with opposite normals, and at both end rings the
  // shared positions also carry cap vertices whose normals differ between the meshes (annulus
  // cap vs disc). Only a sign-invariant field applied per smooth sheet keeps them together.
  const auto cave = swept_cave();
  const NoiseParams p = strong_noise();
  const Mesh tube = displaced(cave.tube, p);
  const Mesh tunnel = displaced(cave.tunnel, p);
  const std::size_t wall = (cave.tube.vertex_count() - 4 * 24) / 2;
  for (std::size_t v = 0; v < wall; ++v) {
    ASSERT_TRUE(bit_equal(tube.positions[wall + v], tunnel.positions[v])) << "vertex " << v;
  }
}

TEST(Displace, ClosedTubeStaysClosedAtHighAmplitude) {
  // Seam copies and cap copies sit at one position with different normals; moving them
  // apart by even one ulp opens the mesh.
  const auto cave = swept_cave(16);
  NoiseParams p = strong_noise();
  p.amplitude = 200.0;  // four times the wall thickness: the walls may cross, seams must not open
  for (const Mesh* m : {&cave.tube, &cave.tunnel}) {
    const Mesh out = displaced(*m, p);
    EXPECT_TRUE(grotto::tests::is_closed_manifold(out));
    EXPECT_TRUE(grotto::tests::all_finite(out));
    EXPECT_TRUE(grotto::tests::normals_are_unit(out));
  }
}

TEST(Displace, SeamCopiesShareTheirRecomputedNormal) {
  // Seam copies have different UVs but one position: a lit seam shows if their normals differ.
  const Mesh tube = swept_cave(12).tube;
  const Mesh out = displaced(tube, strong_noise());
  // Ring i of the outer wall: j = 0 and its seam copy j = 12.
  for (std::size_t ring = 0; ring < 31; ++ring) {
    ASSERT_TRUE(bit_equal(out.normals[ring * 13], out.normals[ring * 13 + 12])) << ring;
  }
}

TEST(Displace, ZeroAmplitudeOrScaleKeepsPositions) {
  // The cheap path must still return a full, valid copy.
  const Mesh tube = swept_cave(8).tube;
  for (auto edit :
       {+[](NoiseParams& p) { p.amplitude = 0.0; }, +[](NoiseParams& p) { p.scale = 0.0; }}) {
    NoiseParams p = strong_noise();
    edit(p);
    const Mesh out = displaced(tube, p);
    EXPECT_EQ(out.positions, tube.positions);
    EXPECT_EQ(out.normals.size(), tube.normals.size());
    EXPECT_EQ(out.indices, tube.indices);
  }
}

TEST(Displace, BadParamsNameTheField) {
  // Both octave bounds, NaN and infinity, and broken meshes.
  const Mesh tube = swept_cave(4).tube;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Bad {
    const char* why;
    NoiseParams params;
    std::string field;
  };
  std::vector<Bad> cases;
  const auto add = [&](const char* why, std::string field, auto edit) {
    NoiseParams p = strong_noise();
    edit(p);
    cases.push_back({why, p, std::move(field)});
  };
  add("zero octaves", "octaves", [](NoiseParams& p) { p.octaves = 0; });
  add("nine octaves", "octaves", [](NoiseParams& p) { p.octaves = 9; });
  add("negative amplitude", "amplitude", [](NoiseParams& p) { p.amplitude = -1.0; });
  add("nan amplitude", "amplitude", [&](NoiseParams& p) { p.amplitude = nan; });
  add("negative scale", "scale", [](NoiseParams& p) { p.scale = -0.01; });
  add("infinite scale", "scale",
      [](NoiseParams& p) { p.scale = std::numeric_limits<double>::infinity(); });
  for (const Bad& b : cases) {
    const auto result = grotto::kernels::displace_mesh(tube, b.params);
    ASSERT_FALSE(result.ok()) << b.why;
    EXPECT_EQ(result.error().code, KernelErrc::kInvalidInput) << b.why;
    EXPECT_EQ(result.error().field, b.field) << b.why;
    const auto checked = grotto::kernels::check_noise_params(b.params);
    ASSERT_TRUE(checked.has_value()) << b.why;
    EXPECT_EQ(checked->field, b.field) << b.why;
  }
  NoiseParams edge = strong_noise();
  edge.octaves = 8;
  EXPECT_TRUE(grotto::kernels::displace_mesh(tube, edge).ok());
  Mesh no_normals = tube;
  no_normals.normals.clear();
  const auto result = grotto::kernels::displace_mesh(no_normals, strong_noise());
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().field, "mesh");
  Mesh bad_index = tube;
  bad_index.indices[4] = static_cast<std::uint32_t>(tube.vertex_count());
  EXPECT_FALSE(grotto::kernels::displace_mesh(bad_index, strong_noise()).ok());
}

TEST(RecomputeNormals, SharesSeamsAndKeepsCreases) {
  // A roof: two 2x1 quads meeting at a 90 degree ridge along Z, each with its own ridge
  // vertices (a crease, normals 90 degrees apart), plus a UV-seam copy of one far-edge vertex
  // on the left slope (same normal as its twin). Hard because both duplicates are
  // bit-identical positions and only the current normals tell them apart.
  Mesh m;
  const float s = std::sqrt(0.5f);
  const glm::vec3 left(-s, s, 0), right(s, s, 0);
  m.positions = {{-1, 0, 0}, {0, 1, 0}, {0, 1, 2}, {-1, 0, 2},  // left slope 0-3
                 {0, 1, 0},  {1, 0, 0}, {1, 0, 2}, {0, 1, 2},  // right slope 4-7
                 {-1, 0, 2}};  // 8: seam copy of 3
  m.normals = {left, left, left, left, right, right, right, right, left};
  m.indices = {0, 2, 1, 0, 8, 2, 4, 7, 5, 5, 7, 6};
  const auto n = grotto::kernels::recompute_normals(m);
  ASSERT_EQ(n.size(), 9u);
  for (int v : {0, 1, 2, 3, 8}) EXPECT_LT(glm::length(n[v] - left), 1e-6f) << v;
  for (int v : {4, 5, 6, 7}) EXPECT_LT(glm::length(n[v] - right), 1e-6f) << v;
  EXPECT_TRUE(bit_equal(n[3], n[8]));  // vertex 3 has no face of its own: it shares 8's
}

TEST(RecomputeNormals, WeighsFacesByArea) {
  // A fan at the origin: a big triangle facing +Z and a small one facing +X. The result must
  // lean towards the big one by the ratio of their areas (8 : 0.5).
  Mesh m;
  m.positions = {{0, 0, 0}, {4, 0, 0}, {0, 4, 0}, {0, 1, 0}, {0, 0, 1}};
  m.normals.assign(5, glm::vec3(0, 0, 1));
  m.indices = {0, 1, 2, 0, 3, 4};
  const auto n = grotto::kernels::recompute_normals(m);
  const glm::vec3 expected = glm::normalize(glm::vec3(0.5f, 0.0f, 8.0f));
  EXPECT_LT(glm::length(n[0] - expected), 1e-6f);
}

TEST(RecomputeNormals, IsolatedAndDegenerateVerticesKeepTheirNormal) {
  // A zero-area triangle and a vertex no triangle uses: both have no face normal at all.
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {5, 5, 5}};  // a collinear triangle
  m.normals = {{0, 1, 0}, {0, 1, 0}, {1, 0, 0}, {0, 0, -1}};
  m.indices = {0, 1, 2};
  const auto n = grotto::kernels::recompute_normals(m);
  EXPECT_EQ(n, m.normals);
}

TEST(Weld, GroupsIdenticalPositionsWithSignedZerosEqual) {
  // -0.0 and +0.0 compare equal but differ in bits; the next float after 3 differs by one ulp.
  const float next3 = std::nextafter(3.0f, 4.0f);
  const std::vector<glm::vec3> positions = {{0.0f, 0.0f, 0.0f},  {-0.0f, 0.0f, -0.0f}, {1, 2, 3},
                                            {0.0f, -0.0f, 0.0f}, {1, 2, next3},        {1, 2, 3},
                                            {-1, -2, -3}};
  const auto w = grotto::kernels::weld_identical_positions(positions);
  EXPECT_EQ(w.group_count, 4u);
  EXPECT_EQ(w.group, (std::vector<std::uint32_t>{0, 0, 1, 0, 2, 1, 3}));
}

TEST(Weld, EmptyInputHasNoGroups) {
  // The table must not be probed at all.
  EXPECT_EQ(grotto::kernels::weld_identical_positions({}).group_count, 0u);
}

TEST(Weld, LargeInputsAreNumberedInFirstSeenOrder) {
  // 5003 distinct positions, interleaved so the table probes across its whole length, half of
  // them written with -0 the second time they appear.
  for (int n : {5003, 400000}) {
    std::vector<glm::vec3> positions;
    for (int i = 0; i < n; ++i) {
      const int k = i % 5003;
      const float zero = (i / 5003) % 2 == 1 && k % 2 == 0 ? -0.0f : 0.0f;
      positions.emplace_back(static_cast<float>(k), zero, -2.0f);
    }
    const auto w = grotto::kernels::weld_identical_positions(positions);
    EXPECT_EQ(w.group_count, 5003u) << n;
    for (int i = 0; i < n; ++i) ASSERT_EQ(w.group[i], static_cast<std::uint32_t>(i % 5003)) << n;
  }
}

TEST(Weld, SweptTubeWeldsExactlyItsSeamAndCapCopies) {
  // A 2049-ring sweep (over 200k vertices): every seam and cap vertex welds with a wall vertex
  // and no two wall vertices weld, so the group count is known in closed form.
  grotto::kernels::SplineParams spline;
  spline.points = {{{0, 0, 0}, std::nullopt, 1.0}, {{5000, 0, 0}, std::nullopt, 1.0}};
  spline.subdivisions = 2048;
  const auto curve = grotto::kernels::sample_spline(spline).value();
  const auto tube = grotto::kernels::sweep_annulus(curve, {}).value().tube;
  const auto w = grotto::kernels::weld_identical_positions(tube.positions);
  EXPECT_EQ(w.group_count, 2u * 2049 * 32);  // the seam and cap copies add no positions
  for (std::size_t ring = 0; ring < 2049; ++ring) {
    ASSERT_EQ(w.group[ring * 33 + 32], w.group[ring * 33]) << ring;
  }
}
