#include "editor/canvas/reroutes.hpp"

#include <algorithm>
#include <cmath>

namespace grotto::editor {
namespace {

constexpr float kDotRadius = 5.0f;  // canvas units
constexpr float kLinkHitPx = 6.0f;
constexpr int kSamplesPerSegment = 24;

// The Bezier of one segment from p to q, as draw_link_path draws it.
ImVec2 bezier_at(ImVec2 p, ImVec2 q, float zoom, float t) {
  const float dx = std::max(40.0f * zoom, std::fabs(q.x - p.x) * 0.5f);
  const ImVec2 c1{p.x + dx, p.y}, c2{q.x - dx, q.y};
  const float u = 1 - t;
  const float a = u * u * u, b = 3 * u * u * t, c = 3 * u * t * t, d = t * t * t;
  return {a * p.x + b * c1.x + c * c2.x + d * q.x, a * p.y + b * c1.y + c * c2.y + d * q.y};
}

float distance2(ImVec2 a, ImVec2 b) {
  return (a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y);
}

// The dot under `mouse`, as (link, index).
std::optional<std::pair<graph::Link, std::size_t>> dot_at(const CanvasState& s,
                                                          const Layout& layout, ImVec2 mouse) {
  const float r = kDotRadius * s.zoom + 3.0f;
  for (const auto& rl : layout.reroutes)
    for (std::size_t i = 0; i < rl.points.size(); ++i) {
      const ImVec2 c = canvas_to_screen(
          s, {static_cast<float>(rl.points[i].x), static_cast<float>(rl.points[i].y)});
      if (distance2(c, mouse) <= r * r) return std::make_pair(rl.link, i);
    }
  return std::nullopt;
}

}  // namespace

const Layout& shown_layout(const Document& doc) {
  static const Layout kNone;
  return doc.scope().empty() ? doc.layout() : kNone;
}

std::vector<ImVec2> link_path(const CanvasState& s, const graph::Graph& g, const Layout& layout,
                              const graph::Link& link) {
  std::vector<ImVec2> path{pin_position(s, g, link.from.node, link.from.port, true)};
  if (const auto* rl = layout.find(link))
    for (const auto& p : rl->points)
      path.push_back(canvas_to_screen(s, {static_cast<float>(p.x), static_cast<float>(p.y)}));
  path.push_back(pin_position(s, g, link.to.node, link.to.port, false));
  return path;
}

void draw_link_path(ImDrawList* dl, const std::vector<ImVec2>& path, ImU32 color, float zoom) {
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const ImVec2 a = path[i], b = path[i + 1];
    const float dx = std::max(40.0f * zoom, std::fabs(b.x - a.x) * 0.5f);
    dl->AddBezierCubic(a, {a.x + dx, a.y}, {b.x - dx, b.y}, b, color, 2.5f * std::max(0.6f, zoom));
  }
}

std::optional<LinkHit> link_at(const CanvasState& s, const graph::Graph& g, const Layout& layout,
                               ImVec2 mouse) {
  std::optional<LinkHit> best;
  float best_d2 = kLinkHitPx * kLinkHitPx;
  for (const auto& l : g.links()) {
    const auto path = link_path(s, g, layout, l);
    for (std::size_t seg = 0; seg + 1 < path.size(); ++seg)
      for (int k = 0; k <= kSamplesPerSegment; ++k) {
        const float t = static_cast<float>(k) / kSamplesPerSegment;
        const float d2 = distance2(bezier_at(path[seg], path[seg + 1], s.zoom, t), mouse);
        if (d2 < best_d2) {
          best_d2 = d2;
          best = LinkHit{l, seg};
        }
      }
  }
  return best;
}

bool press_reroute(Document& doc, CanvasState& s, ImVec2 mouse, bool is_double_click) {
  if (!doc.scope().empty()) return false;
  const graph::Graph& g = doc.shown();
  if (auto dot = dot_at(s, doc.layout(), mouse)) {
    s.dot_link = dot->first;
    s.dot_index = dot->second;
    s.drag = CanvasState::Drag::kReroute;
    return true;
  }
  if (!is_double_click && !ImGui::GetIO().KeyAlt) return false;
  const auto hit = link_at(s, g, doc.layout(), mouse);
  if (!hit) return false;
  const ImVec2 at = screen_to_canvas(s, mouse);
  std::size_t index = 0;
  const auto st = doc.apply_layout("Add reroute dot", [&](Layout& layout) {
    index = add_reroute(layout, hit->link, {at.x, at.y}, hit->segment);
    return graph::ok_status();
  });
  if (!st) return false;
  s.dot_link = hit->link;
  s.dot_index = index;
  s.drag = CanvasState::Drag::kReroute;  // a dot just added can be dragged on at once
  return true;
}

void drag_reroute(Document& doc, CanvasState& s, ImVec2 mouse) {
  const ImGuiIO& io = ImGui::GetIO();
  if (s.dot_link && (io.MouseDelta.x != 0 || io.MouseDelta.y != 0)) {
    const ImVec2 at = screen_to_canvas(s, mouse);
    (void)doc.apply_layout(
        "Move reroute dot",
        [&](Layout& layout) {
          return move_reroute(layout, *s.dot_link, s.dot_index, {at.x, at.y})
                     ? graph::ok_status()
                     : graph::Error{"", "", "", "the reroute dot is gone"};
        },
        "reroute");
  }
  if (!ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
    doc.end_coalescing();
    s.drag = CanvasState::Drag::kNone;
  }
}

void draw_reroutes(ImDrawList* dl, const CanvasState& s, const Document& doc) {
  const graph::Graph& g = doc.shown();
  for (const auto& rl : shown_layout(doc).reroutes) {
    const auto* from = g.find_node(rl.link.from.node);
    const auto* port = from ? g.decl(*from).find_output(rl.link.from.port) : nullptr;
    const ImU32 col = port ? port_type_color(g, port->type) : IM_COL32(200, 200, 200, 255);
    for (std::size_t i = 0; i < rl.points.size(); ++i) {
      const ImVec2 c = canvas_to_screen(
          s, {static_cast<float>(rl.points[i].x), static_cast<float>(rl.points[i].y)});
      dl->AddCircleFilled(c, kDotRadius * s.zoom, col, 12);
      const bool is_selected = s.dot_link == rl.link && s.dot_index == i;
      dl->AddCircle(c, kDotRadius * s.zoom + 1.5f,
                    is_selected ? IM_COL32(255, 200, 60, 255) : IM_COL32(20, 20, 20, 255), 12,
                    is_selected ? 2.5f : 1.5f);
    }
  }
}

}  // namespace grotto::editor
