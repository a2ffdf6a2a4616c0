// Canvas interactions driven through a real ImGui context with synthetic mouse and keyboard
// input: no window, no GL, no backend. Each test checks the graph edits that resulted.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "editor/canvas/canvas.hpp"
#include "editor/canvas/frames.hpp"
#include "editor/canvas/grouping.hpp"
#include "editor/canvas/minimap.hpp"
#include "editor/canvas/node_menu.hpp"
#include "editor/canvas/reroutes.hpp"
#include "editor/model/commands.hpp"
#include "editor/model/document.hpp"
#include "editor/model/grouping.hpp"
#include "graph/serialize.hpp"
#include "nodes/register_all.hpp"
#include "tests/editor/imgui_test_context.hpp"

namespace grotto::editor {
namespace {

// An ImGui context that draws the canvas in one full-size window each frame.
class CanvasHarness : public ::testing::Test {
 protected:
  void SetUp() override {
    ctx_ = tests::make_test_imgui_context({1280, 800});
    // A chain of its own (not an example file, whose layout may change): spline -> sweep ->
    // noise -> export, in a row.
    const char* types[] = {"Spline", "Sweep", "Noise", "ExportGltf"};
    for (int i = 0; i < 4; ++i) ASSERT_TRUE(add_node(doc, types[i], 260.0 * i, 0).ok());
    ASSERT_TRUE(connect(doc, {{"spline", "curve"}, {"sweep", "curve"}}).ok());
    ASSERT_TRUE(connect(doc, {{"sweep", "tube"}, {"noise", "mesh"}}).ok());
    ASSERT_TRUE(connect(doc, {{"noise", "mesh"}, {"export_gltf", "mesh"}}).ok());
    ASSERT_TRUE(doc.save_as(path_).ok());
    ASSERT_TRUE(doc.open(path_).ok());  // a clean history
    frame();  // establishes origin/pan/zoom
  }
  void TearDown() override {
    ImGui::DestroyContext(ctx_);
    std::remove(path_.c_str());
  }

  void frame() {
    ImGui::NewFrame();
    ImGui::SetNextWindowPos({0, 0});
    ImGui::SetNextWindowSize(ImGui::GetIO().DisplaySize);
    ImGui::Begin("canvas", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove);
    draw_canvas(doc, state, eval);
    handle_shortcuts(doc, state, is_canvas_focused);
    ImGui::End();
    ImGui::Render();
    for (auto& k : ImGui::GetIO().KeysDown) k = false;
    ImGui::GetIO().MouseWheel = 0;
  }
  void move(ImVec2 p) {
    ImGui::GetIO().MousePos = p;
    frame();
  }
  void press(ImVec2 p, int button = 0) {
    move(p);
    ImGui::GetIO().MouseDown[button] = true;
    frame();
  }
  void release(ImVec2 p, int button = 0) {
    move(p);
    ImGui::GetIO().MouseDown[button] = false;
    frame();
  }
  void drag(ImVec2 a, ImVec2 b, int button = 0) {
    press(a, button);
    for (int i = 1; i <= 4; ++i) move({a.x + (b.x - a.x) * i / 4.0f, a.y + (b.y - a.y) * i / 4.0f});
    release(b, button);
  }
  void key(int index, bool ctrl = false) {
    ImGuiIO& io = ImGui::GetIO();
    io.KeyCtrl = ctrl;
    io.KeysDown[index] = true;
    frame();
    io.KeyCtrl = false;
    frame();
  }
  ImVec2 pin(const std::string& node, const std::string& port, bool is_output) {
    return pin_position(state, doc.graph(), node, port, is_output);
  }
  void inspector_frame() { tests::inspector_frame(doc, state); }
  // An evaluation report in which Sweep failed on its radii.
  static graph::EvalResult sweep_failed() {
    graph::EvalResult result;
    graph::NodeReport r;
    r.id = "sweep";
    r.type = "Sweep";
    r.status = graph::NodeStatus::kFailed;
    r.error = graph::param_error("sweep", "inner_radius", "must be less than outer_radius");
    result.nodes.push_back(r);
    return result;
  }
  ImVec2 body(const std::string& node) {
    ImVec2 a, b;
    node_rect(state, doc.graph(), node, a, b);
    return {(a.x + b.x) * 0.5f - 20, (a.y + b.y) * 0.5f};
  }

