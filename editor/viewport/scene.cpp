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
  auto add_curve = [&](const graph::Value& v) {
    const auto* c = static_cast<const kernels::Curve*>(v.data.get());
    s.curves.push_back({c->positions});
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
      add_curve(v);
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
        if (const graph::Value v = result.output(id, p.name, g); v) add_curve(v);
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

}  // namespace grotto::editor
