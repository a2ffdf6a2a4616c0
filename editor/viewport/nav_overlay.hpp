// The navigation overlay (issue 15). With the viewport's "navmesh" toggle on, the editor
// evaluates a copy of the graph with a Navigation node added, wired as `grotto check` wires it
// (the cave mesh and instances going into the export node, every Spline's curve), and the
// viewport draws that node's navmesh (its triangle edges), its paths, and a marker where the
// walk is blocked, over the rendered picture (always visible, even through the cave's walls).
// The document is never changed. Like scene.cpp, this adapter reads port values (Mesh, Lines,
// and the NavReport through its JSON form); it calls no kernel.
#pragma once

#include <imgui.h>

#include <memory>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "editor/viewport/camera.hpp"
#include "graph/evaluator.hpp"
#include "graph/graph.hpp"

namespace grotto::editor {

struct NavProbe {
  std::shared_ptr<const graph::Graph> graph;  // the copy with the Navigation node, or the input
  std::string node;  // the added node's id; "" when the graph cannot be checked
  std::string problem;  // why not (no export node, nothing into its mesh, no Spline)
};

// `graph` with a Navigation node (id "navigation_overlay", or with a suffix if taken) added.
NavProbe with_nav_probe(const std::shared_ptr<const graph::Graph>& graph);

struct NavOverlay {
  bool has_result = false;  // the node ran (or failed) in the evaluation
  std::string error;  // the node failed: its message
  std::vector<glm::vec3> edges;  // the navmesh's triangle edges, each once: 2 points each, cm
  std::vector<glm::vec3> path_positions, path_colors;  // the node's path Lines, 2 per segment
  bool is_passable = false;
  bool is_blocked = false;
  glm::vec3 blocked_position{0};  // on the passage axis, cm
  double blocked_arc_cm = 0;  // along the blocked spline
  double clearance_min_cm = 0;
  std::string summary;  // one line for the toolbar, e.g. "passable, narrowest clearance 46 cm"
};

// The overlay of `node`'s outputs in `result`; has_result is false when it did not run.
NavOverlay build_nav_overlay(const graph::Graph& graph, const graph::EvalResult& result,
                             const std::string& node);

// Draws the overlay into `dl` over the viewport picture at `origin`, `size` pixels: navmesh
// edges (cyan), paths (green complete, red partial), and a red ring labelled "blocked".
void draw_nav_overlay(ImDrawList* dl, const Camera& camera, ImVec2 origin, ImVec2 size,
                      const NavOverlay& overlay);

}  // namespace grotto::editor
