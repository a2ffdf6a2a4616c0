// Plain geometry values that flow through Grotto's ports. Flat arrays, no behaviour.
// World space is glTF's: right-handed, +Y up, units are the paper's centimetres.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>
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
  // Optional, one per vertex: the cross-section of a sweep the vertex lies on (curve sample
  // index, 0 = first; end caps take their ring's index). Empty when the mesh was not swept.
  // Boolean uses it to confine its work to the spans where passages meet.
  std::vector<std::uint32_t> sections;

  std::size_t vertex_count() const { return positions.size(); }
  std::size_t triangle_count() const { return indices.size() / 3; }
};

// Placed copies of asset meshes (paper §3.4): what Scatter emits; exported as glTF nodes that
// share one mesh per asset. The per-instance arrays have one entry per instance.
struct Instances {
  std::vector<std::shared_ptr<const Mesh>> assets;  // the instanced meshes, shared read-only
  std::vector<std::string> asset_names;             // one per asset, for glTF mesh names
  std::vector<std::uint32_t> asset_index;           // per instance: index into assets
  std::vector<glm::mat4> transforms;                // per instance: asset space -> world, cm
  std::vector<std::uint8_t> categories;             // per instance: 0 floor, 1 ceiling (Scatter)
};

// Coloured line segments, e.g. Scatter's cast rays (paper Figure 4); exported as glTF LINES.
struct Lines {
  std::vector<glm::vec3> positions;  // 2 per segment (start, end), cm
  std::vector<glm::vec3> colors;     // one per position, linear RGB in [0, 1]
};

// An encoded glTF 2.0 binary (.glb) file, ready to be written to disk as-is.
struct GlbDocument {
  std::vector<std::uint8_t> bytes;  // the whole .glb: 12-byte header, JSON chunk, BIN chunk
};

// A picture (what Render emits): 8-bit sRGB pixels and the same picture encoded as a PNG file.
struct Image {
  int width = 0, height = 0;       // pixels
  std::vector<std::uint8_t> rgb;   // width * height * 3 bytes, row-major, top row first
  std::vector<std::uint8_t> png;   // the encoded .png file, ready to write as-is; empty if not
};

}  // namespace grotto::kernels
