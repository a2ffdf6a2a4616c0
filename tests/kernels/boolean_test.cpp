#include "nodes/kernels/boolean.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "nodes/kernels/noise.hpp"
#include "nodes/kernels/spline.hpp"
#include "nodes/kernels/sweep.hpp"
#include "nodes/kernels/weld.hpp"
#include "tests/common/mesh_checks.hpp"

using grotto::kernels::BooleanParams;
using grotto::kernels::BooleanResult;
using grotto::kernels::KernelErrc;
using grotto::kernels::Mesh;
using grotto::kernels::SweepResult;

namespace {

SweepResult swept(const std::vector<glm::dvec3>& points, int subdivisions = 8, int resolution = 16) {
  grotto::kernels::SplineParams sp;
  for (const auto& p : points) sp.points.push_back({p, std::nullopt, 1.0});
  sp.subdivisions = subdivisions;
  auto curve = grotto::kernels::sample_spline(sp);
  EXPECT_TRUE(curve.ok());
  grotto::kernels::SweepParams params;
  params.resolution = resolution;
  auto s = grotto::kernels::sweep_annulus(curve.value(), params);
  EXPECT_TRUE(s.ok());
  return std::move(s).value();
}

// Both meshes displaced by the same noise field (what two Noise nodes with one seed give).
SweepResult noisy(const SweepResult& s, double amplitude, int octaves = 3) {
  grotto::kernels::NoiseParams np;
  np.amplitude = amplitude;
  np.scale = 0.01;
  np.octaves = octaves;
  auto tube = grotto::kernels::displace_mesh(s.tube, np);
  auto tunnel = grotto::kernels::displace_mesh(s.tunnel, np);
  EXPECT_TRUE(tube.ok() && tunnel.ok());
  SweepResult out;
  if (tube.ok() && tunnel.ok()) {
    out.tube = std::move(tube).value();
    out.tunnel = std::move(tunnel).value();
  }
  return out;
}

// The passage from (1000, 37, 1500) to (1000, 37, -1500) runs back through the first segment
// near (1000, 0, 0), at almost the same height: both tubes' walls cross each other's passages.
const std::vector<glm::dvec3> kCrossing = {
    {0, 0, 0}, {2000, 0, 0}, {2000, 20, 1500}, {1000, 37, 1500}, {1000, 37, -1500}};

// A closed axis-aligned box, outward, 12 triangles.
Mesh box(glm::vec3 lo, glm::vec3 hi) {
  Mesh m;
  for (int i = 0; i < 8; ++i)
    m.positions.emplace_back(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z);
  m.indices = {0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4,
               2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};
  return m;
}

void expect_guarantees(const BooleanResult& r) {
  const auto d = grotto::kernels::diagnose_mesh(r.mesh);
  EXPECT_TRUE(d.is_polygon_mesh);
  EXPECT_TRUE(d.is_closed);
  EXPECT_TRUE(d.is_valid);
  EXPECT_FALSE(d.has_self_intersections);
  EXPECT_TRUE(d.is_outward_oriented);
  EXPECT_EQ(d.degenerate_face_count, 0u);
  EXPECT_EQ(d.component_count, 1u);  // open entrances: one connected surface
  EXPECT_GT(d.volume, 0.0);
  EXPECT_TRUE(grotto::tests::is_closed_manifold(r.mesh));
  EXPECT_TRUE(grotto::tests::all_finite(r.mesh));
  EXPECT_TRUE(grotto::tests::normals_are_unit(r.mesh, 1e-3));
  EXPECT_EQ(r.mesh.uvs.size(), r.mesh.positions.size());
  EXPECT_EQ(r.stats.rounding_self_intersections, 0u);
}

}  // namespace

TEST(Boolean, TubeWithoutCrossingsKeepsItsVolume) {
  // Hard because the cut's wall coincides exactly with the solid's inner wall everywhere.
  const SweepResult s = swept({{0, 0, 0}, {1500, 0, 0}, {3000, 200, 800}});
  auto r = grotto::kernels::subtract_meshes(s.tube, s.tunnel, {});
  ASSERT_TRUE(r.ok()) << r.error().message;
  expect_guarantees(r.value());
  EXPECT_EQ(r.value().stats.solid_self_intersections, 0u);
  const double v = grotto::tests::signed_volume(s.tube);
  EXPECT_NEAR(grotto::tests::signed_volume(r.value().mesh), v, 1e-4 * v);
}

TEST(Boolean, SelfCrossingTubeIsCarvedOpenAndWalkable) {
  const SweepResult s = swept(kCrossing);
  auto r = grotto::kernels::subtract_meshes(s.tube, s.tunnel, {});
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_GT(r.value().stats.solid_self_intersections, 0u);
  EXPECT_GT(r.value().stats.cut_self_intersections, 0u);
  expect_guarantees(r.value());
  // The union of walls has less volume than the two overlapping tubes.
  EXPECT_LT(grotto::tests::signed_volume(r.value().mesh), grotto::tests::signed_volume(s.tube));
  // Walking along either axis through the crossing meets no wall; inside a wall is solid.
  const std::vector<glm::dvec3> segments = {{1000, 37, 700}, {1000, 37, -700},
                                            {300, 0, 0},     {1700, 0, 0}};
  for (bool hit : grotto::kernels::segments_hit_surface(r.value().mesh, segments))
    EXPECT_FALSE(hit);
  const auto sides = grotto::kernels::classify_points(
      r.value().mesh, {{1000, 20, 0}, {500, 275, 0}, {1000, 37, -1000}, {1000, 312, -1000}});
  EXPECT_EQ(sides, (std::vector<int>{-1, 1, -1, 1}));
}

