// The one translation unit that includes CGAL (STYLE.md §1, §11). Conversion from Mesh to CGAL's
// Surface_mesh and back happens here and nowhere else.
#include "nodes/kernels/boolean.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <exception>
#include <limits>
#include <map>
#include <new>
#include <string>
#include <unordered_map>
#include <utility>

#include <glm/geometric.hpp>

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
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

#include "nodes/kernels/weld.hpp"

namespace grotto::kernels {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
using FaceIndex = SurfaceMesh::Face_index;
using VertexIndex = SurfaceMesh::Vertex_index;
// Per face: the input triangle it lies on, as 4 * triangle + 2 * is_from_cut + is_reversed
// (is_reversed: the face winds opposite to its source triangle, so its normal is negated).
using OriginMap = SurfaceMesh::Property_map<FaceIndex, std::int64_t>;
constexpr std::int64_t kUnknownOrigin = -1;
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
  if (m.indices.size() % 3 != 0) {
    out.problem = "its index count is not a multiple of 3";
    return out;
  }
  for (std::uint32_t i : m.indices) {
    if (i >= m.positions.size()) {
      out.problem = "it has an index past its vertex count";
      return out;
    }
  }
  for (const glm::vec3& p : m.positions) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      out.problem = "it has a non-finite vertex position";
      return out;
    }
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
    out.problem = "it is not a consistently oriented 2-manifold (an edge is shared by more than "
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

  void before_subface_creations(FaceIndex f, SurfaceMesh& m) { state->current = state->map_of(m)[f]; }
  void after_subface_created(FaceIndex f, SurfaceMesh& m) {
    state->map_of(m)[f] = state->current;
    if (++state->created > state->face_budget) throw std::length_error("face budget");
    if ((state->created & 1023u) == 0) state->poll();
  }
  // The difference copies the cut's faces into the solid reversed.
  void after_face_copy(FaceIndex from, const SurfaceMesh& source, FaceIndex to,
                       SurfaceMesh& target) {
    const std::int64_t o = state->map_of(source)[from];
    state->map_of(target)[to] = (&source != &target && o >= 0) ? (o ^ 1) : o;
  }
  void progress_filtering_intersections(double) const { state->poll(); }
  void triangulating_faces_step() const {}
  void start_building_output() const { state->poll(); }
};

std::size_t count_self_intersections(const SurfaceMesh& m) {
  std::vector<std::pair<FaceIndex, FaceIndex>> pairs;
  PMP::self_intersections<CGAL::Sequential_tag>(m, std::back_inserter(pairs));
  return pairs.size();
}

// ---- Surface_mesh -> Mesh ------------------------------------------------------------------

struct Attributes {
  glm::vec3 normal{0.0f};
  glm::vec2 uv{0.0f};
};

// Barycentric interpolation of the input triangle's attributes at p (projected on its plane).
Attributes interpolate(const Mesh& m, std::size_t triangle, const Point& p, bool is_reversed) {
  const std::uint32_t* t = &m.indices[3 * triangle];
  const glm::dvec3 a(m.positions[t[0]]), b(m.positions[t[1]]), c(m.positions[t[2]]);
  const glm::dvec3 q(p.x(), p.y(), p.z());
  const glm::dvec3 e0 = b - a, e1 = c - a, d = q - a;
  const double d00 = glm::dot(e0, e0), d01 = glm::dot(e0, e1), d11 = glm::dot(e1, e1);
  const double d20 = glm::dot(d, e0), d21 = glm::dot(d, e1);
  const double denom = d00 * d11 - d01 * d01;
  double w1 = denom > 0 ? (d11 * d20 - d01 * d21) / denom : 0.0;
  double w2 = denom > 0 ? (d00 * d21 - d01 * d20) / denom : 0.0;
  double w0 = 1.0 - w1 - w2;
  Attributes out;
  const double sign = is_reversed ? -1.0 : 1.0;
  if (!m.normals.empty()) {
    const glm::dvec3 n = w0 * glm::dvec3(m.normals[t[0]]) + w1 * glm::dvec3(m.normals[t[1]]) +
                         w2 * glm::dvec3(m.normals[t[2]]);
    const double len = glm::length(n);
    out.normal = glm::vec3(len > 0 ? sign * n / len : glm::dvec3(0.0));
  }
  if (glm::length(glm::dvec3(out.normal)) == 0.0) {
    const glm::dvec3 n = glm::cross(e0, e1);
    const double len = glm::length(n);
    out.normal = glm::vec3(len > 0 ? sign * n / len : glm::dvec3(0, 1, 0));
  }
  if (!m.uvs.empty()) {
    out.uv = glm::vec2(w0 * glm::dvec2(m.uvs[t[0]]) + w1 * glm::dvec2(m.uvs[t[1]]) +
                       w2 * glm::dvec2(m.uvs[t[2]]));
  }
  return out;
}

