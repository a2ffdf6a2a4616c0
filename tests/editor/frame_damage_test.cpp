// Partial frames: what part of the window a frame must redraw, from real ImGui draw lists of two
// frames (a headless context: no window, no GL), and how the rectangles are merged and applied.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "editor/platform/frame_damage.hpp"
#include "tests/editor/imgui_test_context.hpp"

namespace grotto::editor {
namespace {

struct Labels {
  std::string middle = "badge: evaluating";
  bool is_popup = false;
  float left_x = 0;  // where the left window is
};

// A frame of two windows side by side: "left" with three labels (the middle one changes),
// "right" with one; optionally a tooltip-like window over the right one.
const ImDrawData& draw_frame(const Labels& l) {
  ImGui::NewFrame();
  ImGui::SetNextWindowPos({l.left_x, 0});
  ImGui::SetNextWindowSize({400, 600});
  ImGui::Begin("left", nullptr, ImGuiWindowFlags_NoDecoration);
  ImGui::SetCursorPos({20, 20});
  ImGui::TextUnformatted("first label");
  ImGui::SetCursorPos({20, 300});
  ImGui::TextUnformatted(l.middle.c_str());
  ImGui::SetCursorPos({20, 560});
  ImGui::TextUnformatted("last label");
  ImGui::End();
  ImGui::SetNextWindowPos({500, 0});
  ImGui::SetNextWindowSize({400, 600});
  ImGui::Begin("right", nullptr, ImGuiWindowFlags_NoDecoration);
  ImGui::TextUnformatted("the viewport");
  ImGui::End();
  if (l.is_popup) {
    ImGui::SetNextWindowPos({600, 100});
    ImGui::SetNextWindowSize({200, 100});
    ImGui::Begin("popup", nullptr, ImGuiWindowFlags_NoDecoration);
    ImGui::TextUnformatted("a tooltip");
    ImGui::End();
  }
  ImGui::Render();
  return *ImGui::GetDrawData();
}

class FrameDamageTest : public ::testing::Test {
 protected:
  void SetUp() override { ctx_ = tests::make_test_imgui_context({1000, 700}); }
  void TearDown() override { ImGui::DestroyContext(ctx_); }
  // The rectangles the frame `l` redraws after the frames drawn so far.
  std::vector<ScreenRect> frame(const Labels& l, const std::vector<ScreenRect>& extra = {}) {
    return damage_.update(draw_frame(l), extra);
  }
  static float area(const std::vector<ScreenRect>& rects) {
    float a = 0;
    for (const auto& r : rects) a += r.area();
    return a;
  }
  static bool contains(const std::vector<ScreenRect>& rects, float x, float y) {
    for (const auto& r : rects)
      if (x >= r.x0 && x < r.x1 && y >= r.y0 && y < r.y1) return true;
    return false;
  }
  ImGuiContext* ctx_ = nullptr;
  FrameDamage damage_;
};

TEST_F(FrameDamageTest, TheFirstFrameRedrawsTheWholeDisplay) {
  const auto rects = frame({});
  ASSERT_EQ(rects.size(), 1u);
  EXPECT_EQ(rects[0], (ScreenRect{0, 0, 1000, 700}));
}

TEST_F(FrameDamageTest, AnUnchangedFrameRedrawsNothing) {
  (void)frame({});
  (void)frame({});  // ImGui settles window sizes in its first frames
  EXPECT_TRUE(frame({}).empty());
}

TEST_F(FrameDamageTest, AChangedLabelRedrawsOnlyItsOwnTriangles) {
  (void)frame({});
  (void)frame({});
  Labels l;
  l.middle = "badge: done in 12 ms";  // another length: the vertices after it shift
  const auto rects = frame(l);
  ASSERT_FALSE(rects.empty());
  // "badge: " is the same in both: what follows it, from x = 20 + 7 glyphs of 7 px.
  EXPECT_TRUE(contains(rects, 80, 306)) << "the label's changed pixels";
  EXPECT_FALSE(contains(rects, 30, 27)) << "the first label did not change";
  EXPECT_FALSE(contains(rects, 30, 567)) << "nor the last, though its vertices moved in the list";
  EXPECT_FALSE(contains(rects, 600, 10)) << "nor the other window";
  EXPECT_LT(area(rects), 400.0f * 40.0f);
}

TEST_F(FrameDamageTest, AMovedWindowRedrawsWhereItWasAndWhereItIs) {
  (void)frame({});
  (void)frame({});
  Labels l;
  l.left_x = 50;
  const auto rects = frame(l);
  EXPECT_TRUE(contains(rects, 5, 300)) << "where the window was";
  EXPECT_TRUE(contains(rects, 420, 300)) << "where it is";
  EXPECT_FALSE(contains(rects, 700, 300)) << "the right window did not change";
}

TEST_F(FrameDamageTest, AClosedPopupRedrawsWhereItWas) {
  (void)frame({});
  (void)frame({});
  Labels with_popup;
  with_popup.is_popup = true;
  (void)frame(with_popup);
  const auto opened = frame(with_popup);
  EXPECT_TRUE(opened.empty()) << "an open popup that stays the same redraws nothing";
  const auto closed = frame({});
  EXPECT_TRUE(contains(closed, 700, 150));
  EXPECT_FALSE(contains(closed, 30, 300));
}

TEST_F(FrameDamageTest, ExtraRectanglesAndInvalidateAreRedrawn) {
  (void)frame({});
  (void)frame({});
  const auto picture = frame({}, {{520.5f, 40.2f, 880.0f, 580.0f}});
  ASSERT_EQ(picture.size(), 1u);
  EXPECT_EQ(picture[0], (ScreenRect{520, 40, 880, 580})) << "grown to whole pixels";
  damage_.invalidate();
  const auto exposed = frame({});
  ASSERT_EQ(exposed.size(), 1u);
  EXPECT_EQ(exposed[0], (ScreenRect{0, 0, 1000, 700}));
}

TEST_F(FrameDamageTest, ANewDisplaySizeRedrawsTheWholeDisplay) {
  (void)frame({});
  (void)frame({});
  ImGui::GetIO().DisplaySize = {1200, 700};
  const auto rects = frame({});
  ASSERT_EQ(rects.size(), 1u);
  EXPECT_EQ(rects[0], (ScreenRect{0, 0, 1200, 700}));
}

TEST(FrameDamageRects, OverlappingRectanglesMergeAndFarOnesStayApart) {
  std::vector<ScreenRect> rects;
  add_rect(rects, {0, 0, 100, 100});
  add_rect(rects, {50, 0, 150, 100});  // overlaps: one rectangle
  ASSERT_EQ(rects.size(), 1u);
  EXPECT_EQ(rects[0], (ScreenRect{0, 0, 150, 100}));
  add_rect(rects, {800, 500, 820, 520});  // far: its own
  EXPECT_EQ(rects.size(), 2u);
  add_rect(rects, {});  // empty: nothing
  EXPECT_EQ(rects.size(), 2u);
  for (int i = 0; i < 6; ++i)
    add_rect(rects, {300.0f + 60 * i, 300, 310.0f + 60 * i, 310});
  EXPECT_LE(rects.size(), kMaxRects);
  // Every rectangle added is still covered.
  for (float x : {5.0f, 140.0f, 810.0f, 305.0f, 605.0f})
    EXPECT_TRUE(std::any_of(rects.begin(), rects.end(), [&](const ScreenRect& r) {
      const float y = x == 810.0f ? 510.0f : x < 200 ? 50.0f : 305.0f;
      return x >= r.x0 && x < r.x1 && y >= r.y0 && y < r.y1;
    })) << x;
}

TEST_F(FrameDamageTest, ClippedCommandsDrawOnlyInsideTheRectangle) {
  const ImDrawData& frame_data = draw_frame({});
  ImDrawData& data = const_cast<ImDrawData&>(frame_data);
  const ScreenRect rect{100, 200, 300, 400};
  clip_draw_data(data, rect);
  int inside = 0;
  for (int i = 0; i < data.CmdListsCount; ++i)
    for (const ImDrawCmd& c : data.CmdLists[i]->CmdBuffer) {
      const bool is_empty = c.ClipRect.z <= c.ClipRect.x || c.ClipRect.w <= c.ClipRect.y;
      if (is_empty) continue;
      ++inside;
      EXPECT_GE(c.ClipRect.x, rect.x0);
      EXPECT_GE(c.ClipRect.y, rect.y0);
      EXPECT_LE(c.ClipRect.z, rect.x1);
      EXPECT_LE(c.ClipRect.w, rect.y1);
    }
  EXPECT_GT(inside, 0) << "the left window's commands reach into the rectangle";
}

}  // namespace
}  // namespace grotto::editor
