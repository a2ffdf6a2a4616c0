#include "bench/editor_measure.hpp"

#include <algorithm>
#include <cassert>
#include <cstdio>

#include "editor/model/commands.hpp"
#include "editor/viewport/scene.hpp"

namespace grotto::editor {
namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double max_of(const std::vector<double>& v) {
  return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
}

long count_over(const std::vector<double>& v, double limit) {
  return std::count_if(v.begin(), v.end(), [&](double x) { return x > limit; });
}

}  // namespace

std::vector<MeasureEdit> choose_measure_edits(const graph::Graph& graph) {
  std::vector<MeasureEdit> edits;
  for (const auto& [id, n] : graph.nodes()) {
    const auto* p = graph.decl(n).find_param("seed");
    if (p && p->type == graph::ParamType::kInt) {
      edits.push_back({MeasureEdit::Kind::kSeed, id, p->name, 0, 0});
      break;
    }
  }
  for (const auto& t : control_tables(graph)) {
    const auto& table = std::get<graph::Table>(graph.find_node(t.node)->params.at(t.param));
    if (table.rows.empty()) continue;
    edits.push_back({MeasureEdit::Kind::kPoint, t.node, t.param, table.rows.size() > 1 ? 1 : 0,
                     t.position_column});
    break;
  }
  return edits;
}

EditorMeasure::EditorMeasure(std::vector<MeasureEdit> edits, std::function<void()> finish_gpu,
                             std::function<double()> now_s)
    : edits_(std::move(edits)), finish_gpu_(std::move(finish_gpu)), now_s_(std::move(now_s)) {
  assert(!edits_.empty() && "EditorMeasure needs at least one edit");
  frame_start_s_ = now_s_();
}

void EditorMeasure::edit(Document& doc) {
  const MeasureEdit& e = edits_[static_cast<std::size_t>(edit_count_) % edits_.size()];
  const auto* node = doc.graph().find_node(e.node);
  if (!node) return;
  if (e.kind == MeasureEdit::Kind::kSeed) {
    (void)set_param(doc, e.node, e.param, std::int64_t{100 + edit_count_});
    return;
  }
  auto table = std::get<graph::Table>(node->params.at(e.param));
  if (e.row >= static_cast<int>(table.rows.size())) return;
  std::get<graph::Vec3>(table.rows[static_cast<std::size_t>(e.row)][e.position_column]).y += 50;
  (void)set_param(doc, e.node, e.param, table);
}

bool EditorMeasure::after_frame(Document& doc, bool is_current) {
  bool is_edited = false;
  // Timing starts with the first picture on screen; after that every frame counts.
  if (is_current || edit_time_s_ > 0) {
    finish_gpu_();
    const double t = now_s_();
    if (edit_time_s_ > 0 && is_current) {
      latency_ms_.push_back((t - edit_time_s_) * 1000);
      edit_time_s_ = 0;
    } else {
      frame_list_ = edit_time_s_ > 0 ? &busy_frame_ms_ : &frame_ms_;  // busy: while evaluating
    }
    if (static_cast<int>(frame_ms_.size()) >= kFrameCount && edit_time_s_ == 0 &&
        edit_count_ < kEditCount) {
      edit(doc);
      edit_time_s_ = now_s_();
      ++edit_count_;
      is_edited = true;
    }
  }
  return is_edited;
}

void EditorMeasure::end_frame() {
  if (frame_list_) frame_list_->push_back((now_s_() - frame_start_s_) * 1000);
  frame_list_ = nullptr;
}

bool EditorMeasure::is_done(bool is_current) const {
  return edit_count_ >= kEditCount && edit_time_s_ == 0 && is_current;
}

std::string EditorMeasure::json() const {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "{\"frame_ms_median\": %.2f, \"frame_ms_max\": %.2f, \"busy_frame_ms_median\": "
                "%.2f, \"busy_frame_ms_max\": %.2f, \"latency_ms_median\": %.1f, "
                "\"latency_ms_max\": %.1f, \"edits\": %zu, \"busy_frames\": %zu, "
                "\"busy_frames_over_33ms\": %ld}",
                median(frame_ms_), max_of(frame_ms_), median(busy_frame_ms_),
                max_of(busy_frame_ms_), median(latency_ms_), max_of(latency_ms_),
                latency_ms_.size(), busy_frame_ms_.size(), count_over(busy_frame_ms_, 33.0));
  return buf;
}

}  // namespace grotto::editor
