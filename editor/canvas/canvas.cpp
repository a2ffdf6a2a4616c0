#include "editor/canvas/canvas.hpp"
#include "editor/canvas/add_menu.hpp"
#include "editor/canvas/node_menu.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "editor/canvas/frames.hpp"
#include "editor/canvas/grouping.hpp"
#include "editor/canvas/minimap.hpp"
#include "editor/canvas/reroutes.hpp"
#include "editor/model/commands.hpp"
#include "graph/compose.hpp"

namespace grotto::editor {
namespace {

constexpr ImU32 kBackground = IM_COL32(28, 30, 34, 255);
constexpr ImU32 kGridLine = IM_COL32(48, 51, 57, 255);
constexpr ImU32 kNodeBody = IM_COL32(52, 55, 62, 245);
constexpr ImU32 kSelectedOutline = IM_COL32(255, 200, 60, 255);
constexpr ImU32 kErrorColor = IM_COL32(235, 80, 70, 255);
constexpr ImU32 kWarningColor = IM_COL32(235, 190, 70, 255);
constexpr ImU32 kTextColor = IM_COL32(230, 230, 230, 255);
constexpr ImU32 kDimText = IM_COL32(160, 160, 160, 255);

struct PinHit {
  std::string node, port;
  bool is_output = false;
};

float node_height(const graph::NodeDecl& decl) {
  const auto rows = std::max(decl.inputs.size(), decl.outputs.size());
  return kTitleHeight + static_cast<float>(rows) * kRowHeight + kBadgeHeight + 4.0f;
}

ImU32 port_color(const graph::Graph& g, const std::string& type) {
  return port_type_color(g, type);
}

const graph::PortDecl* find_port(const graph::Graph& g, const std::string& node,
                                 const std::string& port, bool is_output) {
  const auto* n = g.find_node(node);
  if (!n) return nullptr;
  const auto& d = g.decl(*n);
  return is_output ? d.find_output(port) : d.find_input(port);
}

std::optional<PinHit> pin_at(const CanvasState& s, const graph::Graph& g, ImVec2 mouse) {
  const float r = kPinRadius * s.zoom + 4.0f;
  for (const auto& [id, n] : g.nodes()) {
    const auto& d = g.decl(n);
    for (int side = 0; side < 2; ++side) {
      const auto& ports = side ? d.outputs : d.inputs;
      for (const auto& p : ports) {
        const ImVec2 c = pin_position(s, g, id, p.name, side == 1);
        const float dx = mouse.x - c.x, dy = mouse.y - c.y;
        if (dx * dx + dy * dy <= r * r) return PinHit{id, p.name, side == 1};
      }
    }
  }
  return std::nullopt;
}

std::string node_at(const CanvasState& s, const graph::Graph& g, ImVec2 mouse) {
  std::string hit;
  for (const auto& [id, n] : g.nodes()) {
    ImVec2 a, b;
    node_rect(s, g, id, a, b);
    if (mouse.x >= a.x && mouse.x <= b.x && mouse.y >= a.y && mouse.y <= b.y) hit = id;
  }
  return hit;  // the last drawn (topmost) wins
}

// The eye toggle in a node's title bar: the node whose output the viewport shows.
ImVec2 display_toggle_center(const CanvasState& s, const graph::Graph& g, const std::string& id) {
  ImVec2 a, b;
  node_rect(s, g, id, a, b);
  return {b.x - 12.0f * s.zoom, a.y + kTitleHeight * 0.5f * s.zoom};
}

void draw_link(ImDrawList* dl, ImVec2 a, ImVec2 b, ImU32 color, float zoom) {
  const float dx = std::max(40.0f * zoom, std::fabs(b.x - a.x) * 0.5f);
  dl->AddBezierCubic(a, {a.x + dx, a.y}, {b.x - dx, b.y}, b, color, 2.5f * std::max(0.6f, zoom));
}

// A node the last evaluation did not report on (not a target, e.g. the export node) whose
// inputs come from a failed node.
bool is_fed_by_failure(const graph::Graph& g, const CanvasEval& eval, const std::string& id,
                       const std::string& prefix) {
  if (!eval.result) return false;
  for (const auto& up : g.upstream_closure({id}))
    if (const auto r = report_for(*eval.result, prefix + up);
        r && (r->status == graph::NodeStatus::kFailed ||
              r->status == graph::NodeStatus::kUpstreamFailed))
      return true;
  return false;
}

// The node executing now is `id`, or one inside it when it is a group or subgraph.
bool is_running(const CanvasEval& eval, const std::string& full_id) {
  const std::string& r = eval.running_node;
  return r == full_id || (r.size() > full_id.size() && r.compare(0, full_id.size(), full_id) == 0 &&
                          r[full_id.size()] == '/');
}

std::string badge_text(const graph::Graph& g, const CanvasEval& eval, const std::string& id,
                       const std::string& prefix, ImU32& color,
                       std::optional<graph::NodeReport>& report) {
  report = eval.result ? report_for(*eval.result, prefix + id) : std::nullopt;
  char buf[64];
  if (is_running(eval, prefix + id)) {
    color = IM_COL32(120, 190, 255, 255);
    std::snprintf(buf, sizeof buf, "running %d%%", static_cast<int>(eval.fraction * 100));
    return buf;
  }
  if (!report) {
    color = kDimText;
    if (eval.is_stale) return "waiting...";
    if (is_fed_by_failure(g, eval, id, prefix)) {
      color = IM_COL32(220, 150, 90, 255);
      return "upstream failed";
    }
    return "not evaluated";
  }
  switch (report->status) {
    case graph::NodeStatus::kComputed:
      color = IM_COL32(140, 220, 140, 255);
      if (report->is_bypassed) {
        color = kWarningColor;
        return "bypassed";
      }
      std::snprintf(buf, sizeof buf, "%.1f ms", report->ms);
      if (!report->warnings.empty()) {
        color = kWarningColor;
        return std::string(buf) + ", warning (hover)";
      }
      return buf;
    case graph::NodeStatus::kCached:
      color = IM_COL32(150, 190, 150, 255);
      if (!report->warnings.empty()) {
        color = kWarningColor;
        return "cached, warning (hover)";
      }
      return "cached";
    case graph::NodeStatus::kFailed:
      color = kErrorColor;
      return "error (hover)";
    case graph::NodeStatus::kUpstreamFailed:
      color = IM_COL32(220, 150, 90, 255);
      return "upstream failed";
    default:
      color = kDimText;
      return graph::node_status_name(report->status);
  }
}

// Inside a group: an input fed by one of the group's interface inputs (from outside the group).
bool is_fed_from_outside(const graph::Graph& g, const std::string& node, const std::string& port) {
  const graph::Endpoint e{node, port};
  for (const auto& in : g.interface().inputs)
    if (std::find(in.bound.begin(), in.bound.end(), e) != in.bound.end()) return true;
  return false;
}

// A bypassed node: dimmed, with a line through it from each passed-through input to its output
// (drawn before its badge, which stays readable).
void draw_bypass(ImDrawList* dl, const CanvasState& s, const graph::Graph& g, const std::string& id,
                 ImVec2 a, ImVec2 b) {
  dl->AddRectFilled(a, b, (kBackground & 0x00ffffff) | 0xa0000000, 5.0f * s.zoom);
  const auto& d = g.decl(*g.find_node(id));
  for (const auto& pass : d.pass_through) {
    const auto* in = d.find_input(pass.input);
    const ImU32 col = in ? port_color(g, in->type) : kTextColor;
    dl->AddLine(pin_position(s, g, id, pass.input, false),
                pin_position(s, g, id, pass.output, true), col, 2.5f * std::max(0.6f, s.zoom));
  }
}

void draw_node(ImDrawList* dl, const CanvasState& s, const Document& doc, const std::string& id,
               const CanvasEval& eval) {
  const graph::Graph& g = doc.shown();
  const auto& node = *g.find_node(id);
  const auto& d = g.decl(node);
  ImVec2 a, b;
  node_rect(s, g, id, a, b);
  const float z = s.zoom, round = 5.0f * z;
  dl->AddRectFilled(a, b, kNodeBody, round);
  dl->AddRectFilled(a, {b.x, a.y + kTitleHeight * z}, category_color(d.category), round,
                    ImDrawFlags_RoundCornersTop);
  const bool is_selected = doc.selection().count(id) > 0;
  dl->AddRect(a, b, is_selected ? kSelectedOutline : IM_COL32(20, 20, 20, 255), round, 0,
              is_selected ? 2.5f : 1.0f);
  ImFont* font = ImGui::GetFont();
  const float fs = ImGui::GetFontSize() * std::clamp(z, 0.5f, 2.0f);
  const std::string title = id == node.type ? id : id + "  (" + node.type + ")";
  dl->AddText(font, fs, {a.x + 8 * z, a.y + (kTitleHeight * z - fs) * 0.5f}, kTextColor,
              title.c_str());
  const ImVec2 eye = display_toggle_center(s, g, id);
  const bool is_display = s.display_node == scope_prefix(doc) + id;
  dl->AddCircle(eye, 5.5f * z, kTextColor, 12, 1.5f);
  if (is_display) dl->AddCircleFilled(eye, 3.0f * z, kTextColor, 12);

  for (int side = 0; side < 2; ++side) {
    const auto& ports = side ? d.outputs : d.inputs;
    for (const auto& p : ports) {
      const ImVec2 c = pin_position(s, g, id, p.name, side == 1);
      const ImU32 col = port_color(g, p.type);
      const bool is_connected =
          side == 0 ? !g.links_into(id, p.name).empty() || is_fed_from_outside(g, id, p.name)
                    : std::any_of(g.links().begin(), g.links().end(), [&](const graph::Link& l) {
                        return l.from.node == id && l.from.port == p.name;
                      });
      if (is_connected || (side == 0 && !p.is_required))
        dl->AddCircleFilled(c, kPinRadius * z, col, 12);
      else
        dl->AddCircle(c, kPinRadius * z, col, 12, 2.0f);
      const std::string label =
          side == 0 && p.is_required && !is_connected ? p.name + " *" : p.name;
      const ImVec2 ts = font->CalcTextSizeA(fs, 1e9f, 0, label.c_str());
      const ImVec2 tp = side == 0 ? ImVec2{c.x + 10 * z, c.y - fs * 0.5f}
                                  : ImVec2{c.x - 10 * z - ts.x, c.y - fs * 0.5f};
      dl->AddText(font, fs, tp, kTextColor, label.c_str());
    }
  }
  if (node.is_bypassed) draw_bypass(dl, s, g, id, a, b);
  ImU32 badge_color = kDimText;
  std::optional<graph::NodeReport> report;
  const std::string badge = badge_text(g, eval, id, scope_prefix(doc), badge_color, report);
  const ImVec2 bp{a.x + 8 * z, b.y - kBadgeHeight * z};
  if (eval.is_stale && eval.running_node != id)
    badge_color = (badge_color & 0x00ffffff) | 0x90000000;
  dl->AddText(font, fs * 0.9f, bp, badge_color, badge.c_str());
  if (report && (report->status == graph::NodeStatus::kFailed ||
                 report->status == graph::NodeStatus::kUpstreamFailed)) {
    dl->AddRect(a, b, kErrorColor, round, 0, 1.5f);
    const ImVec2 m = ImGui::GetIO().MousePos;
    if (m.x >= a.x && m.x <= b.x && m.y >= b.y - kBadgeHeight * z && m.y <= b.y)
      ImGui::SetTooltip("%s", report->error.to_string().c_str());
  } else if (report && !report->warnings.empty()) {
    dl->AddRect(a, b, kWarningColor, round, 0, 1.5f);
    const ImVec2 m = ImGui::GetIO().MousePos;
    if (m.x >= a.x && m.x <= b.x && m.y >= b.y - kBadgeHeight * z && m.y <= b.y) {
      std::string text;
      for (const std::string& w : report->warnings) text += (text.empty() ? "" : "\n") + w;
      ImGui::SetTooltip("%s", text.c_str());
    }
  }
}

bool rects_overlap(ImVec2 a0, ImVec2 a1, ImVec2 b0, ImVec2 b1) {
  return a0.x <= b1.x && b0.x <= a1.x && a0.y <= b1.y && b0.y <= a1.y;
}

// Connects, replacing what fed a single input before: one undo step.
void make_link(Document& doc, CanvasState& s, const graph::Link& link) {
  if (const auto why = type_refusal(doc.shown(), link.from, link.to); !why.empty()) {
    s.hint = s.message = why;
    return;
  }
  const auto* to = find_port(doc.shown(), link.to.node, link.to.port, false);
  auto st = doc.apply("Connect " + link.from.to_string() + " -> " + link.to.to_string(),
                      [&](graph::Graph& g) -> graph::Status {
                        if (to && !to->is_multi)
                          for (const auto& old : g.links_into(link.to.node, link.to.port))
                            if (auto r = g.disconnect(old); !r) return r;
                        return g.connect(link);
                      });
  if (!st) s.hint = s.message = st.error().to_string();
}

}  // namespace

std::string node_badge(const graph::Graph& graph, const CanvasEval& eval, const std::string& id,
                       const std::string& prefix) {
  ImU32 color = 0;
  std::optional<graph::NodeReport> report;
  return badge_text(graph, eval, id, prefix, color, report);
}

ImVec2 canvas_to_screen(const CanvasState& s, ImVec2 c) {
  return {s.origin.x + s.pan.x + c.x * s.zoom, s.origin.y + s.pan.y + c.y * s.zoom};
}

ImVec2 screen_to_canvas(const CanvasState& s, ImVec2 p) {
  return {(p.x - s.origin.x - s.pan.x) / s.zoom, (p.y - s.origin.y - s.pan.y) / s.zoom};
}

void node_rect(const CanvasState& s, const graph::Graph& g, const std::string& id, ImVec2& min,
               ImVec2& max) {
  const auto* n = g.find_node(id);
  assert(n && "node_rect: the node must be in the graph");
  const ImVec2 tl{static_cast<float>(n->ui.x), static_cast<float>(n->ui.y)};
  min = canvas_to_screen(s, tl);
  max = canvas_to_screen(s, {tl.x + kNodeWidth, tl.y + node_height(g.decl(*n))});
}

ImVec2 pin_position(const CanvasState& s, const graph::Graph& g, const std::string& node,
                    const std::string& port, bool is_output) {
  const auto* n = g.find_node(node);
  assert(n && "pin_position: the node must be in the graph");
  const auto& d = g.decl(*n);
  const auto& ports = is_output ? d.outputs : d.inputs;
  std::size_t row = 0;
  while (row < ports.size() && ports[row].name != port) ++row;
  const float y =
      static_cast<float>(n->ui.y) + kTitleHeight + (static_cast<float>(row) + 0.5f) * kRowHeight;
  const float x = static_cast<float>(n->ui.x) + (is_output ? kNodeWidth : 0.0f);
  return canvas_to_screen(s, {x, y});
}

void zoom_about(CanvasState& s, float factor, ImVec2 pivot) {
  const float z = std::clamp(s.zoom * factor, 0.2f, 3.0f);
  const ImVec2 c = screen_to_canvas(s, pivot);
  s.zoom = z;
  s.pan = {pivot.x - s.origin.x - c.x * z, pivot.y - s.origin.y - c.y * z};
}

void frame_nodes(CanvasState& s, const Document& doc, bool is_selection_only) {
  const auto& g = doc.shown();
  float x0 = 1e30f, y0 = 1e30f, x1 = -1e30f, y1 = -1e30f;
  for (const auto& [id, n] : g.nodes()) {
    if (is_selection_only && !doc.selection().empty() && !doc.selection().count(id)) continue;
    x0 = std::min(x0, static_cast<float>(n.ui.x));
    y0 = std::min(y0, static_cast<float>(n.ui.y));
    x1 = std::max(x1, static_cast<float>(n.ui.x) + kNodeWidth);
    y1 = std::max(y1, static_cast<float>(n.ui.y) + node_height(g.decl(n)));
  }
  if (!is_selection_only || doc.selection().empty())
    for (const auto& f : shown_layout(doc).frames) {  // all: the comment frames too
      x0 = std::min(x0, static_cast<float>(f.x));
      y0 = std::min(y0, static_cast<float>(f.y));
      x1 = std::max(x1, static_cast<float>(f.x + f.w));
      y1 = std::max(y1, static_cast<float>(f.y + f.h));
    }
  if (x0 > x1 || s.size.x <= 0 || s.size.y <= 0) return;
  const float margin = 40.0f;
  s.zoom =
      std::clamp(std::min((s.size.x - 2 * margin) / (x1 - x0), (s.size.y - 2 * margin) / (y1 - y0)),
                 0.2f, 1.5f);
  s.pan = {s.size.x * 0.5f - (x0 + x1) * 0.5f * s.zoom,
           s.size.y * 0.5f - (y0 + y1) * 0.5f * s.zoom};
}

std::string type_refusal(const graph::Graph& g, const graph::Endpoint& from,
                         const graph::Endpoint& to) {
  const auto* out = find_port(g, from.node, from.port, true);
  const auto* in = find_port(g, to.node, to.port, false);
  if (!out || !in) return "connect an output pin to an input pin";
  if (from.node == to.node) return "a node cannot feed itself";
  if (out->type != in->type)
    return from.to_string() + " gives " + out->type + " but " + to.to_string() + " takes " +
           in->type;
  return "";
}

ImU32 port_type_color(const graph::Graph& g, const std::string& type) {
  const auto* info = g.registry().find_port_type(type);
  return info ? info->color : IM_COL32(170, 170, 170, 255);
}

ImU32 category_color(const std::string& category) {
  if (category == "Curve") return IM_COL32(150, 110, 40, 255);
  if (category == "Mesh") return IM_COL32(55, 120, 70, 255);
  if (category == "Output") return IM_COL32(60, 90, 150, 255);
  if (category == "Scatter" || category == "Instances") return IM_COL32(160, 95, 40, 255);
  if (category == "Render" || category == "Image") return IM_COL32(120, 70, 140, 255);
  std::uint32_t h = 2166136261u;
  for (char c : category) h = (h ^ static_cast<unsigned char>(c)) * 16777619u;
  return IM_COL32(60 + h % 100, 60 + (h >> 8) % 100, 60 + (h >> 16) % 100, 255);
}

void draw_canvas(Document& doc, CanvasState& s, const CanvasEval& eval) {
  ImGuiIO& io = ImGui::GetIO();
  s.item_rects.clear();
  draw_breadcrumb(doc, s);
  s.origin = ImGui::GetCursorScreenPos();
  s.size = ImGui::GetContentRegionAvail();
  if (s.size.x < 50) s.size.x = 50;
  if (s.size.y < 50) s.size.y = 50;
  if (s.is_frame_wanted) {
    frame_nodes(s, doc, false);
    s.is_frame_wanted = false;
  }
  ImGui::InvisibleButton("canvas", s.size,
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
                             ImGuiButtonFlags_MouseButtonMiddle);
  const bool is_hovered = ImGui::IsItemHovered();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 end{s.origin.x + s.size.x, s.origin.y + s.size.y};
  dl->PushClipRect(s.origin, end, true);
  if (s.opaque_fill) {
    dl->AddCallback(s.opaque_fill, reinterpret_cast<void*>(std::uintptr_t{kBackground}));
    dl->AddCallback(ImDrawCallback_ResetRenderState, nullptr);
  } else {
    dl->AddRectFilled(s.origin, end, kBackground);
  }
  const float step = 32.0f * s.zoom;
  for (float x = std::fmod(s.pan.x, step); x < s.size.x; x += step)
    dl->AddLine({s.origin.x + x, s.origin.y}, {s.origin.x + x, end.y}, kGridLine);
  for (float y = std::fmod(s.pan.y, step); y < s.size.y; y += step)
    dl->AddLine({s.origin.x, s.origin.y + y}, {end.x, s.origin.y + y}, kGridLine);

  const graph::Graph& g = doc.shown();
  const ImVec2 mouse = io.MousePos;

  // --- input -------------------------------------------------------------------------------
  if (is_hovered && io.MouseWheel != 0) zoom_about(s, std::pow(1.15f, io.MouseWheel), mouse);

  if (is_hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
    s.hint.clear();
    s.drag_start = mouse;
    const std::string under = node_at(s, g, mouse);
    const bool is_double_click = ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left);
    s.dot_link.reset();
    s.frame = -1;
    if (is_on_minimap(s, mouse)) {
      s.drag = CanvasState::Drag::kMinimap;
    } else if (auto pin = pin_at(s, g, mouse)) {
      s.drag = CanvasState::Drag::kLink;
      s.link_node = pin->node;
      s.link_port = pin->port;
      s.is_link_from_output = pin->is_output;
      s.is_link_detached = false;
      if (!pin->is_output) {
        // Dragging a link off an input takes it off, still attached to its source.
        const auto links = g.links_into(pin->node, pin->port);
        if (!links.empty()) {
          const graph::Link l = links.back();
          if (auto st = disconnect(doc, l); st) {
            s.link_node = l.from.node;
            s.link_port = l.from.port;
            s.is_link_from_output = true;
            s.is_link_detached = true;
          }
        }
      }
    } else if (under.empty() && press_reroute(doc, s, mouse, is_double_click)) {
      // a dot selected or dragged, or one added on a link
    } else if (!under.empty()) {
      const ImVec2 eye = display_toggle_center(s, g, under);
      const float ex = mouse.x - eye.x, ey = mouse.y - eye.y;
      if (is_double_click && g.find_node(under)->type == graph::kGroupType) {
        enter_group(doc, s, under);  // the canvas shows its inside from the next frame
      } else if (ex * ex + ey * ey <= 64.0f * s.zoom * s.zoom) {
        const std::string shown = scope_prefix(doc) + under;  // as the evaluation names it
        s.display_node = s.display_node == shown ? "" : shown;
      } else if (io.KeyShift || io.KeyCtrl) {
        if (!doc.selection().erase(under)) doc.selection().insert(under);
      } else if (!doc.selection().count(under)) {
        doc.selection() = {under};
      } else {
        s.click_node = under;  // selected already: a drag moves them all, a click keeps it alone
      }
      if (doc.shown().find_node(under)) {  // not when it was a group just entered
        s.active_node = under;
        s.drag = CanvasState::Drag::kNodes;
      }
    } else if (press_frame(doc, s, mouse, is_double_click)) {
      doc.selection().clear();  // a frame selected, moved or resized
    } else {
      if (!io.KeyShift && !io.KeyCtrl) doc.selection().clear();
      s.drag = CanvasState::Drag::kBox;
    }
  }
  if (is_hovered && (ImGui::IsMouseClicked(ImGuiMouseButton_Middle) ||
                     ImGui::IsMouseClicked(ImGuiMouseButton_Right))) {
    s.drag = CanvasState::Drag::kPan;
    s.drag_start = mouse;
  }

