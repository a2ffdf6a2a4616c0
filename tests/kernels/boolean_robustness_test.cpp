// Issue 11: every geometry a designer can reach with one drag or one slider gives a closed,
// 2-manifold, self-intersection-free cave, or a clear error naming the mesh, on both Boolean
// routes. Each case is built the way the nodes build it: Spline -> Sweep (-> Noise) -> Boolean.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "nodes/kernels/boolean.hpp"
#include "nodes/kernels/noise.hpp"
#include "nodes/kernels/spline.hpp"
#include "nodes/kernels/sweep.hpp"
#include "tests/common/mesh_checks.hpp"

using grotto::kernels::BooleanParams;
using grotto::kernels::KernelErrc;
using grotto::kernels::Mesh;
using grotto::kernels::SweepResult;

namespace {

struct Passage {
  std::vector<glm::dvec3> points;
  double noise_amplitude = 0;
  double outer_radius = 300, inner_radius = 250;
};

struct Swept {
  SweepResult sweep;
  bool is_ok = false;
};

Swept sweep_passage(const Passage& passage, int subdivisions = 8, int resolution = 16) {
  grotto::kernels::SplineParams sp;
  for (const auto& p : passage.points) sp.points.push_back({p, std::nullopt, 1.0});
  sp.subdivisions = subdivisions;
  auto curve = grotto::kernels::sample_spline(sp);
  EXPECT_TRUE(curve.ok()) << curve.error().message;
  if (!curve.ok()) return {};
  grotto::kernels::SweepParams params;
  params.resolution = resolution;
  params.outer_radius = passage.outer_radius;
  params.inner_radius = passage.inner_radius;
  auto s = grotto::kernels::sweep_annulus(curve.value(), params);
  EXPECT_TRUE(s.ok()) << s.error().message;
  if (!s.ok()) return {};
  Swept out{std::move(s).value(), true};
  if (passage.noise_amplitude > 0) {
    grotto::kernels::NoiseParams np;
    np.amplitude = passage.noise_amplitude;
    np.scale = 0.004;
    np.octaves = 3;
    auto tube = grotto::kernels::displace_mesh(out.sweep.tube, np);
    auto tunnel = grotto::kernels::displace_mesh(out.sweep.tunnel, np);
    EXPECT_TRUE(tube.ok() && tunnel.ok());
    if (!tube.ok() || !tunnel.ok()) return {};
    out.sweep.tube = std::move(tube).value();
    out.sweep.tunnel = std::move(tunnel).value();
  }
  return out;
}

// Several passages merged into one solid and one cut, as the Merge node does.
struct Inputs {
  Mesh solid, cut;
  bool is_ok = false;
};

Inputs merged(const std::vector<Passage>& passages, int resolution = 16) {
  std::vector<Swept> swept;
  for (const Passage& p : passages) {
    swept.push_back(sweep_passage(p, 8, resolution));
    if (!swept.back().is_ok) return {};
  }
  std::vector<const Mesh*> tubes, tunnels;
  for (const Swept& s : swept) {
    tubes.push_back(&s.sweep.tube);
    tunnels.push_back(&s.sweep.tunnel);
  }
  auto solid = grotto::kernels::concatenate_meshes(tubes);
  auto cut = grotto::kernels::concatenate_meshes(tunnels);
  EXPECT_TRUE(solid.ok() && cut.ok());
  if (!solid.ok() || !cut.ok()) return {};
  return {std::move(solid).value(), std::move(cut).value(), true};
}

// A valid cave or a clear refusal: never anything in between.
void expect_cave_or_clear_error(const Inputs& in, bool is_localised, bool must_carve) {
  ASSERT_TRUE(in.is_ok);
  BooleanParams params;
  params.is_localised = is_localised;
  auto r = grotto::kernels::subtract_meshes(in.solid, in.cut, params);
  if (!r.ok()) {
    EXPECT_FALSE(must_carve) << r.error().message;
    EXPECT_EQ(r.error().code, KernelErrc::kFailed);
    EXPECT_GT(r.error().message.size(), 40u) << "a refusal says what to change";
    return;
  }
  EXPECT_EQ(r.value().stats.rounding_self_intersections, 0u);
  EXPECT_EQ(r.value().stats.rounding_degenerate_count, 0u);
  const auto d = grotto::kernels::diagnose_mesh(r.value().mesh);
  EXPECT_TRUE(d.is_closed);
  EXPECT_TRUE(d.is_valid);
  EXPECT_FALSE(d.has_self_intersections);
  EXPECT_EQ(d.degenerate_face_count, 0u);
  EXPECT_GT(d.volume, 0.0);
  EXPECT_TRUE(grotto::tests::is_closed_manifold(r.value().mesh));
}

void expect_both_routes(const std::vector<Passage>& passages, bool must_carve) {
  const Inputs in = merged(passages);
  {
    SCOPED_TRACE("localised route");
    expect_cave_or_clear_error(in, true, must_carve);
  }
  {
    SCOPED_TRACE("global route");
    expect_cave_or_clear_error(in, false, must_carve);
  }
}

}  // namespace