  ImGuiContext* ctx_ = nullptr;
  // One file per test and process: CTest runs the cases of this fixture in parallel.
  std::string path_ = ::testing::TempDir() + "grotto_canvas_" +
                      ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" +
                      std::to_string(::getpid()) + ".json";
  Document doc{nodes::builtin_registry()};
  CanvasState state;
  CanvasEval eval;
  bool is_canvas_focused = true;
};

TEST_F(CanvasHarness, DraggingPinToPinConnectsCompatibleTypes) {
  auto id = add_node(doc, "Sweep", 300, 320);
  ASSERT_TRUE(id.ok());
  frame();
  drag(pin("spline", "curve", true), pin(id.value(), "curve", false));
  const auto links = doc.graph().links_into(id.value(), "curve");
  ASSERT_EQ(links.size(), 1u);
  EXPECT_EQ(links[0].from.node, "spline");
  EXPECT_TRUE(state.hint.empty());
}

TEST_F(CanvasHarness, IncompatibleTypesAreRefusedWithAHint) {
  auto id = add_node(doc, "Noise", 300, 320);
  ASSERT_TRUE(id.ok());
  frame();
  const auto before = doc.graph().links();
  drag(pin("spline", "curve", true), pin(id.value(), "mesh", false));
  EXPECT_EQ(doc.graph().links(), before);
  EXPECT_NE(state.hint.find("Curve"), std::string::npos) << state.hint;
  EXPECT_NE(state.hint.find("Mesh"), std::string::npos) << state.hint;
}

TEST_F(CanvasHarness, DraggingALinkOffAnInputDisconnectsIt) {
  ASSERT_EQ(doc.graph().links_into("sweep", "curve").size(), 1u);
  const ImVec2 in = pin("sweep", "curve", false);
  drag(in, {in.x - 40, in.y + 150});
  EXPECT_TRUE(doc.graph().links_into("sweep", "curve").empty());
  ASSERT_TRUE(doc.undo());
  EXPECT_EQ(doc.graph().links_into("sweep", "curve").size(), 1u);
}

TEST_F(CanvasHarness, ClickShiftClickAndBoxSelect) {
  press(body("noise"));
  release(body("noise"));
  EXPECT_EQ(doc.selection(), Selection{"noise"});
  EXPECT_EQ(state.active_node, "noise");
  ImGui::GetIO().KeyShift = true;
  press(body("sweep"));
  release(body("sweep"));
  ImGui::GetIO().KeyShift = false;
  EXPECT_EQ(doc.selection(), (Selection{"noise", "sweep"}));
  // Click on empty canvas clears; a box over two nodes selects both.
  press({20, 780});
  release({20, 780});
  EXPECT_TRUE(doc.selection().empty());
  ImVec2 a0, a1, b0, b1;
  node_rect(state, doc.graph(), "spline", a0, a1);
  node_rect(state, doc.graph(), "sweep", b0, b1);
  drag({a0.x - 10, a1.y + 30}, {b0.x + 10, a0.y + 5});
  EXPECT_EQ(doc.selection(), (Selection{"spline", "sweep"}));
}

TEST_F(CanvasHarness, DraggingANodeMovesItInOneUndoStep) {
  const double x0 = doc.graph().find_node("noise")->ui.x;
  drag(body("noise"), {body("noise").x + 100, body("noise").y + 40});
  EXPECT_NEAR(doc.graph().find_node("noise")->ui.x, x0 + 100 / state.zoom, 1e-3);
  EXPECT_EQ(doc.undo_count(), 1u);
  ASSERT_TRUE(doc.undo());
  EXPECT_DOUBLE_EQ(doc.graph().find_node("noise")->ui.x, x0);
}

TEST_F(CanvasHarness, WheelZoomKeepsThePointUnderTheCursor) {
  const ImVec2 m{500, 300};
  move(m);
  const ImVec2 before = screen_to_canvas(state, m);
  ImGui::GetIO().MouseWheel = 2;
  frame();
  EXPECT_GT(state.zoom, 1.2f);
  const ImVec2 after = screen_to_canvas(state, m);
  EXPECT_NEAR(after.x, before.x, 1e-3);
  EXPECT_NEAR(after.y, before.y, 1e-3);
}

TEST_F(CanvasHarness, DeleteCopyPasteAndUndoShortcuts) {
  press(body("noise"));
  release(body("noise"));
  key(ImGui::GetIO().KeyMap[ImGuiKey_C], true);
  key(ImGui::GetIO().KeyMap[ImGuiKey_Delete]);
  EXPECT_EQ(doc.graph().find_node("noise"), nullptr);
  key(ImGui::GetIO().KeyMap[ImGuiKey_V], true);
  EXPECT_NE(doc.graph().find_node("noise"), nullptr) << "pasted back from the clipboard";
  EXPECT_EQ(doc.selection(), Selection{"noise"});
  key(ImGui::GetIO().KeyMap[ImGuiKey_Z], true);
  key(ImGui::GetIO().KeyMap[ImGuiKey_Z], true);
  EXPECT_NE(doc.graph().find_node("noise"), nullptr) << "the delete was undone";
  EXPECT_EQ(doc.graph().links_into("noise", "mesh").size(), 1u);
}

TEST_F(CanvasHarness, DisplayToggleAndFailedNodeBadge) {
  ImVec2 a, b;
  node_rect(state, doc.graph(), "sweep", a, b);
  const ImVec2 eye{b.x - 12 * state.zoom, a.y + kTitleHeight * 0.5f * state.zoom};
  press(eye);
  release(eye);
  EXPECT_EQ(state.display_node, "sweep");
  // A failure report on a node draws without touching the graph.
  const graph::EvalResult result = sweep_failed();
  eval.result = &result;
  move({(a.x + b.x) / 2, b.y - 4});
  EXPECT_EQ(doc.undo_count(), 0u);
}

TEST_F(CanvasHarness, AddNodeMenuSearchesAndEnterAddsTheFirstMatch) {
  move({600, 600});
  key(ImGui::GetIO().KeyMap[ImGuiKey_Tab]);
  frame();  // the search field takes keyboard focus
  ImGui::GetIO().AddInputCharactersUTF8("perlin");
  frame();
  key(ImGui::GetIO().KeyMap[ImGuiKey_Enter]);
  ASSERT_NE(doc.graph().find_node("noise_2"), nullptr) << "Noise's doc mentions Perlin";
  EXPECT_EQ(doc.selection(), Selection{"noise_2"});
  const ImVec2 at = screen_to_canvas(state, {600, 600});
  EXPECT_NEAR(doc.graph().find_node("noise_2")->ui.x, at.x, 1e-3);
}

TEST_F(CanvasHarness, InspectorDrawsEveryParamOfEveryNodeType) {
  for (const auto* d : doc.registry().nodes()) {
    if (d->is_composite) continue;  // Subgraph, Group: made from a file or a selection
    auto id = add_node(doc, d->type_id, 0, 0);
    ASSERT_TRUE(id.ok()) << d->type_id;
    state.active_node = id.value();
    inspector_frame();
    EXPECT_GT(ImGui::GetDrawData()->TotalVtxCount, 100) << d->type_id;
  }
  EXPECT_TRUE(state.message.empty()) << state.message;
}

}  // namespace
}  // namespace grotto::editor

