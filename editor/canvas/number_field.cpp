#include "editor/canvas/number_field.hpp"

#include <imgui_internal.h>  // TempInputId: whether the active field is typed into

#include <algorithm>
#include <cmath>

namespace grotto::editor {
namespace {

// Spans over more than four decades (a face area of 0 .. 1e6 cm^2) drag logarithmically.
bool is_logarithmic(const NumberSpan& s) {
  return !s.is_integer && s.is_finite() && s.min >= 0 && s.max > 1e4 * std::max(s.min, 1.0);
}

// Where `v` sits in the span, 0..1 (in log space for logarithmic spans).
float fill_fraction(const NumberSpan& s, double v) {
  double f = (v - s.min) / (s.max - s.min);
  if (is_logarithmic(s)) f = std::log1p(std::max(0.0, v - s.min)) / std::log1p(s.max - s.min);
  return static_cast<float>(std::clamp(f, 0.0, 1.0));
}

}  // namespace

bool NumberSpan::is_finite() const { return std::isfinite(min) && std::isfinite(max) && max > min; }

NumberSpan number_span(double soft_min, double soft_max, double min, double max, bool is_integer) {
  NumberSpan s;
  s.is_integer = is_integer;
  if (std::isfinite(soft_min) && std::isfinite(soft_max) && soft_max > soft_min) {
    s.min = soft_min;
    s.max = soft_max;
  } else if (std::isfinite(min) && std::isfinite(max) && max > min && max - min <= 1e6) {
    s.min = min;
    s.max = max;
  }
  return s;
}

NumberSpan number_span(const graph::ParamDecl& d) {
  return number_span(d.soft_min, d.soft_max, d.min, d.max, d.type == graph::ParamType::kInt);
}

NumberSpan number_span(const graph::ColumnDecl& d) {
  return number_span(d.soft_min, d.soft_max, d.min, d.max, false);
}

double drag_speed(const NumberSpan& span, double value, float width_px) {
  if (span.is_finite()) return (span.max - span.min) / std::max(width_px, 40.0f);
  return span.is_integer ? 0.2 : std::max(0.1, std::fabs(value) * 0.01);
}

bool number_field(const char* label, NumberTyping& typing, double* values, int count,
                  const NumberSpan& span, const char* format) {
  IM_ASSERT(count >= 1 && count <= 4);
  double edited[4] = {};
  std::copy(values, values + count, edited);
  double largest = 0;  // unbounded fields scrub at 1 % of their largest component
  for (int i = 0; i < count; ++i) largest = std::max(largest, std::fabs(values[i]));
  const float width = ImGui::CalcItemWidth();
  const ImGuiStyle& style = ImGui::GetStyle();
  const float component_width = (width - style.ItemInnerSpacing.x * (count - 1)) / count;
  const bool has_span = span.is_finite();
  const ImGuiSliderFlags flags = is_logarithmic(span) ? ImGuiSliderFlags_Logarithmic : 0;
  const bool is_changed = ImGui::DragScalarN(
      label, ImGuiDataType_Double, edited, count,
      static_cast<float>(drag_speed(span, largest, component_width)),
      has_span ? &span.min : nullptr, has_span ? &span.max : nullptr, format, flags);
  const ImGuiID id = ImGui::GetItemID();
  const ImGuiContext& g = *ImGui::GetCurrentContext();
  const bool is_typing = ImGui::IsItemActive() && g.TempInputId != 0 && g.TempInputId == g.ActiveId;

  if (has_span && count == 1) {
    const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
    const float x1 = a.x + std::min(component_width, b.x - a.x) * fill_fraction(span, values[0]);
    if (!is_typing && x1 > a.x)
      ImGui::GetWindowDrawList()->AddRectFilled(a, {x1, b.y}, IM_COL32(90, 140, 220, 70),
                                                style.FrameRounding);
  }

  if (is_typing) {
    if (typing.id != id) typing = {id, {values, values + count}, -1};
    if (is_changed) typing.values.assign(edited, edited + count);
    typing.drawn_frame = ImGui::GetFrameCount();
    return false;
  }
  if (typing.id != 0 && typing.id == id) {
    // The text field closed: on Enter or a click elsewhere it commits, on Escape it drops.
    const std::vector<double> typed = std::move(typing.values);
    typing = {};
    const bool is_cancelled = !ImGui::IsItemDeactivated() ||
                              ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape), false);
    if (is_cancelled || typed.size() != static_cast<std::size_t>(count) ||
        std::equal(typed.begin(), typed.end(), values))
      return false;
    std::copy(typed.begin(), typed.end(), values);
    return true;
  }
  if (!is_changed) return false;
  std::copy(edited, edited + count, values);
  return true;
}

void configure_editor_io(ImGuiIO& io) {
  io.ConfigDragClickToInputText = true;
  io.ConfigInputTextCursorBlink = false;  // no animation while idle
  // Double-click (enter a group) within the desktops' usual half second: ImGui's 0.3 s is missed
  // when a loaded machine draws the frames in between slowly (software GL, a big cave).
  io.MouseDoubleClickTime = 0.5f;
}

}  // namespace grotto::editor
