// Number fields as in Blender and Houdini: drag to scrub across the param's soft range, click
// (without moving) or double-click to type any value. Dear ImGui only, like the rest of canvas/.
#pragma once

#include <imgui.h>

#include <vector>

#include "graph/param.hpp"

namespace grotto::editor {

// The one number being typed, held until Enter or a click elsewhere commits it (Escape drops
// it): half-typed values ("1" of "150") never reach the graph. View state, one per window.
struct NumberTyping {
  ImGuiID id = 0;  // the ImGui item being typed into, 0 = none
  std::vector<double> values;  // its components as typed so far
  int drawn_frame = -1;  // the last ImGui frame that drew the field being typed into
};

// What a drag spans: the declared soft range, else the hard range when finite and at most 1e6
// wide, else nothing (the drag then scrubs at 1 % of the value per pixel).
struct NumberSpan {
  double min = -graph::kNoLimit, max = graph::kNoLimit;
  bool is_integer = false;
  bool is_finite() const;
};
NumberSpan number_span(double soft_min, double soft_max, double min, double max, bool is_integer);
NumberSpan number_span(const graph::ParamDecl& decl);
NumberSpan number_span(const graph::ColumnDecl& decl);

// Drag speed, in value units per pixel: a drag across `width_px` covers a finite span; without
// one, 1 % of `value` (at least 0.1, or 0.2 for integers).
double drag_speed(const NumberSpan& span, double value, float width_px);

// A field of `count` (1..4) numbers in `values`. Dragging changes them within the span (it never
// drags past it; a value already outside it stays until dragged back); a click without moving,
// a double-click or Ctrl+click opens a text field whose value may lie outside the span (the
// graph's checks then apply the hard limits). A single number shows a bar filled to where it sits
// in a finite span. Returns true when `values` holds new values to commit: every step of a drag,
// or the typed value on Enter or when the field loses focus. Needs
// ImGuiIO::ConfigDragClickToInputText (configure_editor_io).
bool number_field(const char* label, NumberTyping& typing, double* values, int count,
                  const NumberSpan& span, const char* format);

// The ImGui settings the editor's widgets rely on: a click on a number field types into it, and a
// double-click (entering a group) may take half a second.
void configure_editor_io(ImGuiIO& io);

}  // namespace grotto::editor