namespace grotto::editor {
namespace {

// Issue 16: after Ctrl+A a plain click on one node used to keep everything selected, so the
// next Delete removed the whole graph.
TEST_F(CanvasHarness, PlainClickAfterSelectAllSelectsOnlyThatNode) {
  move(body("noise"));
  key(ImGui::GetIO().KeyMap[ImGuiKey_A], true);
  ASSERT_EQ(doc.selection().size(), 4u);
  press(body("noise"));
  release(body("noise"));
  EXPECT_EQ(doc.selection(), Selection{"noise"});
  // A drag of a selected node still moves the whole selection.
  key(ImGui::GetIO().KeyMap[ImGuiKey_A], true);
  const double x0 = doc.graph().find_node("spline")->ui.x;
  drag(body("noise"), {body("noise").x + 60, body("noise").y});
  EXPECT_EQ(doc.selection().size(), 4u);
  EXPECT_NEAR(doc.graph().find_node("spline")->ui.x, x0 + 60 / state.zoom, 1e-3);
}

TEST_F(CanvasHarness, EscapeClosesTheAddNodeSearch) {
  move({600, 600});
  key(ImGui::GetIO().KeyMap[ImGuiKey_Tab]);
  frame();
  EXPECT_TRUE(ImGui::GetIO().WantTextInput) << "the search field has the keys";
  key(ImGui::GetIO().KeyMap[ImGuiKey_Escape]);
  frame();
  EXPECT_FALSE(ImGui::GetIO().WantTextInput) << "Escape closed the search";
  ImGui::GetIO().AddInputCharactersUTF8("perlin");
  frame();
  key(ImGui::GetIO().KeyMap[ImGuiKey_Enter]);
  EXPECT_EQ(doc.graph().find_node("noise_2"), nullptr) << "the search was still open";
}

// Issues 12/16: Ctrl+Z did nothing while the viewport or the inspector had focus.
TEST_F(CanvasHarness, UndoAndRedoWorkWhenAnotherPanelHasFocus) {
  ASSERT_TRUE(set_param(doc, "noise", "seed", std::int64_t{1}).ok());
  is_canvas_focused = false;
  key(ImGui::GetIO().KeyMap[ImGuiKey_Z], true);
  EXPECT_EQ(std::get<std::int64_t>(doc.graph().find_node("noise")->params.at("seed")), 0);
  ImGui::GetIO().KeyShift = true;
  key(ImGui::GetIO().KeyMap[ImGuiKey_Z], true);
  ImGui::GetIO().KeyShift = false;
  EXPECT_EQ(std::get<std::int64_t>(doc.graph().find_node("noise")->params.at("seed")), 1);
  // Canvas-only shortcuts stay with the canvas: Delete does nothing here.
  doc.selection() = {"noise"};
  key(ImGui::GetIO().KeyMap[ImGuiKey_Delete]);
  EXPECT_NE(doc.graph().find_node("noise"), nullptr);
}

}  // namespace
}  // namespace grotto::editor

namespace grotto::editor {
namespace {

// Issue 12: the export node is not evaluated while the graph is broken; its badge said
// "waiting..." for ever instead of saying why.
TEST_F(CanvasHarness, ExportBadgeSaysUpstreamFailedWhenWhatFeedsItFailed) {
  graph::EvalResult result = sweep_failed();
  graph::NodeReport r;
  r.id = "noise";
  r.type = "Noise";
  r.status = graph::NodeStatus::kUpstreamFailed;
  result.nodes.push_back(r);
  eval.result = &result;
  eval.is_stale = false;
  EXPECT_EQ(node_badge(doc.graph(), eval, "export_gltf"), "upstream failed");
  EXPECT_EQ(node_badge(doc.graph(), eval, "sweep"), "error (hover)");
  eval.is_stale = true;  // a newer evaluation is on its way
  EXPECT_EQ(node_badge(doc.graph(), eval, "export_gltf"), "waiting...");
}

// Issue 11: a node that succeeded with a warning (Sweep easing a tight bend) says so on its
// badge, computed or cached.
TEST_F(CanvasHarness, BadgeShowsANodesWarning) {
  graph::EvalResult result;
  graph::NodeReport r;
  r.id = "sweep";
  r.type = "Sweep";
  r.status = graph::NodeStatus::kComputed;
  r.ms = 2.0;
  result.nodes.push_back(r);
  eval.result = &result;
  eval.is_stale = false;
  EXPECT_EQ(node_badge(doc.graph(), eval, "sweep"), "2.0 ms");
  result.nodes[0].warnings = {"3 cross-sections lie on bends tighter than the tube"};
  EXPECT_EQ(node_badge(doc.graph(), eval, "sweep"), "2.0 ms, warning (hover)");
  result.nodes[0].status = graph::NodeStatus::kCached;
  EXPECT_EQ(node_badge(doc.graph(), eval, "sweep"), "cached, warning (hover)");
}

}  // namespace
}  // namespace grotto::editor

