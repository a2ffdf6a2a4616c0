// The viewport's CPU side without GL: which outputs are shown, what the scene holds after a
// real evaluation, the control-point tables it edits, and the camera's picking math.
#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include "editor/model/commands.hpp"
#include "editor/viewport/camera.hpp"
#include "editor/viewport/output_stats.hpp"
#include "editor/viewport/scene.hpp"
#include "editor/viewport/viewport.hpp"
#include "graph/evaluator.hpp"
#include "nodes/kernels/spline.hpp"
#include "nodes/kernels/types.hpp"
#include "nodes/register_all.hpp"
#include "tests/editor/chain_graph.hpp"

namespace grotto::editor {
namespace {

Document chain() { return tests::chain_document(); }

TEST(EditorScene, AutomaticDisplayShowsWhatTheExportNodeWrites) {
  Document doc = chain();
  const auto shown = displayed_outputs(doc.graph(), "");
  ASSERT_EQ(shown.size(), 1u);
  EXPECT_EQ(shown[0].to_string(), "noise.mesh");
  const auto sweep = displayed_outputs(doc.graph(), "sweep");
  ASSERT_FALSE(sweep.empty());
  EXPECT_EQ(sweep[0].node, "sweep");
}

TEST(EditorScene, SceneHoldsTheEvaluatedMeshAndTheGuideCurve) {
  Document doc = chain();
  graph::Cache cache;
  graph::EvalOptions options;
  options.targets = {"noise", "spline"};
  const auto result = graph::evaluate(doc.graph(), cache, options);
  ASSERT_TRUE(result.ok());
  const Scene s = build_scene(doc.graph(), result, displayed_outputs(doc.graph(), ""), {"spline"});
  ASSERT_EQ(s.meshes.size(), 1u);
  EXPECT_GT(s.triangle_count, 100u);
  ASSERT_EQ(s.curves.size(), 1u);
  EXPECT_GT(s.curves[0].positions.size(), 10u);
  EXPECT_FALSE(s.is_empty);
  // Default spline spans 40 m in X; the tube adds its radius around it.
  EXPECT_GT(s.bounds_max.x - s.bounds_min.x, 4000.0f);
}

TEST(EditorScene, ScatterShowsItsInstancesAndDebugRays) {
  // Paper Figure 4 in the viewport: displaying Scatter draws the placed rocks and the cast rays.
  Document doc = chain();
  EXPECT_TRUE(add_node(doc, "Rock", 0, 300).ok());
  EXPECT_TRUE(add_node(doc, "Scatter", 260, 300).ok());
  EXPECT_TRUE(connect(doc, {{"noise", "mesh"}, {"scatter", "cave"}}).ok());
  EXPECT_TRUE(connect(doc, {{"spline", "curve"}, {"scatter", "curve"}}).ok());
  EXPECT_TRUE(connect(doc, {{"rock", "mesh"}, {"scatter", "floor_asset"}}).ok());
  graph::Cache cache;
  graph::EvalOptions options;
  options.targets = {"scatter"};
  const auto result = graph::evaluate(doc.graph(), cache, options);
  ASSERT_TRUE(result.ok());
  const Scene s = build_scene(doc.graph(), result, displayed_outputs(doc.graph(), "scatter"), {});
  EXPECT_FALSE(s.meshes.empty());  // the rock asset, drawn instanced
  ASSERT_FALSE(s.line_positions.empty());
  EXPECT_EQ(s.line_positions.size() % 2, 0u);
  EXPECT_EQ(s.line_colors.size(), s.line_positions.size());
}

// Issue 11 item 5: inner > outer radius fails Sweep; the guide curve still evaluates. The cave
// that was on screen must stay, marked stale with the failure, not be replaced by the curve.
TEST(EditorViewport, FailedEvaluationKeepsTheLastGoodCaveMarkedStale) {
  Document doc = chain();
  graph::Cache cache;
  auto evaluate = [&] {
    auto r = std::make_shared<LiveResult>();
    r->revision = doc.revision();
    r->graph = doc.snapshot();
    graph::EvalOptions options;
    options.targets = {"noise", "spline"};
    r->result = graph::evaluate(*r->graph, cache, options);
    return std::shared_ptr<const LiveResult>(r);
  };
  Viewport view;
  view.update(doc, evaluate(), "");
  ASSERT_EQ(view.scene().meshes.size(), 1u);
  const std::size_t good_tris = view.scene().triangle_count;
  EXPECT_FALSE(view.is_stale());

  ASSERT_TRUE(set_param(doc, "sweep", "inner_radius", 900.0).ok());
  const auto failed = evaluate();
  ASSERT_FALSE(failed->result.ok());
  view.update(doc, failed, "");
  ASSERT_EQ(view.scene().meshes.size(), 1u) << "the cave vanished after a failed evaluation";
  EXPECT_EQ(view.scene().triangle_count, good_tris);
  EXPECT_TRUE(view.is_stale());
  EXPECT_NE(view.stale_reason().find("sweep"), std::string::npos) << view.stale_reason();
  EXPECT_EQ(view.shown_revision(), doc.revision());

  ASSERT_TRUE(set_param(doc, "sweep", "inner_radius", 250.0).ok());
  view.update(doc, evaluate(), "");
  EXPECT_FALSE(view.is_stale());
  EXPECT_EQ(view.scene().meshes.size(), 1u);
}

TEST(EditorScene, ControlTablesFindTheSplinePoints) {
  Document doc = chain();
  const auto tables = control_tables(doc.graph());
  ASSERT_EQ(tables.size(), 1u);
  EXPECT_EQ(tables[0].node, "spline");
  EXPECT_EQ(tables[0].param, "points");
  EXPECT_EQ(tables[0].position_column, 0);
  EXPECT_EQ(tables[0].tangent_column, 1);
}

TEST(EditorCamera, PixelRayPassesThroughTheProjectedPoint) {
  Camera cam;
  cam.frame({-1000, -200, -500}, {3000, 400, 900});
  const glm::vec3 p(1200, 100, 300);
  float x = 0, y = 0;
  ASSERT_TRUE(project(cam, p, 800, 600, x, y));
  const Ray r = pixel_ray(cam, x, y, 800, 600);
  const glm::vec3 to_p = glm::normalize(p - r.origin);
  EXPECT_GT(glm::dot(to_p, r.direction), 0.99999f);
  // Switching to the fly camera keeps the eye where it was.
  const glm::vec3 eye = cam.eye();
  cam.set_fly(true);
  EXPECT_LT(glm::length(cam.eye() - eye), 1e-2f);
  cam.fly({0, 0, 100});
  EXPECT_NEAR(glm::length(cam.eye() - eye), 100.0f, 1e-2f);
}

}  // namespace
}  // namespace grotto::editor