  switch (s.drag) {
    case CanvasState::Drag::kNodes:
      if (io.MouseDelta.x != 0 || io.MouseDelta.y != 0) {
        const std::vector<std::string> ids(doc.selection().begin(), doc.selection().end());
        if (auto st =
                move_nodes(doc, ids, io.MouseDelta.x / s.zoom, io.MouseDelta.y / s.zoom, "move");
            !st)
          s.message = st.error().to_string();
      }
      if (!ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
        const float dx = mouse.x - s.drag_start.x, dy = mouse.y - s.drag_start.y;
        if (!s.click_node.empty() && dx * dx + dy * dy < 9 && doc.shown().find_node(s.click_node))
          doc.selection() = {s.click_node};
        s.click_node.clear();
        doc.end_coalescing();
        s.drag = CanvasState::Drag::kNone;
      }
      break;
    case CanvasState::Drag::kLink: {
      if (!g.find_node(s.link_node)) {
        s.drag = CanvasState::Drag::kNone;
        break;
      }
      const ImVec2 a = pin_position(s, g, s.link_node, s.link_port, s.is_link_from_output);
      const auto* port = find_port(g, s.link_node, s.link_port, s.is_link_from_output);
      const ImU32 col = port ? port_color(g, port->type) : kTextColor;
      if (s.is_link_from_output)
        draw_link(dl, a, mouse, col, s.zoom);
      else
        draw_link(dl, mouse, a, col, s.zoom);
      const auto target = pin_at(s, g, mouse);
      std::optional<graph::Link> link;
      if (target && target->is_output != s.is_link_from_output) {
        link = s.is_link_from_output
                   ? graph::Link{{s.link_node, s.link_port}, {target->node, target->port}}
                   : graph::Link{{target->node, target->port}, {s.link_node, s.link_port}};
        const std::string why = type_refusal(g, link->from, link->to);
        if (!why.empty()) {
          // Over the nodes and other panels, not under them, and kept inside the window.
          const ImVec2 size = ImGui::CalcTextSize(why.c_str());
          const float display_w = ImGui::GetIO().DisplaySize.x;
          const float x = std::max(2.0f, std::min(mouse.x + 14, display_w - size.x - 6));
          ImDrawList* top = ImGui::GetForegroundDrawList();
          top->AddRectFilled({x - 4, mouse.y + 2}, {x + size.x + 4, mouse.y + size.y + 6},
                             IM_COL32(30, 20, 20, 230), 3.0f);
          top->AddText({x, mouse.y + 4}, kErrorColor, why.c_str());
          dl->AddCircle(pin_position(s, g, target->node, target->port, target->is_output),
                        kPinRadius * s.zoom + 4, kErrorColor, 16, 2.0f);
        }
      }
      if (!ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
        if (link)
          make_link(doc, s, *link);
        else if (!target && s.is_link_from_output && !s.is_link_detached && is_hovered &&
                 node_at(s, g, mouse).empty())
          request_add_menu(s, screen_to_canvas(s, mouse), {s.link_node, s.link_port});
        s.drag = CanvasState::Drag::kNone;
      }
      break;
    }
    case CanvasState::Drag::kBox: {
      const ImVec2 b0{std::min(s.drag_start.x, mouse.x), std::min(s.drag_start.y, mouse.y)};
      const ImVec2 b1{std::max(s.drag_start.x, mouse.x), std::max(s.drag_start.y, mouse.y)};
      dl->AddRectFilled(b0, b1, IM_COL32(90, 140, 220, 50));
      dl->AddRect(b0, b1, IM_COL32(90, 140, 220, 200));
      if (!ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
        if (b1.x - b0.x > 3 || b1.y - b0.y > 3)
          for (const auto& [id, n] : g.nodes()) {
            ImVec2 a, b;
            node_rect(s, g, id, a, b);
            if (rects_overlap(a, b, b0, b1)) doc.selection().insert(id);
          }
        s.drag = CanvasState::Drag::kNone;
      }
      break;
    }
    case CanvasState::Drag::kPan:
      s.pan.x += io.MouseDelta.x;
      s.pan.y += io.MouseDelta.y;
      if (!ImGui::IsMouseDown(ImGuiMouseButton_Middle) &&
          !ImGui::IsMouseDown(ImGuiMouseButton_Right)) {
        const float dx = mouse.x - s.drag_start.x, dy = mouse.y - s.drag_start.y;
        if (ImGui::IsMouseReleased(ImGuiMouseButton_Right) && dx * dx + dy * dy < 16) {
          // A right click without a drag: the node's menu on a node, else add a node here.
          if (const std::string on = node_at(s, g, mouse); !on.empty()) {
            open_node_menu(s, doc.scope(), on);
          } else if (const int f = frame_title_at(s, doc, mouse); f >= 0) {
            open_frame_menu(s, doc, f);
          } else {
            request_add_menu(s, screen_to_canvas(s, mouse));
          }
        }
        s.drag = CanvasState::Drag::kNone;
      }
      break;
    case CanvasState::Drag::kReroute:
      drag_reroute(doc, s, mouse);
      break;
    case CanvasState::Drag::kFrameMove:
    case CanvasState::Drag::kFrameResize:
      drag_frame(doc, s);
      break;
    case CanvasState::Drag::kMinimap:
      drag_minimap(s, mouse);
      break;
    case CanvasState::Drag::kNone:
      break;
  }
  if (is_hovered && ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Tab)) && !io.WantTextInput) {
    request_add_menu(s, screen_to_canvas(s, mouse));
  }

  // --- drawing -----------------------------------------------------------------------------
  const graph::Graph& now = doc.shown();  // after this frame's edits
  draw_frames(dl, s, doc);
  for (const auto& l : now.links()) {
    const auto* out = find_port(now, l.from.node, l.from.port, true);
    draw_link_path(dl, link_path(s, now, shown_layout(doc), l),
                   out ? port_color(now, out->type) : kTextColor, s.zoom);
  }
  draw_reroutes(dl, s, doc);
  if (const auto* from = s.add_menu_from.node.empty()
                             ? nullptr
                             : find_port(now, s.add_menu_from.node, s.add_menu_from.port, true))
    draw_link(dl, pin_position(s, now, s.add_menu_from.node, s.add_menu_from.port, true),
              canvas_to_screen(s, s.add_menu_canvas_pos), port_color(now, from->type), s.zoom);
  for (const auto& [id, n] : now.nodes()) draw_node(dl, s, doc, id, eval);
  draw_minimap(dl, s, doc);
  if (!s.hint.empty() && s.drag == CanvasState::Drag::kNone)
    dl->AddText({s.origin.x + 8, end.y - 22}, kErrorColor, s.hint.c_str());
  if (now.nodes().empty())
    dl->AddText({s.origin.x + 16, s.origin.y + 16}, kDimText,
                "Empty graph: right-click or press Tab to add a node");
  dl->PopClipRect();
  add_node_menu(doc, s);
  draw_node_menu(doc, s);
  draw_frame_menu(doc, s);
}