namespace grotto::editor {
namespace {

// Issue 12: values showed as 2.203e+04 and the seed's range tooltip as 4.29497e+09.
TEST(EditorInspector, NumbersAreWrittenAsPeopleWriteThem) {
  EXPECT_EQ(format_number(22030), "22030");
  EXPECT_EQ(format_number(22030.4), "22030");
  EXPECT_EQ(format_number(4294967295.0), "4294967295");
  EXPECT_EQ(format_number(100000), "100000");
  EXPECT_EQ(format_number(40), "40");
  EXPECT_EQ(format_number(2.5), "2.5");
  EXPECT_EQ(format_number(0.004), "0.004");
  EXPECT_EQ(format_number(-1500), "-1500");
}

}  // namespace
}  // namespace grotto::editor

namespace grotto::editor {
namespace {

// Issue 16: pasted copies landed at +40/+40, on top of the originals.
TEST_F(CanvasHarness, PasteLandsAtTheCursor) {
  press(body("noise"));
  release(body("noise"));
  key(ImGui::GetIO().KeyMap[ImGuiKey_C], true);
  move({700, 600});
  key(ImGui::GetIO().KeyMap[ImGuiKey_V], true);
  const auto* copy = doc.graph().find_node("noise_2");
  ASSERT_NE(copy, nullptr);
  const ImVec2 at = screen_to_canvas(state, {700, 600});
  EXPECT_NEAR(copy->ui.x, at.x, 1e-3);
  EXPECT_NEAR(copy->ui.y, at.y, 1e-3);
}

// Issue 16: an error line appearing above the control-point table pushed the rows down under
// the cursor, and the next typed value went into the wrong row.
TEST_F(CanvasHarness, AProblemAppearingDoesNotMoveTheInspectorRows) {
  state.active_node = "sweep";
  inspector_frame();
  inspector_frame();  // the window's first frame lays out differently
  const auto before = state.param_rects;
  ASSERT_TRUE(before.count("resolution"));
  ASSERT_TRUE(set_param(doc, "sweep", "inner_radius", 900.0).ok());
  ASSERT_FALSE(doc.graph().validate_node("sweep").ok());
  inspector_frame();
  EXPECT_EQ(state.param_rects, before);
}

}  // namespace
}  // namespace grotto::editor

namespace grotto::editor {
namespace {

// Issue 12: the hint for an incompatible link was drawn under the nodes and clipped at the
// panel edge. It is drawn on the foreground list, over everything, inside the window.
TEST_F(CanvasHarness, IncompatibleLinkHintIsDrawnOverEverything) {
  auto id = add_node(doc, "Noise", 300, 320);
  ASSERT_TRUE(id.ok());
  frame();
  press(pin("spline", "curve", true));
  move(pin(id.value(), "mesh", false));
  EXPECT_GT(ImGui::GetForegroundDrawList()->VtxBuffer.Size, 0) << "no hint on the foreground";
  float max_x = 0;
  for (const auto& v : ImGui::GetForegroundDrawList()->VtxBuffer) max_x = std::max(max_x, v.pos.x);
  EXPECT_LE(max_x, ImGui::GetIO().DisplaySize.x);
  release(pin(id.value(), "mesh", false));
  frame();
  EXPECT_EQ(ImGui::GetForegroundDrawList()->VtxBuffer.Size, 0) << "the hint outlived the drag";
}

}  // namespace
}  // namespace grotto::editor