TEST(Boolean, HighAmplitudeNoiseKeepsTheGuarantees) {
  // 80 cm on a 50 cm wall: the cut surfaces bulge through each other near the crossing.
  const SweepResult s = noisy(swept(kCrossing), 80);
  auto r = grotto::kernels::subtract_meshes(s.tube, s.tunnel, {});
  ASSERT_TRUE(r.ok()) << r.error().message;
  expect_guarantees(r.value());
}

TEST(Boolean, SmallFragmentsAreRemoved) {
  // A 10 cm box far from the tube: a separate piece of 600 cm^2, below the 1 m^2 default.
  const SweepResult s = swept({{0, 0, 0}, {1500, 0, 0}});
  Mesh solid = s.tube;
  const Mesh pebble = box({5000, 0, 0}, {5010, 10, 10});
  const auto base = static_cast<std::uint32_t>(solid.positions.size());
  solid.positions.insert(solid.positions.end(), pebble.positions.begin(), pebble.positions.end());
  for (std::uint32_t i : pebble.indices) solid.indices.push_back(base + i);
  solid.normals.clear();
  solid.uvs.clear();
  auto r = grotto::kernels::subtract_meshes(solid, s.tunnel, {});
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r.value().stats.removed_fragment_count, 1u);
  EXPECT_NEAR(r.value().stats.removed_fragment_area, 600.0, 1e-6);
  EXPECT_EQ(r.value().stats.component_count, 1u);
  EXPECT_LT(grotto::tests::bounds(r.value().mesh).max.x, 4000.0);
}

TEST(Boolean, UvsAndNormalsComeFromTheSourceTriangles) {
  // Every carved vertex keeps a UV inside the input's UV range, and faces from the cut face the
  // passage: their normals point towards the axis of the straight tube.
  const SweepResult s = swept({{0, 0, 0}, {1500, 0, 0}}, 4, 12);
  auto r = grotto::kernels::subtract_meshes(s.tube, s.tunnel, {});
  ASSERT_TRUE(r.ok()) << r.error().message;
  const Mesh& m = r.value().mesh;
  float u_max = 0;
  for (const auto& uv : s.tube.uvs) u_max = std::max(u_max, uv.x);
  for (std::size_t v = 0; v < m.positions.size(); ++v) {
    const glm::vec3 p = m.positions[v];
    if (p.x < 1 || p.x > 1499) continue;  // end caps have planar UVs
    EXPECT_GE(m.uvs[v].x, -1e-4f);
    EXPECT_LE(m.uvs[v].x, u_max + 1e-4f);
    const float radial = std::sqrt(p.y * p.y + p.z * p.z);
    const bool is_inner_wall = std::abs(radial - 250.0f) < 1.0f && p.x > 1 && p.x < 1499;
    if (is_inner_wall) {
      EXPECT_LT(glm::dot(m.normals[v], glm::vec3(0, p.y, p.z)), 0.0f);
    }
  }
}

TEST(Boolean, SameInputGivesTheSameBytes) {
  const SweepResult s = swept(kCrossing);
  auto a = grotto::kernels::subtract_meshes(s.tube, s.tunnel, {});
  auto b = grotto::kernels::subtract_meshes(s.tube, s.tunnel, {});
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a.value().mesh.positions, b.value().mesh.positions);
  EXPECT_EQ(a.value().mesh.indices, b.value().mesh.indices);
  EXPECT_EQ(a.value().mesh.uvs, b.value().mesh.uvs);
}

TEST(Boolean, BadInputsNameTheMeshAndNeverCrash) {
  const Mesh cube = box({0, 0, 0}, {100, 100, 100});
  const Mesh small = box({10, 10, 10}, {20, 20, 20});
  auto expect_invalid = [](const Mesh& solid, const Mesh& cut, const std::string& field) {
    auto r = grotto::kernels::subtract_meshes(solid, cut, {});
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, KernelErrc::kInvalidInput);
    EXPECT_EQ(r.error().field, field) << r.error().message;
    EXPECT_NE(r.error().message.find(field), std::string::npos) << r.error().message;
  };
  // Open: one face missing leaves three border edges.
  Mesh open = cube;
  open.indices.resize(open.indices.size() - 3);
  expect_invalid(open, small, "solid");
  // Non-manifold: a duplicated triangle puts three faces on each of its edges.
  Mesh non_manifold = small;
  non_manifold.indices.insert(non_manifold.indices.end(), small.indices.begin(), small.indices.begin() + 3);
  expect_invalid(cube, non_manifold, "cut");
  expect_invalid(Mesh{}, small, "solid");
  // Inside out: every triangle reversed.
  Mesh reversed = cube;
  for (std::size_t t = 0; t < reversed.indices.size(); t += 3) std::swap(reversed.indices[t], reversed.indices[t + 1]);
  expect_invalid(reversed, small, "solid");
  // Out-of-range index and a NaN position.
  Mesh bad_index = cube;
  bad_index.indices[0] = 99;
  expect_invalid(bad_index, small, "solid");
  Mesh nan = small;
  nan.positions[0].x = std::nanf("");
  expect_invalid(cube, nan, "cut");
  // Degenerate: a tetrahedron-like closed mesh with a collapsed triangle (two corners alike).
  Mesh collapsed = small;
  collapsed.indices[1] = collapsed.indices[0];
  auto r = grotto::kernels::subtract_meshes(cube, collapsed, {});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().field, "cut");

  BooleanParams p;
  p.min_fragment = -1;
  auto bad_param = grotto::kernels::subtract_meshes(cube, small, p);
  ASSERT_FALSE(bad_param.ok());
  EXPECT_EQ(bad_param.error().field, "min_fragment");
}

