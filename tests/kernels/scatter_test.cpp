#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include <tbb/task_arena.h>
#include <glm/geometric.hpp>

#include "nodes/kernels/assets.hpp"
#include "nodes/kernels/scatter.hpp"
#include "nodes/kernels/spline.hpp"
#include "nodes/kernels/sweep.hpp"

using namespace grotto;

namespace {

// A straight 2000 cm passage along +X (inner radius 250, outer 300) and its curve: the inner
// wall is exactly known, so "on the surface" and "inside the passage" are exact checks.
struct StraightCave {
  kernels::Curve curve;
  kernels::Mesh tube;
};
StraightCave straight_cave(int resolution = 24) {
  kernels::SplineParams sp;
  sp.points = {{{0, 0, 0}, std::nullopt, 1.0}, {{2000, 0, 0}, std::nullopt, 1.0}};
  sp.subdivisions = 8;
  StraightCave c;
  c.curve = kernels::sample_spline(sp).value();
  kernels::SweepParams sw;
  sw.resolution = resolution;
  sw.inner_radius = 250;
  sw.outer_radius = 300;
  c.tube = kernels::sweep_annulus(c.curve, sw).value().tube;
  return c;
}

kernels::ScatterAssets both_assets() {
  kernels::ScatterAssets a;
  a.floor = std::make_shared<const kernels::Mesh>(kernels::make_rock({}).value());
  a.ceiling = std::make_shared<const kernels::Mesh>(kernels::make_stalactite({}).value());
  return a;
}

// Ericson, Real-Time Collision Detection §5.1.5: the closest point of triangle abc to p.
glm::dvec3 closest_on_triangle(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b,
                               const glm::dvec3& c) {
  const glm::dvec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const glm::dvec3 bp = p - b;
  const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const glm::dvec3 cp = p - c;
  const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  }
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

// Distance from p to the passage wall, and the unit normal (CCW) of its nearest triangle. The
// end caps (normals along the X axis) are skipped: anchors at x = 0 or 2000 lie on the rim they
// share with the wall, where the nearest triangle would be ambiguous.
std::pair<double, glm::dvec3> nearest(const kernels::Mesh& m, const glm::dvec3& p) {
  double best = std::numeric_limits<double>::infinity();
  glm::dvec3 normal(0.0);
  for (std::size_t t = 0; t < m.indices.size(); t += 3) {
    const glm::dvec3 a(m.positions[m.indices[t]]), b(m.positions[m.indices[t + 1]]),
        c(m.positions[m.indices[t + 2]]);
    if (std::abs(glm::normalize(glm::cross(b - a, c - a)).x) > 0.9) continue;
    const double d = glm::length(closest_on_triangle(p, a, b, c) - p);
    if (d < best) {
      best = d;
      normal = glm::normalize(glm::cross(b - a, c - a));
    }
  }
  return {best, normal};
}

glm::dvec3 anchor(const glm::mat4& m) { return glm::dvec3(m[3]); }

}  // namespace