namespace grotto::editor {
namespace {

// Issue 12: a node's context menu. Right-click on a node opens it (not the add-node search);
// rename checks the id like the loader and keeps the links; delete and show output act on it.
TEST_F(CanvasHarness, NodeContextMenuRenamesDeletesAndShowsOutput) {
  const ImVec2 at = body("noise");
  press(at, 1);
  release(at, 1);
  frame();
  EXPECT_EQ(state.menu_node, "noise");
  const std::size_t node_count = doc.graph().nodes().size();
  // The rename field has the keys: select its text, type over it, Enter.
  auto retype = [&](const char* text) {
    ImGui::GetIO().KeysDown[ImGui::GetIO().KeyMap[ImGuiKey_A]] = true;
    ImGui::GetIO().KeyCtrl = true;
    frame();
    ImGui::GetIO().KeyCtrl = false;
    ImGui::GetIO().AddInputCharactersUTF8(text);
    frame();
    key(ImGui::GetIO().KeyMap[ImGuiKey_Enter]);
  };
  retype("sweep");  // taken
  EXPECT_NE(doc.graph().find_node("noise"), nullptr) << "renamed onto a taken id";
  EXPECT_EQ(doc.graph().nodes().size(), node_count) << "the add-node search opened instead";
  EXPECT_NE(state.rename_message.find("sweep"), std::string::npos) << state.rename_message;
  frame();  // the field takes the keys again
  retype("rough_walls");
  ASSERT_NE(doc.graph().find_node("rough_walls"), nullptr)
      << state.rename_text << " / " << state.rename_message;
  EXPECT_EQ(doc.graph().find_node("noise"), nullptr);
  EXPECT_EQ(doc.graph().links_into("rough_walls", "mesh").size(), 1u) << "links kept";
  EXPECT_EQ(doc.graph().links_into("export_gltf", "mesh").at(0).from.node, "rough_walls");
  doc.undo();
  EXPECT_NE(doc.graph().find_node("noise"), nullptr) << "one undo step";
}

TEST(NodeMenu, HelpListsPortsAndParamsWithTheirRanges) {
  const std::string help = node_help(*nodes::builtin_registry().find_node("Noise"));
  EXPECT_NE(help.find("amplitude (float, cm, 0 .. 100000 (slider 0 .. 200), default 1"),
            std::string::npos)
      << help;
  EXPECT_NE(help.find("Inputs"), std::string::npos);
  EXPECT_NE(help.find("seed"), std::string::npos);
}

// Issue 13: Ctrl+G collapses the selection into a group; Ctrl+Shift+G puts it back; undoable.
TEST_F(CanvasHarness, CtrlGGroupsTheSelectionAndCtrlShiftGUngroups) {
  const std::string before = graph::save_graph(doc.graph());
  doc.selection() = {"sweep", "noise"};
  key('G', true);
  ASSERT_TRUE(doc.graph().find_node("group")) << state.message;
  EXPECT_FALSE(doc.graph().find_node("sweep"));
  EXPECT_EQ(doc.graph().links_into("group", "curve").size(), 1u);  // the cut spline.curve link
  EXPECT_EQ(doc.graph().links_into("export_gltf", "mesh").front().from.node, "group");
  ImGuiIO& io = ImGui::GetIO();
  io.KeyShift = true;
  key('G', true);
  io.KeyShift = false;
  EXPECT_FALSE(doc.graph().find_node("group"));
  EXPECT_EQ(graph::save_graph(doc.graph()), before);
  key(ImGui::GetKeyIndex(ImGuiKey_Z), true);  // undo the ungroup
  EXPECT_TRUE(doc.graph().find_node("group"));
}

// Issue 13: double-click a group to enter it; Escape, or the breadcrumb's "graph", goes back.
TEST_F(CanvasHarness, DoubleClickEntersAGroupAndEscapeOrTheBreadcrumbLeadsBack) {
  doc.selection() = {"sweep", "noise"};
  key('G', true);
  ASSERT_TRUE(doc.graph().find_node("group")) << state.message;
  frame();
  const ImVec2 at = body("group");
  press(at);
  release(at);
  press(at);  // the second press of a double-click
  release(at);
  ASSERT_EQ(doc.scope(), GroupPath{"group"});
  frame();
  EXPECT_TRUE(doc.shown().find_node("sweep"));
  ASSERT_TRUE(state.item_rects.count("crumb/graph"));
  EXPECT_TRUE(state.item_rects.count("crumb/graph/group"));
  EXPECT_GT(state.origin.y, state.item_rects.at("crumb/graph")[3] - 1) << "the canvas is below it";
  // An edit inside: dragging an inner node moves it inside the group, one undo step.
  ImVec2 a, b;
  node_rect(state, doc.shown(), "sweep", a, b);
  const double x0 = doc.shown().find_node("sweep")->ui.x;
  drag({a.x + 30, a.y + 40}, {a.x + 90, a.y + 40});
  EXPECT_GT(doc.shown().find_node("sweep")->ui.x, x0 + 20);
  EXPECT_TRUE(doc.is_dirty());
  // The eye of an inner node shows its output: named as the evaluation names it.
  node_rect(state, doc.shown(), "sweep", a, b);
  const ImVec2 eye{b.x - 12 * state.zoom, a.y + kTitleHeight * 0.5f * state.zoom};
  press(eye);
  release(eye);
  EXPECT_EQ(state.display_node, "group/sweep");
  key(ImGui::GetKeyIndex(ImGuiKey_Escape));
  EXPECT_TRUE(doc.scope().empty());
  EXPECT_EQ(doc.selection(), Selection{"group"});
  frame();
  const ImVec2 again = body("group");  // the canvas framed the top level again
  press(again);
  release(again);
  press(again);
  release(again);
  ASSERT_EQ(doc.scope(), GroupPath{"group"});
  frame();
  const auto r = state.item_rects.at("crumb/graph");
  const ImVec2 crumb{(r[0] + r[2]) / 2, (r[1] + r[3]) / 2};
  press(crumb);
  release(crumb);
  EXPECT_TRUE(doc.scope().empty());
}

// Issue 13: the node menu's Bypass toggles a node whose type has a pass-through (one undo step);
// for a type without one it is disabled, and a click changes nothing.
TEST_F(CanvasHarness, NodeMenuBypassTogglesWhereATypeHasAPassThrough) {
  auto click_bypass = [&](const std::string& node) {
    const ImVec2 at = body(node);
    press(at, 1);
    release(at, 1);
    frame();
    ASSERT_EQ(state.menu_node, node);
    ASSERT_TRUE(state.item_rects.count("node_menu/Bypass"));
    const auto r = state.item_rects.at("node_menu/Bypass");
    const ImVec2 item{(r[0] + r[2]) / 2, (r[1] + r[3]) / 2};
    press(item);
    release(item);
    frame();
  };
  click_bypass("noise");
  EXPECT_TRUE(doc.graph().find_node("noise")->is_bypassed);
  EXPECT_EQ(doc.undo_label(), "Bypass");
  const std::size_t undo_count = doc.undo_count();
  click_bypass("sweep");
  EXPECT_FALSE(doc.graph().find_node("sweep")->is_bypassed);
  EXPECT_EQ(doc.undo_count(), undo_count);
  EXPECT_EQ(bypass_refusal(doc.graph().decl(*doc.graph().find_node("sweep"))),
            "Sweep cannot be bypassed: it has no input of the same type as an output to pass "
            "through");
  press({1200, 700});  // a click elsewhere closes the menu the disabled item left open
  release({1200, 700});
  frame();
  click_bypass("noise");
  EXPECT_FALSE(doc.graph().find_node("noise")->is_bypassed);
}

}  // namespace
}  // namespace grotto::editor