TEST(Boolean, EmptyResultIsAnError) {
  auto r = grotto::kernels::subtract_meshes(box({10, 10, 10}, {20, 20, 20}), box({0, 0, 0}, {100, 100, 100}), {});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, KernelErrc::kFailed);
  EXPECT_NE(r.error().message.find("empty"), std::string::npos);
}

TEST(Boolean, SizeBoundAndCancellationFailCleanly) {
  const SweepResult s = swept(kCrossing);
  BooleanParams tight;
  tight.max_triangle_count = 1000;
  auto too_big = grotto::kernels::subtract_meshes(s.tube, s.tunnel, tight);
  ASSERT_FALSE(too_big.ok());
  EXPECT_EQ(too_big.error().code, KernelErrc::kTooLarge);

  BooleanParams cancelled;
  cancelled.is_cancelled = [] { return true; };
  auto stopped = grotto::kernels::subtract_meshes(s.tube, s.tunnel, cancelled);
  ASSERT_FALSE(stopped.ok());
  EXPECT_NE(stopped.error().message.find("cancelled"), std::string::npos);

  // Progress is reported, increasing, ending at 1.
  std::vector<double> seen;
  BooleanParams watched;
  watched.report_progress = [&](double f) { seen.push_back(f); };
  ASSERT_TRUE(grotto::kernels::subtract_meshes(s.tube, s.tunnel, watched).ok());
  ASSERT_FALSE(seen.empty());
  EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
  EXPECT_EQ(seen.back(), 1.0);
}

namespace {

struct Carved {
  BooleanResult local, global;
};

// The same inputs carved span by span (the default) and as whole meshes.
Carved carve_both_ways(const Mesh& solid, const Mesh& cut) {
  BooleanParams whole;
  whole.is_localised = false;
  auto local = grotto::kernels::subtract_meshes(solid, cut, {});
  auto global = grotto::kernels::subtract_meshes(solid, cut, whole);
  EXPECT_TRUE(local.ok()) << local.error().message;
  EXPECT_TRUE(global.ok()) << global.error().message;
  if (!local.ok() || !global.ok()) return {};
  return {std::move(local).value(), std::move(global).value()};
}

void expect_same_cave(const Carved& c) {
  expect_guarantees(c.local);
  expect_guarantees(c.global);
  const auto l = grotto::kernels::diagnose_mesh(c.local.mesh);
  const auto g = grotto::kernels::diagnose_mesh(c.global.mesh);
  EXPECT_NEAR(l.volume, g.volume, 1e-6 * g.volume);
  EXPECT_NEAR(l.area, g.area, 1e-6 * g.area);
  EXPECT_EQ(c.local.stats.component_count, c.global.stats.component_count);
  EXPECT_EQ(c.global.stats.localised_spans, 0u);
}

}  // namespace

TEST(BooleanLocalised, CarvingOnlyTheCrossingSpansGivesTheSameCave) {
  const SweepResult s = swept(kCrossing);
  const Carved c = carve_both_ways(s.tube, s.tunnel);
  expect_same_cave(c);
  // The crossing is two spans (one per pass through it); most of the tube is copied untouched.
  EXPECT_EQ(c.local.stats.localised_spans, 2u);
  EXPECT_GT(c.local.stats.copied_triangles, 0u);
  EXPECT_LT(c.local.stats.carved_input_triangles,
            (s.tube.triangle_count() + s.tunnel.triangle_count()) / 2);
}

TEST(BooleanLocalised, HighAmplitudeNoiseGivesTheSameCave) {
  // 80 cm on a 50 cm wall pushes the inner wall through the outer one in places: those places
  // are found as intersections too and carved with the crossing.
  const SweepResult plain = swept(kCrossing);
  const SweepResult s = noisy(plain, 80);
  ASSERT_EQ(s.tube.sections, plain.tube.sections);  // Noise keeps the cross-sections
  const Carved c = carve_both_ways(s.tube, s.tunnel);
  expect_same_cave(c);
  EXPECT_GT(c.local.stats.localised_spans, 0u);
}