void run_canvas_command(Document& doc, CanvasState& s, CanvasCommand command) {
  const std::vector<std::string> selected(doc.selection().begin(), doc.selection().end());
  switch (command) {
    case CanvasCommand::kCopy:
    case CanvasCommand::kCut:
      if (selected.empty()) break;
      ImGui::SetClipboardText(copy_nodes(doc.shown(), selected).c_str());
      if (command == CanvasCommand::kCut) (void)remove_nodes(doc, selected);
      break;
    case CanvasCommand::kPaste: {
      // At the mouse when it is over the canvas (Ctrl+V), else in the middle of the canvas.
      const char* text = ImGui::GetClipboardText();
      const ImVec2 m = ImGui::GetIO().MousePos;
      const bool is_over_canvas = m.x >= s.origin.x && m.y >= s.origin.y &&
                                  m.x < s.origin.x + s.size.x && m.y < s.origin.y + s.size.y;
      const ImVec2 at = screen_to_canvas(
          s, is_over_canvas ? m : ImVec2{s.origin.x + s.size.x / 2, s.origin.y + s.size.y / 2});
      auto pasted = paste_nodes_at(doc, text ? text : "", at.x, at.y);
      if (pasted)
        doc.selection() = Selection(pasted.value().begin(), pasted.value().end());
      else
        s.message = "paste: " + pasted.error().to_string();
      break;
    }
    case CanvasCommand::kDuplicate:
      if (auto st = duplicate_selection(doc, 40, 40); !st) s.message = st.error().to_string();
      break;
    case CanvasCommand::kSelectAll:
      for (const auto& [id, n] : doc.shown().nodes()) doc.selection().insert(id);
      break;
    case CanvasCommand::kDelete:
      if (s.dot_link) {
        const graph::Link link = *s.dot_link;
        const std::size_t index = s.dot_index;
        s.dot_link.reset();
        (void)doc.apply_layout("Delete reroute dot", [&](Layout& layout) {
          return remove_reroute(layout, link, index)
                     ? graph::ok_status()
                     : graph::Error{"", "", "", "the reroute dot is gone"};
        });
        break;
      }
      if (s.frame >= 0) {
        (void)remove_frame(doc, static_cast<std::size_t>(s.frame));
        s.frame = -1;
        break;
      }
      if (auto st = remove_nodes(doc, selected); !st) s.message = st.error().to_string();
      break;
    case CanvasCommand::kFrameSelected:
    case CanvasCommand::kFrameAll:
      frame_nodes(s, doc, command == CanvasCommand::kFrameSelected);
      break;
  }
}

