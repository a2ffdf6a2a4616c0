#include "editor/viewport/output_stats.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "nodes/kernels/types.hpp"
#include "nodes/port_types.hpp"

namespace grotto::editor {
namespace {

void grow_bounds(OutputStats& s, const glm::dvec3& p) {
  if (!s.has_bounds) {
    s.bounds_min = s.bounds_max = p;
    s.has_bounds = true;
  }
  s.bounds_min = glm::min(s.bounds_min, p);
  s.bounds_max = glm::max(s.bounds_max, p);
}

// The range named `name` in `s`, added (empty) when missing.
AttributeRange& range_of(OutputStats& s, const std::string& name, int components) {
  for (auto& a : s.attributes)
    if (a.name == name) return a;
  s.attributes.push_back({name, components, {0, 0, 0}, {0, 0, 0}, 0});
  return s.attributes.back();
}

void grow_range(AttributeRange& a, const glm::dvec3& v) {
  if (a.count == 0) a.min = a.max = v;
  a.min = glm::min(a.min, v);
  a.max = glm::max(a.max, v);
  ++a.count;
}

constexpr double kDegPerRad = 57.29577951308232;

}  // namespace

void add_mesh(OutputStats& s, const kernels::Mesh& mesh) {
  ++s.mesh_count;
  s.vertex_count += mesh.vertex_count();
  s.triangle_count += mesh.triangle_count();
  if (!mesh.positions.empty()) {
    auto& r = range_of(s, "position", 3);
    for (const auto& p : mesh.positions) {
      grow_range(r, glm::dvec3(p));
      grow_bounds(s, glm::dvec3(p));
    }
  }
  if (!mesh.normals.empty()) {
    auto& r = range_of(s, "normal", 3);
    for (const auto& n : mesh.normals) grow_range(r, glm::dvec3(n));
    // Unit length is promised: its range shows at once when it is not.
    auto& len = range_of(s, "normal length", 1);
    for (const auto& n : mesh.normals)
      grow_range(len, glm::dvec3(glm::length(glm::dvec3(n)), 0, 0));
  }
  if (!mesh.uvs.empty()) {
    auto& r = range_of(s, "uv", 2);
    for (const auto& uv : mesh.uvs) grow_range(r, glm::dvec3(uv.x, uv.y, 0));
  }
  if (!mesh.sections.empty()) {
    auto& r = range_of(s, "section", 1);
    for (const auto k : mesh.sections) grow_range(r, glm::dvec3(k, 0, 0));
  }
}

void add_instances(OutputStats& s, const kernels::Instances& in) {
  s.asset_count += in.assets.size();
  for (std::size_t i = 0; i < in.transforms.size(); ++i) {
    const glm::mat4& m = in.transforms[i];
    InstanceRow row;
    const std::size_t a = i < in.asset_index.size() ? in.asset_index[i] : in.assets.size();
    row.asset = a < in.asset_names.size() && !in.asset_names[a].empty()
                    ? in.asset_names[a]
                    : "asset " + std::to_string(a);
    if (a < in.assets.size() && in.assets[a])
      s.asset_triangle_count += in.assets[a]->triangle_count();
    row.category = i < in.categories.size() ? in.categories[i] : -1;
    row.position = glm::vec3(m[3]);
    row.scale = {glm::length(glm::vec3(m[0])), glm::length(glm::vec3(m[1])),
                 glm::length(glm::vec3(m[2]))};
    // R = Rz(c) Ry(b) Rx(a) once the scale is divided out; glm indexes [column][row].
    const glm::vec3 c0 = glm::vec3(m[0]) / std::max(row.scale.x, 1e-12f);
    const glm::vec3 c1 = glm::vec3(m[1]) / std::max(row.scale.y, 1e-12f);
    const glm::vec3 c2 = glm::vec3(m[2]) / std::max(row.scale.z, 1e-12f);
    const double b = std::asin(std::clamp(-static_cast<double>(c0.z), -1.0, 1.0));
    const double ax = std::atan2(c1.z, c2.z), cz = std::atan2(c0.y, c0.x);
    row.rotation_deg = glm::vec3(ax * kDegPerRad, b * kDegPerRad, cz * kDegPerRad);
    grow_bounds(s, glm::dvec3(row.position));
    s.instances.push_back(std::move(row));
  }
  s.instance_count += in.transforms.size();
}

OutputStats output_stats(const graph::Graph& g, const graph::EvalResult& result,
                         const std::vector<graph::Endpoint>& outputs) {
  OutputStats s;
  for (const auto& e : outputs) {
    const graph::Value v = result.output(e.node, e.port, g);
    if (!v || !v.type) continue;
    s.sources.push_back(e.node + "." + e.port);
    const std::string& type = v.type->name;
    if (type == nodes::kMeshType) {
      add_mesh(s, *static_cast<const kernels::Mesh*>(v.data.get()));
    } else if (type == nodes::kInstancesType) {
      add_instances(s, *static_cast<const kernels::Instances*>(v.data.get()));
    } else if (type == nodes::kCurveType) {
      const auto& c = *static_cast<const kernels::Curve*>(v.data.get());
      s.curve_sample_count += c.positions.size();
      for (const auto& p : c.positions) grow_bounds(s, glm::dvec3(p));
    }
  }
  return s;
}

}  // namespace grotto::editor
