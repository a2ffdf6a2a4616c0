// The node canvas and the inspector, drawn with Dear ImGui only (no GL, no window): testable by
// driving an ImGui context with synthetic input. Each frame they draw the Document's graph by its
// stable ids and turn what the user did into commands (editor/model/commands.hpp); they hold no
// copy of node data. Pan, zoom, selection and the display flag are view state.
#pragma once

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <imgui.h>

#include "editor/canvas/number_field.hpp"
#include "editor/model/document.hpp"
#include "editor/model/picked_point.hpp"
#include "graph/evaluator.hpp"
#include "graph/format.hpp"

namespace grotto::editor {

// What the canvas shows about the last evaluation (badges).
struct CanvasEval {
  const graph::EvalResult* result = nullptr;  // the last finished evaluation, or null
  bool is_stale = false;  // an evaluation of a newer graph is pending or running
  std::string running_node;  // node executing now, "" if none
  double fraction = 0;  // its progress, 0..1
};

struct CanvasState {
  // View: screen = origin + pan + canvas * zoom, origin being the canvas area's top-left.
  ImVec2 pan{40, 40};
  float zoom = 1.0f;
  ImVec2 origin{0, 0};  // set by draw_canvas every frame
  ImVec2 size{0, 0};  // of the canvas area, set by draw_canvas
  // Fills the canvas background when set (the editor passes an opaque GL fill, much cheaper on
  // software GL than a blended quad; its user data is the ImU32 colour); null draws a rect.
  ImDrawCallback opaque_fill = nullptr;

  // Whose output the viewport shows ("" = pick automatically), as the evaluation names it: an
  // inner node of group "a" is "a/noise".
  std::string display_node;
  std::string active_node;  // the node the inspector shows (last clicked)
  std::string hint;  // why the last connect was refused, shown near the cursor
  std::string message;  // last error (status bar)
  // Screen rectangle (x0, y0, x1, y1) of each param widget the inspector drew last frame, by
  // param name, and of each table cell and button ("points[2].tangent", "points[2].+"): view
  // state, for the editor's --test-dir hook.
  std::map<std::string, std::array<float, 4>> param_rects;
  NumberTyping typing;  // the inspector's number being typed, until Enter
  // Where `typing` goes: a param of a node at a scope, and for a table its cell (row, column;
  // -1 otherwise). A field that is no longer drawn (another node was clicked) still commits.
  struct TypingTarget {
    GroupPath scope;
    std::string node, param;
    int row = -1, column = -1;
  } typing_target;
  PickedPoint picked_point;  // the control point picked in the table or the viewport
  bool is_pick_from_viewport = false;  // the table scrolls to a point picked in the viewport
  // The tangents the last evaluation derived at each control point, by node (set by the app from
  // the evaluated curves): "derived: set" starts an explicit tangent from the derived one.
  std::map<std::string, std::vector<graph::Vec3>> derived_tangents;