TEST(BooleanLocalised, MergedTubesMeetingAtAJunctionGiveTheSameCave) {
  // Two tubes crossing at right angles, merged into one solid and one cut: the spans are found
  // per tube (each is its own connected piece with its own sections).
  const SweepResult a = swept({{-1500, 0, 0}, {0, 0, 0}, {1500, 0, 0}});
  const SweepResult b = swept({{0, 40, -1500}, {0, 40, 0}, {0, 40, 1500}});
  auto solid = grotto::kernels::concatenate_meshes({&a.tube, &b.tube});
  auto cut = grotto::kernels::concatenate_meshes({&a.tunnel, &b.tunnel});
  ASSERT_TRUE(solid.ok() && cut.ok());
  ASSERT_EQ(solid.value().sections.size(), solid.value().vertex_count());
  const Carved c = carve_both_ways(solid.value(), cut.value());
  expect_same_cave(c);
  EXPECT_EQ(c.local.stats.localised_spans, 2u);
}

TEST(BooleanLocalised, TubeWithoutCrossingsIsCopiedUnchanged) {
  const SweepResult s = swept({{0, 0, 0}, {1500, 0, 0}, {3000, 200, 800}});
  auto r = grotto::kernels::subtract_meshes(s.tube, s.tunnel, {});
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r.value().stats.localised_spans, 0u);
  EXPECT_EQ(r.value().stats.carved_input_triangles, 0u);
  EXPECT_EQ(r.value().stats.copied_triangles, s.tube.triangle_count());
  EXPECT_EQ(r.value().mesh.triangle_count(), s.tube.triangle_count());
  expect_guarantees(r.value());
}

TEST(BooleanLocalised, WithoutSectionsTheWholeMeshesAreCarved) {
  // A mesh that was not swept (e.g. loaded from a file) has no sections: the global route runs
  // and gives the same cave.
  SweepResult s = swept(kCrossing);
  Mesh tube = s.tube, tunnel = s.tunnel;
  tube.sections.clear();
  tunnel.sections.clear();
  auto r = grotto::kernels::subtract_meshes(tube, tunnel, {});
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r.value().stats.localised_spans, 0u);
  EXPECT_EQ(r.value().stats.carved_input_triangles, tube.triangle_count() + tunnel.triangle_count());
  auto local = grotto::kernels::subtract_meshes(s.tube, s.tunnel, {});
  ASSERT_TRUE(local.ok());
  EXPECT_NEAR(grotto::tests::signed_volume(r.value().mesh),
              grotto::tests::signed_volume(local.value().mesh),
              1e-6 * grotto::tests::signed_volume(local.value().mesh));
}

TEST(BooleanLocalised, CarvedSpansSewOntoTheUntouchedRingsWithoutSeams) {
  // Where a carved span meets copied triangles (on input vertices), both sides use the same
  // vertices: no copy of a ring vertex differs from another by rounding alone.
  // After Noise the tunnel's normals are computed on their own, so they differ from the tube's
  // inner wall by rounding: the carved passage wall must take the tube's.
  const SweepResult s = noisy(swept(kCrossing), 40, 1);
  auto r = grotto::kernels::subtract_meshes(s.tube, s.tunnel, {});
  ASSERT_TRUE(r.ok());
  const Mesh& m = r.value().mesh;
  // Copies at one position with bit-identical normals are UV seams; copies whose normals differ
  // only by rounding would be a seam between carved and copied triangles.
  std::set<std::array<float, 3>> input_positions;  // the rings are input vertices
  for (const glm::vec3& q : s.tube.positions) input_positions.insert({q.x, q.y, q.z});
  std::map<std::array<float, 3>, std::vector<glm::vec3>> normals_at;
  for (std::size_t v = 0; v < m.positions.size(); ++v)
    normals_at[{m.positions[v].x, m.positions[v].y, m.positions[v].z}].push_back(m.normals[v]);
  std::size_t near_duplicates = 0;
  for (const auto& [p, normals] : normals_at)
    for (std::size_t i = 0; i < normals.size(); ++i)
      for (std::size_t j = i + 1; j < normals.size(); ++j)
        if (normals[i] != normals[j] && glm::dot(normals[i], normals[j]) > 0.9999f &&
            input_positions.count(p) != 0)
          ++near_duplicates;
  EXPECT_EQ(near_duplicates, 0u);
}

