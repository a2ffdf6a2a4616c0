// Boolean, last stage (docs/boolean.md, "Output"): the result mesh from what CGAL carved (as
// corners with interpolated normals and UVs) and the solid triangles copied unchanged, checked
// as a consumer reads it (float32, bit-identical positions welded), small fragments removed, in
// a canonical order. Plain arrays and EPICK's predicates only: Surface_mesh stays in
// boolean.cpp. Internal to the Boolean kernel (nodes/kernels/boolean.hpp is its interface).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <CGAL/Bbox_3.h>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "nodes/kernels/boolean.hpp"
#include "nodes/kernels/boolean/checks.hpp"
#include "nodes/kernels/result.hpp"
#include "nodes/kernels/types.hpp"

namespace grotto::kernels::boolean_stages {

struct Attributes {
  glm::vec3 normal{0.0f};
  glm::vec2 uv{0.0f};
};

// Barycentric interpolation of the input triangle's attributes at p (projected on its plane).
// At a corner of the triangle: that vertex's own attributes, bit for bit. The normal is negated
// when `is_reversed`; without normals (or where they cancel) it is the face normal.
Attributes interpolate(const Mesh& m, std::size_t triangle, const Point& p, bool is_reversed);

// An output corner as bits: position xyz, normal xyz, uv (-0 stored as +0), so that equal
// corners compare equal and sort the same on every run.
using Corner = std::array<std::uint32_t, 8>;
using CornerTriangle = std::array<Corner, 3>;
Corner make_corner(const glm::vec3& p, const Attributes& a);
// A position's bits (as a Corner's first three).
std::array<std::uint32_t, 3> position_bits(const glm::vec3& p);

// What the output is made of: triangles CGAL made, as corners, and solid triangles copied as
// they are (by index).
struct Pieces {
  std::vector<CornerTriangle> carved;
  std::vector<std::uint32_t> copied;
  std::vector<std::uint32_t> seam;  // weld groups where carved and copied triangles meet
};

// "(x, y, z) cm": the centre of a bounding box, rounded to whole cm, for messages.
std::string centre_text(const CGAL::Bbox_3& box);

// The float32 mesh as a consumer sees it (bit-identical positions welded) is checked to be a
// closed 2-manifold, and around the carved triangles (the copied ones are input triangles,
// already checked) free of intersections and flat triangles created by rounding (when
// params.check_rounding). Then connected pieces (triangles sharing an edge) below min_fragment
// are removed, carved triangles are put in a canonical order (each rotated to its smallest
// corner, then sorted: CGAL's face order can change from run to run for the same geometry)
// ahead of the copied ones in input order, and vertices are numbered by first use. Adds its
// time to stats.timings.finish_ms. Errors: kFailed, with the place of the problem.
KernelResult<BooleanResult> finish(Pieces pieces, const Mesh& solid, const Combined& c,
                                   bool has_uvs, const BooleanParams& params, BooleanStats stats);

}  // namespace grotto::kernels::boolean_stages
