// The one translation unit that includes CGAL (STYLE.md §1, §11). Conversion from Mesh to CGAL's
// Surface_mesh and back happens here and nowhere else.
#include "nodes/kernels/boolean.hpp"

#include "graph/format.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <exception>
#include <limits>
#include <map>
#include <new>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/parallel_sort.h>
#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Cartesian_converter.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/shape_predicates.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>

#include "nodes/kernels/boolean/assemble.hpp"
#include "nodes/kernels/boolean/checks.hpp"
#include "nodes/kernels/boolean/localise.hpp"
#include "nodes/kernels/math.hpp"
#include "nodes/kernels/mesh_checks.hpp"
#include "nodes/kernels/overlap.hpp"
#include "nodes/kernels/union_find.hpp"
#include "nodes/kernels/weld.hpp"

namespace grotto::kernels {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using namespace boolean_stages;  // K, Point, Tri, Combined, the checks, Soup, the spans
using SurfaceMesh = CGAL::Surface_mesh<Point>;
using FaceIndex = SurfaceMesh::Face_index;
using VertexIndex = SurfaceMesh::Vertex_index;
// Per face: the input triangle it lies on, as 4 * triangle + 2 * is_from_cut + is_reversed
// (is_reversed: the face winds opposite to its source triangle, so its normal is negated).
using OriginMap = SurfaceMesh::Property_map<FaceIndex, std::int64_t>;
constexpr std::int64_t kUnknownOrigin = -1;
// Milliseconds since the last call (or construction), for BooleanStats::timings.
class Lap {
 public:
  double next() {
    const auto now = std::chrono::steady_clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - last_).count();
    last_ = now;
    return ms;
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

std::int64_t make_origin(std::size_t triangle, bool is_from_cut) {
  return 4 * static_cast<std::int64_t>(triangle) + (is_from_cut ? 2 : 0);
}

struct Cancelled {};

// ---- Mesh -> Surface_mesh ----------------------------------------------------------------

struct Converted {
  SurfaceMesh mesh;
  std::string problem;  // empty on success; a sentence otherwise
};

// Welds bit-identical positions and builds a Surface_mesh whose face i is triangle i.
Converted to_surface_mesh(const Mesh& m) {
  Converted out;
  MeshRequirements needs;
  needs.needs_triangles = false;
  if (const MeshDefect d = find_mesh_defect(m, needs); d != MeshDefect::kNone) {
    out.problem = defect_text(d);
    return out;
  }
  const Weld weld = weld_identical_positions(m.positions);
  std::vector<Point> points(weld.group_count);
  for (std::size_t v = 0; v < m.positions.size(); ++v) {
    const glm::vec3& p = m.positions[v];
    points[weld.group[v]] = Point(p.x, p.y, p.z);
  }
  std::vector<std::array<std::size_t, 3>> triangles(m.triangle_count());
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) triangles[t][k] = weld.group[m.indices[3 * t + k]];
    if (triangles[t][0] == triangles[t][1] || triangles[t][1] == triangles[t][2] ||
        triangles[t][0] == triangles[t][2]) {
      out.problem = "triangle " + std::to_string(t) + " has two corners at one position";
      return out;
    }
  }
  if (!PMP::is_polygon_soup_a_polygon_mesh(triangles)) {
    out.problem =
        "it is not a consistently oriented 2-manifold (an edge is shared by more than "
        "two triangles, or two triangles disagree on their winding)";
    return out;
  }
  PMP::polygon_soup_to_polygon_mesh(points, triangles, out.mesh);
  if (out.mesh.number_of_faces() != triangles.size()) {
    out.problem = "it could not be converted triangle for triangle";
  }
  return out;
}

// ---- Origin tracking through CGAL's refinement ----------------------------------------------

struct TrackingState {
  std::vector<std::pair<const SurfaceMesh*, OriginMap>> maps;
  std::int64_t current = kUnknownOrigin;
  const BooleanParams* params = nullptr;
  std::size_t face_budget = 0;
  std::size_t created = 0;
  bool is_copy_reversed = true;  // a difference copies the cut's faces reversed; a union does not
  std::size_t intersection_points = 0;

  OriginMap& map_of(const SurfaceMesh& m) {
    for (auto& [mesh, map] : maps)
      if (mesh == &m) return map;
    assert(false && "TrackingState: mesh without an origin map");
    return maps.front().second;
  }
  void poll() const {
    if (params->is_cancelled && params->is_cancelled()) throw Cancelled{};
  }
};

// CGAL copies its visitor, so all state lives behind a pointer.
struct OriginVisitor : PMP::Corefinement::Default_visitor<SurfaceMesh> {
  TrackingState* state = nullptr;

  void before_subface_creations(FaceIndex f, SurfaceMesh& m) {
    state->current = state->map_of(m)[f];
  }
  void after_subface_created(FaceIndex f, SurfaceMesh& m) {
    state->map_of(m)[f] = state->current;
    if (++state->created > state->face_budget) throw std::length_error("face budget");
    if ((state->created & 1023u) == 0) state->poll();
  }
  // The difference copies the cut's faces into the solid reversed.
  void after_face_copy(FaceIndex from, const SurfaceMesh& source, FaceIndex to,
                       SurfaceMesh& target) {
    const std::int64_t o = state->map_of(source)[from];
    const bool is_reversed = state->is_copy_reversed && &source != &target && o >= 0;
    state->map_of(target)[to] = is_reversed ? (o ^ 1) : o;
  }
  template <typename Halfedge>
  void intersection_point_detected(std::size_t, int, Halfedge, Halfedge, const SurfaceMesh&,
                                   const SurfaceMesh&, bool, bool) {
    ++state->intersection_points;
  }
  void progress_filtering_intersections(double) const { state->poll(); }
  void triangulating_faces_step() const {}
  void start_building_output() const { state->poll(); }
};

using FacePairs = std::vector<std::pair<FaceIndex, FaceIndex>>;

