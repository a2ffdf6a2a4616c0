#include "nodes/kernels/navigation.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <glm/gtc/matrix_transform.hpp>

#include "nodes/kernels/spline.hpp"
#include "nodes/kernels/sweep.hpp"

using namespace grotto;
using namespace grotto::kernels;

namespace {

struct Cave {
  Curve curve;
  Mesh tube;
};

// A swept tube (paper defaults: 250 cm passage, 300 cm outer) along the given control points.
Cave make_cave(const std::vector<ControlPoint>& points, int subdivisions = 8) {
  SplineParams sp;
  sp.points = points;
  sp.subdivisions = subdivisions;
  auto curve = sample_spline(sp);
  EXPECT_TRUE(curve.ok());
  auto swept = sweep_annulus(curve.value(), SweepParams{});
  EXPECT_TRUE(swept.ok());
  return {curve.value(), swept.value().tube};
}

std::vector<ControlPoint> straight(double length, int count) {
  std::vector<ControlPoint> points;
  for (int i = 0; i < count; ++i)
    points.push_back({{length * i / (count - 1), 0, 0}, std::nullopt, 1.0});
  return points;
}

NavigationResult navigate_or_die(const Cave& cave,
                                 const std::vector<const Instances*>& obstacles = {}) {
  auto r = navigate(cave.tube, obstacles, {&cave.curve}, NavigationParams{});
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
  return r.ok() ? std::move(r).value() : NavigationResult{};
}

// A closed axis-aligned unit cube centred on the origin, outward faces counter-clockwise.
std::shared_ptr<const Mesh> unit_cube() {
  auto m = std::make_shared<Mesh>();
  for (int i = 0; i < 8; ++i)
    m->positions.emplace_back(i & 1 ? 0.5f : -0.5f, i & 2 ? 0.5f : -0.5f, i & 4 ? 0.5f : -0.5f);
  m->indices = {0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4,
                2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};
  return m;
}

// One cube instance (a rock), `transform` from the unit cube to world.
Instances one_rock(const glm::mat4& transform) {
  Instances rocks;
  rocks.assets = {unit_cube()};
  rocks.asset_names = {"rock"};
  rocks.asset_index = {0};
  rocks.transforms = {transform};
  rocks.categories = {0};
  return rocks;
}

}  // namespace

// The plain case: a 40 m straight passage, nothing in the way.
TEST(Navigation, StraightPassageIsPassable) {
  const Cave cave = make_cave(straight(4000, 3));
  const NavigationResult r = navigate_or_die(cave);
  const NavigationReport& rep = r.report;
  EXPECT_TRUE(rep.is_passable);
  EXPECT_FALSE(rep.is_blocked);
  EXPECT_EQ(rep.island_count, 1u);
  ASSERT_EQ(rep.routes.size(), 1u);
  EXPECT_TRUE(rep.routes[0].is_reachable);
  // A straight walk: the path is the spline's length, give or take the projected ends.
  EXPECT_GT(rep.length_ratio, 0.9);
  EXPECT_LT(rep.length_ratio, 1.05);
  // The floor within 45 degrees of level is 2 * 250 * sin 45 = 354 cm wide: 177 cm each side of
  // the middle, give or take a voxel and the polygon simplification.
  EXPECT_NEAR(rep.clearance_min_cm, 177.0, 25.0);
  // 40 m of that floor, less the 40 cm the agent keeps from each wall.
  EXPECT_NEAR(rep.walkable_area_m2, 40.0 * (3.54 - 0.8), 15.0);
  ASSERT_FALSE(r.navmesh.indices.empty());
  for (const glm::vec3& n : r.navmesh.normals) EXPECT_GT(n.y, 0.5f);
}

// The outer hull's top faces up too; only the floor under the roof may be walkable, so every
// navmesh vertex lies on the passage floor, below the axis (y = 0), none on the hull's top.
TEST(Navigation, OuterHullTopIsNotWalkable) {
  const Cave cave = make_cave(straight(3000, 2));
  const NavigationResult r = navigate_or_die(cave);
  ASSERT_FALSE(r.navmesh.positions.empty());
  for (const glm::vec3& p : r.navmesh.positions) EXPECT_LT(p.y, -150.0f);
}

// One control point at radius scale 0.1: a 25 cm passage there, far too tight for a 40 cm agent.
TEST(Navigation, NarrowPointBlocksAndSaysWhere) {
  std::vector<ControlPoint> points = straight(4000, 5);
  points[2].radius_scale = 0.1;  // at x = 2000
  const Cave cave = make_cave(points, 16);
  const NavigationResult r = navigate_or_die(cave);
  EXPECT_FALSE(r.report.is_passable);
  ASSERT_TRUE(r.report.is_blocked);
  EXPECT_EQ(r.report.blocked_curve, 0u);
  // The walk from the start is lost where the passage gets too low and narrow, before x = 2000.
  EXPECT_NEAR(r.report.blocked_arc_cm, 2000.0, 800.0);
  EXPECT_LT(r.report.blocked_arc_cm, 2000.0);
  EXPECT_NEAR(r.report.blocked_position.x, r.report.blocked_arc_cm, 1.0);
  EXPECT_EQ(r.report.clearance_min_cm, 0.0);
  EXPECT_GE(r.report.island_count, 2u);
}

// Rocks (a 6 m cube at x = 2000, across the whole passage) are obstacles.
TEST(Navigation, RocksFillingThePassageBlockIt) {
  const Cave cave = make_cave(straight(4000, 3));
  const Instances rocks =
      one_rock(glm::scale(glm::translate(glm::mat4(1.0f), glm::vec3(2000, 0, 0)), glm::vec3(600)));
  const NavigationResult r = navigate_or_die(cave, {&rocks});
  EXPECT_FALSE(r.report.is_passable);
  ASSERT_TRUE(r.report.is_blocked);
  EXPECT_NEAR(r.report.blocked_arc_cm, 1700.0, 300.0);
  // Without the rock the same cave is passable.
  EXPECT_TRUE(navigate_or_die(cave).report.is_passable);
}

