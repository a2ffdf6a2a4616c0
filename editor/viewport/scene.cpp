#include "editor/viewport/scene.hpp"

#include <algorithm>
#include <cstring>

#include "nodes/kernels/types.hpp"
#include "nodes/port_types.hpp"

namespace grotto::editor {
namespace {

bool is_drawable(const std::string& type) {
  return type == nodes::kMeshType || type == nodes::kCurveType || type == nodes::kInstancesType ||
         type == nodes::kLinesType;
}

bool is_file_node(const graph::Graph& g, const graph::Node& n) {
  for (const auto& p : g.decl(n).outputs) {
    const auto* t = g.registry().find_port_type(p.type);
    if (t && t->file_bytes) return true;
  }
  return false;
}

void grow(Scene& s, const glm::vec3& p) {
  if (s.is_empty) {
    s.bounds_min = s.bounds_max = p;
    s.is_empty = false;
  }
  s.bounds_min = glm::min(s.bounds_min, p);
  s.bounds_max = glm::max(s.bounds_max, p);
}

}  // namespace

std::vector<graph::Endpoint> displayed_outputs(const graph::Graph& g,
                                               const std::string& display_node) {
  std::vector<graph::Endpoint> out;
  auto outputs_of = [&](const graph::Node& n) {
    if (is_file_node(g, n)) {
      for (const auto& l : g.links())
        if (l.to.node == n.id) out.push_back(l.from);
      return;
    }
    for (const auto& p : g.decl(n).outputs)
      if (is_drawable(p.type)) out.push_back({n.id, p.name});
  };
  if (const auto* n = g.find_node(display_node)) {
    outputs_of(*n);
    return out;
  }
  for (const auto& [id, n] : g.nodes())
    if (is_file_node(g, n)) outputs_of(n);
  if (!out.empty()) return out;
  const auto order = g.topological_order();
  for (auto it = order.rbegin(); it != order.rend() && out.empty(); ++it)
    outputs_of(*g.find_node(*it));
  return out;
}

Scene build_scene(const graph::Graph& g, const graph::EvalResult& result,
                  const std::vector<graph::Endpoint>& outputs,
                  const std::vector<std::string>& curve_nodes) {
  Scene s;
  auto add_curve = [&](const graph::Value& v, const std::string& node) {
    const auto* c = static_cast<const kernels::Curve*>(v.data.get());
    s.curves.push_back({c->positions, node});
    for (const auto& p : c->positions) grow(s, p);
  };
  for (const auto& e : outputs) {
    const graph::Value v = result.output(e.node, e.port, g);
    if (!v || !v.type) continue;
    const std::string& type = v.type->name;
    if (type == nodes::kMeshType) {
      auto mesh = std::static_pointer_cast<const kernels::Mesh>(v.data);
      for (const auto& p : mesh->positions) grow(s, p);
      s.triangle_count += mesh->triangle_count();
      s.meshes.push_back({std::move(mesh), {}});
    } else if (type == nodes::kCurveType) {
      add_curve(v, "");
    } else if (type == nodes::kInstancesType) {
      const auto& inst = *static_cast<const kernels::Instances*>(v.data.get());
      for (std::size_t a = 0; a < inst.assets.size(); ++a) {
        SceneMesh sm;
        sm.mesh = inst.assets[a];
        for (std::size_t i = 0; i < inst.transforms.size(); ++i) {
          if (i >= inst.asset_index.size() || inst.asset_index[i] != a) continue;
          const float* m = &inst.transforms[i][0][0];
          sm.transforms.insert(sm.transforms.end(), m, m + 16);
          grow(s, glm::vec3(inst.transforms[i][3]));
        }
        if (sm.mesh && !sm.transforms.empty()) {
          s.instance_count += sm.transforms.size() / 16;
          s.meshes.push_back(std::move(sm));
        }
      }
    } else if (type == nodes::kLinesType) {
      const auto& l = *static_cast<const kernels::Lines*>(v.data.get());
      s.line_positions.insert(s.line_positions.end(), l.positions.begin(), l.positions.end());
      s.line_colors.insert(s.line_colors.end(), l.colors.begin(), l.colors.end());
      s.line_colors.resize(s.line_positions.size(), glm::vec3(1, 0.3f, 0.3f));
    }
  }
  for (const auto& id : curve_nodes) {
    const auto* n = g.find_node(id);
    if (!n) continue;
    for (const auto& p : g.decl(*n).outputs)
      if (p.type == nodes::kCurveType)
        if (const graph::Value v = result.output(id, p.name, g); v) add_curve(v, id);
  }
  return s;
}

std::vector<ControlTable> control_tables(const graph::Graph& g) {
  std::vector<ControlTable> out;
  for (const auto& [id, n] : g.nodes())
    for (const auto& p : g.decl(n).params) {
      if (p.type != graph::ParamType::kTable) continue;
      const int pos = p.column_index("position");
      if (pos < 0 || p.columns[pos].type != graph::ParamType::kVec3) continue;
      int tan = p.column_index("tangent");
      if (tan >= 0 && p.columns[tan].type != graph::ParamType::kVec3) tan = -1;
      out.push_back({id, p.name, pos, tan});
    }
  return out;
}

std::vector<glm::vec3> knot_tangents(const std::vector<glm::vec3>& samples,
                                     std::size_t point_count) {
  const std::size_t n = samples.size();
  if (point_count < 2 || n < 2 || (n - 1) % (point_count - 1) != 0) return {};
  const std::size_t per_segment = (n - 1) / (point_count - 1);
  const float inv_h = static_cast<float>(per_segment);  // samples are h = 1/per_segment apart in t
  const glm::vec3* s = samples.data();
  // The derivative at a segment's end from its own samples: exact for a cubic with four of them
  // (each segment is one cubic in t), else from three or two. `dir` = +1 forward, -1 backward.
  auto one_sided = [&](std::size_t k, int dir) {
    auto f = [&](int j) { return s[static_cast<std::ptrdiff_t>(k) + dir * j]; };
    glm::vec3 d;
    if (per_segment >= 3)
      d = (-11.0f * f(0) + 18.0f * f(1) - 9.0f * f(2) + 2.0f * f(3)) / 6.0f;
    else if (per_segment == 2)
      d = (-3.0f * f(0) + 4.0f * f(1) - f(2)) / 2.0f;
    else
      d = f(1) - f(0);
    return d * inv_h * static_cast<float>(dir);
  };
  std::vector<glm::vec3> out;
  out.reserve(point_count);
  // The tangent leaving each point (the one arriving, for the last).
  for (std::size_t i = 0; i + 1 < point_count; ++i) out.push_back(one_sided(i * per_segment, 1));
  out.push_back(one_sided(n - 1, -1));
  return out;
}

std::map<std::string, std::vector<graph::Vec3>> derived_tangents(const Scene& scene,
                                                                 const graph::Graph& graph) {
  std::map<std::string, std::vector<graph::Vec3>> out;
  for (const auto& t : control_tables(graph))
    for (const auto& c : scene.curves) {
      if (c.node != t.node) continue;
      const auto& table = std::get<graph::Table>(graph.find_node(t.node)->params.at(t.param));
      const auto tangents = knot_tangents(c.positions, table.rows.size());
      if (tangents.empty()) break;
      auto& v = out[t.node];
      for (const auto& d : tangents) v.push_back({d.x, d.y, d.z});
      break;
    }
  return out;
}

}  // namespace grotto::editor
