// Boolean, stage 1 (docs/boolean.md, steps 1-3): both inputs on one set of welded positions, the
// checks on plain triangle arrays that run on every triangle (no Surface_mesh: CGAL's soup
// conversion costs more than the localised carving itself), and the exact intersection marks.
// Only EPICK's predicates are used here; Surface_mesh and PMP stay in boolean.cpp.
// Internal to the Boolean kernel (nodes/kernels/boolean.hpp is its interface); declared here so
// that its stages can be read and tested on their own.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <glm/vec3.hpp>

#include "nodes/kernels/mesh_checks.hpp"
#include "nodes/kernels/overlap.hpp"
#include "nodes/kernels/result.hpp"
#include "nodes/kernels/topology.hpp"
#include "nodes/kernels/types.hpp"
#include "nodes/kernels/weld.hpp"

namespace grotto::kernels::boolean_stages {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Tri = Triangle;  // nodes/kernels/topology.hpp

// ---- Input arrays -------------------------------------------------------------------------

// The defect in the words of this kernel's messages ("it has no triangles"), or "" for none.
const char* defect_text(MeshDefect d);

// kInvalidInput naming `port`: "The <port> mesh cannot be carved: <problem>. Connect ...".
KernelError input_error(const char* port, const std::string& problem);

// The basic checks that come before welding: triangles, indices in range, finite positions,
// normal and UV counts.
std::optional<KernelError> check_arrays(const Mesh& m, const char* port);

// ---- Both inputs on one set of welded positions ------------------------------------------

// solid - cut = (solid + cut) - cut. Where a cut triangle is the solid's triangle reversed (the
// tunnel wall and the tube's inner wall, bit for bit after Noise), the pair cancels in the sum:
// it adds nothing to the winding number. What is left is the outer hull (outer wall, annular
// caps, the cut's end discs), which meets the cut only at real crossings and at the discs, so
// CGAL no longer corefines thousands of coplanar pairs.
struct Combined {
  std::vector<glm::vec3> positions;  // the solid's vertices, then the cut's
  Weld weld;  // over `positions`
  std::uint32_t cut_base = 0;  // index of the cut's first vertex in `positions`
  std::vector<glm::vec3> group_position;  // per weld group
  std::vector<std::int64_t> partner;  // per cut triangle: the solid triangle it cancels, or -1
  std::vector<bool> solid_gone;  // per solid triangle: cancelled by a cut triangle
  std::size_t cancelled = 0;

  Tri corners(const Mesh& m, std::size_t t, bool is_cut) const {
    const std::uint32_t base = is_cut ? cut_base : 0;
    return Tri{weld.group[base + m.indices[3 * t]], weld.group[base + m.indices[3 * t + 1]],
               weld.group[base + m.indices[3 * t + 2]]};
  }
};

// Welds both meshes' positions together and finds the cut triangles that cancel a solid one.
Combined combine(const Mesh& solid, const Mesh& cut);

// ---- Checks on plain triangle arrays -----------------------------------------------------

// CGAL::orientation(p, q, r, s) for several points s against one plane (p, q, r), exact, with
// the plane's cross product computed once: a semi-static filter (the sign of (q - p) x (r - p)
// . (s - p) in doubles, trusted only beyond a bound on its rounding error) decides almost
// every point; the others, such as points on the plane, go to CGAL's exact predicate.
class PlaneSide {
 public:
  PlaneSide(const Point& p, const Point& q, const Point& r);
  CGAL::Orientation of(const Point& s) const;

