// The inspector's number fields driven through a real ImGui context with synthetic mouse and
// keyboard input (no window, no GL): drag to scrub within the soft range, click to type any value
// up to the hard limits, Enter commits once, Escape drops.
#include <gtest/gtest.h>

#include <string>

#include "editor/canvas/canvas.hpp"
#include "editor/canvas/number_field.hpp"
#include "editor/model/commands.hpp"
#include "editor/model/document.hpp"
#include "editor/model/grouping.hpp"
#include "nodes/register_all.hpp"
#include "tests/editor/imgui_test_context.hpp"

namespace grotto::editor {
namespace {

class InspectorHarness : public ::testing::Test {
 protected:
  void SetUp() override {
    ctx_ = tests::make_test_imgui_context({800, 900});
    ASSERT_TRUE(add_node(doc, "Noise", 0, 0).ok());
    state.active_node = "noise";
    frame();
    frame();  // the window's first frame lays out differently
  }
  void TearDown() override { ImGui::DestroyContext(ctx_); }

  void frame() {
    tests::inspector_frame(doc, state);
    for (auto& k : ImGui::GetIO().KeysDown) k = false;
  }
  void move(ImVec2 p) {
    ImGui::GetIO().MousePos = p;
    frame();
  }
  void press(ImVec2 p) {
    move(p);
    ImGui::GetIO().MouseDown[0] = true;
    frame();
  }
  void release(ImVec2 p) {
    move(p);
    ImGui::GetIO().MouseDown[0] = false;
    frame();
  }
  void key(ImGuiKey_ k) {
    ImGui::GetIO().KeysDown[ImGui::GetIO().KeyMap[k]] = true;
    frame();
    frame();
  }
  void type(const char* text) {
    ImGui::GetIO().AddInputCharactersUTF8(text);
    frame();
  }
  ImVec2 centre(const std::string& param) {
    const auto r = state.param_rects.at(param);
    return {(r[0] + r[2]) / 2, (r[1] + r[3]) / 2};
  }
  // A click without moving: the field becomes a text field.
  void click(const std::string& param) {
    press(centre(param));
    release(centre(param));
    frame();
  }
  double amplitude() const {
    return std::get<double>(doc.graph().find_node("noise")->params.at("amplitude"));
  }

  ImGuiContext* ctx_ = nullptr;
  Document doc{nodes::builtin_registry()};
  CanvasState state;
};

// Issue 12: amplitude was a logarithmic slider over 0..100,000 cm, and a 180 px drag went from
// 40 to 22,030 cm. Its soft range is 0..200 cm: a drag across the field covers it, no more.
TEST_F(InspectorHarness, DragScrubsWithinTheSoftRange) {
  ASSERT_TRUE(set_param(doc, "noise", "amplitude", 40.0).ok());
  frame();
  const ImVec2 c = centre("amplitude");
  press(c);
  for (int i = 1; i <= 6; ++i) move({c.x + 30.0f * i, c.y});
  release({c.x + 180, c.y});
  EXPECT_GT(amplitude(), 40.0);
  EXPECT_LE(amplitude(), 200.0) << "a drag went past the soft range";
  EXPECT_EQ(doc.undo_count(), 3u) << "one undo step per drag (after add and set)";
  EXPECT_FALSE(ImGui::GetIO().WantTextInput) << "a drag does not open the text field";
}

// Issue 12: only Ctrl+click typed. A plain click opens the text field; the value typed is
// committed once, on Enter, and may go past the soft range up to the hard limit.
TEST_F(InspectorHarness, ClickToTypePastTheSoftRangeCommitsOnceOnEnter) {
  click("amplitude");
  ASSERT_TRUE(ImGui::GetIO().WantTextInput) << "a click did not open a text field";
  EXPECT_EQ(amplitude(), 1.0) << "the click changed the value";
  type("5");  // the text is selected on open: typing replaces it
  type("0");
  type("00");
  EXPECT_EQ(amplitude(), 1.0) << "a half-typed value reached the graph";
  EXPECT_EQ(doc.undo_count(), 1u);
  key(ImGuiKey_Enter);
  EXPECT_EQ(amplitude(), 5000.0);
  EXPECT_EQ(doc.undo_count(), 2u) << "typing is one edit";
  frame();  // (io.WantTextInput tells of the frame before)
  EXPECT_FALSE(ImGui::GetIO().WantTextInput);
}

TEST_F(InspectorHarness, TypingPastTheHardLimitIsRefusedWithTheLimit) {
  click("amplitude");
  ASSERT_TRUE(ImGui::GetIO().WantTextInput);
  type("200000");
  key(ImGuiKey_Enter);
  EXPECT_EQ(amplitude(), 1.0);
  EXPECT_NE(state.message.find("amplitude"), std::string::npos) << state.message;
  EXPECT_NE(state.message.find("100000"), std::string::npos) << state.message;
}

TEST_F(InspectorHarness, EscapeDropsTheTypedValue) {
  click("amplitude");
  ASSERT_TRUE(ImGui::GetIO().WantTextInput);
  type("77");
  key(ImGuiKey_Escape);
  frame();
  EXPECT_FALSE(ImGui::GetIO().WantTextInput);
  EXPECT_EQ(amplitude(), 1.0);
  EXPECT_EQ(doc.undo_count(), 1u);
}

// Integers too (the seed: click, type, Enter), and every number field is a drag, not a slider.
TEST_F(InspectorHarness, IntegerFieldsTakeAClickToType) {
  click("seed");
  ASSERT_TRUE(ImGui::GetIO().WantTextInput);
  type("4294967295");
  key(ImGuiKey_Enter);
  EXPECT_EQ(std::get<std::int64_t>(doc.graph().find_node("noise")->params.at("seed")),
            4294967295LL);
}

TEST(NumberSpan, SoftRangeElseFiniteHardRangeElseNone) {
  const auto& noise = *nodes::builtin_registry().find_node("Noise");
  const NumberSpan amplitude = number_span(*noise.find_param("amplitude"));
  EXPECT_EQ(amplitude.min, 0);
  EXPECT_EQ(amplitude.max, 200);
  const NumberSpan octaves = number_span(*noise.find_param("octaves"));
  EXPECT_EQ(octaves.min, 1);
  EXPECT_EQ(octaves.max, 8);
  EXPECT_TRUE(octaves.is_integer);
  EXPECT_FALSE(number_span(-graph::kNoLimit, graph::kNoLimit, 0, 1e9, false).is_finite());
  // A drag across the field's width covers the span.
  EXPECT_DOUBLE_EQ(drag_speed(amplitude, 40, 200), 1.0);
}

}  // namespace
}  // namespace grotto::editor