TEST(BooleanSealed, SealedCrossingCaveIsAnOuterSkinAndOneCavity) {
  // Sealed ends: the carved cave is two closed surfaces, the outside of the rock and the
  // passage inside it, and nothing else; the ends are solid rock.
  grotto::kernels::SplineParams sp;
  for (const auto& q : kCrossing) sp.points.push_back({q, std::nullopt, 1.0});
  sp.subdivisions = 8;
  auto curve = grotto::kernels::sample_spline(sp);
  ASSERT_TRUE(curve.ok());
  grotto::kernels::SweepParams params;
  params.resolution = 16;
  params.is_sealed = true;
  auto s = grotto::kernels::sweep_annulus(curve.value(), params);
  ASSERT_TRUE(s.ok()) << s.error().message;
  const Carved c = carve_both_ways(s.value().tube, s.value().tunnel);
  for (const BooleanResult* r : {&c.local, &c.global}) {
    const auto d = grotto::kernels::diagnose_mesh(r->mesh);
    EXPECT_TRUE(d.is_closed);
    EXPECT_TRUE(d.is_valid);
    EXPECT_FALSE(d.has_self_intersections);
    EXPECT_EQ(d.degenerate_face_count, 0u);
    EXPECT_EQ(d.component_count, 2u);
    EXPECT_EQ(r->stats.component_count, 2u);
    EXPECT_GT(d.volume, 0.0);
    EXPECT_EQ(r->stats.rounding_self_intersections, 0u);
    // In the passage at the crossing: outside the solid. On the axis 20 cm in from the first
    // end: inside the rock plug. Outside the tube: outside.
    const auto sides = grotto::kernels::classify_points(
        r->mesh, {{1000, 20, 0}, {20, 0, 0}, {500, 275, 0}, {500, 400, 0}});
    EXPECT_EQ(sides, (std::vector<int>{-1, 1, 1, -1}));
  }
  EXPECT_GT(c.local.stats.localised_spans, 0u);
  const auto l = grotto::kernels::diagnose_mesh(c.local.mesh);
  const auto g = grotto::kernels::diagnose_mesh(c.global.mesh);
  EXPECT_NEAR(l.volume, g.volume, 1e-6 * g.volume);
}

TEST(BooleanLocalised, FarApartCrossingsAreCarvedAsSeparateClustersAndGiveTheSameCave) {
  // Two junctions 100 m apart: their spans never touch, so they are carved independently (in
  // parallel); the result equals carving everything at once, and is the same on every run.
  const SweepResult a = swept({{-1500, 0, 0}, {0, 0, 0}, {1500, 0, 0}});
  const SweepResult b = swept({{0, 40, -1500}, {0, 40, 0}, {0, 40, 1500}});
  const SweepResult c = swept({{8500, 0, 0}, {10000, 0, 0}, {11500, 0, 0}});
  const SweepResult d = swept({{10000, -30, -1500}, {10000, -30, 0}, {10000, -30, 1500}});
  auto solid = grotto::kernels::concatenate_meshes({&a.tube, &b.tube, &c.tube, &d.tube});
  auto cut = grotto::kernels::concatenate_meshes({&a.tunnel, &b.tunnel, &c.tunnel, &d.tunnel});
  ASSERT_TRUE(solid.ok() && cut.ok());
  const Carved both = carve_both_ways(solid.value(), cut.value());
  const auto l = grotto::kernels::diagnose_mesh(both.local.mesh);
  const auto g = grotto::kernels::diagnose_mesh(both.global.mesh);
  EXPECT_TRUE(l.is_closed);
  EXPECT_FALSE(l.has_self_intersections);
  EXPECT_EQ(l.component_count, 2u);  // two separate caves
  EXPECT_NEAR(l.volume, g.volume, 1e-6 * g.volume);
  EXPECT_NEAR(l.area, g.area, 1e-6 * g.area);
  EXPECT_EQ(both.local.stats.localised_spans, 4u);
  EXPECT_EQ(both.local.stats.carved_clusters, 2u);
  auto again = grotto::kernels::subtract_meshes(solid.value(), cut.value(), {});
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again.value().mesh.positions, both.local.mesh.positions);
  EXPECT_EQ(again.value().mesh.indices, both.local.mesh.indices);
}

TEST(BooleanRounding, ExactlySymmetricCrossingStaysCleanInFloat32) {
  // Both passages at exactly the same height, mirror-image rings: the carve makes slivers
  // thinner than a float step, which flipped over when rounded (8 intersecting triangles before
  // snapping). Their shortest edges are collapsed before rounding, on both routes.
  const SweepResult s = swept({{0, 0, 0}, {2000, 0, 0}, {2000, 0, 1500}, {1000, 0, 1500}, {1000, 0, -1500}});
  const Carved c = carve_both_ways(s.tube, s.tunnel);
  expect_same_cave(c);
  EXPECT_GT(c.local.stats.snapped_edges + c.global.stats.snapped_edges, 0u);
}

TEST(BooleanRounding, PaperCaveUnder80CmOfNoiseKeepsTheGuarantees) {
  // The paper's self-crossing cave with 80 cm of noise on its 50 cm wall: the inner wall breaks
  // through the outer one in many places (several clusters), and rounding the carve to float32
  // needs snapping; the result keeps every guarantee and equals the global route.
  grotto::kernels::SplineParams sp;
  for (const auto& q : std::vector<glm::dvec3>{{0, 0, 0}, {1500, 0, 0}, {3000, 100, 800}, {3300, 200, 2400},
                                               {2100, 250, 3300}, {900, 150, 2700}, {1200, 60, 1200},
                                               {1700, 0, -1200}, {3000, -100, -2400}, {4600, -200, -2100}})
    sp.points.push_back({q, std::nullopt, 1.0});
  sp.subdivisions = 16;
  auto curve = grotto::kernels::sample_spline(sp);
  ASSERT_TRUE(curve.ok());
  auto plain = grotto::kernels::sweep_annulus(curve.value(), {});
  ASSERT_TRUE(plain.ok());
  grotto::kernels::NoiseParams np;
  np.amplitude = 80;
  np.scale = 0.01;
  np.octaves = 3;
  np.seed = 1;
  auto tube = grotto::kernels::displace_mesh(plain.value().tube, np);
  auto tunnel = grotto::kernels::displace_mesh(plain.value().tunnel, np);
  ASSERT_TRUE(tube.ok() && tunnel.ok());
  const Carved c = carve_both_ways(tube.value(), tunnel.value());
  expect_same_cave(c);
  EXPECT_GT(c.local.stats.carved_clusters, 1u);
  EXPECT_GT(c.local.stats.snapped_edges, 0u);
}