void handle_shortcuts(Document& doc, CanvasState& s, bool is_canvas_focused) {
  ImGuiIO& io = ImGui::GetIO();
  if (io.WantTextInput) return;
  const bool ctrl = io.KeyCtrl || io.KeySuper;
  auto pressed = [](int key) { return ImGui::IsKeyPressed(key, false); };
  auto run = [&](CanvasCommand c) { run_canvas_command(doc, s, c); };
  if (ctrl && pressed(ImGui::GetKeyIndex(ImGuiKey_Z))) {
    if (io.KeyShift ? doc.redo() : doc.undo()) s.hint.clear();
  } else if (ctrl && pressed(ImGui::GetKeyIndex(ImGuiKey_Y))) {
    doc.redo();
  } else if (!is_canvas_focused) {
    return;  // the rest act on the canvas selection
  } else if (ctrl && pressed(ImGui::GetKeyIndex(ImGuiKey_C))) {
    run(CanvasCommand::kCopy);
  } else if (ctrl && pressed(ImGui::GetKeyIndex(ImGuiKey_X))) {
    run(CanvasCommand::kCut);
  } else if (ctrl && pressed(ImGui::GetKeyIndex(ImGuiKey_V))) {
    run(CanvasCommand::kPaste);
  } else if (ctrl && pressed('D')) {
    run(CanvasCommand::kDuplicate);
  } else if (ctrl && pressed('G')) {
    handle_group_key(doc, s, {doc.selection().begin(), doc.selection().end()}, io.KeyShift);
  } else if (ctrl && pressed('J')) {
    frame_selection(doc, s, screen_to_canvas(s, io.MousePos));
  } else if (ctrl && pressed(ImGui::GetKeyIndex(ImGuiKey_A))) {
    run(CanvasCommand::kSelectAll);
  } else if (!ctrl && (pressed(ImGui::GetKeyIndex(ImGuiKey_Delete)) ||
                       pressed(ImGui::GetKeyIndex(ImGuiKey_Backspace)))) {
    run(CanvasCommand::kDelete);
  } else if (!ctrl && pressed(ImGui::GetKeyIndex(ImGuiKey_Escape)) && !doc.scope().empty()) {
    leave_group(doc, s, doc.scope().size() - 1);
  } else if (!ctrl && pressed('F')) {
    run(CanvasCommand::kFrameSelected);
  } else if (!ctrl && pressed(ImGui::GetKeyIndex(ImGuiKey_Home))) {
    run(CanvasCommand::kFrameAll);
  }
}

}  // namespace grotto::editor