namespace grotto::editor {
namespace {

// Issue 12, Wiring: a link dragged from an output and dropped on empty canvas opens the add-node
// search there, listing only types that take it; the node chosen comes connected. A Boolean
// dropped after Noise takes both its mesh (solid) and its tunnel (cut): one undo step.
TEST_F(CanvasHarness, DroppingALinkOnEmptyCanvasAddsAConnectedNode) {
  ASSERT_TRUE(disconnect(doc, {{"noise", "mesh"}, {"export_gltf", "mesh"}}).ok());
  ASSERT_TRUE(connect(doc, {{"sweep", "tunnel"}, {"noise", "tunnel"}}).ok());
  frame();
  const std::size_t steps = doc.undo_count(), nodes = doc.graph().nodes().size();
  const ImVec2 drop{700, 500};
  drag(pin("noise", "mesh", true), drop);
  frame();  // the search field takes keyboard focus
  frame();
  EXPECT_TRUE(ImGui::GetIO().WantTextInput) << "the drop opened no search";
  EXPECT_EQ(doc.graph().nodes().size(), nodes) << "a drop adds nothing until a type is chosen";
  ImGui::GetIO().AddInputCharactersUTF8("boolean");
  frame();
  key(ImGui::GetIO().KeyMap[ImGuiKey_Enter]);
  ASSERT_NE(doc.graph().find_node("boolean"), nullptr);
  EXPECT_EQ(doc.graph().links_into("boolean", "solid"),
            (std::vector<graph::Link>{{{"noise", "mesh"}, {"boolean", "solid"}}}));
  EXPECT_EQ(doc.graph().links_into("boolean", "cut"),
            (std::vector<graph::Link>{{{"noise", "tunnel"}, {"boolean", "cut"}}}));
  EXPECT_EQ(doc.undo_count(), steps + 1) << "adding and wiring is one undo step";
  EXPECT_EQ(doc.selection(), Selection{"boolean"});
  // The new node's first input sits at the drop point.
  frame();
  const ImVec2 solid = pin("boolean", "solid", false);
  EXPECT_NEAR(solid.x, drop.x, 1.0);
  EXPECT_NEAR(solid.y, drop.y, 1.0);
  ASSERT_TRUE(doc.undo());
  EXPECT_EQ(doc.graph().find_node("boolean"), nullptr);
  EXPECT_EQ(doc.graph().nodes().size(), nodes);
}

TEST_F(CanvasHarness, DropSearchListsOnlyTypesTakingTheOutputAndEscapeCancels) {
  const std::size_t steps = doc.undo_count(), nodes = doc.graph().nodes().size();
  drag(pin("spline", "curve", true), {700, 500});
  frame();
  frame();
  ASSERT_TRUE(ImGui::GetIO().WantTextInput);
  ImGui::GetIO().AddInputCharactersUTF8("export");  // ExportGltf takes no Curve
  frame();
  key(ImGui::GetIO().KeyMap[ImGuiKey_Enter]);
  EXPECT_EQ(doc.graph().find_node("export_gltf_2"), nullptr) << "a type taking no Curve was added";
  EXPECT_EQ(doc.graph().nodes().size(), nodes);
  key(ImGui::GetIO().KeyMap[ImGuiKey_Escape]);
  frame();
  EXPECT_FALSE(ImGui::GetIO().WantTextInput) << "Escape closed the search";
  EXPECT_EQ(doc.undo_count(), steps) << "Escape changed nothing";
  EXPECT_EQ(doc.graph().nodes().size(), nodes);
  // Dragging a link off an input and dropping it on empty canvas only takes it off.
  const ImVec2 in = pin("sweep", "curve", false);
  drag(in, {in.x - 40, in.y + 150});
  frame();
  EXPECT_FALSE(ImGui::GetIO().WantTextInput) << "a detached link opened the search";
  EXPECT_TRUE(doc.graph().links_into("sweep", "curve").empty());
}

}  // namespace
}  // namespace grotto::editor

