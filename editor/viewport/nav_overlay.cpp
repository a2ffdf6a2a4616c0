#include "editor/viewport/nav_overlay.hpp"

#include <algorithm>
#include <cstdio>
#include <utility>

#include <nlohmann/json.hpp>

#include "nodes/kernels/types.hpp"
#include "nodes/port_types.hpp"

namespace grotto::editor {
namespace {

constexpr const char* kProbeId = "navigation_overlay";
const ImU32 kEdgeColor = IM_COL32(70, 210, 255, 150);
const ImU32 kBlockedColor = IM_COL32(255, 60, 50, 255);

ImU32 to_imgui(const glm::vec3& c) {
  auto byte = [](float v) { return static_cast<int>(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f); };
  return IM_COL32(byte(c.x), byte(c.y), byte(c.z), 255);
}

// The export node whose mesh input holds the cave: the first (id order) with a file output
// other than a picture and a mesh input, as `grotto check` picks it.
const graph::Node* export_node(const graph::Graph& g) {
  for (const auto& [id, node] : g.nodes()) {
    const graph::NodeDecl& d = g.decl(node);
    if (!d.find_input("mesh")) continue;
    for (const auto& port : d.outputs) {
      const auto* type = g.registry().find_port_type(port.type);
      if (type && type->file_bytes && type->file_extension != ".png") return &node;
    }
  }
  return nullptr;
}

}  // namespace

NavProbe with_nav_probe(const std::shared_ptr<const graph::Graph>& graph) {
  NavProbe probe{graph, "", ""};
  const graph::Node* exporter = export_node(*graph);
  if (!exporter) {
    probe.problem = "no export node: the navmesh is built from the cave the export writes";
    return probe;
  }
  const auto mesh = graph->links_into(exporter->id, "mesh");
  if (mesh.empty()) {
    probe.problem = "nothing is connected to the export's mesh";
    return probe;
  }
  std::vector<graph::Endpoint> curves;
  for (const auto& [id, node] : graph->nodes())
    if (node.type == "Spline") curves.push_back({id, "curve"});
  if (curves.empty()) {
    probe.problem = "no Spline: the check connects the ends of its curves";
    return probe;
  }
  std::string id = kProbeId;
  for (int i = 1; graph->find_node(id); ++i) id = std::string(kProbeId) + "_" + std::to_string(i);
  auto copy = std::make_shared<graph::Graph>(*graph);
  graph::Status st = copy->add_node(id, "Navigation");
  if (st) st = copy->connect({mesh.front().from, {id, "cave"}});
  if (graph->decl(*exporter).find_input("instances"))
    for (const auto& l : graph->links_into(exporter->id, "instances"))
      if (st) st = copy->connect({l.from, {id, "instances"}});
  for (const auto& c : curves)
    if (st) st = copy->connect({c, {id, "curves"}});
  if (!st) {
    probe.problem = st.error().to_string();
    return probe;
  }
  probe.graph = std::move(copy);
  probe.node = id;
  return probe;
}

NavOverlay build_nav_overlay(const graph::Graph& g, const graph::EvalResult& result,
                             const std::string& node) {
  NavOverlay o;
  if (node.empty() || !g.find_node(node)) return o;
  for (const auto& n : result.nodes)
    if (n.id == node && n.status == graph::NodeStatus::kFailed) {
      o.has_result = true;
      o.error = n.error.to_string();
      o.summary = "navigation failed: " + o.error;
      return o;
    }
  const graph::Value mesh = result.output(node, "navmesh", g);
  const graph::Value path = result.output(node, "path", g);
  const graph::Value report = result.output(node, "report", g);
  if (!mesh || !path || !report || !report.type->serialize) return o;
  o.has_result = true;
  // Each undirected edge once (the triangles share theirs).
  const auto& m = *static_cast<const kernels::Mesh*>(mesh.data.get());
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  edges.reserve(m.indices.size());
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = m.indices[t + k], b = m.indices[t + (k + 1) % 3];
      edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  for (const auto& [a, b] : edges) o.edges.insert(o.edges.end(), {m.positions[a], m.positions[b]});
  const auto& lines = *static_cast<const kernels::Lines*>(path.data.get());
  o.path_positions = lines.positions;
  o.path_colors = lines.colors;
  o.path_colors.resize(o.path_positions.size(), glm::vec3(1.0f));

  const auto j = nlohmann::json::parse(report.type->serialize(report.data.get()), nullptr, false);
  if (!j.is_object()) return o;
  o.is_passable = j.value("passable", false);
  o.clearance_min_cm = j.value("clearance_min_cm", 0.0);
  const auto& blocked = j["blocked_at"];
  char text[160];
  if (blocked.is_object() && blocked["position"].is_array() && blocked["position"].size() == 3) {
    o.is_blocked = true;
    o.blocked_arc_cm = blocked.value("arc_length_cm", 0.0);
    for (int k = 0; k < 3; ++k) o.blocked_position[k] = blocked["position"][k].get<float>();
    std::snprintf(text, sizeof text, "not passable: blocked %.1f m along the passage",
                  o.blocked_arc_cm / 100.0);
  } else if (o.is_passable) {
    std::snprintf(text, sizeof text, "passable, narrowest clearance %.0f cm", o.clearance_min_cm);
  } else {
    std::snprintf(text, sizeof text, "not passable");
  }
  o.summary = text;
  return o;
}

void draw_nav_overlay(ImDrawList* dl, const Camera& camera, ImVec2 origin, ImVec2 size,
                      const NavOverlay& o) {
  auto segment = [&](const glm::vec3& a, const glm::vec3& b, ImU32 color, float thickness) {
    float ax, ay, bx, by;
    if (!project(camera, a, size.x, size.y, ax, ay) || !project(camera, b, size.x, size.y, bx, by))
      return;
    dl->AddLine({origin.x + ax, origin.y + ay}, {origin.x + bx, origin.y + by}, color, thickness);
  };
  dl->PushClipRect(origin, {origin.x + size.x, origin.y + size.y}, true);
  for (std::size_t i = 0; i + 1 < o.edges.size(); i += 2)
    segment(o.edges[i], o.edges[i + 1], kEdgeColor, 1.0f);
  for (std::size_t i = 0; i + 1 < o.path_positions.size(); i += 2)
    segment(o.path_positions[i], o.path_positions[i + 1], to_imgui(o.path_colors[i]), 2.5f);
  float x, y;
  if (o.is_blocked && project(camera, o.blocked_position, size.x, size.y, x, y)) {
    const ImVec2 at{origin.x + x, origin.y + y};
    dl->AddCircle(at, 12.0f, kBlockedColor, 24, 3.0f);
    dl->AddText({at.x + 15.0f, at.y - 8.0f}, kBlockedColor, "blocked");
  }
  dl->PopClipRect();
}

}  // namespace grotto::editor
