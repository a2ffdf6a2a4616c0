#include <gtest/gtest.h>

#include "nodes/kernels/assets.hpp"
#include "tests/common/mesh_checks.hpp"

using namespace grotto;

TEST(Rock, EveryShapeIsAClosedOutwardSolidWithIcosphereCounts) {
  // Subdivision 2 shares midpoints across faces: a missed share would open a crack.
  for (auto shape : {kernels::RockShape::kBoulder, kernels::RockShape::kSlab,
                     kernels::RockShape::kShard}) {
    kernels::RockParams p;
    p.subdivisions = 2;
    p.shape = shape;
    auto rock = kernels::make_rock(p);
    ASSERT_TRUE(rock.ok()) << rock.error().message;
    const kernels::Mesh& m = rock.value();
    EXPECT_EQ(m.triangle_count(), 20u * 16u);
    EXPECT_EQ(m.vertex_count(), 162u);  // 10 * 4^2 + 2
    EXPECT_TRUE(tests::is_closed_manifold(m));
    EXPECT_GT(tests::signed_volume(m), 0.0);
    EXPECT_TRUE(tests::normals_are_unit(m));
  }
}

TEST(Rock, EmbedSinksThatFractionOfTheHeightBelowTheOrigin) {
  kernels::RockParams p;
  p.embed = 0.25;
  const kernels::Mesh m = kernels::make_rock(p).value();
  const tests::Bounds b = tests::bounds(m);
  EXPECT_NEAR(-b.min.y / b.size().y, 0.25, 1e-4);
}

TEST(Rock, SameSeedSameBytesOtherSeedOtherShape) {
  kernels::RockParams p;
  p.seed = 7;
  const kernels::Mesh a = kernels::make_rock(p).value();
  const kernels::Mesh b = kernels::make_rock(p).value();
  EXPECT_EQ(a.positions, b.positions);
  p.seed = 8;
  const kernels::Mesh c = kernels::make_rock(p).value();
  EXPECT_NE(a.positions, c.positions);
}

TEST(Rock, BadParamsNameTheField) {
  kernels::RockParams p;
  p.radius = 0;
  EXPECT_EQ(kernels::make_rock(p).error().field, "radius");
  p = {};
  p.subdivisions = 7;  // 327680 triangles for one pebble: refused
  EXPECT_EQ(kernels::make_rock(p).error().field, "subdivisions");
  p = {};
  p.roughness = 1.5;
  EXPECT_EQ(kernels::make_rock(p).error().field, "roughness");
}

TEST(Stalactite, ClosedTaperedConeWithTipOnPlusY) {
  // One ring only: the tip fan attaches straight to the base ring, the smallest closed case.
  for (int rings : {1, 6}) {
    kernels::StalactiteParams p;
    p.rings = rings;
    p.radial_segments = 8;
    auto s = kernels::make_stalactite(p);
    ASSERT_TRUE(s.ok()) << s.error().message;
    const kernels::Mesh& m = s.value();
    const auto r = static_cast<std::size_t>(rings);
    EXPECT_EQ(m.vertex_count(), r * 8 + 1 + 8 + 1);
    EXPECT_EQ(m.triangle_count(), (r - 1) * 8 * 2 + 8 + 8);
    EXPECT_TRUE(tests::is_closed_manifold(m));
    EXPECT_GT(tests::signed_volume(m), 0.0);
    const tests::Bounds b = tests::bounds(m);
    EXPECT_FLOAT_EQ(static_cast<float>(b.max.y), 120.0f);
    EXPECT_LT(b.min.y, 0.0);  // the base is sunk into the ceiling
    EXPECT_GT(b.min.y, -10.0);
  }
}

TEST(Stalactite, SeedChangesTheSurfaceNotTheCounts) {
  kernels::StalactiteParams p;
  const kernels::Mesh a = kernels::make_stalactite(p).value();
  p.seed = 3;
  const kernels::Mesh b = kernels::make_stalactite(p).value();
  EXPECT_EQ(a.vertex_count(), b.vertex_count());
  EXPECT_NE(a.positions, b.positions);
  EXPECT_EQ(a.positions, kernels::make_stalactite(kernels::StalactiteParams{}).value().positions);
}

TEST(Stalactite, BadParamsNameTheField) {
  kernels::StalactiteParams p;
  p.radial_segments = 2;
  EXPECT_EQ(kernels::make_stalactite(p).error().field, "radial_segments");
  p = {};
  p.length = -1;
  EXPECT_EQ(kernels::make_stalactite(p).error().field, "length");
  p = {};
  p.taper = 0;
  EXPECT_EQ(kernels::make_stalactite(p).error().field, "taper");
}