namespace grotto::editor {
namespace {

// Issue 12, Layout: a double-click on a link adds a reroute dot there, the link's path goes
// through it, a drag moves it (one undo step), a click selects it and Delete removes it (not the
// nodes). The graph never changes.
TEST_F(CanvasHarness, RerouteDotsAddMoveAndDelete) {
  const graph::Link link{{"noise", "mesh"}, {"export_gltf", "mesh"}};
  const ImVec2 a = pin("noise", "mesh", true), b = pin("export_gltf", "mesh", false);
  const ImVec2 mid{(a.x + b.x) / 2, (a.y + b.y) / 2};
  ASSERT_TRUE(link_at(state, doc.graph(), doc.layout(), mid).has_value());
  const std::string before = graph::save_graph(doc.graph());
  const std::size_t steps = doc.undo_count();
  press(mid);
  release(mid);
  press(mid);
  release(mid);
  ASSERT_NE(doc.layout().find(link), nullptr) << "a double-click on the link added no dot";
  ASSERT_EQ(doc.layout().find(link)->points.size(), 1u);
  EXPECT_EQ(doc.undo_count(), steps + 1);

  const ImVec2 low{mid.x, mid.y + 120};
  drag(mid, low);
  const CanvasPoint moved = doc.layout().find(link)->points[0];
  const ImVec2 at = screen_to_canvas(state, low);
  EXPECT_NEAR(moved.x, at.x, 1e-3);
  EXPECT_NEAR(moved.y, at.y, 1e-3);
  EXPECT_EQ(doc.undo_count(), steps + 2) << "a drag is one undo step";
  // The drawn path goes through the dot, and no longer along the straight line.
  EXPECT_EQ(link_path(state, doc.graph(), doc.layout(), link).size(), 3u);
  EXPECT_TRUE(link_at(state, doc.graph(), doc.layout(), {low.x, low.y}).has_value());
  EXPECT_FALSE(link_at(state, doc.graph(), doc.layout(), mid).has_value());

  press(low);
  release(low);
  ASSERT_TRUE(state.dot_link.has_value()) << "a click did not select the dot";
  key(ImGui::GetIO().KeyMap[ImGuiKey_Delete]);
  EXPECT_EQ(doc.layout().find(link), nullptr) << "Delete left the dot";
  EXPECT_EQ(doc.graph().nodes().size(), 4u) << "Delete removed nodes with the dot";
  EXPECT_EQ(graph::save_graph(doc.graph()), before) << "a reroute changed the graph";
  ASSERT_TRUE(doc.undo());
  EXPECT_NE(doc.layout().find(link), nullptr);

  ASSERT_TRUE(doc.undo());  // the move: the dot is back on the straight line
  EXPECT_EQ(doc.layout().find(link)->points[0], (CanvasPoint{745, 35}));

  // Alt+click adds one too, between the output and the first dot.
  const ImVec2 near_a{a.x + 18, a.y};
  ImGui::GetIO().KeyAlt = true;
  press(near_a);
  release(near_a);
  ImGui::GetIO().KeyAlt = false;
  EXPECT_EQ(doc.layout().find(link)->points.size(), 2u) << "Alt+click added no dot";
  EXPECT_NEAR(doc.layout().find(link)->points[0].x, screen_to_canvas(state, near_a).x, 1e-3)
      << "a dot nearer the output comes first";
}

}  // namespace
}  // namespace grotto::editor