// On all cores; sorted, so that what is read from the pairs does not depend on the schedule.
FacePairs self_intersecting_pairs(const SurfaceMesh& m) {
  FacePairs pairs;
  PMP::self_intersections<CGAL::Parallel_if_available_tag>(m, std::back_inserter(pairs));
  for (auto& [a, b] : pairs)
    if (b < a) std::swap(a, b);
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

// Face f's corners as vertex indices, offset by `base` (for several meshes on one point list).
Tri corners_of(const SurfaceMesh& m, FaceIndex f, std::size_t base = 0) {
  Tri t{};
  int k = 0;
  for (VertexIndex v : m.vertices_around_face(m.halfedge(f)))
    t[k++] = static_cast<std::uint32_t>(base + v);
  return t;
}

// The faces of `m` that are flat (collinear corners) or intersect another face anywhere but in
// the corners they share, marked by face index: the faces PMP::self_intersections reports (a
// flat face as the pair (f, f), and not tested against others), found by mark_intersecting
// (the grid broad phase and exact tests, on all cores) instead of CGAL's box intersection,
// which took 1 us a face, on one core, on every carved cluster.
std::vector<bool> broken_faces(const SurfaceMesh& m) {
  std::vector<Point> points(m.num_vertices());
  for (VertexIndex v : m.vertices()) points[v] = m.point(v);
  std::vector<bool> broken(m.num_faces(), false);
  std::vector<Tri> triangles;
  std::vector<FaceIndex> faces;
  triangles.reserve(m.number_of_faces());
  faces.reserve(m.number_of_faces());
  for (FaceIndex f : m.faces()) {
    const Tri t = corners_of(m, f);
    if (CGAL::collinear(points[t[0]], points[t[1]], points[t[2]])) {
      broken[f] = true;
      continue;
    }
    triangles.push_back(t);
    faces.push_back(f);
  }
  std::vector<bool> marks;
  if (mark_intersecting(points, triangles, nullptr, marks) > 0) {
    for (std::size_t i = 0; i < faces.size(); ++i)
      if (marks[i]) broken[faces[i]] = true;
  }
  return broken;
}

// PMP::does_self_intersect, by broken_faces.
bool has_broken_faces(const SurfaceMesh& m) {
  const std::vector<bool> broken = broken_faces(m);
  return std::find(broken.begin(), broken.end(), true) != broken.end();
}

// CGAL 5.5's autorefinement puts the point where three pairwise-intersecting faces meet at the
// intersection of their three planes. When those planes do not meet in one point (two of the
// faces coplanar, or all three through one line, as where a fold squeezes walls together) it
// reads a point that is not there (intersection_nodes.h, add_new_node(h1, h2, h3), guarded only
// by a CGAL_assertion) and the process dies. Such a triple is found here first, with exact
// arithmetic: its planes meet in one point exactly when the three normals are independent.
// Returns one face of the first such triple.
std::optional<FaceIndex> find_degenerate_triple(const SurfaceMesh& m, const FacePairs& pairs) {
  using EK = CGAL::Exact_predicates_exact_constructions_kernel;
  std::unordered_map<std::uint32_t, std::vector<std::uint32_t>> neighbours;
  for (const auto& [a, b] : pairs) {
    neighbours[a.idx()].push_back(b.idx());
    neighbours[b.idx()].push_back(a.idx());
  }
  for (auto& [f, list] : neighbours) std::sort(list.begin(), list.end());
  const CGAL::Cartesian_converter<K, EK> to_exact;
  auto normal = [&](std::uint32_t f) {
    const auto h = m.halfedge(FaceIndex(f));
    const EK::Point_3 a = to_exact(m.point(m.source(h)));
    return CGAL::cross_product(to_exact(m.point(m.target(h))) - a,
                               to_exact(m.point(m.target(m.next(h)))) - a);
  };
  for (const auto& [fa, fb] : pairs) {
    const std::uint32_t a = fa.idx(), b = fb.idx();
    const std::vector<std::uint32_t>& of_b = neighbours[b];
    for (const std::uint32_t c : neighbours[a]) {
      if (c == b || !std::binary_search(of_b.begin(), of_b.end(), c)) continue;
      if (CGAL::orientation(normal(a), normal(b), normal(c)) == CGAL::COPLANAR) return fa;
    }
  }
  return std::nullopt;
}

// ---- Diagnosis on a Surface_mesh -------------------------------------------------------------

MeshDiagnosis diagnose(SurfaceMesh& sm) {
  MeshDiagnosis d;
  d.is_polygon_mesh = true;
  d.is_closed = CGAL::is_closed(sm);
  d.is_valid = CGAL::is_valid_polygon_mesh(sm);
  for (FaceIndex f : sm.faces())
    if (PMP::is_degenerate_triangle_face(f, sm)) ++d.degenerate_face_count;
  d.has_self_intersections = PMP::does_self_intersect<CGAL::Sequential_tag>(sm);
  auto component = sm.add_property_map<FaceIndex, std::size_t>("f:diag_cc", 0).first;
  d.component_count = PMP::connected_components(sm, component);
  d.area = PMP::area(sm);
  if (d.is_closed && sm.number_of_faces() > 0) {
    // Per component: outward when its enclosed volume is positive (CGAL's is_outward_oriented
    // looks at one extreme vertex only, so a second, reversed piece would go unseen).
    std::vector<double> volumes(d.component_count, 0.0);
    const Point origin = sm.point(*sm.vertices().begin());
    for (FaceIndex f : sm.faces()) {
      auto h = sm.halfedge(f);
      const Point& a = sm.point(sm.source(h));
      const Point& b = sm.point(sm.target(h));
      const Point& c = sm.point(sm.target(sm.next(h)));
      volumes[component[f]] += CGAL::volume(origin, a, b, c);
    }
    d.is_outward_oriented = PMP::is_outward_oriented(sm);
    for (double v : volumes) {
      d.volume += v;
      if (!(v > 0)) d.is_outward_oriented = false;
    }
  }
  return d;
}

// The input as a Surface_mesh whose face i is triangle i, with origins (the global route only).
SurfaceMesh input_mesh(const Mesh& m, bool is_cut) {
  Converted c = to_surface_mesh(m);
  auto origin = c.mesh.add_property_map<FaceIndex, std::int64_t>("f:origin", kUnknownOrigin).first;
  std::size_t i = 0;
  for (FaceIndex f : c.mesh.faces()) origin[f] = make_origin(i++, is_cut);
  return std::move(c.mesh);
}

// Whether the soup's triangles form a closed, consistently oriented 2-manifold on its points:
// what PMP::is_polygon_soup_a_polygon_mesh and CGAL::is_closed decide together, in linear time
// (manifold_problem's edge table instead of CGAL's std::set of edges and its orienter's maps,
// which cost more than building the mesh).
bool is_closed_manifold_soup(const Soup& soup) {
  const std::size_t n = soup.points.size();
  for (const Tri& t : soup.triangles) {
    if (t[0] >= n || t[1] >= n || t[2] >= n) return false;
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return false;
  }
  EdgeTable table;
  return manifold_problem(soup.triangles, static_cast<std::uint32_t>(n), table).empty();
}

// The soup as a Surface_mesh whose face i is triangle i, with its "f:origin" map; false when it
// is not a closed, consistently oriented 2-manifold.
bool to_closed_mesh(const Soup& soup, SurfaceMesh& out) {
  out.clear();
  if (soup.triangles.empty() || !is_closed_manifold_soup(soup)) return false;
  PMP::polygon_soup_to_polygon_mesh(soup.points, soup.triangles, out);
  if (out.number_of_faces() != soup.triangles.size()) {
    out.clear();
    return false;
  }
  auto origin = out.add_property_map<FaceIndex, std::int64_t>("f:origin", kUnknownOrigin).first;
  std::size_t i = 0;
  for (FaceIndex f : out.faces()) origin[f] = soup.origins[i++];
  return true;
}

// The outer hull: every solid and cut triangle that did not cancel. False (hull left empty) when
// nothing cancelled or the hull is not a closed 2-manifold; the caller then uses the solid.
bool build_hull(const Combined& c, const Mesh& solid, const Mesh& cut, SurfaceMesh& hull) {
  if (c.cancelled == 0) return false;
  Soup soup;
  SoupBuilder builder(c, soup);
  for (std::size_t t = 0; t < solid.triangle_count(); ++t)
    if (!c.solid_gone[t]) builder.add(c.corners(solid, t, false), make_origin(t, false));
  for (std::size_t t = 0; t < cut.triangle_count(); ++t)
    if (c.partner[t] < 0) builder.add(c.corners(cut, t, true), make_origin(t, true));
  return to_closed_mesh(soup, hull);
}

// The stores are volatile on purpose: without them the double -> float -> double round trip in
// round_to_float's loop did not take effect in the -O3 build (GCC 12, -frounding-math; observed
// by comparing with the float mesh the output is made of), so new vertices stayed in double.
// The spacing of float32 values at the face's largest coordinate, cm: what rounding can move a
// corner by. 0.0078 cm at 65,536 cm from the origin, 0.0625 cm at 524,288 cm.
double float_step_near(const SurfaceMesh& m, FaceIndex f) {
  double largest = 0;
  for (VertexIndex v : m.vertices_around_face(m.halfedge(f))) {
    const Point& p = m.point(v);
    largest = std::max({largest, std::abs(p.x()), std::abs(p.y()), std::abs(p.z())});
  }
  const float x = static_cast<float>(largest);
  return static_cast<double>(std::nextafter(x, std::numeric_limits<float>::infinity())) -
         static_cast<double>(x);
}

std::array<float, 3> rounded(const Point& p) {
  volatile float x = static_cast<float>(p.x());
  volatile float y = static_cast<float>(p.y());
  volatile float z = static_cast<float>(p.z());
  return {x, y, z};
}

// Rounds every vertex to float32 (the Mesh and glTF type). Edges whose ends round to one point
// are collapsed first, so no triangle gets two corners at one position. Returns false when an
// edge cannot be collapsed without breaking the manifold (the link condition).
bool round_to_float(SurfaceMesh& m) {
  std::vector<SurfaceMesh::Edge_index> short_edges;
  for (auto e : m.edges()) {
    const auto h = m.halfedge(e);
    if (rounded(m.point(m.source(h))) == rounded(m.point(m.target(h)))) short_edges.push_back(e);
  }
  for (auto e : short_edges) {
    if (m.is_removed(e)) continue;
    const auto h = m.halfedge(e);
    const std::array<float, 3> target = rounded(m.point(m.target(h)));
    if (rounded(m.point(m.source(h))) != target) continue;
    if (!CGAL::Euler::does_satisfy_link_condition(e, m)) return false;
    const VertexIndex v = CGAL::Euler::collapse_edge(e, m);
    m.point(v) = Point(target[0], target[1], target[2]);
  }
  for (VertexIndex v : m.vertices()) {
    const std::array<float, 3> r = rounded(m.point(v));
    m.point(v) = Point(r[0], r[1], r[2]);
  }
  return true;
}

// How round_with_snapping snaps what rounding breaks.
struct SnapPolicy {
  // Thresholds of at least the float32 step (far from the origin); else the fixed 0.1 mm edge
  // and 50 um sliver height.
  bool is_step_scaled = true;
  // The edge threshold doubles every second pass (16 times the first one in the last two of 10
  // passes), and a pass that changes nothing moves on to the next instead of ending.
  bool widens = false;
  // Slivers are flipped also where the triangle across their long edge comes from another input
  // triangle: the surface then moves by the sliver's height, under one float step.
  bool flips_any_sliver = false;
  int passes = 4;
};
constexpr SnapPolicy kScaledSnaps{true, false, false, 4};
constexpr SnapPolicy kFixedSnaps{false, false, false, 4};
constexpr SnapPolicy kWideSnaps{true, true, true, 10};

// A cap sliver (one angle near 180 degrees, none of its edges short) thinner than rounding can
// keep: its longest edge is flipped when the triangle across it comes from the same input
// triangle (the two are coplanar, so the flip changes no geometry; with
// `policy.flips_any_sliver`, from any input triangle, whose source both new triangles then take)
// and the flip gives two triangles facing the same way. Never at a temporary cap. True when it
// flipped.
bool flip_sliver(SurfaceMesh& m, FaceIndex f, const OriginMap& origin, const SnapPolicy& policy) {
  const double height =
      policy.is_step_scaled ? std::max(0.005, float_step_near(m, f)) : 0.005;  // cm
  const double kMaxSliverHeightSquared = height * height;
  SurfaceMesh::Halfedge_index longest = m.halfedge(f);
  double best = -1;
  for (auto h : m.halfedges_around_face(m.halfedge(f))) {
    const double d = CGAL::squared_distance(m.point(m.source(h)), m.point(m.target(h)));
    if (d > best) {
      best = d;
      longest = h;
    }
  }
  const VertexIndex a = m.source(longest), b = m.target(longest), c = m.target(m.next(longest));
  if (m.point(a) == m.point(b) ||
      CGAL::squared_distance(m.point(c), K::Line_3(m.point(a), m.point(b))) >
          kMaxSliverHeightSquared) {
    return false;
  }
  const auto across = m.opposite(longest);
  const FaceIndex g = m.face(across);
  if (g == SurfaceMesh::null_face() || origin[f] < 0 || origin[g] < 0) return false;
  if (origin[g] != origin[f] && !policy.flips_any_sliver) return false;
  const VertexIndex d = m.target(m.next(across));
  if (c == d || CGAL::halfedge(c, d, m).second) return false;
  auto at = [&](VertexIndex v) {
    return glm::dvec3(m.point(v).x(), m.point(v).y(), m.point(v).z());
  };
  // The quad is a, d, b, c counter-clockwise; the new diagonal c-d gives (a, d, c) and (d, b, c).
  const glm::dvec3 facing = glm::cross(at(a) - at(b), at(d) - at(b));
  if (!(glm::dot(facing, facing) > 0)) return false;
  if (!(glm::dot(glm::cross(at(d) - at(a), at(c) - at(a)), facing) > 0) ||
      !(glm::dot(glm::cross(at(b) - at(d), at(c) - at(d)), facing) > 0)) {
    return false;
  }
  CGAL::Euler::flip_edge(longest, m);
  // Both new triangles are halves of g's triangle (the sliver is thinner than a float step):
  // they take its source, so their corners' normals and UVs are read in that input triangle,
  // not extrapolated from the sliver's.
  origin[f] = origin[g];
  return true;
}

enum class Rounding { kClean, kUnclean, kBroken };

// Rounds to float32 (round_to_float), and where that makes triangles intersect or go flat —
// slivers thinner than a float step flip over — collapses the shortest edge of each offending
// triangle in the double-precision mesh and rounds again, up to `policy.passes` times. Only
// edges shorter than 0.1 mm are collapsed (with `is_step_scaled`, two float steps where those
// are coarser: far from the origin; `widens` doubles that every second pass), and none at a
// vertex of a temporary cap (the rings the carved spans are sewn back on). kUnclean: rounded,
// but what could not be snapped this way is left; kBroken: rounding broke the manifold. Counts
// the collapsed edges and flipped slivers in `snapped`.
Rounding round_with_snapping(SurfaceMesh& m, std::size_t& snapped, const SnapPolicy& policy) {
  for (int pass = 0; pass < policy.passes; ++pass) {
    m.collect_garbage();
    SurfaceMesh trial = m;
    if (!round_to_float(trial)) return Rounding::kBroken;
    // Face indices of `m` survive in `trial` until its own garbage collection: keep them.
    auto source = trial.add_property_map<FaceIndex, std::uint32_t>("f:snap_source", 0).first;
    for (FaceIndex f : trial.faces()) source[f] = static_cast<std::uint32_t>(f);
    trial.collect_garbage();
    const std::vector<bool> broken = broken_faces(trial);
    std::vector<std::uint32_t> faces;
    for (FaceIndex f : trial.faces())
      if (broken[f]) faces.push_back(source[f]);
    if (faces.empty()) {
      trial.remove_property_map(source);
      m = std::move(trial);
      return Rounding::kClean;
    }
    std::sort(faces.begin(), faces.end());
    faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
    const OriginMap origin = m.property_map<FaceIndex, std::int64_t>("f:origin").first;
    auto touches_cap = [&](VertexIndex v) {
      for (FaceIndex f : m.faces_around_target(m.halfedge(v)))
        if (f != SurfaceMesh::null_face() && origin[f] == kCapOrigin) return true;
      return false;
    };
    bool is_changed = false;
    for (std::uint32_t i : faces) {
      const FaceIndex f(i);
      if (m.is_removed(f)) continue;
      SurfaceMesh::Halfedge_index shortest;
      const double widening = policy.widens ? std::ldexp(1.0, pass / 2) : 1.0;
      const double snap =
          widening *
          (policy.is_step_scaled ? std::max(0.01, 2 * float_step_near(m, f)) : 0.01);  // cm
      double best = snap * snap;
      for (auto h : m.halfedges_around_face(m.halfedge(f))) {
        const double d = CGAL::squared_distance(m.point(m.source(h)), m.point(m.target(h)));
        if (d <= best) {
          best = d;
          shortest = h;
        }
      }
      if (shortest == SurfaceMesh::null_halfedge()) {
        if (flip_sliver(m, f, origin, policy)) {
          ++snapped;
          is_changed = true;
        }
        continue;
      }
      if (touches_cap(m.source(shortest)) || touches_cap(m.target(shortest))) continue;
      const auto e = m.edge(shortest);
      if (!CGAL::Euler::does_satisfy_link_condition(e, m)) continue;
      CGAL::Euler::collapse_edge(e, m);
      ++snapped;
      is_changed = true;
    }
    if (!is_changed && (!policy.widens || pass + 1 == policy.passes)) {
      trial.remove_property_map(source);
      m = std::move(trial);
      return Rounding::kUnclean;
    }
  }
  return round_to_float(m) ? Rounding::kUnclean : Rounding::kBroken;
}

// round_with_snapping with thresholds scaled to the float32 step, and where that leaves
// intersecting or flat triangles, from the same double-precision mesh with the fixed 0.1 mm ones:
// neither is clean everywhere (the looping cave's crossings 2 km out need the fixed ones, a
// crossing 3 km out the scaled ones). Where neither is clean, the widening snaps with slivers
// flipped across input triangles (a crossing of the 4 km looping cave 2.9 km out had a sliver
// 0.0015 cm high on a 49 cm edge, across from another input triangle; 11 of its 256 crossings
// need them). False when rounding breaks the manifold every way. `is_clean`: whether the result
// was tested and found free of intersecting and flat faces (otherwise finish finds them).
bool round_to_float_cleanly(SurfaceMesh& m, BooleanStats& stats, bool& is_clean) {
  is_clean = true;
  SurfaceMesh original = m;
  std::size_t scaled_snaps = 0;
  const Rounding scaled = round_with_snapping(m, scaled_snaps, kScaledSnaps);
  if (scaled != Rounding::kClean) {
    SurfaceMesh wide = original;
    std::size_t fixed_snaps = 0;
    const Rounding fixed = round_with_snapping(original, fixed_snaps, kFixedSnaps);
    if (fixed == Rounding::kClean) {
      m = std::move(original);
      stats.snapped_edges += fixed_snaps;
      return true;
    }
    std::size_t wide_snaps = 0;
    if (round_with_snapping(wide, wide_snaps, kWideSnaps) == Rounding::kClean) {
      m = std::move(wide);
      stats.snapped_edges += wide_snaps;
      ++stats.widely_snapped_clusters;
      return true;
    }
    is_clean = false;
    if (scaled == Rounding::kBroken && fixed != Rounding::kBroken) {
      m = std::move(original);
      stats.snapped_edges += fixed_snaps;
      return true;
    }
  }
  stats.snapped_edges += scaled_snaps;
  return scaled != Rounding::kBroken;
}

std::string place_of(const SurfaceMesh& m) {
  CGAL::Bbox_3 box;
  for (VertexIndex v : m.vertices()) box += m.point(v).bbox();
  return "around " + centre_text(box);
}

KernelError unresolved(const char* what, const std::string& place) {
  return KernelError{KernelErrc::kFailed, what,
                     std::string("The ") + what + " crosses itself " + place +
                         " in a way that could not be resolved (e.g. three surfaces meeting "
                         "along one line, or walls squeezed together by a bend tighter than the "
                         "tube); move the spline points there apart, lower the Noise amplitude, "
                         "or make the tube narrower."};
}

// A valid halfedge structure (CGAL::is_valid_polygon_mesh), closed, triangles only, with every
// connected piece enclosing a positive volume when `is_outward` (a union; a difference may hold
// cavities): what CGAL's corefinement requires of its inputs and its outputs are checked against.
bool is_sound(SurfaceMesh& m, bool is_outward) {
  if (m.number_of_faces() == 0 || !CGAL::is_valid_polygon_mesh(m) || !CGAL::is_closed(m) ||
      !CGAL::is_triangle_mesh(m)) {
    return false;
  }
  if (!is_outward) return true;
  auto piece = m.add_property_map<FaceIndex, std::size_t>("f:sound_piece", 0).first;
  std::vector<double> volumes(PMP::connected_components(m, piece), 0.0);
  const Point origin = m.point(*m.vertices().begin());
  for (FaceIndex f : m.faces()) {
    const auto h = m.halfedge(f);
    volumes[piece[f]] += CGAL::volume(origin, m.point(m.source(h)), m.point(m.target(h)),
                                      m.point(m.target(m.next(h))));
  }
  m.remove_property_map(piece);
  return std::all_of(volumes.begin(), volumes.end(), [](double v) { return v > 0; });
}

// An open end is where the solid and the cut end on one surface: the cut's end disc (its
// triangles that no solid triangle cancels) is also in the hull, with the same orientation.
// CGAL's corefinement intersects every pair of touching coplanar triangles, and the disc is a fan
// whose R triangles all touch at its centre: R^2 pairs (seconds at R = 256 when the end lies in a
// carved span). So every cut vertex inside such a shared patch (all of its faces shared) is moved
// out of the hull, along its faces' normal, by a thousandth of its longest edge: the two copies
// then touch only along the patch's rim, and the difference is the same (the hull's copy lies
// inside the cut, the cut's copy outside the solid, and neither is in the result). Returns how
// many vertices moved.
std::size_t lift_shared_patches(const SurfaceMesh& hull, SurfaceMesh& cut) {
  const auto hull_origin = hull.property_map<FaceIndex, std::int64_t>("f:origin").first;
  const auto cut_origin = cut.property_map<FaceIndex, std::int64_t>("f:origin").first;
  std::unordered_set<std::int64_t> from_cut;  // origins of hull faces that came from the cut
  for (FaceIndex f : hull.faces())
    if (hull_origin[f] >= 0 && (hull_origin[f] & 2) != 0) from_cut.insert(hull_origin[f]);
  if (from_cut.empty()) return 0;
  std::vector<std::pair<VertexIndex, Point>> moves;
  for (VertexIndex v : cut.vertices()) {
    K::Vector_3 normal(0, 0, 0);
    double longest = 0;
    bool is_inside = true;
    for (FaceIndex f : CGAL::faces_around_target(cut.halfedge(v), cut)) {
      if (f == SurfaceMesh::null_face() || from_cut.count(cut_origin[f]) == 0) {
        is_inside = false;
        break;
      }
      const auto h = cut.halfedge(f);
      const Point& a = cut.point(cut.source(h));
      const Point& b = cut.point(cut.target(h));
      const Point& d = cut.point(cut.target(cut.next(h)));
      normal = normal + CGAL::cross_product(b - a, d - a);
    }
    if (!is_inside) continue;
    for (VertexIndex w : CGAL::vertices_around_target(cut.halfedge(v), cut))
      longest = std::max(longest, std::sqrt(CGAL::squared_distance(cut.point(v), cut.point(w))));
    const double length = std::sqrt(normal.squared_length());
    if (!(length > 0) || !(longest > 0)) continue;
    moves.emplace_back(v, cut.point(v) + normal * (1e-3 * longest / length));
  }
  for (const auto& [v, p] : moves) cut.point(v) = p;
  return moves.size();
}

// The difference s - c when c lies inside s without touching it: no face of c meets a face of s
// (exact tests, the Boolean's own broad phase) and each connected piece of c is inside s. Then
// s - c is s with c's faces added reversed, as cavities: the faces CGAL's difference returns
// (the cut's with their origins reversed, as OriginVisitor::after_face_copy gives them), whose
// order step 13 makes irrelevant. It is the case wherever spans carve a crossing: the carving
// is in the unions, each tunnel lies inside its own hull (outer_radius - inner_radius from its
// wall) and a hull's wall inside the other hull is not in their union, so the two unions never
// meet, and CGAL spent most of its difference testing the two walls of each tube against each
// other (its box intersection, on one core: carve/paper_default 17.9 -> 15.5 ms). False, with s
// unchanged, when c is not so placed.
bool subtract_nested(SurfaceMesh& s, SurfaceMesh& c) {
  const std::size_t offset = s.num_vertices();
  std::vector<Point> points(offset + c.num_vertices());
  for (VertexIndex v : s.vertices()) points[v] = s.point(v);
  for (VertexIndex v : c.vertices()) points[offset + v] = c.point(v);
  std::vector<Tri> triangles;
  triangles.reserve(s.number_of_faces() + c.number_of_faces());
  for (FaceIndex f : s.faces()) triangles.push_back(corners_of(s, f));
  const std::size_t s_faces = triangles.size();
  for (FaceIndex f : c.faces()) triangles.push_back(corners_of(c, f, offset));
  std::vector<bool> is_solid(triangles.size(), false), is_cut(triangles.size(), false);
  std::fill(is_solid.begin(), is_solid.begin() + static_cast<std::ptrdiff_t>(s_faces), true);
  std::fill(is_cut.begin() + static_cast<std::ptrdiff_t>(s_faces), is_cut.end(), true);
  std::vector<bool> marks;
  try {
    if (mark_intersecting(points, triangles, &is_solid, marks, &is_cut) > 0) return false;
  } catch (const std::runtime_error&) {
    return false;  // the broad phase could not run: CGAL's difference decides
  }
  {
    const CGAL::Side_of_triangle_mesh<SurfaceMesh, K> inside(s);
    auto piece = c.add_property_map<FaceIndex, std::size_t>("f:nest_piece", 0).first;
    const std::size_t pieces = PMP::connected_components(c, piece);
    std::vector<char> is_tested(pieces, 0);
    bool is_inside = true;
    for (FaceIndex f : c.faces()) {
      if (is_tested[piece[f]]) continue;
      is_tested[piece[f]] = 1;
      if (inside(c.point(c.target(c.halfedge(f)))) != CGAL::ON_BOUNDED_SIDE) {
        is_inside = false;
        break;
      }
    }
    c.remove_property_map(piece);
    if (!is_inside) return false;
  }
  OriginMap to_origin = s.property_map<FaceIndex, std::int64_t>("f:origin").first;
  const OriginMap from_origin = c.property_map<FaceIndex, std::int64_t>("f:origin").first;
  std::vector<VertexIndex> to(c.num_vertices());
  for (VertexIndex v : c.vertices()) to[v] = s.add_vertex(c.point(v));
  for (FaceIndex f : c.faces()) {
    const Tri t = corners_of(c, f);
    const FaceIndex g = s.add_face(to[t[0]], to[t[2]], to[t[1]]);
    const std::int64_t o = from_origin[f];
    to_origin[g] = o >= 0 ? (o ^ 1) : o;
  }
  return true;
}

// s := self-union(s) - self-union(c), then rounded to float32; for a cluster whose spans were
// united (`is_united`), directly where c lies inside s (subtract_nested). Both closed, outward,
// with "f:origin" maps; `state` tracks origins through CGAL's refinement. `is_rounded_cleanly`:
// whether the rounded result was tested whole and found free of intersecting and flat faces.
std::optional<KernelError> carve(SurfaceMesh& s, SurfaceMesh& c, TrackingState& state,
                                 BooleanStats& stats, const std::function<void(double)>& progress,
                                 double from, double to, bool is_united = false,
                                 bool* is_rounded_cleanly = nullptr) {
  if (!is_united) stats.lifted_vertices += lift_shared_patches(s, c);
  state.maps = {{&s, s.property_map<FaceIndex, std::int64_t>("f:origin").first},
                {&c, c.property_map<FaceIndex, std::int64_t>("f:origin").first}};
  // Self-union first: corefining self-intersecting inputs returns true with a wrong,
  // self-intersecting result on CGAL 5.5.1 (issue 3), so the difference only ever sees
  // intersection-free meshes. The two meshes are repaired at the same time, each with its own
  // tracking state; the output's canonical order (finish) makes the bytes independent of CGAL's
  // face order, which can change from run to run.
  state.poll();
  struct Repair {
    SurfaceMesh* mesh;
    std::size_t* count;
    const char* name;
    TrackingState tracking;
    bool is_fixed = true;
    std::string place;  // where it failed, when known better than the mesh's centre
  };
  Repair repairs[2] = {{&s, &stats.solid_self_intersections, "solid", {}, true, {}},
                       {&c, &stats.cut_self_intersections, "cut", {}, true, {}}};
  for (Repair& r : repairs) {
    r.tracking.params = state.params;
    r.tracking.face_budget = state.face_budget;
    r.tracking.maps = {{r.mesh, r.mesh->property_map<FaceIndex, std::int64_t>("f:origin").first}};
  }
  auto repair = [](Repair& r) {
    const FacePairs pairs = self_intersecting_pairs(*r.mesh);
    *r.count += pairs.size();
    if (pairs.empty()) return;
    if (const auto f = find_degenerate_triple(*r.mesh, pairs)) {
      CGAL::Bbox_3 box;
      for (VertexIndex v : r.mesh->vertices_around_face(r.mesh->halfedge(*f)))
        box += r.mesh->point(v).bbox();
      r.place = "around " + centre_text(box);
      r.is_fixed = false;
      return;
    }
    OriginVisitor v;
    v.state = &r.tracking;
    // CGAL 5.5's autorefinement can return true with a mesh that is not a valid halfedge
    // structure (seen on folded sweeps, issue 11); the difference then corrupts memory. Its
    // output is checked before anything else reads it.
    r.is_fixed = PMP::experimental::autorefine_and_remove_self_intersections(
                     *r.mesh, PMP::parameters::visitor(v)) &&
                 is_sound(*r.mesh, true) &&
                 !PMP::does_self_intersect<CGAL::Parallel_if_available_tag>(*r.mesh);
  };
  if (!is_united) tbb::parallel_invoke([&] { repair(repairs[0]); }, [&] { repair(repairs[1]); });
  for (const Repair& r : repairs)
    if (!r.is_fixed) return unresolved(r.name, r.place.empty() ? place_of(*r.mesh) : r.place);
  if (progress) progress(from + 0.6 * (to - from));
  OriginVisitor visitor;
  visitor.state = &state;
  state.poll();
  // Only united clusters: elsewhere (autorefined clusters, the global route, where the solid's
  // inner wall is the cut's) the checks would run over inputs they refuse.
  const bool is_nested =
      is_united && state.params->subtracts_nested_directly && subtract_nested(s, c);
  stats.nested_differences += is_nested ? 1 : 0;
  const bool is_done =
      is_nested || PMP::corefine_and_compute_difference(s, c, s, PMP::parameters::visitor(visitor),
                                                        PMP::parameters::default_values(),
                                                        PMP::parameters::default_values());
  if (!is_done || (s.number_of_faces() > 0 && !is_sound(s, false))) {
    return KernelError{KernelErrc::kFailed, "",
                       "The difference of solid and cut is not a valid solid (CGAL refused it); "
                       "check that the cut is not exactly touching the solid's outside."};
  }
  bool is_clean = false;
  if (!round_to_float_cleanly(s, stats, is_clean)) {
    return KernelError{KernelErrc::kFailed, "",
                       "The carved cave cannot be rounded to float32 without breaking its "
                       "surface; move the cave closer to the origin or change the noise."};
  }
  if (is_rounded_cleanly) *is_rounded_cleanly = is_clean;
  if (progress) progress(to);
  return std::nullopt;
}

// ---- Self-union of a cluster, span by span --------------------------------------------------
//
// A cluster is usually two or more spans that meet each other, each free of self-intersections
// on its own (a crossing of two passages). Their union by corefinement, one span at a time, costs
// a fraction of autorefining the whole cluster as one mesh (measured: 3-4 ms against 9-17 ms per
// mesh of 1,152 faces). When a span meets itself, or CGAL refuses, or the union is not a sound,
// intersection-free solid, the caller autorefines the cluster instead, as before.

// The soup's spans as closed meshes of their own, in span order; false when a span is not one,
// or (with `is_dirty`, see is_clean_span) when one may meet itself.
bool split_by_span(const Soup& soup, const std::function<bool(std::int64_t)>& is_dirty,
                   std::vector<SurfaceMesh>& out) {
  std::map<std::int32_t, std::vector<std::size_t>> by_span;
  for (std::size_t t = 0; t < soup.triangles.size(); ++t) by_span[soup.spans[t]].push_back(t);
  out.assign(by_span.size(), SurfaceMesh{});
  std::size_t k = 0;
  for (const auto& [span, triangles] : by_span) {
    Soup part;
    std::unordered_map<std::uint32_t, std::uint32_t> local;
    for (std::size_t t : triangles) {
      Tri tri;
      for (int i = 0; i < 3; ++i) {
        const std::uint32_t v = soup.triangles[t][i];
        auto [it, is_new] = local.try_emplace(v, static_cast<std::uint32_t>(part.points.size()));
        if (is_new) part.points.push_back(soup.points[v]);
        tri[i] = it->second;
      }
      part.triangles.push_back(tri);
      part.origins.push_back(soup.origins[t]);
    }
    if (!is_clean_span(part, is_dirty) || !to_closed_mesh(part, out[k++])) return false;
  }
  return true;
}

// The union of `pieces` (each free of flat and intersecting faces) in `out` (the first piece,
// grown); false when it does not apply.
bool unite_pieces(std::vector<SurfaceMesh>& pieces, TrackingState& state, std::size_t& count,
                  SurfaceMesh& out) {
  if (pieces.size() < 2) return false;
  out = std::move(pieces[0]);
  state.is_copy_reversed = false;
  for (std::size_t i = 1; i < pieces.size(); ++i) {
    state.maps = {{&out, out.property_map<FaceIndex, std::int64_t>("f:origin").first},
                  {&pieces[i], pieces[i].property_map<FaceIndex, std::int64_t>("f:origin").first}};
    OriginVisitor visitor;
    visitor.state = &state;
    state.poll();
    if (!PMP::corefine_and_compute_union(out, pieces[i], out, PMP::parameters::visitor(visitor),
                                         PMP::parameters::default_values(),
                                         PMP::parameters::default_values())) {
      return false;
    }
  }
  count += state.intersection_points;
  return is_sound(out, true) && !has_broken_faces(out);
}

// Whether no point of the soup is used by triangles of two spans: the soup is then the disjoint
// union of its spans, closed exactly when each of them is.
bool are_spans_apart(const Soup& soup) {
  std::vector<std::int32_t> span_of(soup.points.size(), -1);
  for (std::size_t t = 0; t < soup.triangles.size(); ++t)
    for (std::uint32_t v : soup.triangles[t]) {
      if (span_of[v] >= 0 && span_of[v] != soup.spans[t]) return false;
      span_of[v] = soup.spans[t];
    }
  return true;
}

// The hull and the cut of one cluster, each united span by span; false when that does not apply
// (fewer than two spans, a patch the hull and cut share, or unite_pieces refuses).
bool unite_cluster(const Soup& hull, const Soup& cut, const TrackingState& base,
                   const std::function<bool(std::int64_t)>& is_dirty, BooleanStats& stats,
                   SurfaceMesh& united_hull, SurfaceMesh& united_cut) {
  // lift_shared_patches moves nothing when no hull face comes from the cut; when, besides, each
  // soup is the disjoint union of its spans, the spans' own closed meshes (split_by_span) say
  // all that the whole ones would, and those are not built.
  const bool is_from_cut_in_hull = std::any_of(
      hull.origins.begin(), hull.origins.end(), [](std::int64_t o) { return o >= 0 && (o & 2) != 0; });
  if (is_from_cut_in_hull || !are_spans_apart(hull) || !are_spans_apart(cut)) {
    // lift_shared_patches must see the cluster whole; where it would lift, autorefine.
    SurfaceMesh whole_hull, whole_cut;
    bool is_hull_closed = false, is_cut_closed = false;
    tbb::parallel_invoke([&] { is_hull_closed = to_closed_mesh(hull, whole_hull); },
                         [&] { is_cut_closed = to_closed_mesh(cut, whole_cut); });
    if (!is_hull_closed || !is_cut_closed) return false;
    if (lift_shared_patches(whole_hull, whole_cut) > 0) return false;
  }
  std::vector<SurfaceMesh> hull_pieces, cut_pieces;
  TrackingState hull_state = base, cut_state = base;
  bool is_hull_united = false, is_cut_united = false;
  tbb::parallel_invoke(
      [&] {
        is_hull_united = split_by_span(hull, is_dirty, hull_pieces) &&
                         unite_pieces(hull_pieces, hull_state, stats.solid_self_intersections,
                                      united_hull);
      },
      [&] {
        is_cut_united = split_by_span(cut, is_dirty, cut_pieces) &&
                        unite_pieces(cut_pieces, cut_state, stats.cut_self_intersections,
                                     united_cut);
      });
  return is_hull_united && is_cut_united;
}

// ---- Output corners ----------------------------------------------------------------------

// On the localised route every input triangle that meets another was marked by the whole-cave
// test (find_dirty, exact), so a carved face that is an input triangle unchanged (the same
// three corners, exactly) and unmarked meets no other input triangle, carved or copied. Every
// intersecting pair of the output then holds a carved face that is not: one CGAL made, one that
// snapping or rounding changed, or a marked one. The output's rounding check (finish) tests
// those against all the others, not every carved face.
class ChangedFaces {
 public:
  ChangedFaces(const Mesh& solid, const Mesh& cut, const Combined& c,
               const std::function<bool(std::int64_t)>& is_dirty)
      : solid_(solid), cut_(cut), c_(c), is_dirty_(is_dirty) {}

  // Whether face f of m, whose "f:origin" is `origin`, may meet another face.
  bool operator()(const SurfaceMesh& m, FaceIndex f, std::int64_t origin) const {
    if (origin < 0 || is_dirty_(origin)) return true;
    const auto t = static_cast<std::size_t>(origin / 4);
    const bool is_from_cut = (origin & 2) != 0;
    const Tri corners = c_.corners(is_from_cut ? cut_ : solid_, t, is_from_cut);
    for (VertexIndex v : m.vertices_around_face(m.halfedge(f))) {
      const Point& p = m.point(v);
      const bool is_corner = std::any_of(corners.begin(), corners.end(), [&](std::uint32_t g) {
        const glm::vec3& q = c_.group_position[g];
        return p.x() == q.x && p.y() == q.y && p.z() == q.z;
      });
      if (!is_corner) return true;
    }
    return false;  // its input triangle's three distinct corners: that triangle, unchanged
  }

 private:
  const Mesh& solid_;
  const Mesh& cut_;
  const Combined& c_;
  const std::function<bool(std::int64_t)>& is_dirty_;
};

// Appends the faces of a carved mesh (skipping temporary caps) as corners whose normals and UVs
// come from the input triangle each face lies on. A cut face that cancelled a solid face takes
// that solid face's attributes, so the passage wall looks the same carved or not. False when a
// face lost track of its source. With `changed`, appends to `is_changed` whether each face may
// meet another (ChangedFaces).
bool append_carved(const SurfaceMesh& s, const Mesh& solid, const Mesh& cut, const Combined& c,
                   std::vector<CornerTriangle>& out, const ChangedFaces* changed = nullptr,
                   std::vector<char>* is_changed = nullptr) {
  const OriginMap origin = s.property_map<FaceIndex, std::int64_t>("f:origin").first;
  out.reserve(out.size() + s.number_of_faces());
  for (FaceIndex f : s.faces()) {
    const std::int64_t o = origin[f];
    if (o == kCapOrigin) continue;
    if (o < 0) return false;
    if (changed) is_changed->push_back((*changed)(s, f, o) ? 1 : 0);
    bool is_from_cut = (o & 2) != 0;
    bool is_reversed = (o & 1) != 0;
    auto triangle = static_cast<std::size_t>(o / 4);
    if (is_from_cut && c.partner[triangle] >= 0) {
      triangle = static_cast<std::size_t>(c.partner[triangle]);
      is_from_cut = false;
      is_reversed = !is_reversed;
    }
    const Mesh& source = is_from_cut ? cut : solid;
    CornerTriangle t;
    int k = 0;
    for (VertexIndex v : s.vertices_around_face(s.halfedge(f))) {
      const Point& p = s.point(v);
      t[k++] = make_corner(glm::vec3(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                     static_cast<float>(p.z())),
                           interpolate(source, triangle, p, is_reversed));
    }
    out.push_back(t);
  }
  return true;
}

// ---- Localisation: carve only the spans where passages meet ------------------------------
//
// A swept tube can only meet itself, or another tube, where triangles actually intersect. The
// faces around those places are found (exact triangle tests after a box filter), widened to
// whole spans of cross-sections (Mesh::sections) plus a margin, and only those spans go through
// CGAL, closed by temporary cone caps that are dropped afterwards. Every other solid face is
// copied unchanged: nothing intersects it, so it is kept as it is. The carved spans are sewn back
// on the untouched rings (bit-identical vertices). docs/boolean.md has the preconditions.

// "(x, y, z) cm": the centre of a soup's bounding box, for messages.
std::string soup_place(const Soup& soup) {
  CGAL::Bbox_3 box;
  for (const Point& p : soup.points) box += p.bbox();
  return centre_text(box);
}

// Whether the localised route can start: both inputs carry their sweep sections and something
// cancelled (a tube and its tunnel).
bool is_localisable(const Mesh& solid, const Mesh& cut, const Combined& c) {
  return c.cancelled > 0 && solid.sections.size() == solid.vertex_count() &&
         cut.sections.size() == cut.vertex_count();
}

// The refusal of walls that pass through each other almost everywhere (estimate_overlaps).
KernelError overlap_refusal(double overlaps) {
  return KernelError{KernelErrc::kFailed, "solid",
                     "The walls pass through each other almost everywhere (each triangle "
                     "touches about " +
                         std::to_string(std::lround(overlaps)) +
                         " others; a cave's touch under 60), so carving would take far too "
                         "long. Lower the Noise amplitude (keep it near the wall thickness, "
                         "outer_radius - inner_radius) or its scale, or make the tube "
                         "narrower than its bends."};
}

// The localised route (is_localisable); nothing when it does not apply (caps that would touch
// the geometry at every margin tried, or a carved span that does not sew back onto its rings)
// and the caller then carves globally, or when the overlap estimate taken before the
// whole-cave test (find_dirty, into `overlaps`) is over kMaxMeanOverlaps, and the caller
// refuses.
std::optional<KernelResult<BooleanResult>> carve_locally(
    const Mesh& solid, const Mesh& cut, const Combined& c, const BooleanParams& params,
    TrackingState& state, const std::function<void(double)>& progress,
    const BooleanStats::Timings& timings, std::optional<KernelError>& failure, double& overlaps) {
  BooleanStats stats;
  stats.timings = timings;
  stats.cancelled_face_pairs = c.cancelled;
  Lap lap;
  std::vector<bool> solid_dirty, cut_dirty;
  if (!find_dirty(solid, cut, c, solid_dirty, cut_dirty, stats, overlaps)) return std::nullopt;
  stats.timings.broad_phase_ms = lap.next();
  // Whether the input triangle behind a soup origin intersects anything: a cut triangle that
  // cancels a solid one is that triangle reversed.
  const std::function<bool(std::int64_t)> is_dirty = [&](std::int64_t origin) {
    const auto t = static_cast<std::size_t>(origin / 4);
    if ((origin & 2) == 0) return static_cast<bool>(solid_dirty[t]);
    return c.partner[t] >= 0 ? static_cast<bool>(solid_dirty[static_cast<std::size_t>(c.partner[t])])
                             : static_cast<bool>(cut_dirty[t]);
  };
  const ChangedFaces changed(solid, cut, c, is_dirty);
  state.poll();
  // Far from the origin float32 steps grow (0.0625 cm past 2^19 cm) and the carved walls no
  // longer round cleanly (a 4 km looping cave failed that way after 32 s): said before CGAL runs.
  if (params.max_crossing_distance > 0) {
    float farthest = 0;
    glm::vec3 where(0.0f);
    for (std::size_t t = 0; t < solid.triangle_count(); ++t) {
      if (!solid_dirty[t]) continue;
      for (int k = 0; k < 3; ++k) {
        const glm::vec3& p = solid.positions[solid.indices[3 * t + k]];
        const float d = std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)});
        if (d > farthest) {
          farthest = d;
          where = p;
        }
      }
    }
    if (farthest > params.max_crossing_distance) {
      failure = KernelError{
          KernelErrc::kFailed, "solid",
          "Passages meet at (" + graph::format_number(where.x) + ", " +
              graph::format_number(where.y) + ", " + graph::format_number(where.z) +
              ") cm, farther from the origin than " +
              graph::format_number(params.max_crossing_distance) +
              " cm on an axis: float32 positions there are " +
              graph::format_number(
                  std::nextafter(farthest, std::numeric_limits<float>::infinity()) - farthest) +
              " cm apart, too coarse to carve the crossing cleanly. Move the cave closer "
              "to the origin (its Spline points), or split it into caves that each stay within "
              "that distance."};
      return std::nullopt;
    }
  }
  progress(0.15);
  const auto stations = find_stations(solid, cut, c);
  if (!stations) return std::nullopt;
  // Spans start without a margin; the dirty triangles of a span whose caps touch something
  // widen by the next margin, and past the widest the localised route gives up. A try after
  // the first tests only the caps near the spans that changed (`widened`, per span): the others
  // are the same spans as before, with the same neighbours, and were clear.
  constexpr std::uint32_t kMargins[] = {0, 1, 2, 4, 8};
  constexpr std::uint8_t kLevels = std::size(kMargins);
  std::vector<std::pair<bool, std::uint32_t>> dirty;  // (is_cut, triangle)
  for (std::size_t t = 0; t < solid.triangle_count(); ++t)
    if (solid_dirty[t]) dirty.emplace_back(false, static_cast<std::uint32_t>(t));
  for (std::size_t t = 0; t < cut.triangle_count(); ++t)
    if (cut_dirty[t]) dirty.emplace_back(true, static_cast<std::uint32_t>(t));
  // Per triangle (only dirty ones change): its margin's index in kMargins.
  std::vector<std::uint8_t> solid_level(solid.triangle_count(), 0);
  std::vector<std::uint8_t> cut_level(cut.triangle_count(), 0);
  std::vector<char> is_bumped;  // per dirty triangle: widened for this try
  auto margin_of = [&](bool is_cut, std::size_t t) {
    return kMargins[is_cut ? cut_level[t] : solid_level[t]];
  };
  for (;;) {
    auto spans = find_spans(solid, cut, c, *stations, solid_dirty, cut_dirty, margin_of);
    if (!spans) return std::nullopt;
    auto span_of = [&](const std::pair<bool, std::uint32_t>& d) {
      return static_cast<std::size_t>(d.first ? spans->cut_span[d.second]
                                              : spans->solid_span[d.second]);
    };
    Soup hull_soup, cut_soup;
    SoupBuilder hull_builder(c, hull_soup), cut_builder(c, cut_soup);
    for (std::size_t t = 0; t < solid.triangle_count(); ++t) {
      const std::int32_t span = spans->solid_span[t];
      if (span >= 0 && !c.solid_gone[t])
        hull_builder.add(c.corners(solid, t, false), make_origin(t, false), span);
    }
    for (std::size_t t = 0; t < cut.triangle_count(); ++t) {
      const std::int32_t span = spans->cut_span[t];
      if (span < 0) continue;
      if (c.partner[t] < 0) hull_builder.add(c.corners(cut, t, true), make_origin(t, true), span);
      cut_builder.add(c.corners(cut, t, true), make_origin(t, true), span);
    }
    Pieces pieces;
    if (cut_soup.triangles.empty() != hull_soup.triangles.empty()) return std::nullopt;
    if (!cut_soup.triangles.empty()) {
      std::uint32_t next_key = c.weld.group_count;
      auto hull_border = close_with_caps(hull_soup, true, next_key);
      auto cut_border = close_with_caps(cut_soup, false, next_key);
      if (!hull_border || !cut_border) return std::nullopt;
      std::vector<char> widened;
      if (!is_bumped.empty()) {
        widened.assign(spans->span_count, 0);
        for (std::size_t i = 0; i < dirty.size(); ++i)
          if (is_bumped[i]) widened[span_of(dirty[i])] = 1;
      }
      const std::vector<std::int32_t> touching =
          spans_with_touching_caps(hull_soup, cut_soup, widened.empty() ? nullptr : &widened);
      if (!touching.empty()) {
        std::vector<char> is_touching(spans->span_count, 0);
        for (std::int32_t span : touching) is_touching[static_cast<std::size_t>(span)] = 1;
        is_bumped.assign(dirty.size(), 0);
        for (std::size_t i = 0; i < dirty.size(); ++i) {
          if (!is_touching[span_of(dirty[i])]) continue;
          std::uint8_t& l = (dirty[i].first ? cut_level : solid_level)[dirty[i].second];
          if (++l == kLevels) return std::nullopt;
          is_bumped[i] = 1;
        }
        continue;  // try again, those spans wider
      }
      const auto clusters = cluster_spans(hull_soup, cut_soup, spans->span_count);
      std::vector<Soup> hull_parts, cut_parts;
      tbb::parallel_invoke([&] { split_by_cluster(hull_soup, clusters, hull_parts); },
                           [&] { split_by_cluster(cut_soup, clusters, cut_parts); });
      // CGAL's cost grows with a cluster's triangles (~20 us each, more where they intersect):
      // a cluster past the global route's limit is refused before any work, as the whole
      // cave would be.
      for (std::size_t k = 0; k < hull_parts.size(); ++k) {
        const std::size_t size = hull_parts[k].triangles.size() + cut_parts[k].triangles.size();
        if (size <= params.max_global_triangle_count) continue;
        failure = KernelError{KernelErrc::kFailed, "solid",
                              "Carving the passages that meet near " + soup_place(hull_parts[k]) +
                                  " needs " + std::to_string(size) +
                                  " triangles at once, over the limit of " +
                                  std::to_string(params.max_global_triangle_count) +
                                  "; lower the sweep resolution or the spline subdivisions, or "
                                  "move passages that run side by side apart."};
        return std::nullopt;
      }
      stats.timings.localise_ms += lap.next();
      // Clusters touch nothing of each other's: carved on their own, in parallel. Each result
      // only depends on its own inputs; they are joined in cluster order.
      std::vector<std::vector<CornerTriangle>> carved(hull_parts.size());
      std::vector<std::vector<char>> is_changed(hull_parts.size());
      std::vector<BooleanStats> local(hull_parts.size());
      std::vector<char> is_done(hull_parts.size(), 0), is_clean(hull_parts.size(), 0);
      std::vector<std::optional<KernelError>> errors(hull_parts.size());
      tbb::parallel_for(std::size_t{0}, hull_parts.size(), [&](std::size_t k) {
        TrackingState cluster_state;
        cluster_state.params = state.params;
        cluster_state.face_budget =
            std::min(state.face_budget,
                     2 * (hull_parts[k].triangles.size() + cut_parts[k].triangles.size()) + 16384);
        SurfaceMesh sk, kk;
        BooleanStats united_stats = local[k];
        const bool is_united = params.is_united_by_span &&
                               unite_cluster(hull_parts[k], cut_parts[k], cluster_state,
                                             is_dirty, united_stats, sk, kk);
        if (is_united) {
          local[k] = united_stats;
          local[k].united_clusters = 1;
        } else if (!to_closed_mesh(hull_parts[k], sk) || !to_closed_mesh(cut_parts[k], kk)) {
          return;
        }
        bool is_rounded_cleanly = false;
        if (auto e = carve(sk, kk, cluster_state, local[k], nullptr, 0, 0, is_united,
                           &is_rounded_cleanly)) {
          errors[k] = std::move(e);
          return;
        }
        is_clean[k] = is_rounded_cleanly ? 1 : 0;
        is_done[k] = append_carved(sk, solid, cut, c, carved[k], &changed, &is_changed[k]) ? 1 : 0;
      });
      progress(0.85);
      stats.timings.carve_ms = lap.next();
      for (std::size_t k = 0; k < carved.size(); ++k) {
        if (!is_done[k]) {
          failure = errors[k];
          return std::nullopt;
        }
        pieces.carved.insert(pieces.carved.end(), carved[k].begin(), carved[k].end());
        pieces.cluster_ends.push_back(static_cast<std::uint32_t>(pieces.carved.size()));
        pieces.is_changed.insert(pieces.is_changed.end(), is_changed[k].begin(),
                                 is_changed[k].end());
        stats.solid_self_intersections += local[k].solid_self_intersections;
        stats.snapped_edges += local[k].snapped_edges;
        stats.widely_snapped_clusters += local[k].widely_snapped_clusters;
        stats.cut_self_intersections += local[k].cut_self_intersections;
        stats.lifted_vertices += local[k].lifted_vertices;
        stats.united_clusters += local[k].united_clusters;
        stats.nested_differences += local[k].nested_differences;
      }
      stats.carved_clusters = carved.size();
      if (std::find(is_clean.begin(), is_clean.end(), 0) != is_clean.end())
        pieces.cluster_ends.clear();
      // The carved spans must end exactly on the rings they were cut from: the hull's border
      // edges as they were, the cut's reversed (its faces face the passage in the result).
      std::vector<std::pair<std::array<std::uint32_t, 3>, std::array<std::uint32_t, 3>>> expected,
          found;
      auto position = [&](std::uint32_t group) { return position_bits(c.group_position[group]); };
      for (const auto& [u, v] : *hull_border) expected.emplace_back(position(u), position(v));
      for (const auto& [u, v] : *cut_border) expected.emplace_back(position(v), position(u));
      // The carved triangles' directed edges (by position); a border edge is one whose reverse
      // is not among them. Each is kept by its ends in order (low, high) and its direction, so
      // that after one sort an edge and its reverse are neighbours.
      struct Edge {
        std::array<std::uint32_t, 3> low, high;
        bool is_reversed;  // the edge runs from high to low
        bool operator<(const Edge& o) const {
          return std::tie(low, high, is_reversed) < std::tie(o.low, o.high, o.is_reversed);
        }
      };
      std::vector<Edge> edges(3 * pieces.carved.size());
      tbb::parallel_for(std::size_t{0}, pieces.carved.size(), [&](std::size_t t) {
        for (int j = 0; j < 3; ++j) {
          const Corner& e0 = pieces.carved[t][j];
          const Corner& e1 = pieces.carved[t][(j + 1) % 3];
          const std::array<std::uint32_t, 3> from{e0[0], e0[1], e0[2]}, to{e1[0], e1[1], e1[2]};
          edges[3 * t + j] = to < from ? Edge{to, from, true} : Edge{from, to, false};
        }
      });
      tbb::parallel_sort(edges.begin(), edges.end());
      for (std::size_t i = 0, j = 0; i < edges.size(); i = j) {
        bool has[2] = {false, false};
        for (j = i; j < edges.size() && edges[j].low == edges[i].low &&
                    edges[j].high == edges[i].high;
             ++j)
          has[edges[j].is_reversed ? 1 : 0] = true;
        if (has[0] == has[1] || edges[i].low == edges[i].high) continue;  // both ways, or a point
        if (has[0]) found.emplace_back(edges[i].low, edges[i].high);
        else found.emplace_back(edges[i].high, edges[i].low);
      }
      std::sort(found.begin(), found.end());
      std::sort(expected.begin(), expected.end());
      if (expected != found) return std::nullopt;
      for (const auto* border : {&*hull_border, &*cut_border})
        for (const auto& [u, v] : *border) pieces.seam.push_back(u);
    }
    for (std::size_t t = 0; t < solid.triangle_count(); ++t)
      if (spans->solid_span[t] < 0) pieces.copied.push_back(static_cast<std::uint32_t>(t));
    stats.localised_spans = spans->span_count;
    stats.carved_input_triangles = hull_soup.triangles.size() + cut_soup.triangles.size();
    stats.copied_triangles = pieces.copied.size();
    stats.timings.localise_ms += lap.next();
    const bool has_uvs = !solid.uvs.empty() || !cut.uvs.empty();
    auto result = finish(std::move(pieces), solid, c, has_uvs, params, stats);
    progress(1.0);
    return result;
  }
  return std::nullopt;
}

