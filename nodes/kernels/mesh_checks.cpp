#include "nodes/kernels/mesh_checks.hpp"

#include "nodes/kernels/math.hpp"

namespace grotto::kernels {

MeshDefect find_mesh_defect(const Mesh& mesh, const MeshRequirements& r) {
  const std::size_t n = mesh.positions.size();
  if (r.needs_triangles && (mesh.indices.size() < 3 || n == 0)) return MeshDefect::kNoTriangles;
  if (mesh.indices.size() % 3 != 0) return MeshDefect::kPartialTriangle;
  if (n > r.max_vertex_count) return MeshDefect::kTooManyVertices;
  for (const std::uint32_t i : mesh.indices)
    if (i >= n) return MeshDefect::kIndexPastVertices;
  for (const glm::vec3& p : mesh.positions)
    if (!is_finite(p)) return MeshDefect::kNonFinitePosition;
  if (mesh.normals.size() != n && (r.needs_normals || !mesh.normals.empty()))
    return MeshDefect::kNormalCount;
  if (r.checks_uvs && !mesh.uvs.empty() && mesh.uvs.size() != n) return MeshDefect::kUvCount;
  return MeshDefect::kNone;
}

}  // namespace grotto::kernels