namespace grotto::editor {
namespace {

// Issue 16: "derived: set" made a zero tangent, at once an error ("tangent is zero") whose blue
// handle sat on the point. It starts from the derived tangent, so the curve does not change.
TEST_F(InspectorHarness, DerivedSetStartsFromTheDerivedTangent) {
  ASSERT_TRUE(add_node(doc, "Spline", 0, 200).ok());
  state.active_node = "spline";
  frame();
  frame();
  const auto points = [&] {
    return std::get<graph::Table>(doc.graph().find_node("spline")->params.at("points"));
  };
  ASSERT_GE(points().rows.size(), 3u);
  state.derived_tangents["spline"].assign(points().rows.size(), graph::Vec3{});
  state.derived_tangents["spline"][1] = {1300.4, 0, -20.6};
  const auto r = state.param_rects.at("points[1].tangent");
  press({(r[0] + r[2]) / 2, (r[1] + r[3]) / 2});
  release({(r[0] + r[2]) / 2, (r[1] + r[3]) / 2});
  ASSERT_TRUE(std::holds_alternative<graph::Vec3>(points().rows[1][1])) << "no explicit tangent";
  EXPECT_EQ(std::get<graph::Vec3>(points().rows[1][1]), (graph::Vec3{1300, 0, -21}));
  EXPECT_TRUE(doc.graph().validate_node("spline").ok());

  // Before any evaluation: the chord to the next point, never zero.
  state.derived_tangents.clear();
  frame();
  const auto r2 = state.param_rects.at("points[2].tangent");
  press({(r2[0] + r2[2]) / 2, (r2[1] + r2[3]) / 2});
  release({(r2[0] + r2[2]) / 2, (r2[1] + r2[3]) / 2});
  ASSERT_TRUE(std::holds_alternative<graph::Vec3>(points().rows[2][1]));
  EXPECT_NE(std::get<graph::Vec3>(points().rows[2][1]), graph::Vec3{});
  EXPECT_TRUE(doc.graph().validate_node("spline").ok())
      << doc.graph().validate_node("spline").error().to_string();
}

// Issue 13: right-click a param > Expose, under a name typed in the menu (a taken one is refused
// with the reason and the menu stays); Unexpose from the same menu. Both undoable.
TEST_F(InspectorHarness, RightClickExposesAParamUnderATypedNameAndUnexposes) {
  auto right_click = [&](const std::string& param) {
    const ImVec2 at = centre(param);
    move(at);
    ImGui::GetIO().MouseDown[1] = true;
    frame();
    ImGui::GetIO().MouseDown[1] = false;
    frame();
    frame();
  };
  ASSERT_TRUE(set_param(doc, "noise", "amplitude", 42.0));
  ASSERT_TRUE(expose_param(doc, {}, "noise", "seed", "rough"));
  right_click("amplitude");
  ASSERT_EQ(state.param_menu, "amplitude");
  EXPECT_EQ(state.expose_name, "amplitude");
  ASSERT_TRUE(state.param_rects.count("menu/Expose"));
  // The name field has the keys: select all with Ctrl+A, type over it.
  ImGui::GetIO().KeyCtrl = true;
  key(ImGuiKey_A);
  ImGui::GetIO().KeyCtrl = false;
  type("rough");
  key(ImGuiKey_Enter);
  EXPECT_NE(state.expose_message.find("taken"), std::string::npos) << state.expose_message;
  EXPECT_EQ(exposed_name(doc, {}, "noise", "amplitude"), "");
  frame();
  ImGui::GetIO().KeyCtrl = true;
  key(ImGuiKey_A);
  ImGui::GetIO().KeyCtrl = false;
  type("wall_bumps");
  key(ImGuiKey_Enter);
  ASSERT_EQ(exposed_name(doc, {}, "noise", "amplitude"), "wall_bumps") << state.expose_message;
  const auto* e = doc.graph().interface().find_param("wall_bumps");
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(std::get<double>(e->decl.default_value), 42.0);
  EXPECT_EQ(e->soft_max, 200);  // Noise amplitude's slider range
  right_click("amplitude");
  ASSERT_TRUE(state.param_rects.count("menu/Unexpose"));
  const auto r = state.param_rects.at("menu/Unexpose");
  press({(r[0] + r[2]) / 2, (r[1] + r[3]) / 2});
  release({(r[0] + r[2]) / 2, (r[1] + r[3]) / 2});
  EXPECT_EQ(exposed_name(doc, {}, "noise", "amplitude"), "");
  ASSERT_TRUE(doc.undo());
  EXPECT_EQ(exposed_name(doc, {}, "noise", "amplitude"), "wall_bumps");
}

}  // namespace
}  // namespace grotto::editor