KernelResult<BooleanResult> run(const Mesh& solid, const Mesh& cut, const BooleanParams& params) {
  if (!std::isfinite(params.min_fragment) || params.min_fragment < 0) {
    return invalid_input("min_fragment", "The minimum fragment area is " +
                                             graph::format_number(params.min_fragment) +
                                             " cm^2; it must be a finite number, 0 or more.");
  }
  if (solid.triangle_count() + cut.triangle_count() > params.max_triangle_count) {
    return too_large("solid", "The solid and the cut have " +
                                  std::to_string(solid.triangle_count() + cut.triangle_count()) +
                                  " triangles together, over the limit of " +
                                  std::to_string(params.max_triangle_count) +
                                  "; lower the sweep resolution or spline subdivisions.");
  }
  // Never backwards, also when the localised route gives up and the global one starts over.
  double reported = 0;
  const std::function<void(double)> progress = [&](double f) {
    if (f <= reported && f < 1.0) return;
    reported = f;
    if (params.report_progress) params.report_progress(f);
  };
  Lap lap;
  BooleanStats::Timings timings;
  TrackingState state;
  state.params = &params;
  // CGAL's refinement creates faces in proportion to the intersections; a few times the input
  // is far more than any cave needs, and stops runaway refinement long before it costs minutes.
  state.face_budget = std::min(4 * params.max_triangle_count,
                               2 * (solid.triangle_count() + cut.triangle_count()) + 16384);
  state.poll();

  if (auto error = check_arrays(solid, "solid")) return *error;
  if (auto error = check_arrays(cut, "cut")) return *error;
  const Combined combined = combine(solid, cut);
  // A swept cave's triangle touches the boxes of 10 to 60 others (its neighbours, and the
  // other passage at a crossing); walls shredded by noise far above the wall thickness, or a
  // tube far wider than its bends, touch hundreds to thousands, and CGAL would take minutes.
  // The localised route estimates that on its whole-cave test's own grid, before the test;
  // otherwise the estimate runs with the inputs' checks. Both read only `combined`: all at
  // once, the errors then reported in a fixed order (solid, cut, cost).
  const bool is_local = params.is_localised && is_localisable(solid, cut, combined);
  std::optional<KernelError> solid_error, cut_error;
  double overlaps = 0;
  tbb::parallel_invoke([&] { solid_error = validate(solid, combined, false, "solid"); },
                       [&] { cut_error = validate(cut, combined, true, "cut"); },
                       [&] {
                         if (!is_local) overlaps = estimate_overlaps(solid, cut, combined);
                       });
  if (solid_error) return *solid_error;
  if (cut_error) return *cut_error;
  if (overlaps > kMaxMeanOverlaps) return overlap_refusal(overlaps);
  timings.check_ms = lap.next();
  std::optional<KernelError> local_failure;
  if (is_local) {
    if (auto local = carve_locally(solid, cut, combined, params, state, progress, timings,
                                   local_failure, overlaps)) {
      // A cluster that rounds badly may round cleanly when carved with everything else.
      if (local->ok()) return std::move(*local);
      local_failure = local->error();
    }
    if (overlaps > kMaxMeanOverlaps) return overlap_refusal(overlaps);
  }
  if (solid.triangle_count() + cut.triangle_count() > params.max_global_triangle_count) {
    if (local_failure) return *local_failure;
    return KernelError{KernelErrc::kFailed, "solid",
                       "The crossings of this cave could not be carved one by one, and carving "
                       "it whole (" +
                           std::to_string(solid.triangle_count() + cut.triangle_count()) +
                           " triangles) would take too long; lower the sweep resolution or "
                           "spline subdivisions, or move passages that run side by side apart."};
  }

  // Global route: every triangle through CGAL.
  BooleanStats stats;
  lap.next();
  stats.timings.check_ms = timings.check_ms;
  SurfaceMesh s = input_mesh(solid, false);
  SurfaceMesh c = input_mesh(cut, true);
  SurfaceMesh hull;
  if (build_hull(combined, solid, cut, hull)) {
    stats.cancelled_face_pairs = combined.cancelled;
    s = std::move(hull);
  }
  progress(0.1);
  if (auto error = carve(s, c, state, stats, progress, 0.1, 0.8)) return *error;
  stats.timings.carve_ms = lap.next();
  Pieces pieces;
  if (!append_carved(s, solid, cut, combined, pieces.carved)) {
    return KernelError{KernelErrc::kFailed, "",
                       "Internal error: a carved triangle lost track of its source triangle."};
  }
  stats.carved_input_triangles = solid.triangle_count() + cut.triangle_count();
  const bool has_uvs = !solid.uvs.empty() || !cut.uvs.empty();
  auto result = finish(std::move(pieces), solid, combined, has_uvs, params, stats);
  progress(1.0);
  return result;
}

}  // namespace