TEST(BooleanRobustness, BendTighterThanTheTubeGivesACave) {
  // The passage turns back with a turn radius (about 400 cm) under twice its outer radius, so
  // Sweep eases the inside of the bend; the legs, 800 cm apart, do not overlap.
  expect_both_routes({{{{0, 0, 0}, {1500, 0, 0}, {2300, 0, 400}, {1500, 0, 800}, {0, 0, 800}}}},
                     true);
}

TEST(BooleanRobustness, HairpinWhoseLegsOverlapGivesACaveOrARefusal) {
  // Issue 11's first crash: the passage folds back within less than its outer radius (300 cm),
  // so the wall on the inside of the bend would sweep through itself, and the two legs, 400 cm
  // apart, overlap along their length.
  expect_both_routes({{{{0, 0, 0}, {1500, 0, 0}, {2200, 0, 200}, {1500, 0, 400}, {0, 0, 400}}}},
                     false);
}

TEST(BooleanRobustness, TubesTouchingTangentiallyGiveACaveOrARefusal) {
  // Outer walls exactly 600 cm apart (2 x outer radius): they touch along a line, the case
  // exact arithmetic finds hardest.
  expect_both_routes({{{{0, 0, 0}, {3000, 0, 0}}}, {{{0, 600, 0}, {3000, 600, 0}}}}, false);
}

TEST(BooleanRobustness, PassagesRunningTogetherMergeIntoOneCave) {
  // Two passages 200 cm apart (less than one radius) over 20 m: one wide passage.
  expect_both_routes({{{{0, 0, 0}, {1000, 0, 0}, {3000, 0, 0}, {4000, 0, 0}}},
                      {{{0, 200, 1500}, {1000, 200, 0}, {3000, 200, 0}, {4000, 200, 1500}}}},
                     true);
}

TEST(BooleanRobustness, CrossingThroughAnEndCapGivesACave) {
  // The second passage starts inside the first one's wall, its open end cap cutting through it.
  expect_both_routes(
      {{{{0, 0, 0}, {2000, 0, 0}, {4000, 0, 0}}}, {{{2000, 0, 100}, {2000, 0, 2500}}}}, true);
}

TEST(BooleanRobustness, ThreePassagesThroughOneSpotGiveACaveOrARefusal) {
  expect_both_routes({{{{-2000, 0, 0}, {2000, 0, 0}}},
                      {{{0, 0, -2000}, {0, 0, 2000}}},
                      {{{-1500, 30, -1500}, {1500, 30, 1500}}}},
                     false);
}

TEST(BooleanRobustness, CrossingFarFromTheOriginGivesACave) {
  // 655 m from the origin (a point's x at 65536): float32 steps are 8 um there.
  const glm::dvec3 far(65536, 0, 0);
  expect_both_routes({{{far, far + glm::dvec3(2000, 0, 0), far + glm::dvec3(2000, 20, 1500),
                        far + glm::dvec3(1000, 37, 1500), far + glm::dvec3(1000, 37, -1500)}}},
                     true);
}

