// `grotto-editor --screenshot OUT.png --measure [--orbit] GRAPH`: the editor's frame-time and
// edit-to-screen harness (figures in docs/benchmarks.md). Once the first picture is on screen it
// times 30 frames, then makes 10 edits one after the other, each as soon as the last one's
// picture is on screen, timing the frames while it evaluates and the latency from the edit to
// its picture. The edits are chosen from the graph, so any graph can be measured.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "editor/model/document.hpp"

namespace grotto::editor {

// One kind of edit the harness makes.
struct MeasureEdit {
  enum class Kind {
    kSeed,  // set the int param `param` of `node` to 100 + the edit's number
    kPoint,  // move row `row` of the control-point table `param` of `node` 50 cm up (+y)
  };
  Kind kind = Kind::kSeed;
  std::string node, param;
  int row = 0;
  int position_column = 0;  // kPoint: the table's "position" column
};

// The edits for `graph`, alternating in this order: the first int param named `seed` (nodes in
// id order), then the second row (or the only one) of the first node's control-point table.
// Either may be missing; empty when the graph has neither.
std::vector<MeasureEdit> choose_measure_edits(const graph::Graph& graph);

class EditorMeasure {
 public:
  static constexpr int kFrameCount = 30, kEditCount = 10;
  // `edits` must not be empty. `finish_gpu` waits for the frame's drawing to be done (glFinish)
  // before it is timed; `now_s` is a monotonic clock in seconds.
  EditorMeasure(std::vector<MeasureEdit> edits, std::function<void()> finish_gpu,
                std::function<double()> now_s);

  // A frame's time runs from begin_frame() (call when the frame starts, after any wait for
  // input or pacing: the editor draws frames only when something changes, and paces them while
  // it evaluates) to end_frame() (call after the swap). Waits between frames are not counted.
  void begin_frame() { frame_start_s_ = now_s_(); }
  // Call after each frame is drawn, before the swap. `is_current`: no evaluation is running and
  // the picture on screen is of the document's revision. Returns true when it made an edit (the
  // picture is not current any more).
  bool after_frame(Document& doc, bool is_current);
  void end_frame();
  // All edits are made and the last one's picture is on screen.
  bool is_done(bool is_current) const;
  // One JSON line: frame_ms_median, frame_ms_max, busy_frame_ms_median, busy_frame_ms_max,
  // latency_ms_median, latency_ms_max, edits (latencies measured), busy_frames (frames timed
  // while evaluating), busy_frames_over_33ms.
  std::string json() const;
  bool has_frames() const { return !frame_ms_.empty(); }

 private:
  void edit(Document& doc);

  std::vector<MeasureEdit> edits_;
  std::function<void()> finish_gpu_;
  std::function<double()> now_s_;
  std::vector<double> frame_ms_, busy_frame_ms_, latency_ms_;
  double frame_start_s_ = 0;
  std::vector<double>* frame_list_ = nullptr;  // where this frame's time goes, if it is timed
  double edit_time_s_ = 0;  // when the edit waiting for its picture was made (0 = none)
  int edit_count_ = 0;
};

}  // namespace grotto::editor