namespace grotto::editor {
namespace {

// Issue 16: "derived: set" made a zero tangent (an error, and a handle sitting on its point). It
// starts from the tangent the evaluation derived, read back from the sampled curve: it matches
// the Spline kernel's own Catmull-Rom tangents.
TEST(EditorScene, DerivedTangentsMatchTheSplinesOwn) {
  Document doc = chain();
  graph::Cache cache;
  graph::EvalOptions options;
  options.targets = {"spline"};
  const auto snapshot = doc.snapshot();
  const auto result = graph::evaluate(*snapshot, cache, options);
  ASSERT_TRUE(result.ok());
  const Scene scene = build_scene(*snapshot, result, {}, {"spline"});
  const auto derived = derived_tangents(scene, *snapshot);
  ASSERT_EQ(derived.count("spline"), 1u);
  const auto& table = std::get<graph::Table>(snapshot->find_node("spline")->params.at("points"));
  ASSERT_EQ(derived.at("spline").size(), table.rows.size());
  std::vector<kernels::ControlPoint> points;
  for (const auto& row : table.rows) {
    const auto& p = std::get<graph::Vec3>(row[0]);
    points.push_back({{p.x, p.y, p.z}, std::nullopt, 1.0});
  }
  const auto segments = kernels::segment_tangents(points, kernels::TangentMode::kCatmullRom);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const glm::dvec3 want = i < segments.size() ? segments[i].start : segments.back().end;
    const graph::Vec3 got = derived.at("spline")[i];
    EXPECT_LT(glm::length(glm::dvec3(got.x, got.y, got.z) - want), 1e-3 * glm::length(want))
        << "point " << i;
  }
  // A table whose size no longer fits the evaluated curve (3 segments of 16 samples) is left out.
  ASSERT_EQ(scene.curves[0].positions.size(), 49u);
  EXPECT_TRUE(knot_tangents(scene.curves[0].positions, table.rows.size() + 2).empty());
}

}  // namespace
}  // namespace grotto::editor

