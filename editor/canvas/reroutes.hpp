// Reroute dots on links (editor/model/layout.hpp): a link's drawn path goes through its dots.
// Double-click a link (or Alt+click it) to add a dot there; drag a dot to move it; click it to
// select it and Delete removes it. Top level only (the layout is not kept inside groups).
#pragma once

#include <optional>
#include <vector>

#include <imgui.h>

#include "editor/canvas/canvas.hpp"

namespace grotto::editor {

// The layout the canvas shows: the document's at the top level, none inside a group.
const Layout& shown_layout(const Document& doc);

// Screen points of a link's path: its output pin, its dots, its input pin.
std::vector<ImVec2> link_path(const CanvasState& state, const graph::Graph& graph,
                              const Layout& layout, const graph::Link& link);
// Draws a path of screen points as horizontal-tangent Bezier segments (the link shape).
void draw_link_path(ImDrawList* dl, const std::vector<ImVec2>& path, ImU32 color, float zoom);

// The link whose drawn path passes within a few pixels of `mouse`, and the segment (0 = from the
// output to the first dot) under it: a dot added there gets that index.
struct LinkHit {
  graph::Link link;
  std::size_t segment = 0;
};
std::optional<LinkHit> link_at(const CanvasState& state, const graph::Graph& graph,
                               const Layout& layout, ImVec2 mouse);

// Left press on the canvas (not on a pin or node): a dot is selected and dragged; a
// double-click or Alt+click on a link adds a dot. Returns true when it took the press.
bool press_reroute(Document& doc, CanvasState& state, ImVec2 mouse, bool is_double_click);
// While Drag::kReroute: moves the dot with the mouse (one undo step per drag).
void drag_reroute(Document& doc, CanvasState& state, ImVec2 mouse);
// The dots, over the links.
void draw_reroutes(ImDrawList* dl, const CanvasState& state, const Document& doc);

}  // namespace grotto::editor
