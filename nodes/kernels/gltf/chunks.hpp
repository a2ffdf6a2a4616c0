// Spatial chunks for the glTF writer: a mesh cut along a grid of cubes, each piece with its own
// origin and positions relative to it, so that float32 positions in the file stay precise far
// from the world origin (docs/scaling.md). Plain data, no tinygltf.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "nodes/kernels/result.hpp"
#include "nodes/kernels/types.hpp"

namespace grotto::kernels::gltf {

struct MeshChunk {
  std::array<std::int64_t, 3> cell{};  // grid cell (i, j, k): covers [i, i + 1) * size on x, ...
  // World position of the cell's corner nearest the world origin, cm (0 on an axis where the
  // cell index is 0 or -1).
  glm::dvec3 origin{0.0};
  Mesh mesh;  // the cell's triangles; positions relative to `origin`, cm; normals, UVs kept
};

// The chunk size a mesh is written with, in cm: `requested` when > 0; when 0 (automatic),
// kAutoChunkSizeCm if some vertex lies kAutoChunkFromCm or farther from the origin along an
// axis, else 0, meaning one node at the origin (the file is then what it was before chunks).
// `requested` is >= 0 and positions are finite.
double resolve_chunk_size(const Mesh& mesh, double requested);

// Cuts `mesh` along a grid of cubes of `size` cm (> 0). Each triangle goes to the cell holding
// its centroid (computed in double); a vertex used by triangles of several cells is copied into
// each. Chunks are in cell order (i, then j, then k, ascending); within a chunk, triangles keep
// their input order and vertices come in order of first use. Every position is converted once:
// local = float(world - origin). When `size` is a power of two this is exact for any float
// input whose triangles stick out of their cell by less than a cell: reading back
// origin + local gives the input's bits, so copies of a vertex in two chunks still weld.
// `sections` are not kept (the file does not store them).
// Precondition: finite positions, indices in range. Errors: kInvalidInput ("chunk_size") when
// the size is so small against the mesh's extent that cell indices would exceed 2^40.
KernelResult<std::vector<MeshChunk>> split_into_chunks(const Mesh& mesh, double size);

}  // namespace grotto::kernels::gltf