 private:
  const Point& p_;
  const Point& q_;
  const Point& r_;
  double nx_, ny_, nz_;  // (q - p) x (r - p), rounded
  double max_x_, max_y_, max_z_;  // the largest |q - p|, |r - p| per axis, rounded
};

// Whether triangles a and b (on one point array; shared corners are shared indices) intersect
// anywhere but in the corners they share. Exact predicates.
bool do_triangles_intersect(const std::vector<Point>& p, const Tri& a, const Tri& b);

// Whether the triangles `around[0..count)` (indices into `triangles`: all those with corner v)
// form one fan around v that a projection along a coordinate axis maps one-to-one: a single
// cycle of counter-clockwise sectors, each turning the same way under half a turn, closing after
// one turn (exact predicates). Any two of them then meet only in v and the edges they share, so
// do_triangles_intersect is false for every pair of them. False also past
// kMostUmbrellaTriangles triangles (the pair tests then decide).
constexpr std::size_t kMostUmbrellaTriangles = 24;
bool is_simple_umbrella(const std::vector<Point>& p, const std::vector<Tri>& triangles,
                        std::uint32_t v, const std::uint32_t* around, std::size_t count);

// Marks every triangle that intersects another (do_triangles_intersect) and returns how many
// were marked. When `among` is given, only pairs with at least one triangle in it are tested;
// with `partners` as well, only pairs of a triangle in `among` and one in `partners`.
// The broad phase is nodes/kernels/overlap.hpp's, on all cores; the marks do not depend on the
// schedule. Throws std::runtime_error when the broad phase cannot run.
std::size_t mark_intersecting(const std::vector<Point>& points, const std::vector<Tri>& triangles,
                              const std::vector<bool>* among, std::vector<bool>& marks,
                              const std::vector<bool>* partners = nullptr);
// The same over all pairs, after the broad phase's `preview` (nodes/kernels/overlap.hpp) on the
// same grid; nothing (and no marks) when the preview stopped it.
std::optional<std::size_t> mark_intersecting(const std::vector<Point>& points,
                                             const std::vector<Tri>& triangles,
                                             const Preview& preview, std::vector<bool>& marks);

// One input on the combined weld: a closed, consistently oriented, outward 2-manifold without
// degenerate triangles; otherwise kInvalidInput naming `port`.
std::optional<KernelError> validate(const Mesh& m, const Combined& c, bool is_cut,
                                    const char* port);

// ---- Predicted work ------------------------------------------------------------------------

// Above this mean number of touching boxes per triangle the carve is refused before CGAL runs:
// a swept cave's triangle touches 10 to 60 others.
constexpr double kMaxMeanOverlaps = 80;

// The sample behind the overlap estimate, over two parts of a list of boxes (the solid's and
// the cut's, sampled apart: a cut shredded by noise is a small part of the triangles, and would
// vanish in one mean over both). Each part's sample is kOverlapRuns runs of consecutive members,
// evenly spread, at most kOverlapSample boxes: a mesh's neighbouring triangles are mostly
// neighbours in its list too (a sweep's are ring by ring), so the sample touches few grid
// cells, and the collision sorts and sweeps only what is in them (every k-th triangle alone
// touched most of the cave's cells: 2.2 of the paper cave's 36 ms on one core).
constexpr std::size_t kOverlapSample = 256;
constexpr std::size_t kOverlapRuns = 8;
class OverlapSample {
 public:
  // part_of(i): 0 or 1, the part box i belongs to; anything else, neither.
  OverlapSample(std::size_t box_count, const std::function<int(std::size_t)>& part_of);
  // The sampled boxes, ascending (for_each_overlapping_pair's `among`, or a Preview's sample).
  const std::vector<std::uint32_t>& boxes() const { return boxes_; }
  // Counts the broad phase's pairs of sampled boxes (a PairBatch; thread-safe).
  void count(const BoxPair* pairs, std::size_t n);
  // The larger of the two parts' mean number of boxes a sampled box touches.
  double mean() const;

 private:
  std::vector<std::uint32_t> boxes_;
  std::vector<std::int8_t> part_of_;  // -1: not sampled
  std::size_t sampled_[2] = {0, 0};
  std::atomic<std::uint64_t> touching_[2] = {0, 0};
};

// The mean number of other boxes a sampled triangle's box touches, over the solid's
// uncancelled triangles and the cut's (each sampled apart, the larger mean returned). Linear
// in the triangle count for any geometry.
double estimate_overlaps(const Mesh& solid, const Mesh& cut, const Combined& combined);

}  // namespace grotto::kernels::boolean_stages