// A crossing, a noisy crossing and a junction of merged tubes (solid, cut): clusters whose
// spans are each free of self-intersections, so the localised route unites them span by span.
struct CrossingCases {
  SweepResult crossing = swept(kCrossing);
  SweepResult rough = noisy(crossing, 30);
  SweepResult a = swept({{-1500, 0, 0}, {0, 0, 0}, {1500, 0, 0}});
  SweepResult b = swept({{0, 40, -1500}, {0, 40, 0}, {0, 40, 1500}});
  grotto::kernels::KernelResult<Mesh> junction_solid =
      grotto::kernels::concatenate_meshes({&a.tube, &b.tube});
  grotto::kernels::KernelResult<Mesh> junction_cut =
      grotto::kernels::concatenate_meshes({&a.tunnel, &b.tunnel});
  bool is_ok = junction_solid.ok() && junction_cut.ok();

  std::vector<std::pair<const Mesh*, const Mesh*>> list() const {
    return {{&crossing.tube, &crossing.tunnel},
            {&rough.tube, &rough.tunnel},
            {&junction_solid.value(), &junction_cut.value()}};
  }
};

TEST(BooleanLocalised, UnitingSpansOneByOneGivesTheSameBytesAsAutorefining) {
  // Uniting a cluster's spans by corefinement, one span at a time, replaces the autorefinement
  // of the cluster as one mesh where every span is free of self-intersections: same cave, same
  // bytes, for a crossing, a noisy crossing and a junction of merged tubes.
  const CrossingCases crossings;
  ASSERT_TRUE(crossings.is_ok);
  const auto cases = crossings.list();
  BooleanParams autorefined;
  autorefined.is_united_by_span = false;
  for (const auto& [solid, cut] : cases) {
    auto united = grotto::kernels::subtract_meshes(*solid, *cut, {});
    auto reference = grotto::kernels::subtract_meshes(*solid, *cut, autorefined);
    ASSERT_TRUE(united.ok()) << united.error().message;
    ASSERT_TRUE(reference.ok()) << reference.error().message;
    EXPECT_GT(united.value().stats.united_clusters, 0u);
    EXPECT_EQ(reference.value().stats.united_clusters, 0u);
    EXPECT_GT(united.value().stats.cut_self_intersections, 0u);
    expect_guarantees(united.value());
    ASSERT_FALSE(united.value().mesh.indices.empty());
    EXPECT_EQ(united.value().mesh.positions, reference.value().mesh.positions);
    EXPECT_EQ(united.value().mesh.indices, reference.value().mesh.indices);
  }
}

TEST(BooleanLocalised, ANestedCutIsSubtractedDirectlyWithTheSameCave) {
  // Where spans carve a crossing, the hulls' union and the tunnels' union never meet (each
  // tunnel lies inside its own hull), so the difference is the hulls' union with the tunnels'
  // faces added reversed, without CGAL's search for intersections: the same cave, to the byte,
  // as CGAL's difference, for a crossing, a noisy crossing and a junction of merged tubes. The
  // global route (the solid's inner wall is the cut's) always takes CGAL's: the same cave.
  const CrossingCases crossings;
  ASSERT_TRUE(crossings.is_ok);
  const auto cases = crossings.list();
  for (const bool is_localised : {true, false}) {
    SCOPED_TRACE(is_localised ? "localised route" : "global route");
    BooleanParams direct_params, reference_params;
    direct_params.is_localised = reference_params.is_localised = is_localised;
    reference_params.subtracts_nested_directly = false;
    for (const auto& [solid, cut] : cases) {
      auto direct = grotto::kernels::subtract_meshes(*solid, *cut, direct_params);
      auto reference = grotto::kernels::subtract_meshes(*solid, *cut, reference_params);
      ASSERT_TRUE(direct.ok()) << direct.error().message;
      ASSERT_TRUE(reference.ok()) << reference.error().message;
      EXPECT_EQ(direct.value().stats.nested_differences > 0, is_localised);
      EXPECT_EQ(reference.value().stats.nested_differences, 0u);
      expect_guarantees(direct.value());
      ASSERT_FALSE(direct.value().mesh.indices.empty());
      EXPECT_EQ(direct.value().mesh.positions, reference.value().mesh.positions);
      EXPECT_EQ(direct.value().mesh.normals, reference.value().mesh.normals);
      EXPECT_EQ(direct.value().mesh.indices, reference.value().mesh.indices);
    }
  }
}

