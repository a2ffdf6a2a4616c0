// Where the three panels go: the node canvas on the left, the viewport top right, the inspector
// (or spreadsheet) bottom right, split by two draggable splitters. Plain arithmetic, no ImGui
// state: tested headlessly.
#pragma once

#include <string>

namespace grotto::editor {

// The splitters' positions as fractions of the window, so that a resized window keeps its
// proportions. They are clamped when the panels are laid out, never here.
struct PanelSplit {
  float canvas_fraction = 0.42f;  // the canvas's share of the window's width
  float viewport_fraction = 0.62f;  // the viewport's share of the height below the menu bar
};

struct PanelRect {
  float x = 0, y = 0, width = 0, height = 0;  // screen pixels
};

struct PanelRects {
  PanelRect canvas, viewport, inspector;
};

// Below this a panel is not made smaller by a splitter (pixels), unless the window itself is
// too small for two of them: then the window is split in the middle.
constexpr float kMinPanelWidth = 240, kMinPanelHeight = 120;

// The panels of a `width` x `height` window whose menu bar is `top` pixels high. Panel edges
// fall on whole pixels; the panels tile the window below the menu bar exactly.
PanelRects layout_panels(const PanelSplit& split, float width, float height, float top);

// The split that puts the vertical splitter at screen x `x` (the canvas's right edge), or the
// horizontal one at screen y `y` (the viewport's bottom edge), in a window laid out as above.
PanelSplit split_at_x(PanelSplit split, float x, float width);
PanelSplit split_at_y(PanelSplit split, float y, float height, float top);

// The split kept between sessions in `path` (two numbers on one line: the canvas's and the
// viewport's fraction). A missing or unreadable file, or numbers outside 0..1, give the default.
PanelSplit load_panel_split(const std::string& path);
// Writes `split` to `path` atomically (its folder is created); false when that fails.
bool save_panel_split(const std::string& path, const PanelSplit& split);

}  // namespace grotto::editor
