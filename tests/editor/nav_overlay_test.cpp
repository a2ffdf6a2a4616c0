// The viewport's navigation overlay without GL: the Navigation node the editor adds to what it
// evaluates, what the overlay holds after a real evaluation (navmesh edges, paths, the blocked
// spot), and what it draws into an ImGui draw list.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <string>

#include "editor/viewport/nav_overlay.hpp"
#include "graph/evaluator.hpp"
#include "graph/serialize.hpp"
#include "nodes/register_all.hpp"
#include "tests/common/paths.hpp"

namespace grotto::editor {
namespace {

std::shared_ptr<const graph::Graph> shipped(const std::string& name) {
  auto g = graph::load_graph_file(tests::source_dir() + "/graphs/" + name + ".json",
                                  nodes::builtin_registry());
  EXPECT_TRUE(g.ok()) << (g.ok() ? "" : g.error().to_string());
  return g.ok() ? std::make_shared<const graph::Graph>(std::move(g).value()) : nullptr;
}

// The probe graph evaluated up to its Navigation node, and the overlay read from it.
NavOverlay evaluate_overlay(const std::shared_ptr<const graph::Graph>& g) {
  const NavProbe probe = with_nav_probe(g);
  EXPECT_FALSE(probe.node.empty()) << probe.problem;
  graph::Cache cache;
  graph::EvalOptions options;
  options.targets = {probe.node};
  const auto result = graph::evaluate(*probe.graph, cache, options);
  return build_nav_overlay(*probe.graph, result, probe.node);
}

TEST(EditorNavOverlay, ProbeIsWiredLikeTheCheckAndLeavesTheDocumentAlone) {
  const auto g = shipped("paper-default");
  ASSERT_TRUE(g);
  const NavProbe probe = with_nav_probe(g);
  ASSERT_EQ(probe.node, "navigation_overlay") << probe.problem;
  ASSERT_NE(probe.graph, g);
  EXPECT_EQ(probe.graph->nodes().size(), g->nodes().size() + 1);
  EXPECT_FALSE(g->find_node(probe.node));  // the evaluated copy only
  ASSERT_EQ(probe.graph->links_into(probe.node, "cave").size(), 1u);
  EXPECT_EQ(probe.graph->links_into(probe.node, "cave")[0].from.to_string(), "noise.mesh");
  ASSERT_EQ(probe.graph->links_into(probe.node, "instances").size(), 1u);
  EXPECT_EQ(probe.graph->links_into(probe.node, "instances")[0].from.to_string(),
            "scatter.instances");
  ASSERT_EQ(probe.graph->links_into(probe.node, "curves").size(), 1u);
  // A graph that already holds that id gets the next free one.
  const NavProbe again = with_nav_probe(probe.graph);
  EXPECT_EQ(again.node, "navigation_overlay_1");
}

TEST(EditorNavOverlay, GraphWithoutAnExportCannotBeChecked) {
  auto g = std::make_shared<graph::Graph>(nodes::builtin_registry());
  ASSERT_TRUE(g->add_node("spline", "Spline").ok());
  const NavProbe probe = with_nav_probe(g);
  EXPECT_TRUE(probe.node.empty());
  EXPECT_EQ(probe.graph, g);
  EXPECT_NE(probe.problem.find("export"), std::string::npos) << probe.problem;
}

TEST(EditorNavOverlay, PassableCaveShowsItsNavmeshAndACompletePath) {
  const auto g = shipped("self-crossing");
  ASSERT_TRUE(g);
  const NavOverlay o = evaluate_overlay(g);
  ASSERT_TRUE(o.has_result) << o.error;
  EXPECT_TRUE(o.error.empty());
  EXPECT_TRUE(o.is_passable);
  EXPECT_FALSE(o.is_blocked);
  EXPECT_GT(o.edges.size(), 100u);
  ASSERT_FALSE(o.path_positions.empty());
  EXPECT_EQ(o.path_positions.size(), o.path_colors.size());
  EXPECT_GT(o.path_colors.front().y, 0.5f);  // green: complete
  EXPECT_NE(o.summary.find("passable, narrowest clearance"), std::string::npos) << o.summary;
}

TEST(EditorNavOverlay, WalledCrossingIsMarkedWhereTheWalkStops) {
  // paper-table2 keeps Table 2's Apply Intersections off: the crossing's walls ~12 m in.
  const auto g = shipped("paper-table2");
  ASSERT_TRUE(g);
  const NavOverlay o = evaluate_overlay(g);
  ASSERT_TRUE(o.has_result) << o.error;
  EXPECT_FALSE(o.is_passable);
  ASSERT_TRUE(o.is_blocked);
  EXPECT_NEAR(o.blocked_arc_cm, 1200.0, 300.0);
  EXPECT_NEAR(o.blocked_position.x, 1200.0f, 300.0f);  // the first segment runs along +x
  EXPECT_NE(o.summary.find("blocked 12."), std::string::npos) << o.summary;
  EXPECT_FALSE(o.edges.empty());

  // Drawn from above the blocked spot: navmesh edges, the path, and the red ring with its label.
  ImGuiContext* ctx = ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize = {800, 600};
  io.IniFilename = nullptr;
  unsigned char* pixels = nullptr;
  int w = 0, h = 0;
  io.Fonts->GetTexDataAsRGBA32(&pixels, &w, &h);
  ImGui::NewFrame();
  ImGui::SetNextWindowPos({0, 0});
  ImGui::SetNextWindowSize(io.DisplaySize);
  ImGui::Begin("viewport", nullptr, ImGuiWindowFlags_NoDecoration);
  Camera camera;
  camera.frame(o.blocked_position - glm::vec3(1500.0f), o.blocked_position + glm::vec3(1500.0f));
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const int before = dl->VtxBuffer.Size;
  draw_nav_overlay(dl, camera, {0, 0}, {800, 600}, o);
  int red = 0, cyan = 0;
  for (int i = before; i < dl->VtxBuffer.Size; ++i) {
    const ImU32 c = dl->VtxBuffer[i].col;
    red += c == IM_COL32(255, 60, 50, 255);
    cyan += (c & 0x00ffffff) == (IM_COL32(70, 210, 255, 0) & 0x00ffffff);
  }
  ImGui::End();
  ImGui::Render();
  ImGui::DestroyContext(ctx);
  EXPECT_GT(cyan, 100);  // the navmesh's edges
  EXPECT_GT(red, 24);  // the ring (and the red part of the path)
}

}  // namespace
}  // namespace grotto::editor
