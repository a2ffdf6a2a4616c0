// The app controller's plain parts without a window: the panel layout, its splitters and the
// file that keeps the split, and
// the edits the --measure harness (bench/editor_measure.hpp) chooses from a graph.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "bench/editor_measure.hpp"
#include "editor/app/layout.hpp"
#include "editor/model/commands.hpp"
#include "graph/serialize.hpp"
#include "nodes/register_all.hpp"

namespace grotto::editor {
namespace {

std::string source_dir() {
  const char* env = std::getenv("GROTTO_SOURCE_DIR");
  return env && *env ? env : GROTTO_SOURCE_DIR_DEFAULT;
}

TEST(EditorLayout, DefaultSplitIsTheFixedLayoutOfBefore) {
  // 1600 x 900 with a 19 px menu bar: the canvas 42 % wide, the viewport 62 % of the rest high.
  const PanelRects r = layout_panels({}, 1600, 900, 19);
  EXPECT_EQ(r.canvas.width, 672);
  EXPECT_EQ(r.canvas.height, 881);
  EXPECT_EQ(r.viewport.x, 672);
  EXPECT_EQ(r.viewport.width, 928);
  EXPECT_EQ(r.viewport.height, 546);
  EXPECT_EQ(r.inspector.y, 19 + 546);
  EXPECT_EQ(r.inspector.height, 881 - 546);
}

TEST(EditorLayout, SplittersMoveTheEdgesToTheMouseAndPanelsTileTheWindow) {
  PanelSplit split = split_at_x({}, 500, 1600);
  split = split_at_y(split, 300, 900, 19);
  const PanelRects r = layout_panels(split, 1600, 900, 19);
  EXPECT_EQ(r.canvas.width, 500);
  EXPECT_EQ(r.viewport.x, 500);
  EXPECT_EQ(r.viewport.width, 1100);
  EXPECT_EQ(r.viewport.y + r.viewport.height, 300);
  EXPECT_EQ(r.inspector.y, 300);
  EXPECT_EQ(r.inspector.y + r.inspector.height, 900);
}

TEST(EditorLayout, PanelsKeepAMinimumSizeAndTheirProportionsOnResize) {
  // Dragged to the window's edge: the panel beyond it keeps kMinPanelWidth.
  const PanelSplit wide = split_at_x({}, 1590, 1600);
  EXPECT_EQ(layout_panels(wide, 1600, 900, 19).viewport.width, kMinPanelWidth);
  const PanelSplit low = split_at_y({}, 5, 900, 19);
  EXPECT_EQ(layout_panels(low, 1600, 900, 19).viewport.height, kMinPanelHeight);
  // A smaller window keeps the split's proportion.
  const PanelSplit third = split_at_x({}, 533, 1600);
  EXPECT_NEAR(layout_panels(third, 800, 600, 19).canvas.width, 266, 1);
  // Too small for two panels: split in the middle, nothing negative.
  const PanelRects tiny = layout_panels(wide, 300, 200, 19);
  EXPECT_EQ(tiny.canvas.width, 150);
  EXPECT_EQ(tiny.viewport.width, 150);
  EXPECT_GE(tiny.inspector.height, 0);
}

TEST(EditorLayout, TheSplitIsKeptInAFileAndABadFileGivesTheDefault) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / "grotto_layout_test";
  std::filesystem::remove_all(dir);
  const std::string path = (dir / "state" / "layout.txt").string();
  EXPECT_EQ(load_panel_split(path).canvas_fraction, PanelSplit{}.canvas_fraction) << "missing";
  ASSERT_TRUE(save_panel_split(path, {0.25f, 0.75f}));
  EXPECT_NEAR(load_panel_split(path).canvas_fraction, 0.25f, 1e-6);
  EXPECT_NEAR(load_panel_split(path).viewport_fraction, 0.75f, 1e-6);
  // Untrusted: garbage, a fraction past 1, one number only.
  for (const char* text : {"garbage", "0.5 7", "0.5", "nan 0.5"}) {
    std::ofstream(path) << text;
    const PanelSplit s = load_panel_split(path);
    EXPECT_EQ(s.canvas_fraction, PanelSplit{}.canvas_fraction) << text;
    EXPECT_EQ(s.viewport_fraction, PanelSplit{}.viewport_fraction) << text;
  }
  std::filesystem::remove_all(dir);
}

TEST(EditorMeasure, EditsAreChosenFromTheGraphNotFromNames) {
  auto g = graph::load_graph_file(source_dir() + "/graphs/self-crossing.json",
                                  nodes::builtin_registry());
  ASSERT_TRUE(g.ok()) << g.error().to_string();
  const auto edits = choose_measure_edits(g.value());
  ASSERT_EQ(edits.size(), 2u);
  EXPECT_EQ(edits[0].kind, MeasureEdit::Kind::kSeed);
  EXPECT_EQ(edits[0].node, "noise");
  EXPECT_EQ(edits[1].kind, MeasureEdit::Kind::kPoint);
  EXPECT_EQ(edits[1].node, "spline");
  EXPECT_EQ(edits[1].row, 1);

  // Renamed nodes and no seed at all: the point edit alone, on the renamed spline.
  Document doc(nodes::builtin_registry());
  ASSERT_TRUE(add_node(doc, "Spline", 0, 0).ok());
  ASSERT_TRUE(add_node(doc, "Sweep", 260, 0).ok());
  ASSERT_TRUE(rename_node(doc, "spline", "path").ok());
  const auto only_point = choose_measure_edits(doc.graph());
  ASSERT_EQ(only_point.size(), 1u);
  EXPECT_EQ(only_point[0].node, "path");

  Document empty(nodes::builtin_registry());
  EXPECT_TRUE(choose_measure_edits(empty.graph()).empty());
}

TEST(EditorMeasure, HarnessTimesFramesThenEditsUntilEachPictureIsCurrent) {
  Document doc(nodes::builtin_registry());
  ASSERT_TRUE(add_node(doc, "Spline", 0, 0).ok());
  const std::size_t undo_before = doc.undo_count();  // the add
  double clock = 0;
  int finishes = 0;
  EditorMeasure m(
      choose_measure_edits(doc.graph()), [&] { ++finishes; }, [&] { return clock; });
  // Nothing is timed before the first picture.
  clock += 0.5;
  EXPECT_FALSE(m.after_frame(doc, false));
  EXPECT_FALSE(m.has_frames());
  int edits = 0;
  bool is_current = true, is_slow_frame_made = false;
  for (int frame = 0; frame < 1000 && !m.is_done(is_current); ++frame) {
    clock += 0.090;  // waiting for input or pacing: not part of the frame
    m.begin_frame();
    clock += 0.008;
    if (!is_current && !is_slow_frame_made) {
      clock += 0.030;  // one busy frame of 40 ms
      is_slow_frame_made = true;
    }
    if (m.after_frame(doc, is_current)) {
      ++edits;
      is_current = false;  // the edit's picture arrives two frames later
    } else if (!is_current && frame % 3 == 0) {
      is_current = true;
    }
    clock += 0.002;  // the swap
    m.end_frame();
  }
  EXPECT_EQ(edits, EditorMeasure::kEditCount);
  EXPECT_TRUE(m.is_done(true));
  EXPECT_EQ(doc.undo_count() - undo_before, static_cast<std::size_t>(EditorMeasure::kEditCount));
  const std::string json = m.json();
  EXPECT_NE(json.find("\"frame_ms_median\": 10.00"), std::string::npos) << json;
  EXPECT_NE(json.find("\"edits\": 10"), std::string::npos) << json;
  EXPECT_NE(json.find("\"busy_frame_ms_max\": 40.00"), std::string::npos) << json;
  EXPECT_NE(json.find("\"busy_frames_over_33ms\": 1}"), std::string::npos) << json;
  EXPECT_EQ(json.find("\"busy_frames\": 0,"), std::string::npos) << json;
  EXPECT_GT(finishes, EditorMeasure::kFrameCount);
}

}  // namespace
}  // namespace grotto::editor
