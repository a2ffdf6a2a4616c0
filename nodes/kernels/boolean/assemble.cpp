#include "nodes/kernels/boolean/assemble.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstring>

#include <tbb/parallel_invoke.h>
#include <glm/geometric.hpp>

#include "nodes/kernels/union_find.hpp"

namespace grotto::kernels::boolean_stages {
namespace {

std::uint32_t bits_of(float f) {
  if (f == 0.0f) f = 0.0f;  // +0 and -0 share a key
  std::uint32_t b;
  std::memcpy(&b, &f, sizeof b);
  return b;
}

float as_float(std::uint32_t b) {
  float f;
  std::memcpy(&f, &b, sizeof f);
  return f;
}

}  // namespace

Attributes interpolate(const Mesh& m, std::size_t triangle, const Point& p, bool is_reversed) {
  const std::uint32_t* t = &m.indices[3 * triangle];
  const double sign = is_reversed ? -1.0 : 1.0;
  // At a corner of the source triangle: that vertex's own attributes, bit for bit, so carved
  // faces and untouched ones agree where they meet.
  for (int k = 0; k < 3; ++k) {
    const glm::vec3& v = m.positions[t[k]];
    if (!m.normals.empty() && p.x() == v.x && p.y() == v.y && p.z() == v.z) {
      Attributes out;
      out.normal = glm::vec3(sign * glm::dvec3(m.normals[t[k]]));
      if (!m.uvs.empty()) out.uv = m.uvs[t[k]];
      return out;
    }
  }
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

std::string centre_text(const CGAL::Bbox_3& box) {
  auto number = [](double x) { return std::to_string(static_cast<long long>(std::llround(x))); };
  return "(" + number((box.xmin() + box.xmax()) / 2) + ", " +
         number((box.ymin() + box.ymax()) / 2) + ", " + number((box.zmin() + box.zmax()) / 2) +
         ") cm";
}

Corner make_corner(const glm::vec3& p, const Attributes& a) {
  return {bits_of(p.x),        bits_of(p.y),        bits_of(p.z),    bits_of(a.normal.x),
          bits_of(a.normal.y), bits_of(a.normal.z), bits_of(a.uv.x), bits_of(a.uv.y)};
}

std::array<std::uint32_t, 3> position_bits(const glm::vec3& p) {
  return {bits_of(p.x), bits_of(p.y), bits_of(p.z)};
}

namespace {

// mark_intersecting(points, triangles, &is_tested, marks) given only the triangles that can
// meet a tested one: those whose bounding box reaches a cell that a tested triangle's box
// touches, on a grid of cells twice the tested boxes' median size, kept as one bit per cell
// hashed into about 64 bits per tested triangle, up to 2^22 (a collision only lets a triangle
// in). Each cell index is a monotonic
// function of the coordinate, so two boxes that overlap share a cell: no pair that could meet
// is left out, and the marks and count are the same as over all triangles. On the localised
// route the tested triangles lie at the crossings, and most of a cave's triangles are then not
// even boxed by the broad phase (a looping N = 512 cave: 222 k triangles near with 64 cells
// along the whole cave, 120 k with these). With `partners`, only pairs of a tested triangle and
// one in `partners` are tested; the broad phase then follows whichever of the two sets has
// fewer triangles near (a crossing's seam, or its changed triangles).
std::size_t mark_near_tested(const std::vector<Point>& points, const std::vector<Tri>& triangles,
                             const std::vector<bool>& is_tested, std::vector<bool>& marks,
                             const std::vector<bool>* partners = nullptr) {
  constexpr std::int64_t kMostCells = 4096;  // per box; a wider untested box is taken as near
  auto box_of = [&](const Tri& t) {
    return points[t[0]].bbox() + points[t[1]].bbox() + points[t[2]].bbox();
  };
  marks.assign(triangles.size(), false);
  CGAL::Bbox_3 bounds;
  std::vector<double> extents;
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    if (!is_tested[t]) continue;
    const CGAL::Bbox_3 b = box_of(triangles[t]);
    bounds += b;
    extents.push_back(std::max({b.xmax() - b.xmin(), b.ymax() - b.ymin(), b.zmax() - b.zmin()}));
  }
  if (extents.empty()) return 0;
  const double lo[3] = {bounds.xmin(), bounds.ymin(), bounds.zmin()};
  const double extent =
      std::max({bounds.xmax() - lo[0], bounds.ymax() - lo[1], bounds.zmax() - lo[2]});
  const auto middle = extents.begin() + static_cast<std::ptrdiff_t>(extents.size() / 2);
  std::nth_element(extents.begin(), middle, extents.end());
  // Twice the median box, and never more than 2^16 cells along the extent (each tested box
  // then spans few cells; one that spans too many makes the cells coarser).
  double size = std::max(2 * *middle, extent / 65536);
  if (!(size > 0)) size = 1.0;
  // Clamped (monotonic still) so that a far box cannot overflow the index.
  auto cell = [&](double v, int a) {
    return static_cast<std::int64_t>(std::clamp(std::floor((v - lo[a]) / size), -1e12, 1e12));
  };
  // The box's cells, or kMostCells + 1 for more.
  auto span = [&](const CGAL::Bbox_3& b) {
    std::int64_t count = 1;
    for (int a = 0; a < 3; ++a) {
      count *= cell(b.max(a), a) - cell(b.min(a), a) + 1;
      if (count > kMostCells) return kMostCells + 1;
    }
    return count;
  };
  for (std::size_t t = 0; t < triangles.size(); ++t)
    while (is_tested[t] && span(box_of(triangles[t])) > kMostCells) size *= 2;
  // About 64 bits per tested triangle (a few cells each), from 2^12 to 2^22 bits.
  const int filter_bits = std::clamp(static_cast<int>(std::bit_width(64 * extents.size())), 12, 22);
  std::vector<std::uint64_t> touched((std::size_t{1} << filter_bits) / 64, 0);
  // Calls f(bit) for every cell of the box's range, until it returns true; whether one did.
  auto any_cell = [&](const CGAL::Bbox_3& b, auto&& f) {
    const std::int64_t x0 = cell(b.xmin(), 0), x1 = cell(b.xmax(), 0), y0 = cell(b.ymin(), 1),
                       y1 = cell(b.ymax(), 1), z0 = cell(b.zmin(), 2), z1 = cell(b.zmax(), 2);
    for (std::int64_t x = x0; x <= x1; ++x)
      for (std::int64_t y = y0; y <= y1; ++y)
        for (std::int64_t z = z0; z <= z1; ++z) {
          const std::uint64_t key = (static_cast<std::uint64_t>(x) * 0x9E3779B97F4A7C15ull) ^
                                    (static_cast<std::uint64_t>(y) * 0xC2B2AE3D27D4EB4Full) ^
                                    (static_cast<std::uint64_t>(z) * 0x165667B19E3779F9ull);
          if (f(static_cast<std::size_t>((key * 0xD6E8FEB86659FD93ull) >> (64 - filter_bits))))
            return true;
        }
    return false;
  };
  for (std::size_t t = 0; t < triangles.size(); ++t)
    if (is_tested[t])
      any_cell(box_of(triangles[t]), [&](std::size_t i) {
        touched[i / 64] |= std::uint64_t{1} << (i % 64);
        return false;
      });
  std::vector<std::uint32_t> near;
  std::vector<Tri> near_triangles;
  std::vector<bool> near_tested, near_partners;
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    if (!is_tested[t]) {
      const CGAL::Bbox_3 b = box_of(triangles[t]);
      if (!CGAL::do_overlap(b, bounds)) continue;
      if (span(b) <= kMostCells &&
          !any_cell(b, [&](std::size_t i) { return (touched[i / 64] >> (i % 64) & 1) != 0; }))
        continue;
    }
    near.push_back(static_cast<std::uint32_t>(t));
    near_triangles.push_back(triangles[t]);
    near_tested.push_back(is_tested[t]);
    if (partners) near_partners.push_back((*partners)[t]);
  }
  std::vector<bool> near_marks;
  const bool is_partners_fewer =
      partners && std::count(near_partners.begin(), near_partners.end(), true) <
                      std::count(near_tested.begin(), near_tested.end(), true);
  const std::size_t count =
      is_partners_fewer
          ? mark_intersecting(points, near_triangles, &near_partners, near_marks, &near_tested)
          : mark_intersecting(points, near_triangles, &near_tested, near_marks,
                              partners ? &near_partners : nullptr);
  for (std::size_t k = 0; k < near.size(); ++k) marks[near[k]] = near_marks[k];
  return count;
}

// Whether Pieces::cluster_ends covers the carved triangles (the first of `welded`) and no two
// clusters' bounding boxes meet.
bool are_clusters_apart(const Pieces& pieces, const std::vector<Tri>& welded,
                        const std::vector<Point>& points) {
  if (pieces.cluster_ends.empty() || pieces.cluster_ends.back() != pieces.carved.size())
    return false;
  std::vector<CGAL::Bbox_3> boxes(pieces.cluster_ends.size());
  for (std::size_t k = 0, t = 0; k < boxes.size(); ++k)
    for (; t < pieces.cluster_ends[k]; ++t)
      for (std::uint32_t v : welded[t]) boxes[k] += points[v].bbox();
  std::sort(boxes.begin(), boxes.end(),
            [](const CGAL::Bbox_3& a, const CGAL::Bbox_3& b) { return a.xmin() < b.xmin(); });
  for (std::size_t i = 0; i < boxes.size(); ++i)
    for (std::size_t j = i + 1; j < boxes.size() && boxes[j].xmin() <= boxes[i].xmax(); ++j)
      if (CGAL::do_overlap(boxes[i], boxes[j])) return false;
  return true;
}

}  // namespace

