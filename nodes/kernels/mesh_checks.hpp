// The structural checks every kernel makes on an input Mesh, written once: what the kernel
// requires (MeshRequirements) and the first way a mesh falls short of it (MeshDefect). Kernels
// word the message for their own users; the checks themselves are the same everywhere.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>

#include "nodes/kernels/types.hpp"

namespace grotto::kernels {

struct MeshRequirements {
  bool needs_triangles = true;  // at least one whole triangle
  bool needs_normals = false;  // one normal per vertex; otherwise none or one per vertex
  bool checks_uvs = false;  // UVs, when there are any, one per vertex
  std::size_t max_vertex_count = std::numeric_limits<std::uint32_t>::max();
};

enum class MeshDefect {
  kNone,
  kNoTriangles,  // no index at all, or no vertex (when triangles are needed)
  kPartialTriangle,  // an index count that is not a multiple of 3
  kTooManyVertices,  // more than max_vertex_count
  kIndexPastVertices,  // an index >= the vertex count
  kNonFinitePosition,  // a position with a NaN or infinite coordinate
  kNormalCount,  // normals neither one per vertex nor (when allowed) none
  kUvCount,  // UVs neither one per vertex nor none
};

// The first defect, checked in the order the enum lists them; kNone when the mesh meets them.
// Linear in the mesh size.
MeshDefect find_mesh_defect(const Mesh& mesh, const MeshRequirements& requirements = {});

}  // namespace grotto::kernels