TEST(BooleanLocalised, CrossingFarFromTheOriginIsRefusedBeforeCarving) {
  // 22 km out float32 steps are 0.25 cm, too coarse to round carved walls to without moving
  // them visibly, so the crossing is refused as soon as the broad phase has found it, naming
  // where.
  SweepResult s = swept(kCrossing);
  for (Mesh* m : {&s.tube, &s.tunnel})
    for (glm::vec3& p : m->positions) p.x += 2200000.0f;
  BooleanParams params;
  params.max_global_triangle_count = 2000;  // no fallback to carving it whole (27,840 triangles)
  auto r = grotto::kernels::subtract_meshes(s.tube, s.tunnel, params);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().field, "solid");
  EXPECT_NE(r.error().message.find("farther from the origin than 2097152 cm"), std::string::npos)
      << r.error().message;
  // The same crossing at the origin carves (the limit is about the distance, nothing else).
  const SweepResult near = swept(kCrossing);
  params.max_global_triangle_count = BooleanParams{}.max_global_triangle_count;
  auto carved = grotto::kernels::subtract_meshes(near.tube, near.tunnel, params);
  EXPECT_TRUE(carved.ok()) << carved.error().message;
}

TEST(BooleanLocalised, CrossingsOutToTheRefusalDistanceCarve) {
  // Between 1 km and 20 km from the origin float32 steps are 0.008 to 0.125 cm. The looping
  // cave at N = 2048 crosses itself out to 12.8 km and carves; so do these.
  for (const float offset : {100000.0f, 206000.0f, 300000.0f, 450000.0f, 600000.0f, 1000000.0f,
                             1300000.0f, 1600000.0f, 2000000.0f}) {
    const SweepResult near = noisy(swept(kCrossing), 60);
    SweepResult s = near;
    for (Mesh* m : {&s.tube, &s.tunnel})
      for (glm::vec3& p : m->positions) p.x += offset;
    auto r = grotto::kernels::subtract_meshes(s.tube, s.tunnel, {});
    ASSERT_TRUE(r.ok()) << offset << ": " << r.error().message;
    expect_guarantees(r.value());
  }
}

TEST(BooleanLocalised, FarCrossingsThatOnlyTheWideningSnapsRoundCleanlyCarve) {
  // Two crossings, 9 and 13 km out (float32 steps 0.0625 and 0.125 cm), whose carved walls
  // neither the scaled nor the fixed snapping thresholds round cleanly: one has a sliver across
  // from another input triangle, the other needs an edge of a few float steps collapsed.
  struct Case {
    int subdivisions, resolution;
    double amplitude;
    float offset;
  };
  for (const Case& c : {Case{11, 32, 60, 919909.0f}, Case{11, 20, 50, 1279846.0f}}) {
    SweepResult s = noisy(swept(kCrossing, c.subdivisions, c.resolution), c.amplitude);
    for (Mesh* m : {&s.tube, &s.tunnel}) {
      for (glm::vec3& p : m->positions) {
        p.x += c.offset;
        p.z += 0.37f * c.offset;
      }
    }
    auto r = grotto::kernels::subtract_meshes(s.tube, s.tunnel, {});
    ASSERT_TRUE(r.ok()) << c.offset << ": " << r.error().message;
    EXPECT_GE(r.value().stats.widely_snapped_clusters, 1u) << c.offset;
    expect_guarantees(r.value());
  }
}

namespace {

// Issue 14's looping cave with N points (Y-up), swept and displaced like the shipped graph:
// N / 8 crossings. Carved whole: the sweep's frames, so its triangles at a crossing, depend on
// all of the path.
// Returns how many clusters needed the widening snaps.
std::size_t expect_looping_cave_carves(int count) {
  grotto::kernels::SplineParams sp;
  for (int i = 0; i < count; ++i) {
    const double t = -M_PI + i * 2.0 * M_PI * (count / 8.0) / (count - 1);
    const double x = 800.0 * t - 2400.0 * std::sin(t), y = 2400.0 * std::cos(t),
                 z = 500.0 * std::cos(t) - 30.0 * t;
    sp.points.push_back({glm::dvec3(x, z, -y), std::nullopt, 1.0});
  }
  sp.subdivisions = 16;
  auto curve = grotto::kernels::sample_spline(sp);
  EXPECT_TRUE(curve.ok());
  if (!curve.ok()) return 0;
  grotto::kernels::SweepParams params;
  auto swept_cave = grotto::kernels::sweep_annulus(curve.value(), params);
  EXPECT_TRUE(swept_cave.ok());
  if (!swept_cave.ok()) return 0;
  grotto::kernels::NoiseParams np;
  np.amplitude = 20;
  np.scale = 0.004;
  auto tube = grotto::kernels::displace_mesh(swept_cave.value().tube, np);
  auto tunnel = grotto::kernels::displace_mesh(swept_cave.value().tunnel, np);
  EXPECT_TRUE(tube.ok() && tunnel.ok());
  if (!tube.ok() || !tunnel.ok()) return 0;
  BooleanParams carving;
  carving.max_triangle_count = std::size_t{1} << 24;  // 6.3 M triangles at N = 2048
  auto r = grotto::kernels::subtract_meshes(tube.value(), tunnel.value(), carving);
  EXPECT_TRUE(r.ok()) << r.error().message;
  if (!r.ok()) return 0;
  const Mesh& cave = r.value().mesh;
  EXPECT_EQ(r.value().stats.rounding_self_intersections, 0u);
  EXPECT_GT(cave.triangle_count(), tube.value().triangle_count());
  EXPECT_TRUE(grotto::tests::is_closed_manifold(cave));
  // Every crossing opened: the carved cave of a path with k crossings is one closed surface of
  // genus 2k + 1 (Euler characteristic -4k) once equal positions are welded; a crossing left
  // walled would not change the genus.
  const auto vertices = static_cast<long long>(
      grotto::kernels::weld_identical_positions(cave.positions).group_count);
  const auto faces = static_cast<long long>(cave.triangle_count());
  EXPECT_EQ(vertices - 3 * faces / 2 + faces, -4LL * (count / 8));
  return r.value().stats.widely_snapped_clusters;
}

}  // namespace