KernelResult<BooleanResult> finish(Pieces pieces, const Mesh& solid, const Combined& c,
                                   bool has_uvs, const BooleanParams& params, BooleanStats stats) {
  const auto start = std::chrono::steady_clock::now();
  // Point ids: the combined weld groups for copied triangles (and carved corners on the seam),
  // fresh ids past them for every other carved position.
  const std::size_t carved_count = pieces.carved.size();
  const std::size_t count = carved_count + pieces.copied.size();
  std::vector<Point> points;
  points.reserve(c.weld.group_count + carved_count);
  for (const glm::vec3& q : c.group_position) points.emplace_back(q.x, q.y, q.z);
  BitsIndex<3> ids(pieces.seam.size() + carved_count);
  for (std::uint32_t g : pieces.seam) ids.try_emplace(position_bits(c.group_position[g]), g);
  std::vector<Tri> welded(count);
  for (std::size_t t = 0; t < carved_count; ++t) {
    for (int k = 0; k < 3; ++k) {
      const Corner& corner = pieces.carved[t][k];
      const auto [id, is_new] = ids.try_emplace({corner[0], corner[1], corner[2]},
                                                static_cast<std::uint32_t>(points.size()));
      if (is_new)
        points.emplace_back(as_float(corner[0]), as_float(corner[1]), as_float(corner[2]));
      welded[t][k] = id;
    }
  }
  for (std::size_t i = 0; i < pieces.copied.size(); ++i)
    welded[carved_count + i] = c.corners(solid, pieces.copied[i], false);
  // The triangles the rounding check tests against all the others (Pieces::is_changed).
  std::vector<bool> is_tested(count, false);
  for (std::size_t t = 0; t < carved_count; ++t)
    is_tested[t] = pieces.is_changed.empty() || pieces.is_changed[t] != 0;

  // The surface check and the rounding check read the same triangles: both at once.
  const bool is_rounding_checked = params.check_rounding && carved_count > 0;
  // Each cluster was tested whole after its rounding (Pieces::cluster_ends). When no two
  // clusters' boxes meet, a carved triangle can then only meet a copied one: only those pairs
  // are tested (at a looping cave's crossing, the carved triangles' pairs are most).
  std::vector<bool> is_copied;
  if (is_rounding_checked && are_clusters_apart(pieces, welded, points)) {
    is_copied.assign(count, false);
    std::fill(is_copied.begin() + static_cast<std::ptrdiff_t>(carved_count), is_copied.end(), true);
  }
  EdgeTable table;
  std::string problem;
  std::vector<bool> marks;
  tbb::parallel_invoke(
      [&] { problem = manifold_problem(welded, static_cast<std::uint32_t>(points.size()), table); },
      [&] {
        if (is_rounding_checked)
          stats.rounding_self_intersections = mark_near_tested(
              points, welded, is_tested, marks, is_copied.empty() ? nullptr : &is_copied);
      });
  if (!problem.empty()) {
    return KernelError{KernelErrc::kFailed, "",
                       "The carved cave is not a closed surface after rounding to float32 (" +
                           problem +
                           "); move the cave closer to the origin or change the noise "
                           "slightly."};
  }
  if (is_rounding_checked) {
    CGAL::Bbox_3 broken;
    for (std::size_t t = 0; t < count; ++t) {
      const Tri& w = welded[t];
      const bool is_flat =
          t < carved_count && CGAL::collinear(points[w[0]], points[w[1]], points[w[2]]);
      stats.rounding_degenerate_count += is_flat ? 1 : 0;
      if (is_flat || marks[t])
        broken += points[w[0]].bbox() + points[w[1]].bbox() + points[w[2]].bbox();
    }
    if (stats.rounding_self_intersections > 0 || stats.rounding_degenerate_count > 0) {
      return KernelError{
          KernelErrc::kFailed, "solid",
          "Rounding the carved cave to float32 made " +
              std::to_string(stats.rounding_self_intersections) +
              " triangles intersect others and " +
              std::to_string(stats.rounding_degenerate_count) + " flat, around " +
              centre_text(broken) +
              ": walls there are closer together than float32 can keep apart (squeezed by a bend "
              "tighter than the tube, or far from the origin). Move the spline points there "
              "apart, make the tube narrower, or move the cave closer to the origin."};
    }
  }

  // Pieces of surface: triangles joined across each edge (to its twin's triangle).
  UnionFind pieces_of(count);
  auto find = [&](std::uint32_t x) { return pieces_of.find(x); };
  for (std::size_t k = 0; k < table.twin.size(); ++k)
    pieces_of.unite(static_cast<std::uint32_t>(k / 3), table.twin[k] / 3);
  std::vector<double> areas(count, 0.0);  // per root
  for (std::size_t t = 0; t < count; ++t) {
    auto point = [&](int k) {
      const Point& q = points[welded[t][k]];
      return glm::dvec3(q.x(), q.y(), q.z());
    };
    areas[find(static_cast<std::uint32_t>(t))] +=
        0.5 * glm::length(glm::cross(point(1) - point(0), point(2) - point(0)));
  }
  for (std::size_t t = 0; t < count; ++t) {
    if (find(static_cast<std::uint32_t>(t)) != t) continue;
    if (areas[t] < params.min_fragment) {
      ++stats.removed_fragment_count;
      stats.removed_fragment_area += areas[t];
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
  auto is_kept = [&](std::size_t t) {
    return areas[find(static_cast<std::uint32_t>(t))] >= params.min_fragment;
  };
  std::vector<CornerTriangle> carved;
  carved.reserve(carved_count);
  for (std::size_t t = 0; t < carved_count; ++t) {
    if (!is_kept(t)) continue;
    CornerTriangle tri = pieces.carved[t];
    std::rotate(tri.begin(), std::min_element(tri.begin(), tri.end()), tri.end());
    carved.push_back(tri);
  }
  std::sort(carved.begin(), carved.end());

  BooleanResult result;
  Mesh& out = result.mesh;
  BitsIndex<8> corners(2 * carved.size() + pieces.seam.size());
  out.indices.reserve(3 * count);
  out.positions.reserve(carved.size() + solid.vertex_count());
  out.normals.reserve(out.positions.capacity());
  if (has_uvs) out.uvs.reserve(out.positions.capacity());
  auto add_vertex = [&](const Corner& corner) {
    out.positions.emplace_back(as_float(corner[0]), as_float(corner[1]), as_float(corner[2]));
    out.normals.emplace_back(as_float(corner[3]), as_float(corner[4]), as_float(corner[5]));
    if (has_uvs) out.uvs.emplace_back(as_float(corner[6]), as_float(corner[7]));
  };
  auto emit = [&](const Corner& corner) {
    const auto [id, is_new] =
        corners.try_emplace(corner, static_cast<std::uint32_t>(out.positions.size()));
    if (is_new) add_vertex(corner);
    return id;
  };
  for (const CornerTriangle& t : carved)
    for (const Corner& corner : t) out.indices.push_back(emit(corner));
  // Copied triangles keep their vertices: one output vertex per solid vertex (found among the
  // carved corners on the seam), unless the solid has no normals and each face brings its own.
  // Such a vertex's corner can equal another output corner only where its position is shared:
  // by a carved corner (then it is among `ids`' positions) or by another solid vertex (in its
  // weld group). Every other one is a vertex of its own, and `corners` needs no entry for it:
  // no later corner can equal it either.
  constexpr std::uint32_t kUnset = ~std::uint32_t{0};
  std::vector<std::uint32_t> vertex_of(solid.normals.empty() ? 0 : solid.vertex_count(), kUnset);
  std::vector<std::uint8_t> solid_vertices_in_group;  // per weld group: 0, 1, or 2 for more
  if (!vertex_of.empty()) {
    solid_vertices_in_group.assign(c.weld.group_count, 0);
    for (std::size_t v = 0; v < solid.vertex_count(); ++v) {
      std::uint8_t& n = solid_vertices_in_group[c.weld.group[v]];
      n = n < 2 ? n + 1 : 2;
    }
  }
  for (std::size_t i = 0; i < pieces.copied.size(); ++i) {
    if (!is_kept(carved_count + i)) continue;
    const std::uint32_t t = pieces.copied[i];
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = solid.indices[3 * t + k];
      if (!vertex_of.empty() && vertex_of[v] != kUnset) {
        out.indices.push_back(vertex_of[v]);
        continue;
      }
      const glm::vec3& p = solid.positions[v];
      Attributes a;
      if (solid.normals.empty()) {
        a = interpolate(solid, t, Point(p.x, p.y, p.z), false);  // the face normal
      } else {
        a.normal = solid.normals[v];
        if (!solid.uvs.empty()) a.uv = solid.uvs[v];
      }
      const Corner corner = make_corner(p, a);
      std::uint32_t id;
      if (!vertex_of.empty() && solid_vertices_in_group[c.weld.group[v]] == 1 &&
          !ids.contains({corner[0], corner[1], corner[2]})) {
        id = static_cast<std::uint32_t>(out.positions.size());
        add_vertex(corner);
      } else {
        id = emit(corner);
      }
      if (!vertex_of.empty()) vertex_of[v] = id;
      out.indices.push_back(id);
    }
  }
  result.stats = stats;
  result.stats.timings.finish_ms +=
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace grotto::kernels::boolean_stages