namespace grotto::editor {
namespace {

// The canvas and the inspector side by side, drawn in the editor's order (canvas first), so a
// click on the canvas changes the node the inspector shows within the frame.
class CanvasAndInspector : public InspectorHarness {
 protected:
  void SetUp() override {
    ctx_ = tests::make_test_imgui_context({1300, 900});
    ASSERT_TRUE(add_node(doc, "Noise", 0, 0).ok());
    ASSERT_TRUE(add_node(doc, "Noise", 0, 200).ok());
    state.active_node = "noise";
    both();
    both();
  }
  void both() {
    ImGui::NewFrame();
    ImGui::SetNextWindowPos({0, 0});
    ImGui::SetNextWindowSize({700, 900});
    ImGui::Begin("canvas", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove);
    draw_canvas(doc, state, eval);
    ImGui::End();
    ImGui::SetNextWindowPos({700, 0});
    ImGui::SetNextWindowSize({600, 900});
    ImGui::Begin("inspector");
    draw_inspector(doc, state);
    ImGui::End();
    ImGui::Render();
    for (auto& k : ImGui::GetIO().KeysDown) k = false;
  }
  void click_at(ImVec2 p) {
    ImGui::GetIO().MousePos = p;
    both();
    ImGui::GetIO().MouseDown[0] = true;
    both();
    ImGui::GetIO().MouseDown[0] = false;
    both();
    both();
  }
  ImVec2 node_body(const std::string& id) {
    ImVec2 a, b;
    node_rect(state, doc.graph(), id, a, b);
    return {(a.x + b.x) / 2 - 20, (a.y + b.y) / 2};
  }
  double amplitude_of(const std::string& id) const {
    return std::get<double>(doc.graph().find_node(id)->params.at("amplitude"));
  }
  CanvasEval eval;
};

// Issue 12 (docs/editor.md: "Typing is one edit, committed on Enter or a click elsewhere"): a
// value typed into a field was dropped when the user clicked another node instead of pressing
// Enter: the field was no longer drawn, so it never saw itself lose the keys.
TEST_F(CanvasAndInspector, ClickingAnotherNodeCommitsTheValueBeingTyped) {
  click_at(centre("amplitude"));
  ASSERT_TRUE(ImGui::GetIO().WantTextInput) << "a click did not open a text field";
  ImGui::GetIO().AddInputCharactersUTF8("55");
  both();
  EXPECT_EQ(amplitude_of("noise"), 1.0) << "a half-typed value reached the graph";
  const std::size_t steps = doc.undo_count();
  click_at(node_body("noise_2"));
  ASSERT_EQ(state.active_node, "noise_2");
  EXPECT_EQ(amplitude_of("noise"), 55.0) << "the typed value was dropped";
  EXPECT_EQ(amplitude_of("noise_2"), 1.0) << "the typed value went to the node clicked";
  EXPECT_EQ(doc.undo_count(), steps + 1) << "typing is one edit";
  both();
  EXPECT_FALSE(ImGui::GetIO().WantTextInput);
}

}  // namespace
}  // namespace grotto::editor
