// Shared mesh checkers for tests in every folder. Predicates return a ::testing::AssertionResult
// whose message says what failed and where, so EXPECT_TRUE(is_closed_manifold(mesh)) explains
// itself.
#pragma once

#include <gtest/gtest.h>

#include <glm/vec3.hpp>

#include "nodes/kernels/types.hpp"

namespace grotto::tests {

// Index count a multiple of 3, every index in range, normals and uvs empty or one per vertex.
::testing::AssertionResult is_well_formed(const kernels::Mesh& mesh);

// After welding bit-identical positions (+0 == -0), every undirected edge is used by exactly two
// triangles, once in each direction (so the orientation is consistent), and no triangle has two
// corners at one position. Implies is_well_formed.
::testing::AssertionResult is_closed_manifold(const kernels::Mesh& mesh);

// Every position, normal and uv is finite.
::testing::AssertionResult all_finite(const kernels::Mesh& mesh);

// Every normal has length 1 within `tolerance`.
::testing::AssertionResult normals_are_unit(const kernels::Mesh& mesh, double tolerance = 1e-4);

// Success (true) when some triangle has two corners at one position or an area at most
// `relative_area` times its longest edge squared; the message names the first one. Use as
// EXPECT_FALSE(has_degenerate_triangles(mesh)).
::testing::AssertionResult has_degenerate_triangles(const kernels::Mesh& mesh,
                                                    double relative_area = 1e-7);

// Volume enclosed by the triangles (divergence theorem, in double), cm^3: positive for a closed
// mesh whose faces wind counter-clockwise seen from outside.
double signed_volume(const kernels::Mesh& mesh);

struct Bounds {
  glm::dvec3 min{0.0};
  glm::dvec3 max{0.0};
  glm::dvec3 size() const { return max - min; }
};
// Axis-aligned bounds of the positions; both corners 0 for an empty mesh.
Bounds bounds(const kernels::Mesh& mesh);

}  // namespace grotto::tests
