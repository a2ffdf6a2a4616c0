#include "nodes/kernels/gltf/chunks.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>

#include "graph/format.hpp"
#include "nodes/kernels/gltf.hpp"

namespace grotto::kernels::gltf {
namespace {

// Beyond this many cells from the origin along an axis, a cell index is refused: it keeps the
// index and its centre (index + 0.5) * size exact in double and in the JSON.
constexpr double kMaxCellIndex = 1099511627776.0;  // 2^40
constexpr std::uint32_t kUnused = std::numeric_limits<std::uint32_t>::max();

using Cell = std::array<std::int64_t, 3>;

}  // namespace

double resolve_chunk_size(const Mesh& mesh, double requested) {
  if (requested > 0.0) return requested;
  for (const glm::vec3& p : mesh.positions) {
    if (std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)}) >= kAutoChunkFromCm) {
      return kAutoChunkSizeCm;
    }
  }
  return 0.0;
}

KernelResult<std::vector<MeshChunk>> split_into_chunks(const Mesh& mesh, double size) {
  double extent = 0.0;
  for (const glm::vec3& p : mesh.positions) {
    extent =
        std::max({extent, std::abs(double{p.x}), std::abs(double{p.y}), std::abs(double{p.z})});
  }
  if (!(size > 0.0) || !std::isfinite(size) || extent / size > kMaxCellIndex) {
    return invalid_input("chunk_size", "The mesh reaches " + graph::format_number(extent) +
                                           " cm from the origin, more than 2^40 chunks of " +
                                           graph::format_number(size) +
                                           " cm; move it nearer the origin or use larger chunks.");
  }
  // The triangles of each cell, in input order; a map keeps the cells in ascending order. A
  // cave has few cells and long runs of triangles in one, so the last cell is tried first.
  std::map<Cell, std::vector<std::uint32_t>> triangles_of;
  std::vector<std::uint32_t>* last = nullptr;
  Cell last_cell{};
  const std::size_t triangle_count = mesh.indices.size() / 3;
  for (std::size_t t = 0; t < triangle_count; ++t) {
    glm::dvec3 centroid(0.0);
    for (std::size_t c = 0; c < 3; ++c) {
      centroid += glm::dvec3(mesh.positions[mesh.indices[3 * t + c]]);
    }
    centroid /= 3.0;
    Cell cell;
    for (std::size_t a = 0; a < 3; ++a) {
      cell[a] =
          static_cast<std::int64_t>(std::floor(centroid[static_cast<glm::length_t>(a)] / size));
    }
    if (!last || cell != last_cell) {
      last = &triangles_of[cell];
      last_cell = cell;
    }
    last->push_back(static_cast<std::uint32_t>(t));
  }

  const bool has_normals = !mesh.normals.empty();
  const bool has_uvs = !mesh.uvs.empty();
  std::vector<std::uint32_t> local_index(mesh.positions.size(), kUnused);
  std::vector<std::uint32_t> used;  // vertices given a local index in the current chunk
  std::vector<MeshChunk> chunks;
  chunks.reserve(triangles_of.size());
  for (const auto& [cell, triangles] : triangles_of) {
    MeshChunk chunk;
    chunk.cell = cell;
    for (std::size_t a = 0; a < 3; ++a) {
      // The cell's corner nearest the world origin: cells 0 and -1 keep positions as they are.
      const std::int64_t corner = cell[a] < 0 ? cell[a] + 1 : cell[a];
      chunk.origin[static_cast<glm::length_t>(a)] = static_cast<double>(corner) * size;
    }
    Mesh& out = chunk.mesh;
    out.indices.reserve(3 * triangles.size());
    for (const std::uint32_t t : triangles) {
      for (std::size_t c = 0; c < 3; ++c) {
        const std::uint32_t v = mesh.indices[3 * std::size_t{t} + c];
        if (local_index[v] == kUnused) {
          local_index[v] = static_cast<std::uint32_t>(out.positions.size());
          used.push_back(v);
          out.positions.push_back(glm::vec3(glm::dvec3(mesh.positions[v]) - chunk.origin));
          if (has_normals) out.normals.push_back(mesh.normals[v]);
          if (has_uvs) out.uvs.push_back(mesh.uvs[v]);
        }
        out.indices.push_back(local_index[v]);
      }
    }
    for (const std::uint32_t v : used) local_index[v] = kUnused;
    used.clear();
    chunks.push_back(std::move(chunk));
  }
  return chunks;
}

}  // namespace grotto::kernels::gltf