TEST(Scatter, EveryAnchorLiesOnTheInnerWallFacingTheRightWay) {
  const StraightCave cave = straight_cave();
  kernels::ScatterParams p;
  p.floor.density = 1.0;
  p.ceiling.density = 1.0;
  auto r = kernels::scatter(cave.tube, cave.curve, both_assets(), p);
  ASSERT_TRUE(r.ok()) << r.error().message;
  const kernels::Instances& in = r.value().instances;
  ASSERT_GT(in.transforms.size(), 40u);
  std::size_t floors = 0;
  for (std::size_t i = 0; i < in.transforms.size(); ++i) {
    const glm::dvec3 at = anchor(in.transforms[i]);
    const auto [distance, normal] = nearest(cave.tube, at);
    EXPECT_LT(distance, 0.05) << "instance " << i;
    // On the passage wall (a 24-gon inscribed in radius 250), not the outer wall at 300.
    const double radial = std::hypot(at.y, at.z);
    EXPECT_LE(radial, 250.0 + 1e-3);
    EXPECT_GE(radial, 250.0 * std::cos(3.14159265 / 24) - 1e-3);
    const glm::dvec3 axis = glm::normalize(glm::dvec3(in.transforms[i][1]));
    if (in.categories[i] == kernels::kFloorCategory) {
      ++floors;
      EXPECT_GE(normal.y, 0.5 - 1e-9) << "floor instance " << i << " on a surface not facing up";
      EXPECT_LT(at.y, 0.0);
      EXPECT_NEAR(glm::dot(axis, normal), 1.0, 1e-5);  // up_blend 0: along the normal
      EXPECT_EQ(in.asset_index[i], 0u);
    } else {
      EXPECT_GE(-normal.y, 0.5 - 1e-9) << "ceiling instance " << i << " on a surface not facing down";
      EXPECT_GT(at.y, 0.0);
      EXPECT_NEAR(axis.y, -1.0, 1e-6);  // up_blend 1: hangs straight down
      EXPECT_EQ(in.asset_index[i], 1u);
    }
    const double scale = glm::length(glm::dvec3(in.transforms[i][0]));
    EXPECT_GE(scale, 0.8 - 1e-6);
    EXPECT_LE(scale, 1.5 + 1e-6);
  }
  EXPECT_GT(floors, 0u);
  EXPECT_LT(floors, in.transforms.size());
}

TEST(Scatter, SpacingIsHonouredAlongTheArcLength) {
  // One centred candidate per sample and density 1: exactly one rock per 200 cm, 0..2000.
  const StraightCave cave = straight_cave();
  kernels::ScatterParams p;
  p.candidates = 1;
  p.offset_fraction = 0.0;
  p.floor.density = 1.0;
  kernels::ScatterAssets assets = both_assets();
  assets.ceiling = nullptr;
  const kernels::Instances in = kernels::scatter(cave.tube, cave.curve, assets, p).value().instances;
  ASSERT_EQ(in.transforms.size(), 11u);
  for (std::size_t i = 0; i < 11; ++i) {
    EXPECT_NEAR(anchor(in.transforms[i]).x, 200.0 * static_cast<double>(i), 1e-2);
    EXPECT_NEAR(anchor(in.transforms[i]).y, -250.0, 1e-2);  // straight below, on the floor
  }
}

TEST(Scatter, DensityIsHonouredWithinStatisticalTolerance) {
  const StraightCave cave = straight_cave();
  kernels::ScatterParams p;
  p.candidates = 64;
  p.floor.density = 0.3;
  p.ceiling.density = 0.0;
  auto r = kernels::scatter(cave.tube, cave.curve, both_assets(), p).value();
  const double hits = 11.0 * 64.0;  // every centred-ish candidate is inside the passage
  const double n = static_cast<double>(r.instances.transforms.size());
  // Binomial(704, 0.3): mean 211, sd 12; allow 5 sd.
  EXPECT_NEAR(n, 0.3 * hits, 60.0);
  EXPECT_EQ(r.ray_count, 11u * 64u * 2u);
  EXPECT_EQ(r.rays.positions.size(), r.ray_count * 2);
}

TEST(Scatter, OriginsOutsideThePassageNeverPlaceAnything) {
  // Claiming a 1000 cm radius throws most origins into the wall solid or outside the tube: the
  // inside test must drop them, leaving anchors only on the inner wall.
  const StraightCave cave = straight_cave();
  kernels::ScatterParams p;
  p.inner_radius = 1000;
  p.offset_fraction = 1.0;
  p.candidates = 32;
  p.floor.density = 1.0;
  p.ceiling.density = 1.0;
  auto r = kernels::scatter(cave.tube, cave.curve, both_assets(), p).value();
  ASSERT_GT(r.instances.transforms.size(), 0u);
  EXPECT_LT(r.instances.transforms.size(), 11u * 32u);
  for (const glm::mat4& m : r.instances.transforms) {
    const glm::dvec3 at = anchor(m);
    EXPECT_LE(std::hypot(at.y, at.z), 250.0 + 1e-3);
    EXPECT_LE(std::abs(at.z), 250.0);
  }
  // Some rays hit a face from behind (yellow) and some missed (blue).
  EXPECT_LT(r.hit_count, r.ray_count);
}