TEST(BooleanLocalised, LoopingCaveAtN512CarvesAllItsCrossings) {
  // 64 crossings out to 3.2 km. The one 2 km out rounded cleanly only with the fixed snapping
  // thresholds, one 3 km out (CrossingsOutToTheRefusalDistanceCarve) only with the scaled ones.
  expect_looping_cave_carves(512);
}

TEST(BooleanLocalised, LoopingCaveAtN2048CarvesAllItsCrossings) {
  // The 4 km cave: 256 crossings out to 12.8 km (float32 steps up to 0.125 cm), 6.3 M input
  // triangles; 11 crossings round cleanly only with the widening snaps.
  EXPECT_GE(expect_looping_cave_carves(2048), 1u);
}

namespace {

// A UV sphere (closed, outward) of `rings` x `segments`, each vertex moved by up to `jitter`
// and then snapped to a grid of `step`: folds, crossings, walls through walls, and on the grid
// exactly coplanar and collinear corners.
Mesh jittered_sphere(int rings, int segments, double jitter, double step, std::mt19937& rng) {
  std::uniform_real_distribution<double> offset(-jitter, jitter);
  auto place = [&](glm::dvec3 p) {
    p += glm::dvec3(offset(rng), offset(rng), offset(rng));
    return glm::vec3(glm::round(p / step) * step);
  };
  Mesh m;
  m.positions.push_back(place({0, 0, -1}));
  for (int r = 1; r < rings; ++r) {
    const double theta = M_PI * r / rings;
    for (int s = 0; s < segments; ++s) {
      const double phi = 2 * M_PI * s / segments;
      m.positions.push_back(place({std::sin(theta) * std::cos(phi),
                                   std::sin(theta) * std::sin(phi), -std::cos(theta)}));
    }
  }
  m.positions.push_back(place({0, 0, 1}));
  const auto ring = [&](int r, int s) {
    return static_cast<std::uint32_t>(1 + (r - 1) * segments + (s % segments));
  };
  const auto top = static_cast<std::uint32_t>(m.positions.size() - 1);
  for (int s = 0; s < segments; ++s) {
    m.indices.insert(m.indices.end(), {0, ring(1, s + 1), ring(1, s)});
    for (int r = 1; r + 1 < rings; ++r) {
      m.indices.insert(m.indices.end(), {ring(r, s), ring(r, s + 1), ring(r + 1, s + 1)});
      m.indices.insert(m.indices.end(), {ring(r, s), ring(r + 1, s + 1), ring(r + 1, s)});
    }
    m.indices.insert(m.indices.end(), {ring(rings - 1, s), ring(rings - 1, s + 1), top});
  }
  return m;
}

}  // namespace

// The Boolean tests its carved clusters for self-intersections with its own broad phase and
// exact predicates instead of PMP::self_intersections: on crumpled spheres with exact
// degeneracies the two mark the same triangles, flat ones included.
TEST(Boolean, ItsSelfIntersectionTestMarksTheSameTrianglesAsCgal) {
  std::mt19937 rng(11);
  int compared = 0, with_crossings = 0, with_flat = 0, clean = 0;
  for (int i = 0; i < 300; ++i) {
    const double jitter = (i % 3 == 0) ? 0.02 : (i % 3 == 1 ? 0.15 : 0.4);
    const double step = (i % 2 == 0) ? 0.125 : 1.0 / 1024;
    const Mesh m = jittered_sphere(6 + i % 5, 8 + i % 7, jitter, step, rng);
    const grotto::kernels::SelfIntersectionMarks marks = grotto::kernels::mark_self_intersections(m);
    if (marks.cgal.empty()) continue;  // two corners snapped onto one point: not a mesh
    ++compared;
    ASSERT_EQ(marks.grotto.size(), m.triangle_count()) << i;
    ASSERT_EQ(marks.grotto, marks.cgal) << "sphere " << i;
    const auto marked = std::count(marks.cgal.begin(), marks.cgal.end(), true);
    if (marked == 0) ++clean;
    if (marked > 0) ++with_crossings;
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
      const glm::dvec3 a = m.positions[m.indices[3 * t]], b = m.positions[m.indices[3 * t + 1]],
                       c = m.positions[m.indices[3 * t + 2]];
      if (glm::length(glm::cross(b - a, c - a)) == 0) {
        ++with_flat;
        break;
      }
    }
  }
  // The cases the comparison must have seen for it to mean anything.
  EXPECT_GE(compared, 150);
  EXPECT_GE(with_crossings, 50);
  EXPECT_GE(with_flat, 10);
  EXPECT_GE(clean, 20);
}