namespace grotto::editor {
namespace {

std::vector<Handle> row_of_points(int count, float spacing_px) {
  std::vector<Handle> h;
  for (int i = 0; i < count; ++i) {
    Handle p;
    p.table.node = "spline";
    p.row = i;
    p.screen = {100 + spacing_px * static_cast<float>(i), 100};
    h.push_back(p);
  }
  return h;
}

// Issue 16: all 128 control points of long-cave-128 covered the cave at frame-all zoom. Points
// are sized by their spacing on screen.
TEST(EditorViewport, ControlPointsAreSizedByTheirSpacingOnScreen) {
  for (const float r : handle_radii(row_of_points(128, 4), "")) EXPECT_EQ(r, 2.0f);
  for (const float r : handle_radii(row_of_points(4, 300), "")) EXPECT_EQ(r, 6.0f);
  const auto mid = handle_radii(row_of_points(3, 12), "");
  EXPECT_FLOAT_EQ(mid[1], 4.0f);
}

// Issue 16: a point picked in the table wins where handles overlap; a tangent handle sitting on
// its point stays draggable.
TEST(EditorViewport, PickingPrefersThePickedPointThenTangentHandles) {
  auto handles = row_of_points(3, 4);  // 4 px apart: all within reach of the mouse
  EXPECT_EQ(pick_handle(handles, {104, 100}, {})->row, 1) << "the nearest";
  EXPECT_EQ(pick_handle(handles, {104, 100}, {"spline", 2})->row, 2) << "the picked one";
  Handle tangent = handles[0];
  tangent.is_tangent = true;
  tangent.screen = {102, 101};
  handles.push_back(tangent);
  EXPECT_TRUE(pick_handle(handles, {100, 100}, {})->is_tangent);
  EXPECT_EQ(pick_handle(handles, {300, 300}, {}), nullptr) << "nothing within 10 px";
}

// The spreadsheet's numbers on hand-made values: a single triangle whose attributes all differ
// per vertex (so a range that read the wrong array or component shows), one normal of the wrong
// length (the "normal length" range must reveal it), and two instances, one scaled and turned.
TEST(EditorSpreadsheet, StatsGiveCountsBoundsAttributeRangesAndInstanceRows) {
  kernels::Mesh mesh;
  mesh.positions = {{0, 0, 0}, {100, 0, -20}, {0, 50, 30}};
  mesh.normals = {{0, 0, 1}, {0, 1, 0}, {0, 0, 2}};
  mesh.uvs = {{0, 0.5f}, {1, 0.25f}, {2, 1}};
  mesh.sections = {3, 3, 7};
  mesh.indices = {0, 1, 2};
  OutputStats s;
  add_mesh(s, mesh);
  EXPECT_EQ(s.vertex_count, 3u);
  EXPECT_EQ(s.triangle_count, 1u);
  ASSERT_TRUE(s.has_bounds);
  EXPECT_EQ(s.bounds_min, glm::dvec3(0, 0, -20));
  EXPECT_EQ(s.bounds_max, glm::dvec3(100, 50, 30));
  ASSERT_EQ(s.attributes.size(), 5u);
  EXPECT_EQ(s.attributes[0].name, "position");
  EXPECT_EQ(s.attributes[1].name, "normal");
  EXPECT_EQ(s.attributes[1].max, glm::dvec3(0, 1, 2));
  EXPECT_EQ(s.attributes[2].name, "normal length");
  EXPECT_EQ(s.attributes[2].min.x, 1);
  EXPECT_EQ(s.attributes[2].max.x, 2);
  EXPECT_EQ(s.attributes[3].name, "uv");
  EXPECT_EQ(s.attributes[3].component_count, 2);
  EXPECT_EQ(s.attributes[3].min.y, 0.25);
  EXPECT_EQ(s.attributes[3].max.x, 2);
  EXPECT_EQ(s.attributes[4].name, "section");
  EXPECT_EQ(s.attributes[4].min.x, 3);
  EXPECT_EQ(s.attributes[4].max.x, 7);

  kernels::Instances in;
  in.assets = {std::make_shared<const kernels::Mesh>(mesh)};
  in.asset_names = {"rock"};
  in.asset_index = {0, 0};
  glm::mat4 turned(0.0f);  // 90 degrees about Z, scale 2, at (10, 20, 30)
  turned[0] = {0, 2, 0, 0};
  turned[1] = {-2, 0, 0, 0};
  turned[2] = {0, 0, 2, 0};
  turned[3] = {10, 20, 30, 1};
  in.transforms = {glm::mat4(1.0f), turned};
  in.categories = {0, 1};
  add_instances(s, in);
  EXPECT_EQ(s.instance_count, 2u);
  EXPECT_EQ(s.asset_triangle_count, 2u);
  ASSERT_EQ(s.instances.size(), 2u);
  EXPECT_EQ(s.instances[1].asset, "rock");
  EXPECT_EQ(s.instances[1].category, 1);
  EXPECT_EQ(s.instances[1].position, glm::vec3(10, 20, 30));
  EXPECT_NEAR(s.instances[1].scale.x, 2, 1e-6);
  EXPECT_NEAR(s.instances[1].rotation_deg.x, 0, 1e-4);
  EXPECT_NEAR(s.instances[1].rotation_deg.y, 0, 1e-4);
  EXPECT_NEAR(s.instances[1].rotation_deg.z, 90, 1e-4);
  EXPECT_EQ(s.instances[0].rotation_deg, glm::vec3(0));
}

// The spreadsheet counts what the viewport shows: the export's mesh by default, the displayed
// node's outputs when a show-output ring is on.
TEST(EditorSpreadsheet, ViewportStatsFollowTheDisplayedOutput) {
  Document doc = chain();
  graph::Cache cache;
  auto r = std::make_shared<LiveResult>();
  r->revision = doc.revision();
  r->graph = doc.snapshot();
  graph::EvalOptions options;
  options.targets = {"noise", "spline", "sweep"};
  r->result = graph::evaluate(*r->graph, cache, options);
  ASSERT_TRUE(r->result.ok());
  Viewport view;
  view.update(doc, r, "");
  const OutputStats& all = view.output_stats();
  EXPECT_EQ(all.triangle_count, view.scene().triangle_count);
  EXPECT_GT(all.triangle_count, 100u);
  ASSERT_EQ(all.sources.size(), 1u);
  EXPECT_EQ(all.sources[0], "noise.mesh");
  view.update(doc, r, "sweep");  // tube and tunnel
  EXPECT_EQ(view.output_stats().mesh_count, 2u);
  EXPECT_EQ(view.output_stats().triangle_count, view.scene().triangle_count);
}

}  // namespace
}  // namespace grotto::editor
