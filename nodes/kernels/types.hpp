// Plain geometry values that flow through Grotto's ports. Flat arrays, no behaviour.
// World space is glTF's: right-handed, +Y up, units are the paper's centimetres.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace grotto::kernels {

// Oriented samples along a curve (paper §3.1): what Spline emits and Sweep consumes.
// All arrays have the same length, one entry per sample, in curve order.
struct Curve {
  std::vector<glm::vec3> positions;  // world position of each sample, cm
  std::vector<glm::quat> rotations;  // unit quaternion, local -> world; local +Z is the tangent,
                                     // local +X the normal, local +Y the binormal (an RMF frame)
  std::vector<float> scales;         // radius scale (1 = nominal profile radius), > 0
  std::vector<float> arc_lengths;    // cumulative chord length from the first sample, cm
};

// Indexed triangle mesh. Seam and crease vertices are duplicated (one vertex per distinct
// normal/UV); a mesh is "closed" when welding vertices with bit-identical positions gives a
// closed 2-manifold. Solids have outward-facing normals and counter-clockwise front faces.
struct Mesh {
  std::vector<glm::vec3> positions;     // one per vertex, cm
  std::vector<glm::vec3> normals;       // one per vertex, unit length; empty if not computed
  std::vector<glm::vec2> uvs;           // one per vertex, texture repeats; empty if none
  std::vector<std::uint32_t> indices;   // 3 per triangle, counter-clockwise seen from the front

  std::size_t vertex_count() const { return positions.size(); }
  std::size_t triangle_count() const { return indices.size() / 3; }
};

// An encoded glTF 2.0 binary (.glb) file, ready to be written to disk as-is.
struct GlbDocument {
  std::vector<std::uint8_t> bytes;  // the whole .glb: 12-byte header, JSON chunk, BIN chunk
};

}  // namespace grotto::kernels