std::uint32_t bits_of(float f) {
  if (f == 0.0f) f = 0.0f;  // +0 and -0 share a key
  std::uint32_t b;
  std::memcpy(&b, &f, sizeof b);
  return b;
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

KernelError input_error(const char* port, const std::string& problem) {
  return invalid_input(port, std::string("The ") + port + " mesh cannot be carved: " + problem +
                                 ". Connect a closed solid (e.g. Sweep's tube or tunnel, after "
                                 "Noise).");
}

// Validates one input and returns its Surface_mesh with origins set, or an error.
KernelResult<SurfaceMesh> prepare(const Mesh& m, const char* port, bool is_cut) {
  if (m.indices.empty()) return input_error(port, "it has no triangles");
  Converted c = to_surface_mesh(m);
  if (!c.problem.empty()) return input_error(port, c.problem);
  SurfaceMesh& sm = c.mesh;
  if (!CGAL::is_closed(sm)) return input_error(port, "it is open (it has border edges)");
  for (FaceIndex f : sm.faces()) {
    if (PMP::is_degenerate_triangle_face(f, sm)) {
      return input_error(port, "triangle " + std::to_string(std::size_t(f)) +
                                   " is degenerate (its corners are collinear)");
    }
  }
  if (!(PMP::volume(sm) > 0)) {
    return input_error(port, "it is inside out (its volume is not positive)");
  }
  auto origin = sm.add_property_map<FaceIndex, std::int64_t>("f:origin", kUnknownOrigin).first;
  std::size_t i = 0;
  for (FaceIndex f : sm.faces()) origin[f] = make_origin(i++, is_cut);
  return std::move(sm);
}

// solid - cut = (solid + cut) - cut. Where a cut triangle is the solid's triangle reversed (the
// tunnel wall and the tube's inner wall, bit for bit after Noise), the pair cancels in the sum:
// it adds nothing to the winding number. What is left is the outer hull (outer wall, annular
// caps, the cut's end discs), which meets the cut only at real crossings and at the discs, so
// CGAL no longer corefines thousands of coplanar pairs. Returns the number of pairs cancelled,
// or 0 (and leaves `hull` empty) when nothing cancels or the sum is not a closed 2-manifold; the
// caller then uses the solid as it is.
std::size_t cancel_coincident_faces(const Mesh& solid, const Mesh& cut, SurfaceMesh& hull) {
  std::vector<glm::vec3> positions = solid.positions;
  positions.insert(positions.end(), cut.positions.begin(), cut.positions.end());
  const Weld weld = weld_identical_positions(positions);
  const auto cut_base = static_cast<std::uint32_t>(solid.positions.size());
  using Tri = std::array<std::uint32_t, 3>;
  auto corners = [&](const Mesh& m, std::size_t t, std::uint32_t base) {
    return Tri{weld.group[base + m.indices[3 * t]], weld.group[base + m.indices[3 * t + 1]],
               weld.group[base + m.indices[3 * t + 2]]};
  };
  auto sorted = [](Tri t) {
    std::sort(t.begin(), t.end());
    return t;
  };
  struct TriHash {
    std::size_t operator()(const Tri& t) const {
      return (t[0] * 0x9e3779b97f4a7c15ull) ^ (t[1] * 0xc2b2ae3d27d4eb4full) ^ (t[2] * 0x165667b19e3779f9ull);
    }
  };
  std::unordered_map<Tri, std::uint32_t, TriHash> solid_faces;
  solid_faces.reserve(solid.triangle_count());
  for (std::size_t t = 0; t < solid.triangle_count(); ++t)
    solid_faces.emplace(sorted(corners(solid, t, 0)), static_cast<std::uint32_t>(t));
  std::vector<bool> solid_gone(solid.triangle_count(), false), cut_gone(cut.triangle_count(), false);
  std::size_t cancelled = 0;
  for (std::size_t t = 0; t < cut.triangle_count(); ++t) {
    const Tri c = corners(cut, t, cut_base);
    auto it = solid_faces.find(sorted(c));
    if (it == solid_faces.end() || solid_gone[it->second]) continue;
    const Tri s = corners(solid, it->second, 0);
    const Tri reversed = {c[0], c[2], c[1]};
    const bool is_opposite = (s == reversed) || (s == Tri{reversed[1], reversed[2], reversed[0]}) ||
                             (s == Tri{reversed[2], reversed[0], reversed[1]});
    if (!is_opposite) continue;
    solid_gone[it->second] = true;
    cut_gone[t] = true;
    ++cancelled;
  }
  if (cancelled == 0) return 0;

  std::vector<Point> points(weld.group_count);
  for (std::size_t v = 0; v < positions.size(); ++v)
    points[weld.group[v]] = Point(positions[v].x, positions[v].y, positions[v].z);
  std::vector<Tri> triangles;
  std::vector<std::int64_t> origins;
  for (std::size_t t = 0; t < solid.triangle_count(); ++t) {
    if (solid_gone[t]) continue;
    triangles.push_back(corners(solid, t, 0));
    origins.push_back(make_origin(t, false));
  }
  for (std::size_t t = 0; t < cut.triangle_count(); ++t) {
    if (cut_gone[t]) continue;
    triangles.push_back(corners(cut, t, cut_base));
    origins.push_back(make_origin(t, true));
  }
  if (triangles.empty() || !PMP::is_polygon_soup_a_polygon_mesh(triangles)) return 0;
  PMP::polygon_soup_to_polygon_mesh(points, triangles, hull);
  if (hull.number_of_faces() != triangles.size() || !CGAL::is_closed(hull)) {
    hull.clear();
    return 0;
  }
  auto origin = hull.add_property_map<FaceIndex, std::int64_t>("f:origin", kUnknownOrigin).first;
  std::size_t i = 0;
  for (FaceIndex f : hull.faces()) origin[f] = origins[i++];
  return cancelled;
}

std::array<float, 3> rounded(const Point& p) {
  return {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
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

KernelError unresolved(const char* what) {
  return KernelError{KernelErrc::kFailed, what,
                     std::string("The ") + what +
                         " crosses itself in a way that could not be resolved (e.g. three "
                         "surfaces meeting along one line); move the spline points or change "
                         "the noise slightly."};
}

KernelResult<BooleanResult> run(const Mesh& solid, const Mesh& cut, const BooleanParams& params) {
  if (!std::isfinite(params.min_fragment) || params.min_fragment < 0) {
    return invalid_input("min_fragment", "The minimum fragment area is " +
                                             std::to_string(params.min_fragment) +
                                             " cm^2; it must be a finite number, 0 or more.");
  }
  if (solid.triangle_count() + cut.triangle_count() > params.max_triangle_count) {
    return too_large("solid", "The solid and the cut have " +
                                  std::to_string(solid.triangle_count() + cut.triangle_count()) +
                                  " triangles together, over the limit of " +
                                  std::to_string(params.max_triangle_count) +
                                  "; lower the sweep resolution or spline subdivisions.");
  }
  auto progress = [&](double f) {
    if (params.report_progress) params.report_progress(f);
  };
  TrackingState state;
  state.params = &params;
  state.face_budget = 4 * params.max_triangle_count;
  state.poll();

  auto prepared_solid = prepare(solid, "solid", false);
  if (!prepared_solid.ok()) return prepared_solid.error();
  auto prepared_cut = prepare(cut, "cut", true);
  if (!prepared_cut.ok()) return prepared_cut.error();
  SurfaceMesh s = std::move(prepared_solid).value();
  SurfaceMesh c = std::move(prepared_cut).value();
  SurfaceMesh hull;
  BooleanStats stats;
  stats.cancelled_face_pairs = cancel_coincident_faces(solid, cut, hull);
  if (stats.cancelled_face_pairs > 0) s = std::move(hull);
  state.maps = {{&s, s.property_map<FaceIndex, std::int64_t>("f:origin").first},
                {&c, c.property_map<FaceIndex, std::int64_t>("f:origin").first}};
  progress(0.1);

  // Self-union first: corefining self-intersecting inputs returns true with a wrong,
  // self-intersecting result on CGAL 5.5.1 (issue 3), so the difference only ever sees
  // intersection-free meshes. Sequential on purpose: running the two in parallel changed the
  // face order of the result from run to run (CGAL orders some work by address).
  const std::pair<SurfaceMesh*, std::size_t*> repairs[] = {
      {&s, &stats.solid_self_intersections}, {&c, &stats.cut_self_intersections}};
  for (auto [mesh, count] : repairs) {
    state.poll();
    *count = count_self_intersections(*mesh);
    if (*count == 0) continue;
    OriginVisitor v;
    v.state = &state;
    const bool is_fixed = PMP::experimental::autorefine_and_remove_self_intersections(
        *mesh, PMP::parameters::visitor(v));
    if (!is_fixed || PMP::does_self_intersect<CGAL::Sequential_tag>(*mesh)) {
      return unresolved(mesh == &s ? "solid" : "cut");
    }
    progress(mesh == &s ? 0.35 : 0.55);
  }
  OriginVisitor visitor;
  visitor.state = &state;

  state.poll();
  const bool is_done = PMP::corefine_and_compute_difference(
      s, c, s, PMP::parameters::visitor(visitor), PMP::parameters::default_values(),
      PMP::parameters::default_values());
  if (!is_done) {
    return KernelError{KernelErrc::kFailed, "",
                       "The difference of solid and cut is not a valid solid (CGAL refused it); "
                       "check that the cut is not exactly touching the solid's outside."};
  }
  progress(0.8);
  if (!round_to_float(s)) {
    return KernelError{KernelErrc::kFailed, "",
                       "The carved cave cannot be rounded to float32 without breaking its "
                       "surface; move the cave closer to the origin or change the noise."};
  }

  // Fragments: connected pieces below min_fragment in area.
  auto component = s.add_property_map<FaceIndex, std::size_t>("f:cc", 0).first;
  const std::size_t component_count = PMP::connected_components(s, component);
  std::vector<double> areas(component_count, 0.0);
  for (FaceIndex f : s.faces()) areas[component[f]] += PMP::face_area(f, s);
  std::vector<bool> is_kept(component_count, true);
  for (std::size_t k = 0; k < component_count; ++k) {
    if (areas[k] < params.min_fragment) {
      is_kept[k] = false;
      ++stats.removed_fragment_count;
      stats.removed_fragment_area += areas[k];
    } else {
      ++stats.component_count;
    }
  }
  if (stats.component_count == 0) {
    return KernelError{KernelErrc::kFailed, "",
                       "The carved cave is empty: the cut removes the whole solid, or every "
                       "piece is smaller than min_fragment. Check that solid and cut are the "
                       "tube and tunnel of the same sweep, or lower min_fragment."};
  }
  std::vector<FaceIndex> dropped;
  for (FaceIndex f : s.faces())
    if (!is_kept[component[f]]) dropped.push_back(f);
  for (FaceIndex f : dropped) CGAL::Euler::remove_face(s.halfedge(f), s);
  // CGAL's self-intersection test indexes faces 0..n-1: drop the removed ones first.
  s.collect_garbage();


  // Corners as plain values; triangles are put in a canonical order (each rotated to start at
  // its smallest corner, then sorted) because CGAL's face order can change from run to run for
  // the same geometry. Vertices are then numbered by first use.
  using Corner = std::array<std::uint32_t, 8>;  // position, normal, uv bits
  const OriginMap origin = state.maps.front().second;
  const bool has_uvs = !solid.uvs.empty() || !cut.uvs.empty();
  std::vector<std::array<Corner, 3>> triangles;
  triangles.reserve(s.number_of_faces());
  for (FaceIndex f : s.faces()) {
    const std::int64_t o = origin[f];
    if (o == kUnknownOrigin) {
      return KernelError{KernelErrc::kFailed, "",
                         "Internal error: a carved triangle lost track of its source triangle."};
    }
    const bool is_from_cut = (o & 2) != 0;
    const Mesh& source = is_from_cut ? cut : solid;
    const auto triangle = static_cast<std::size_t>(o / 4);
    std::array<Corner, 3> t{};
    int k = 0;
    for (VertexIndex v : s.vertices_around_face(s.halfedge(f))) {
      const Point& p = s.point(v);
      const Attributes a = interpolate(source, triangle, p, (o & 1) != 0);
      t[k++] = {bits_of(static_cast<float>(p.x())), bits_of(static_cast<float>(p.y())),
                bits_of(static_cast<float>(p.z())), bits_of(a.normal.x), bits_of(a.normal.y),
                bits_of(a.normal.z), bits_of(a.uv.x), bits_of(a.uv.y)};
    }
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    triangles.push_back(t);
  }
  std::sort(triangles.begin(), triangles.end());
  BooleanResult result;
  Mesh& out = result.mesh;
  std::map<Corner, std::uint32_t> corners;
  auto as_float = [](std::uint32_t b) {
    float f;
    std::memcpy(&f, &b, sizeof f);
    return f;
  };
  for (const auto& t : triangles) {
    for (const Corner& corner : t) {
      auto [it, is_new] =
          corners.try_emplace(corner, static_cast<std::uint32_t>(out.positions.size()));
      if (is_new) {
        out.positions.emplace_back(as_float(corner[0]), as_float(corner[1]), as_float(corner[2]));
        out.normals.emplace_back(as_float(corner[3]), as_float(corner[4]), as_float(corner[5]));
        if (has_uvs) out.uvs.emplace_back(as_float(corner[6]), as_float(corner[7]));
      }
      out.indices.push_back(it->second);
    }
  }
  // The float32 mesh as a consumer sees it (bit-identical positions welded) must still be a
  // closed 2-manifold; intersections or flat triangles made by rounding are counted.
  Converted welded = to_surface_mesh(out);
  if (!welded.problem.empty() || !CGAL::is_closed(welded.mesh)) {
    return KernelError{KernelErrc::kFailed, "",
                       "The carved cave is not a closed surface after rounding to float32 (" +
                           (welded.problem.empty() ? std::string("open edges") : welded.problem) +
                           "); move the cave closer to the origin or change the noise slightly."};
  }
  if (params.check_rounding) {
    stats.rounding_self_intersections = count_self_intersections(welded.mesh);
    for (FaceIndex f : welded.mesh.faces())
      if (PMP::is_degenerate_triangle_face(f, welded.mesh)) ++stats.rounding_degenerate_count;
  }
  result.stats = stats;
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
    return too_large("solid", "Carving would create more than " +
                                  std::to_string(4 * params.max_triangle_count) +
                                  " triangles; lower the sweep resolution or the noise.");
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
  if (meshes.empty()) return invalid_input("meshes", "Nothing is connected to meshes; connect one or more meshes.");
  std::size_t vertices = 0, triangles = 0, with_normals = 0, with_uvs = 0;
  for (const Mesh* m : meshes) {
    assert(m && "concatenate_meshes: null mesh");
    vertices += m->vertex_count();
    triangles += m->triangle_count();
    with_normals += m->normals.empty() ? 0 : 1;
    with_uvs += m->uvs.empty() ? 0 : 1;
  }
  if (vertices >= (std::size_t{1} << 32) || triangles > max_triangle_count) {
    return too_large("meshes", "The merged mesh would have " + std::to_string(vertices) +
                                   " vertices and " + std::to_string(triangles) +
                                   " triangles, over the limit; merge fewer or lighter meshes.");
  }
  if (with_normals != 0 && with_normals != meshes.size()) {
    return invalid_input("meshes", "Some merged meshes have normals and some do not; connect "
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
    for (std::uint32_t i : m->indices) out.indices.push_back(base + i);
  }
  return out;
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