TEST(Scatter, SameSeedSameInstancesForAnyThreadCount) {
  // 101 samples x 64 candidates crosses the parallel threshold.
  const StraightCave cave = straight_cave();
  kernels::ScatterParams p;
  p.spacing = 20;
  p.candidates = 64;
  const kernels::ScatterAssets assets = both_assets();
  const auto a = kernels::scatter(cave.tube, cave.curve, assets, p).value();
  kernels::ScatterResult b;
  tbb::task_arena(1).execute([&] { b = kernels::scatter(cave.tube, cave.curve, assets, p).value(); });
  EXPECT_EQ(a.instances.transforms, b.instances.transforms);
  EXPECT_EQ(a.instances.asset_index, b.instances.asset_index);
  EXPECT_EQ(a.rays.positions, b.rays.positions);
  p.seed = 1;
  const auto c = kernels::scatter(cave.tube, cave.curve, assets, p).value();
  EXPECT_NE(a.instances.transforms, c.instances.transforms);
}

TEST(Scatter, ChangingCeilingParamsLeavesFloorInstancesAlone) {
  const StraightCave cave = straight_cave();
  kernels::ScatterParams p;
  const kernels::ScatterAssets assets = both_assets();
  const auto floors = [&](const kernels::ScatterResult& r) {
    std::vector<glm::mat4> out;
    for (std::size_t i = 0; i < r.instances.transforms.size(); ++i) {
      if (r.instances.categories[i] == kernels::kFloorCategory) out.push_back(r.instances.transforms[i]);
    }
    return out;
  };
  const auto a = kernels::scatter(cave.tube, cave.curve, assets, p).value();
  p.ceiling.density = 0.9;
  p.ceiling.scale_min = 0.1;
  const auto b = kernels::scatter(cave.tube, cave.curve, assets, p).value();
  // Two empty lists are equal too: there must be floor instances to leave alone.
  ASSERT_FALSE(floors(a).empty());
  EXPECT_EQ(floors(a), floors(b));
}

TEST(Scatter, OneSharedAssetForBothCategoriesIsListedOnce) {
  const StraightCave cave = straight_cave();
  kernels::ScatterAssets assets = both_assets();
  assets.ceiling = assets.floor;
  const auto r = kernels::scatter(cave.tube, cave.curve, assets, {}).value();
  EXPECT_EQ(r.instances.assets.size(), 1u);
  for (const std::uint32_t a : r.instances.asset_index) EXPECT_EQ(a, 0u);
}

TEST(Scatter, BadInputNamesTheField) {
  const StraightCave cave = straight_cave();
  const kernels::ScatterAssets assets = both_assets();
  kernels::ScatterParams p;
  p.spacing = 0;
  EXPECT_EQ(kernels::scatter(cave.tube, cave.curve, assets, p).error().field, "spacing");
  p = {};
  p.spacing = 0.001;  // 2 million samples x 4 candidates: refused before any allocation
  const auto tiny = kernels::scatter(cave.tube, cave.curve, assets, p);
  ASSERT_FALSE(tiny.ok());
  EXPECT_EQ(tiny.error().code, kernels::KernelErrc::kTooLarge);
  EXPECT_EQ(tiny.error().field, "spacing");
  EXPECT_NE(tiny.error().message.find("raise spacing"), std::string::npos);
  p = {};
  p.floor.scale_min = 2.0;  // above max 1.5
  EXPECT_EQ(kernels::scatter(cave.tube, cave.curve, assets, p).error().field, "floor_scale");
  p = {};
  p.ceiling.density = 1.5;
  EXPECT_EQ(kernels::scatter(cave.tube, cave.curve, assets, p).error().field, "ceiling_density");
  EXPECT_EQ(kernels::scatter(kernels::Mesh{}, cave.curve, assets, {}).error().field, "cave");
  EXPECT_EQ(kernels::scatter(cave.tube, kernels::Curve{}, assets, {}).error().field, "curve");
  kernels::ScatterAssets empty = assets;
  empty.floor = std::make_shared<const kernels::Mesh>();
  EXPECT_EQ(kernels::scatter(cave.tube, cave.curve, empty, {}).error().field, "floor_asset");
}