TEST(BooleanRobustness, NoiseFarAboveTheWallThicknessIsRefusedQuickly) {
  // Issue 11's hang: amplitude 65536 cm on a 50 cm wall shreds the tube; refused from the
  // overlap estimate before CGAL starts, with a message naming the Noise amplitude.
  const Inputs in = merged(
      {{{{0, 0, 0}, {2000, 0, 0}, {2000, 20, 1500}, {1000, 37, 1500}, {1000, 37, -1500}}, 65536}});
  ASSERT_TRUE(in.is_ok);
  for (bool is_localised : {true, false}) {
    BooleanParams params;
    params.is_localised = is_localised;
    auto r = grotto::kernels::subtract_meshes(in.solid, in.cut, params);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().field, "solid");
    EXPECT_NE(r.error().message.find("Noise amplitude"), std::string::npos) << r.error().message;
  }
}

TEST(BooleanRobustness, HighNoiseOnACrossingGivesACaveOrARefusal) {
  expect_both_routes(
      {{{{0, 0, 0}, {2000, 0, 0}, {2000, 20, 1500}, {1000, 37, 1500}, {1000, 37, -1500}}, 120}},
      false);
}

TEST(BooleanRobustness, TubeFarWiderThanItsCurveGivesACaveOrARefusal) {
  // A fuzz crash (tests/fuzz/regressions/self-crossing-s7-c9645-crash.json): radii 20284/7244
  // cm on a 15 m curve. Every section is eased, the walls are squeezed flat onto one another,
  // and three of their faces meet along one line; CGAL 5.5's autorefinement then read a point
  // that was not there. Such triples are now found first.
  Passage wide{
      {{0, 0, 0}, {1500, 0, 0}, {2000, 0, 800}, {1200, 0, 1400}, {600, 0, 400}}, 0, 20284, 7244};
  expect_both_routes({wide}, false);
}

TEST(BooleanRobustness, OpenEndInsideACrossingIsLiftedOffTheHull) {
  // An open end inside another passage: the cut's end disc is also in the hull, coplanar and
  // the same way round. Its centre is lifted off the hull's copy (a fan's coplanar pairs
  // otherwise cost CGAL R^2: 8 s at R = 256), and the cave is the same closed, valid surface.
  const Inputs in =
      merged({{{{0, 0, 0}, {2000, 0, 0}, {4000, 0, 0}}}, {{{2000, 0, 100}, {2000, 0, 2500}}}}, 64);
  ASSERT_TRUE(in.is_ok);
  for (bool is_localised : {true, false}) {
    SCOPED_TRACE(is_localised ? "localised route" : "global route");
    BooleanParams params;
    params.is_localised = is_localised;
    auto r = grotto::kernels::subtract_meshes(in.solid, in.cut, params);
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_GE(r.value().stats.lifted_vertices, 1u);
    // A cluster with a lifted patch is not united, so its difference is CGAL's: the same cave as
    // with the direct one off.
    params.subtracts_nested_directly = false;
    auto reference = grotto::kernels::subtract_meshes(in.solid, in.cut, params);
    ASSERT_TRUE(reference.ok()) << reference.error().message;
    EXPECT_EQ(r.value().stats.nested_differences, 0u);
    ASSERT_FALSE(r.value().mesh.indices.empty());
    EXPECT_EQ(r.value().mesh.positions, reference.value().mesh.positions);
    EXPECT_EQ(r.value().mesh.indices, reference.value().mesh.indices);
    const auto d = grotto::kernels::diagnose_mesh(r.value().mesh);
    EXPECT_TRUE(d.is_closed && d.is_valid);
    EXPECT_FALSE(d.has_self_intersections);
    EXPECT_GT(d.volume, 0.0);
  }
}