// A rock too tall to step onto (120 cm), beside the middle of the floor: the agent walks
// around it, with less room there.
TEST(Navigation, SmallRockLeavesThePassageOpen) {
  const Cave cave = make_cave(straight(4000, 3));
  const Instances rocks = one_rock(glm::scale(
      glm::translate(glm::mat4(1.0f), glm::vec3(2000, -250, 100)), glm::vec3(80, 240, 80)));
  const NavigationResult r = navigate_or_die(cave, {&rocks});
  EXPECT_TRUE(r.report.is_passable);
  EXPECT_LT(r.report.clearance_min_cm, 177.0 - 20.0);  // narrower beside the rock
}

// A vertical shaft has walls only: no floor, no route.
TEST(Navigation, VerticalShaftIsNotWalkable) {
  const Cave cave = make_cave({{{0, 0, 0}, std::nullopt, 1.0},
                               {{0, 2000, 0}, std::nullopt, 1.0},
                               {{0, 4000, 0}, std::nullopt, 1.0}});
  const NavigationResult r = navigate_or_die(cave);
  EXPECT_FALSE(r.report.is_passable);
  EXPECT_LT(r.report.walkable_area_m2, 1.0);
  EXPECT_TRUE(r.report.is_blocked);
}

TEST(Navigation, SameInputGivesSameOutput) {
  const Cave cave = make_cave(straight(3000, 3));
  const NavigationResult a = navigate_or_die(cave), b = navigate_or_die(cave);
  EXPECT_EQ(a.navmesh.positions, b.navmesh.positions);
  EXPECT_EQ(a.navmesh.indices, b.navmesh.indices);
  EXPECT_EQ(a.path.positions, b.path.positions);
  EXPECT_EQ(a.report.clearance_min_cm, b.report.clearance_min_cm);
}

// A meandering 120 m passage over many 25.6 m navmesh tiles, with rocks beside the middle of the
// floor: the walk crosses a dozen tile edges and still finds one floor, one island, end to end.
TEST(Navigation, PassageAcrossManyTilesIsOneIsland) {
  const Cave cave = make_cave({{{0, 0, 0}, std::nullopt, 1.0},
                               {{4000, 0, 3000}, std::nullopt, 1.0},
                               {{8000, 0, -3000}, std::nullopt, 1.0},
                               {{12000, 0, 0}, std::nullopt, 1.0}},
                              16);
  const NavigationResult r = navigate_or_die(cave);
  EXPECT_TRUE(r.report.is_passable);
  EXPECT_EQ(r.report.island_count, 1u);
  EXPECT_GT(r.report.length_ratio, 0.9);
  EXPECT_LT(r.report.length_ratio, 1.05);
  // At least a straight passage's floor per metre along the whole ~180 m: no tile is left out
  // (the bends' floor is a little wider: 3.1 against 2.5 m2 per metre).
  const double per_m = navigate_or_die(make_cave(straight(4000, 3))).report.walkable_area_m2 / 40;
  EXPECT_GT(r.report.walkable_area_m2, 0.95 * per_m * r.report.spline_length_cm / 100.0);
  EXPECT_GT(r.report.clearance_min_cm, 150.0);
}

// Tiles are built on every core; each reads only the shared input and writes its own slot, so
// one thread and many give the same navmesh, paths and report, bit for bit.
TEST(Navigation, OneThreadAndManyGiveTheSameBytes) {
  const Cave cave = make_cave({{{0, 0, 0}, std::nullopt, 1.0},
                               {{5000, 100, 4000}, std::nullopt, 1.0},
                               {{10000, 0, 0}, std::nullopt, 1.0}},
                              16);
  const Instances rocks = one_rock(glm::scale(
      glm::translate(glm::mat4(1.0f), glm::vec3(2600, -180, 2300)), glm::vec3(80, 240, 80)));
  const NavigationResult all = navigate_or_die(cave, {&rocks});
  NavigationResult one;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = navigate_or_die(cave, {&rocks});
  }
  ASSERT_FALSE(all.navmesh.indices.empty());
  ASSERT_GT(all.report.polygon_count, 20u);  // several tiles' worth
  EXPECT_EQ(all.navmesh.positions, one.navmesh.positions);
  EXPECT_EQ(all.navmesh.indices, one.navmesh.indices);
  EXPECT_EQ(all.navmesh.normals, one.navmesh.normals);
  EXPECT_EQ(all.path.positions, one.path.positions);
  EXPECT_EQ(all.report.polygon_count, one.report.polygon_count);
  EXPECT_EQ(all.report.path_length_cm, one.report.path_length_cm);
  EXPECT_EQ(all.report.clearance_min_cm, one.report.clearance_min_cm);
  EXPECT_EQ(all.report.walkable_area_m2, one.report.walkable_area_m2);
}

TEST(Navigation, BadParamsAndInputsNameTheField) {
  const Cave cave = make_cave(straight(3000, 2));
  NavigationParams p;
  p.agent_radius = -1;
  auto r = navigate(cave.tube, {}, {&cave.curve}, p);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().field, "agent_radius");
  p = NavigationParams{};
  p.cell_size = 60;  // wider than the agent
  r = navigate(cave.tube, {}, {&cave.curve}, p);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().field, "cell_size");
  r = navigate(cave.tube, {}, {}, NavigationParams{});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().field, "curves");
  r = navigate(Mesh{}, {}, {&cave.curve}, NavigationParams{});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().field, "cave");
}
