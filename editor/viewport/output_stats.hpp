// What the spreadsheet panel shows of the viewed output: counts, bounds, the range of each
// per-vertex attribute and the list of instances. Plain data, computed from the evaluated port
// values by the same adapter route as scene.hpp (output_stats.cpp reads the plain structs of
// nodes/kernels/types.hpp and calls no kernel).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "graph/evaluator.hpp"
#include "graph/graph.hpp"

namespace grotto::kernels {
struct Mesh;
struct Instances;
}  // namespace grotto::kernels

namespace grotto::editor {

// The per-component range of one attribute over the vertices that have it.
struct AttributeRange {
  std::string name;  // "position", "normal", "uv", "section", or "normal length"
  int component_count = 0;  // 1..3: x, y, z (u, v for UVs)
  glm::dvec3 min{0}, max{0};  // only the first component_count are meaningful
  std::size_t count = 0;  // vertices with the attribute
};

// One placed copy of an asset.
struct InstanceRow {
  std::string asset;  // the asset's name, or "asset N" when it has none
  int category = -1;  // 0 floor, 1 ceiling (Scatter), -1 not given
  glm::vec3 position{0};  // world, cm
  glm::vec3 scale{1};  // lengths of the transform's axes
  glm::vec3 rotation_deg{0};  // XYZ Euler angles (R = Rz Ry Rx), degrees
};

struct OutputStats {
  std::vector<std::string> sources;  // "node.port" of each value counted
  std::size_t mesh_count = 0;  // Mesh values
  std::size_t vertex_count = 0, triangle_count = 0;  // of the Mesh values (not the assets)
  std::size_t curve_sample_count = 0;  // of the Curve values shown as outputs
  std::size_t instance_count = 0, asset_count = 0;
  std::size_t asset_triangle_count = 0;  // triangles of all instances together
  bool has_bounds = false;
  glm::dvec3 bounds_min{0}, bounds_max{0};  // of mesh vertices, curve samples, instance origins
  std::vector<AttributeRange> attributes;  // of the Mesh values, in the order above
  std::vector<InstanceRow> instances;
};

// Adds `mesh` to `stats`: counts, bounds, and the ranges of positions, normals (and their
// lengths), UVs and sections, each only when the mesh has it.
void add_mesh(OutputStats& stats, const kernels::Mesh& mesh);
// Adds the instances, one row each, and their origins to the bounds.
void add_instances(OutputStats& stats, const kernels::Instances& instances);

// The statistics of the drawable values of `outputs` in `result` (Mesh, Curve, Instances;
// others are listed as sources only). Costs one pass over the vertices and instances.
OutputStats output_stats(const graph::Graph& graph, const graph::EvalResult& result,
                         const std::vector<graph::Endpoint>& outputs);

}  // namespace grotto::editor