KernelResult<BooleanResult> subtract_meshes(const Mesh& solid, const Mesh& cut,
                                            const BooleanParams& params) {
  try {
    return run(solid, cut, params);
  } catch (const Cancelled&) {
    return KernelError{KernelErrc::kFailed, "", "Carving was cancelled."};
  } catch (const std::length_error&) {
    return KernelError{KernelErrc::kFailed, "solid",
                       "Carving would create far more triangles than the meshes have: their "
                       "walls meet along a great many short pieces (a very thin inner radius, "
                       "walls squeezed together, or noise far above the wall thickness). Thicken "
                       "the passage, lower the Noise amplitude, or move the passages apart."};
  } catch (const std::bad_alloc&) {
    return too_large("solid", "Carving ran out of memory; lower the sweep resolution.");
  } catch (const std::exception& e) {
    return KernelError{KernelErrc::kFailed, "",
                       std::string("CGAL could not carve these meshes (") + e.what() +
                           "); move the spline points or change the noise slightly."};
  }
}

KernelResult<Mesh> concatenate_meshes(const std::vector<const Mesh*>& meshes,
                                      std::size_t max_triangle_count) {
  if (meshes.empty())
    return invalid_input("meshes", "Nothing is connected to meshes; connect one or more meshes.");
  std::size_t vertices = 0, triangles = 0, with_normals = 0, with_uvs = 0, with_sections = 0;
  for (const Mesh* m : meshes) {
    assert(m && "concatenate_meshes: null mesh");
    vertices += m->vertex_count();
    triangles += m->triangle_count();
    with_normals += m->normals.empty() ? 0 : 1;
    with_uvs += m->uvs.empty() ? 0 : 1;
    with_sections += m->sections.size() == m->vertex_count() ? 1 : 0;
  }
  if (vertices >= (std::size_t{1} << 32) || triangles > max_triangle_count) {
    return too_large("meshes", "The merged mesh would have " + std::to_string(vertices) +
                                   " vertices and " + std::to_string(triangles) +
                                   " triangles, over the limit; merge fewer or lighter meshes.");
  }
  if (with_normals != 0 && with_normals != meshes.size()) {
    return invalid_input("meshes",
                         "Some merged meshes have normals and some do not; connect "
                         "meshes of the same kind (e.g. all from Noise or Sweep).");
  }
  Mesh out;
  out.positions.reserve(vertices);
  out.indices.reserve(3 * triangles);
  if (with_normals) out.normals.reserve(vertices);
  if (with_uvs) out.uvs.reserve(vertices);
  for (const Mesh* m : meshes) {
    const auto base = static_cast<std::uint32_t>(out.positions.size());
    out.positions.insert(out.positions.end(), m->positions.begin(), m->positions.end());
    if (with_normals) out.normals.insert(out.normals.end(), m->normals.begin(), m->normals.end());
    if (with_uvs) {
      if (m->uvs.empty()) {
        out.uvs.resize(out.positions.size(), glm::vec2(0.0f));
      } else {
        out.uvs.insert(out.uvs.end(), m->uvs.begin(), m->uvs.end());
      }
    }
    if (with_sections == meshes.size())
      out.sections.insert(out.sections.end(), m->sections.begin(), m->sections.end());
    for (std::uint32_t i : m->indices) out.indices.push_back(base + i);
  }
  return out;
}

