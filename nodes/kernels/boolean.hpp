// Boolean difference of closed meshes that may intersect themselves (paper §3.2, "Apply
// Intersections"), plus the CGAL-predicate checks that tests and the node use on its output.
// CGAL is used only inside boolean.cpp; this header exposes plain Mesh values.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include <glm/vec3.hpp>

#include "nodes/kernels/result.hpp"
#include "nodes/kernels/types.hpp"

namespace grotto::kernels {

struct BooleanParams {
  // Connected pieces of the result whose surface area is below this are removed, cm^2, >= 0.
  // Area rather than volume because a cavity piece and a floating piece are both closed
  // surfaces: area needs no orientation and is what a player sees.
  double min_fragment = 1e4;
  // Refuse (kTooLarge) before any work when solid + cut have more triangles than this, and fail
  // cleanly when the refined meshes grow past 4x this.
  std::size_t max_triangle_count = std::size_t{1} << 22;
  // Check that rounding the double-precision result to float32 (the Mesh and glTF type) keeps it
  // free of self-intersections and flat triangles; a failure is an error (kFailed, "solid") with
  // the counts in its message. Off: not checked (the stats stay 0).
  bool check_rounding = true;
  // Carve only the spans of cross-sections where triangles intersect (needs Mesh::sections on
  // both inputs and a cut that cancels against the solid, as Sweep + Noise give); the rest of
  // the solid is copied unchanged. When it does not apply, the whole meshes are carved. Off:
  // always carve the whole meshes (slower; the reference the tests compare against).
  bool is_localised = true;
  // On the localised route, unite the spans of a cluster one by one by corefinement before the
  // difference, instead of autorefining the cluster as one mesh, wherever each span is free of
  // self-intersections (several times cheaper). Off: always autorefine (the reference).
  bool is_united_by_span = true;
  // Where the cut lies inside the solid without touching it (each tunnel span inside its own
  // hull, as where spans carve a crossing: the carving is in the unions), take the difference
  // as the solid with the cut's faces added reversed, after exact checks that it is so, instead
  // of CGAL's corefinement, which tests the two walls of each tube against each other at every
  // face. Off: always CGAL's difference (the reference; the same result).
  bool subtracts_nested_directly = true;
  // Refuse, before any CGAL work, crossings farther than this from the origin on an axis (cm;
  // 0: no limit). Past 2^21 cm (21 km) float32 steps reach 0.25 cm, coarser than carved walls
  // can be rounded to the float32 Mesh without moving them visibly.
  double max_crossing_distance = 2097152;
  // The whole meshes (or one cluster of crossings) go through CGAL only up to this many
  // triangles (solid + cut, ~20 us each, several times that where they intersect);
  // larger inputs that cannot be carved span by span fail with a message instead of running
  // for minutes.
  std::size_t max_global_triangle_count = 60000;
  // Polled between steps and inside CGAL's corefinement; returning true stops the kernel with
  // kFailed ("cancelled"). May be empty.
  std::function<bool()> is_cancelled;
  // Receives the fraction done, 0..1, from the calling thread. May be empty.
  std::function<void(double)> report_progress;
};

struct BooleanStats {
  std::size_t cancelled_face_pairs = 0;  // cut triangles equal to a solid triangle reversed
  std::size_t solid_self_intersections =
      0;  // intersections CGAL resolved in the solid (triangle pairs, or points where spans met)
  std::size_t cut_self_intersections = 0;  // ... in the cut
  std::size_t component_count = 0;  // connected surfaces in the output
  std::size_t removed_fragment_count = 0;  // pieces dropped by min_fragment
  double removed_fragment_area = 0;  // their total area, cm^2
  std::size_t rounding_self_intersections = 0;  // triangles intersecting another after rounding
  std::size_t rounding_degenerate_count = 0;  // triangles made collinear by that rounding
  std::size_t snapped_edges = 0;  // sliver edges (< 0.1 mm) collapsed so rounding stays clean
  std::size_t widely_snapped_clusters = 0;  // clusters that rounded cleanly only with the
                                            // widening snaps (docs/boolean.md, step 8)
  std::size_t localised_spans = 0;  // spans carved on their own; 0: carved globally
  std::size_t carved_clusters = 0;  // groups of spans carved independently, in parallel
  std::size_t united_clusters = 0;  // of which united span by span (is_united_by_span)
  std::size_t nested_differences = 0;  // differences taken directly (subtracts_nested_directly)
  std::size_t carved_input_triangles = 0;  // triangles that went through CGAL (with caps)
  std::size_t copied_triangles = 0;  // solid triangles copied unchanged
  std::size_t lifted_vertices = 0;  // cut vertices moved off a patch it shares with the hull
  // Where the wall time went, ms (not part of any output; benchmarks and --stats read them).
  struct Timings {
    double check_ms = 0;  // weld, cancellation, input validation, overlap estimate
    double broad_phase_ms = 0;  // localised route: every triangle tested for intersections
    double localise_ms = 0;  // spans, caps, clusters
    double carve_ms = 0;  // CGAL (all clusters, or the whole meshes)
    double finish_ms = 0;  // weld, rounding check, fragments, output mesh
  } timings;
};

struct BooleanResult {
  Mesh mesh;  // closed, 2-manifold after welding, outward oriented, normals + UVs per vertex
  BooleanStats stats;
};

// solid minus cut, where either may intersect itself (the normal case for a tube whose spline
// crosses itself, or several merged tubes): each is first replaced by its self-union
// (autorefinement, then removal of the faces inside), then the cut is subtracted. Exact
// predicates, double-precision constructions (CGAL EPICK).
// Faces of the result that come from the cut are reversed (they face the passage); every new
// face keeps the normals and UVs of the input triangle it lies on, interpolated at its corners,
// with cut normals negated. Vertices are duplicated where normals or UVs differ (seams, rims).
// Preconditions on both inputs (checked, kInvalidInput naming "solid" or "cut"): non-empty,
// well-formed indices, finite positions, closed and 2-manifold after welding bit-identical
// positions, outward oriented, no degenerate triangle. Normals and UVs are optional (empty or
// one per vertex); missing ones become face normals and zero UVs.
// Errors: kInvalidInput (as above, or "min_fragment"); kTooLarge ("solid" for
// max_triangle_count); kFailed when CGAL cannot repair the self-intersections, the difference
// is empty after fragment removal, the result fails its own checks, or on cancellation.
// Cost: about linear in triangle count for CGAL's refinement (~10 us per triangle on one core),
// single-threaded.
KernelResult<BooleanResult> subtract_meshes(const Mesh& solid, const Mesh& cut,
                                            const BooleanParams& params);

// Several meshes as one (the Merge node), in the given order: vertices and triangles appended,
// indices offset. Normals and UVs are kept when every input has them; missing UVs become (0, 0);
// sections are kept when every input has them (each tube stays its own connected piece).
// Overlapping pieces are fine: subtract_meshes resolves them. Errors: kInvalidInput ("meshes")
// for no input, or some inputs with normals and some without; kTooLarge ("meshes") past 2^32
// vertices or max_triangle_count triangles.
KernelResult<Mesh> concatenate_meshes(const std::vector<const Mesh*>& meshes,
                                      std::size_t max_triangle_count = std::size_t{1} << 26);

// What CGAL's own predicates say about a mesh, after welding bit-identical positions.
struct MeshDiagnosis {
  bool is_polygon_mesh = false;  // the triangles form an oriented 2-manifold (maybe open)
  bool is_closed = false;  // and no border edges
  bool is_valid = false;  // CGAL::is_valid_polygon_mesh
  bool has_self_intersections = true;
  bool is_outward_oriented = false;  // every component: CGAL::is_outward_oriented
  std::size_t degenerate_face_count = 0;
  std::size_t component_count = 0;
  double volume = 0;  // CGAL::Polygon_mesh_processing::volume, cm^3 (only when closed)
  double area = 0;  // cm^2
};
MeshDiagnosis diagnose_mesh(const Mesh& mesh);

// The triangles a self-intersection test marks: flat ones (collinear corners), and those that
// meet another triangle anywhere but in the corners they share; after welding bit-identical
// positions, by triangle index. `grotto` is the Boolean's own test (the grid broad phase and
// exact predicates, on all cores), which it runs on every carved cluster; `cgal` is what
// PMP::self_intersections reports, which it replaced. They must agree. Both empty when the
// triangles do not form an oriented 2-manifold.
struct SelfIntersectionMarks {
  std::vector<bool> grotto, cgal;
};
SelfIntersectionMarks mark_self_intersections(const Mesh& mesh);

// For each point: +1 strictly inside the closed mesh, -1 strictly outside, 0 on the surface
// (CGAL::Side_of_triangle_mesh). Precondition: diagnose_mesh(mesh).is_closed; otherwise every
// entry is 0.
std::vector<int> classify_points(const Mesh& mesh, const std::vector<glm::dvec3>& points);

// For each segment (points[2k], points[2k+1]): whether it touches the mesh surface.
std::vector<bool> segments_hit_surface(const Mesh& mesh, const std::vector<glm::dvec3>& points);

}  // namespace grotto::kernels
