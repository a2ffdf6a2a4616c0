// The editor's --test-dir hook (docs/editor.md, Test hook): DIR/state.json, what the real-input
// UI tests (tests/editor/ui_test.cpp) check without reading pixels.
#pragma once

#include <array>
#include <map>
#include <string>

#include "editor/canvas/canvas.hpp"
#include "editor/model/document.hpp"
#include "editor/viewport/viewport.hpp"

namespace grotto::editor {

// How the window shows its frames (EditorWindow, partial frames).
struct FrameStats {
  bool is_partial = false;      // frames redraw and show only what changed
  long partial_frames = 0;      // frames so far that redrew less than the whole window
  double redrawn_fraction = 1;  // the part of the window the last frame redrew
};

// What state.json is made from, as the editor's frame left it.
struct TestHookView {
  const Document& doc;
  const CanvasState& canvas;
  const Viewport& viewport;
  bool is_busy;  // an evaluation is running or waiting
  const std::string& open_modal;  // the modal drawn this frame ("" = none)
  const std::string& status;  // the menu bar's message (the canvas's message wins)
  const std::map<std::string, std::array<float, 4>>& item_rects;  // menu items, popup buttons
  const OutputStats* spreadsheet = nullptr;  // the Spreadsheet tab's numbers, when it is shown
  FrameStats frames{};
};

// One JSON object: frame number (a test sees the editor went idle), revision, dirty flag, path,
// node and undo counts, the group path shown (`scope`) with its exposed params and bypassed
// nodes, evaluation and viewport state (triangles, instances, curves, stale, navmesh), the open
// modal, whether a text field has the keys, the message, active and displayed node, zoom,
// selection, screen rectangles of the nodes shown, the inspector's params and the items, and the
// active node's param values as `grotto nodes` writes them; with the Spreadsheet tab shown, its
// counts and attribute names (`spreadsheet`, else null); how frames are shown (`frames`).
std::string test_hook_state(const TestHookView& view);

}  // namespace grotto::editor