SelfIntersectionMarks mark_self_intersections(const Mesh& mesh) {
  Converted c = to_surface_mesh(mesh);
  SelfIntersectionMarks marks;
  if (!c.problem.empty()) return marks;
  marks.grotto = broken_faces(c.mesh);
  marks.cgal.assign(c.mesh.num_faces(), false);
  for (const auto& [f, g] : self_intersecting_pairs(c.mesh)) {
    marks.cgal[f] = true;
    marks.cgal[g] = true;
  }
  return marks;
}

MeshDiagnosis diagnose_mesh(const Mesh& mesh) {
  Converted c = to_surface_mesh(mesh);
  if (!c.problem.empty()) return MeshDiagnosis{};
  return diagnose(c.mesh);
}

std::vector<int> classify_points(const Mesh& mesh, const std::vector<glm::dvec3>& points) {
  std::vector<int> sides(points.size(), 0);
  Converted c = to_surface_mesh(mesh);
  if (!c.problem.empty() || !CGAL::is_closed(c.mesh)) return sides;
  const CGAL::Side_of_triangle_mesh<SurfaceMesh, K> side(c.mesh);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto s = side(Point(points[i].x, points[i].y, points[i].z));
    sides[i] = s == CGAL::ON_BOUNDED_SIDE ? 1 : s == CGAL::ON_UNBOUNDED_SIDE ? -1 : 0;
  }
  return sides;
}

std::vector<bool> segments_hit_surface(const Mesh& mesh, const std::vector<glm::dvec3>& points) {
  std::vector<bool> hits(points.size() / 2, false);
  Converted c = to_surface_mesh(mesh);
  if (!c.problem.empty()) return hits;
  using Primitive = CGAL::AABB_face_graph_triangle_primitive<SurfaceMesh>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;
  const Tree tree(faces(c.mesh).first, faces(c.mesh).second, c.mesh);
  for (std::size_t k = 0; k < hits.size(); ++k) {
    const glm::dvec3& a = points[2 * k];
    const glm::dvec3& b = points[2 * k + 1];
    hits[k] = tree.do_intersect(K::Segment_3(Point(a.x, a.y, a.z), Point(b.x, b.y, b.z)));
  }
  return hits;
}

}  // namespace grotto::kernels