namespace grotto::editor {
namespace {

// Issue 12, Layout: Ctrl+J frames the selection and asks for a title; dragging the frame's title
// moves it with the nodes inside it (one undo step); its corner resizes it; a click selects it
// and Delete removes the frame only. The graph's params and links never change.
TEST_F(CanvasHarness, CommentFramesHoldMoveResizeAndDelete) {
  state.pan = {80, 160};  // room above the nodes for the frame's title
  frame();
  doc.selection() = {"spline", "sweep"};
  move({900, 600});
  key('J', true);
  frame();
  frame();
  ASSERT_EQ(doc.layout().frames.size(), 1u) << "Ctrl+J added no frame";
  const Frame f0 = doc.layout().frames[0];
  EXPECT_LT(f0.x, 0);
  EXPECT_GT(f0.x + f0.w, 260 + kNodeWidth) << "the frame holds both nodes";
  ASSERT_TRUE(ImGui::GetIO().WantTextInput) << "the title field has no keys";
  ImGui::GetIO().KeysDown[ImGui::GetIO().KeyMap[ImGuiKey_A]] = true;
  ImGui::GetIO().KeyCtrl = true;
  frame();
  ImGui::GetIO().KeyCtrl = false;
  ImGui::GetIO().AddInputCharactersUTF8("Tube");
  frame();
  key(ImGui::GetIO().KeyMap[ImGuiKey_Enter]);
  EXPECT_EQ(doc.layout().frames[0].title, "Tube");
  frame();

  const auto title = state.item_rects.at("frame/0/title");
  const ImVec2 grab{title[0] + 40, (title[1] + title[3]) / 2};
  const std::size_t steps = doc.undo_count();
  const double noise_x = doc.graph().find_node("noise")->ui.x;
  drag(grab, {grab.x + 100, grab.y + 60});
  EXPECT_EQ(doc.undo_count(), steps + 1) << "a frame drag is one undo step";
  EXPECT_NEAR(doc.layout().frames[0].x, f0.x + 100 / state.zoom, 1e-3);
  EXPECT_NEAR(doc.graph().find_node("spline")->ui.x, 100 / state.zoom, 1e-3);
  EXPECT_NEAR(doc.graph().find_node("sweep")->ui.y, 60 / state.zoom, 1e-3);
  EXPECT_EQ(doc.graph().find_node("noise")->ui.x, noise_x) << "a node outside the frame moved";
  ASSERT_TRUE(doc.undo());
  EXPECT_EQ(doc.graph().find_node("spline")->ui.x, 0);
  EXPECT_EQ(doc.layout().frames[0].x, f0.x);

  frame();
  const auto corner = state.item_rects.at("frame/0/corner");
  const ImVec2 grip{(corner[0] + corner[2]) / 2, (corner[1] + corner[3]) / 2};
  drag(grip, {grip.x + 80, grip.y + 40});
  EXPECT_NEAR(doc.layout().frames[0].w, f0.w + 80 / state.zoom, 2);
  EXPECT_NEAR(doc.layout().frames[0].h, f0.h + 40 / state.zoom, 2);
  EXPECT_EQ(doc.graph().find_node("spline")->ui.x, 0) << "a resize moved a node";

  press(grab);
  release(grab);
  EXPECT_EQ(state.frame, 0) << "a click on the title did not select the frame";
  key(ImGui::GetIO().KeyMap[ImGuiKey_Delete]);
  EXPECT_TRUE(doc.layout().frames.empty()) << "Delete left the frame";
  EXPECT_EQ(doc.graph().nodes().size(), 4u) << "Delete took the frame's nodes";
}

TEST_F(CanvasHarness, FrameMenuRecoloursAndDeletes) {
  ASSERT_TRUE(add_frame(doc, {"Noise", 0x3a6ea5, 500, -40, 260, 200}).ok());
  frame();
  const auto title = state.item_rects.at("frame/0/title");
  const ImVec2 at{title[0] + 40, (title[1] + title[3]) / 2};
  press(at, 1);
  release(at, 1);
  frame();
  ASSERT_TRUE(state.item_rects.count("frame_menu/colour3")) << "right-click opened no menu";
  const auto c = state.item_rects.at("frame_menu/colour3");
  press({(c[0] + c[2]) / 2, (c[1] + c[3]) / 2});
  release({(c[0] + c[2]) / 2, (c[1] + c[3]) / 2});
  EXPECT_NE(doc.layout().frames[0].rgb, 0x3a6ea5u) << "the colour did not change";
  EXPECT_EQ(doc.layout().frames[0].title, "Noise");
}

}  // namespace
}  // namespace grotto::editor

namespace grotto::editor {
namespace {

// Issue 12, Layout: a minimap only while the graph is larger than the canvas; a click on it
// centres the canvas there, a drag pans on, and the graph does not change.
TEST_F(CanvasHarness, MinimapShowsWhenTheGraphDoesNotFitAndAClickPansThere) {
  frame();
  EXPECT_FALSE(state.item_rects.count("minimap")) << "everything fits: no minimap";
  zoom_about(state, 3.0f, {0, 0});
  frame();
  ASSERT_TRUE(state.item_rects.count("minimap")) << "the graph is larger than the canvas";
  const auto r = state.item_rects.at("minimap");
  EXPECT_GT(r[0], 1280 - 260);  // in the bottom-right corner
  EXPECT_GT(r[1], 800 - 190);
  // Where export_gltf's centre is on the map: click there, the canvas centres on it.
  const graph::NodeUi ui = doc.graph().find_node("export_gltf")->ui;
  const ImVec2 target{static_cast<float>(ui.x) + kNodeWidth / 2, static_cast<float>(ui.y) + 30};
  const ImVec2 on_map{
      state.minimap_min.x + (target.x - state.minimap_canvas_min.x) * state.minimap_scale,
      state.minimap_min.y + (target.y - state.minimap_canvas_min.y) * state.minimap_scale};
  const std::size_t steps = doc.undo_count();
  press(on_map);
  release(on_map);
  const ImVec2 centre = screen_to_canvas(
      state, {state.origin.x + state.size.x / 2, state.origin.y + state.size.y / 2});
  EXPECT_NEAR(centre.x, target.x, 2 / state.minimap_scale);
  EXPECT_NEAR(centre.y, target.y, 2 / state.minimap_scale);
  EXPECT_EQ(doc.undo_count(), steps) << "panning is no edit";
  EXPECT_TRUE(doc.selection().empty()) << "a click on the map selected nodes under it";
  // A drag on the map keeps panning.
  const ImVec2 pan0 = state.pan;
  drag(on_map, {on_map.x - 30, on_map.y});
  EXPECT_GT(state.pan.x, pan0.x) << "dragging left on the map moves the view left";
}

}  // namespace
}  // namespace grotto::editor
