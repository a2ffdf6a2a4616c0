// What the viewport draws, as plain CPU arrays, read from evaluated port values. This adapter is
// the one place in the editor that knows geometry: it includes nodes/kernels/types.hpp (plain
// data structs) and nodes/port_types.hpp (the port type names) to read Mesh, Curve, Instances
// and Lines (Scatter's debug rays) values. It calls no kernel function and registers nothing in
// the graph.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "graph/evaluator.hpp"
#include "graph/graph.hpp"

namespace grotto::kernels {
struct Mesh;
}

namespace grotto::editor {

struct SceneMesh {
  std::shared_ptr<const kernels::Mesh> mesh;  // shared with the cache, read-only
  std::vector<float> transforms;  // instances: 16 floats per instance (column-major); empty = once
};

struct SceneCurve {
  std::vector<glm::vec3> positions;  // the sampled curve, cm
  std::string node;  // the control-table node it is the curve of ("" for a displayed output)
};

struct Scene {
  std::vector<SceneMesh> meshes;
  std::vector<SceneCurve> curves;
  std::vector<glm::vec3> line_positions, line_colors;  // 2 positions per segment
  glm::vec3 bounds_min{0}, bounds_max{0};
  bool is_empty = true;
  std::size_t triangle_count = 0, instance_count = 0;
};

// The nodes whose outputs are shown: `display_node` if set, else the inputs of the graph's
// export nodes (outputs that are files), else the last node (topological order) with a
// drawable output. Export nodes stand for what feeds them.
std::vector<graph::Endpoint> displayed_outputs(const graph::Graph& graph,
                                               const std::string& display_node);

// Collects the drawable values of `outputs` (and the curves of every node in `curve_nodes`)
// from an evaluation result. Values of unknown types are skipped.
Scene build_scene(const graph::Graph& graph, const graph::EvalResult& result,
                  const std::vector<graph::Endpoint>& outputs,
                  const std::vector<std::string>& curve_nodes);

// Nodes with an editable control-point table: a kTable param with a kVec3 "position" column.
struct ControlTable {
  std::string node, param;
  int position_column = -1, tangent_column = -1;  // tangent: an optional kVec3 column, or -1
};
std::vector<ControlTable> control_tables(const graph::Graph& graph);

// dP/dt (cm per unit t) at each of `point_count` control points of a curve sampled at evenly
// spaced t per segment plus the last point, as Spline samples: the tangent leaving each point
// (arriving, for the last), differentiated from the samples of that segment alone (exact for a
// cubic segment sampled at least 3 times, up to float rounding). Empty when the sample count
// does not fit `point_count`.
std::vector<glm::vec3> knot_tangents(const std::vector<glm::vec3>& samples,
                                     std::size_t point_count);
// The tangents the last evaluation derived at the control points of each control table of
// `graph`, by node, from the curves of `scene`: what the inspector's "derived: set" seeds an
// explicit tangent with. A table whose row count no longer fits its curve is left out.
std::map<std::string, std::vector<graph::Vec3>> derived_tangents(const Scene& scene,
                                                                 const graph::Graph& graph);

}  // namespace grotto::editor