// The scene Scatter casts against holds only the triangles under its ray origins. Every
// triangle whose x-z projection holds a point, and every triangle whose x-z bounds do, is kept
// (a vertical line through the point can meet it); a triangle whose bounds are far from every
// point is not. Triangles of mixed sizes, a few spanning many cells, and points on corners and
// edges.
TEST(Scatter, TheTrianglesUnderThePointsAreEveryOneAVerticalLineThroughThemCanMeet) {
  kernels::Mesh m;
  std::uint64_t state = 12345;
  auto next = [&] {  // uniform in [0, 1)
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<float>((state >> 40) & 0xFFFFFF) / 16777216.0f;
  };
  for (int t = 0; t < 3000; ++t) {
    const float size = t % 500 == 0 ? 4000.0f : 20.0f + 80.0f * next();
    const glm::vec3 at{10000.0f * next() - 5000.0f, 100.0f * next(), 10000.0f * next() - 5000.0f};
    for (int k = 0; k < 3; ++k) {
      m.positions.push_back(at + glm::vec3{size * next(), 50.0f * next(), size * next()});
      m.indices.push_back(static_cast<std::uint32_t>(m.positions.size() - 1));
    }
  }
  std::vector<glm::vec2> points;
  for (int i = 0; i < 300; ++i)
    points.push_back({10000.0f * next() - 5000.0f, 10000.0f * next() - 5000.0f});
  for (int t = 0; t < 3000; t += 97) {  // a corner, and an edge's midpoint
    const glm::vec3& a = m.positions[m.indices[3 * t]];
    const glm::vec3& b = m.positions[m.indices[3 * t + 1]];
    points.push_back({a.x, a.z});
    points.push_back({(a.x + b.x) / 2, (a.z + b.z) / 2});
  }
  const std::vector<std::uint32_t> under = kernels::triangles_under_points(m, points);
  ASSERT_FALSE(under.empty());
  EXPECT_TRUE(std::is_sorted(under.begin(), under.end()));
  std::vector<char> is_under(m.triangle_count(), 0);
  for (const std::uint32_t t : under) is_under[t] = 1;
  std::size_t far = 0;
  for (std::size_t t = 0; t < m.triangle_count(); ++t) {
    float x0 = 1e30f, x1 = -1e30f, z0 = 1e30f, z1 = -1e30f;
    for (int k = 0; k < 3; ++k) {
      const glm::vec3& p = m.positions[m.indices[3 * t + k]];
      x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), z0 = std::min(z0, p.z),
      z1 = std::max(z1, p.z);
    }
    bool holds = false, is_near = false;
    for (const glm::vec2& q : points) {
      holds = holds || (q.x >= x0 && q.x <= x1 && q.y >= z0 && q.y <= z1);
      is_near = is_near || (q.x >= x0 - 1 && q.x <= x1 + 1 && q.y >= z0 - 1 && q.y <= z1 + 1);
    }
    if (holds) {
      EXPECT_TRUE(is_under[t]) << "triangle " << t << " holds a point but was dropped";
    }
    if (!is_near && x1 - x0 < 200 && z1 - z0 < 200) {
      ++far;
      EXPECT_FALSE(is_under[t]) << "triangle " << t << " is far from every point but was kept";
    }
  }
  EXPECT_GT(far, 2000u);  // most triangles are far from the points: the test can see a drop
  EXPECT_TRUE(kernels::triangles_under_points(m, {}).empty());
  // Points that are not finite, or far outside the mesh, are under nothing.
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  EXPECT_TRUE(
      kernels::triangles_under_points(m, {{nan, 0.0f}, {0.0f, nan}, {inf, -inf}, {3e38f, 3e38f}})
          .empty());
}