  // Interaction in progress.
  enum class Drag {
    kNone,
    kNodes,
    kLink,
    kBox,
    kPan,
    kReroute,
    kFrameMove,
    kFrameResize,
    kMinimap
  };
  Drag drag = Drag::kNone;
  std::string click_node;  // a selected node pressed without Shift/Ctrl: alone if not dragged
  std::string link_node, link_port;  // the pin a link drag started from
  bool is_link_from_output = true;
  bool is_link_detached =
      false;  // the link was taken off an input: a drop on empty canvas drops it
  ImVec2 drag_start{0, 0};
  // The reroute dot selected (Delete removes it) or dragged: its link and index; and the comment
  // frame selected, dragged or resized (-1 = none) with the nodes it carries (inside it when the
  // drag began), the frame whose menu is open and the title being typed there.
  std::optional<graph::Link> dot_link;
  std::size_t dot_index = 0;
  int frame = -1;
  std::vector<std::string> frame_nodes;
  int frame_menu = -1;
  std::string frame_title;
  bool is_frame_menu_requested = false;
  // The minimap drawn last frame (editor/canvas/minimap.hpp): its screen rectangle and the canvas
  // point at its top-left, canvas units to pixels (0 = not shown).
  ImVec2 minimap_min{0, 0}, minimap_max{0, 0}, minimap_canvas_min{0, 0};
  float minimap_scale = 0;
  bool is_add_menu_requested = false;
  // The node context menu (editor/canvas/node_menu.hpp): its node, the id being typed, why a
  // rename was refused, and the node whose help window is open ("" = none).
  std::string menu_node, rename_text, rename_message, help_node;
  GroupPath menu_scope;  // where menu_node is
  // The inspector's param menu (right-click a param: Expose / Unexpose): its param, the exposed
  // name being typed and why the last Expose was refused.
  std::string param_menu, expose_name, expose_message;
  bool is_expose_focus_wanted = false;
  bool is_node_menu_requested = false, is_rename_focus_wanted = false;
  // "Save group as file..." chosen in the node menu: the group whose file the app asks for.
  std::string save_group_node;
  // Frame the nodes shown at the next draw (a group was entered or left).
  bool is_frame_wanted = false;
  // Screen rectangles of the breadcrumb's buttons ("crumb/graph", "crumb/graph/tunnel_a") and
  // the node menu's items ("node_menu/Bypass") drawn last frame: view state, for --test-dir.
  std::map<std::string, std::array<float, 4>> item_rects;
  ImVec2 add_menu_canvas_pos{0, 0};
  // The output a link was dragged from and dropped on empty canvas: the add-node search then
  // lists the types that take it and connects the one chosen (editor/model/wiring.hpp). Empty
  // node = a plain search (Tab, right-click).
  graph::Endpoint add_menu_from;
  char search[64] = {};
};

// Layout, in canvas units (scaled by zoom on screen).
inline constexpr float kNodeWidth = 190.0f;
inline constexpr float kTitleHeight = 24.0f;
inline constexpr float kRowHeight = 22.0f;
inline constexpr float kBadgeHeight = 20.0f;
inline constexpr float kPinRadius = 6.0f;

// Draws the canvas filling the current window's content region and applies the user's edits.
// It shows the graph at doc.scope() (a group entered by double-clicking it), under a breadcrumb.
void draw_canvas(Document& doc, CanvasState& state, const CanvasEval& eval);

// Screen position of a pin (valid after a draw_canvas call set origin/pan/zoom).
ImVec2 pin_position(const CanvasState& state, const graph::Graph& graph, const std::string& node,
                    const std::string& port, bool is_output);
// Screen rectangle of a node.
void node_rect(const CanvasState& state, const graph::Graph& graph, const std::string& node,
               ImVec2& min, ImVec2& max);
ImVec2 canvas_to_screen(const CanvasState& state, ImVec2 canvas);
ImVec2 screen_to_canvas(const CanvasState& state, ImVec2 screen);

// Zooms by `factor` keeping the canvas point under `screen_pivot` fixed.
void zoom_about(CanvasState& state, float factor, ImVec2 screen_pivot);
// Fits the nodes (the selection, or all and the comment frames when empty) into the canvas area.
void frame_nodes(CanvasState& state, const Document& doc, bool is_selection_only);

// Why `from` (an output) cannot feed `to` (an input), or "" if the types match.
std::string type_refusal(const graph::Graph& graph, const graph::Endpoint& from,
                         const graph::Endpoint& to);

// The text of a node's badge: its time, "cached", "running N%", "error (hover)", "upstream
// failed" (also for a node the evaluation did not cover, such as the export node, when what
// feeds it failed), "waiting..." while a newer evaluation is pending, or "not evaluated". A
// Group or Subgraph node follows the same rules with its inner nodes' reports (report_for in
// editor/canvas/grouping.hpp). `prefix` is the evaluation's id prefix of `graph`'s nodes
// ("a/" inside group a; scope_prefix).
std::string node_badge(const graph::Graph& graph, const CanvasEval& eval, const std::string& id,
                       const std::string& prefix = "");

// Colour of a port type's pins and links.
ImU32 port_type_color(const graph::Graph& graph, const std::string& type);

// Fill colour of a node's title bar for its category.
ImU32 category_color(const std::string& category);

// A number as the inspector writes it, the way people write numbers: whole numbers in full
// (22030, 4294967295, not 2.203e+04 or 4.29497e+09); the one formatter of graph/format.hpp.
using graph::format_number;

// The inspector: every param of state.active_node with the widget its declaration implies.
void draw_inspector(Document& doc, CanvasState& state);

// Keyboard shortcuts of the window. Call once per frame, whichever panel has focus; it does
// nothing while a text field takes the keys. Undo/redo (Ctrl+Z, Ctrl+Shift+Z, Ctrl+Y) work
// everywhere; copy/cut/paste, delete, duplicate, select all and framing act on the canvas and
// only when `is_canvas_focused`.
void handle_shortcuts(Document& doc, CanvasState& state, bool is_canvas_focused = true);

// What the canvas shortcuts and the Edit menu do. Copy/cut put the selection on the clipboard as
// a graph file; paste lands at the mouse when it is over the canvas, else mid-canvas.
enum class CanvasCommand {
  kCopy,
  kCut,
  kPaste,
  kDuplicate,
  kSelectAll,
  kDelete,
  kFrameSelected,
  kFrameAll
};
void run_canvas_command(Document& doc, CanvasState& state, CanvasCommand command);

}  // namespace grotto::editor
