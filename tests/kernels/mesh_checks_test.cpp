// One set of structural mesh checks for every kernel (nodes/kernels/mesh_checks.hpp).
#include "nodes/kernels/mesh_checks.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "nodes/kernels/boolean.hpp"
#include "nodes/kernels/noise.hpp"

namespace grotto::kernels {
namespace {

Mesh triangle() {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.indices = {0, 1, 2};
  return m;
}

TEST(MeshDefects, AWholeTriangleMeetsTheDefaults) {
  EXPECT_EQ(find_mesh_defect(triangle()), MeshDefect::kNone);
}

TEST(MeshDefects, EachDefectIsNamedInOrder) {
  Mesh empty;
  EXPECT_EQ(find_mesh_defect(empty), MeshDefect::kNoTriangles);
  MeshRequirements may_be_empty;
  may_be_empty.needs_triangles = false;
  EXPECT_EQ(find_mesh_defect(empty, may_be_empty), MeshDefect::kNone);

  Mesh partial = triangle();
  partial.indices.push_back(0);
  EXPECT_EQ(find_mesh_defect(partial), MeshDefect::kPartialTriangle);

  MeshRequirements two_vertices;
  two_vertices.max_vertex_count = 2;
  EXPECT_EQ(find_mesh_defect(triangle(), two_vertices), MeshDefect::kTooManyVertices);

  Mesh past = triangle();
  past.indices[2] = 3;
  EXPECT_EQ(find_mesh_defect(past), MeshDefect::kIndexPastVertices);

  Mesh nan = triangle();
  nan.positions[1].y = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(find_mesh_defect(nan), MeshDefect::kNonFinitePosition);
  nan.positions[1].y = std::numeric_limits<float>::infinity();
  EXPECT_EQ(find_mesh_defect(nan), MeshDefect::kNonFinitePosition);

  Mesh normals = triangle();
  normals.normals = {{0, 0, 1}};
  EXPECT_EQ(find_mesh_defect(normals), MeshDefect::kNormalCount);
  MeshRequirements needs_normals;
  needs_normals.needs_normals = true;
  EXPECT_EQ(find_mesh_defect(triangle(), needs_normals), MeshDefect::kNormalCount);

  Mesh uvs = triangle();
  uvs.uvs = {{0, 0}, {1, 0}};
  EXPECT_EQ(find_mesh_defect(uvs), MeshDefect::kNone);  // UVs only when asked
  MeshRequirements checks_uvs;
  checks_uvs.checks_uvs = true;
  EXPECT_EQ(find_mesh_defect(uvs, checks_uvs), MeshDefect::kUvCount);
}

TEST(MeshDefects, KernelsWordTheSameDefectForTheirUsers) {
  Mesh m = triangle();
  m.normals = {{0, 0, 1}, {0, 0, 1}};  // two normals for three vertices
  auto carved = subtract_meshes(m, triangle(), {});
  ASSERT_FALSE(carved.ok());
  EXPECT_EQ(carved.error().field, "solid");
  EXPECT_NE(carved.error().message.find("normal count"), std::string::npos)
      << carved.error().message;
  auto displaced = displace_mesh(m, NoiseParams{});
  ASSERT_FALSE(displaced.ok());
  EXPECT_EQ(displaced.error().field, "mesh");
  EXPECT_NE(displaced.error().message.find("2 normals for 3 vertices"), std::string::npos)
      << displaced.error().message;
}

}  // namespace
}  // namespace grotto::kernels
