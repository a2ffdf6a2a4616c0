// Boolean, stage 1: inputs welded together, checks on plain triangle arrays, intersection marks
// (nodes/kernels/boolean/checks.hpp). EPICK predicates only; no Surface_mesh.
#include "nodes/kernels/boolean/checks.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "nodes/kernels/overlap.hpp"

namespace grotto::kernels::boolean_stages {
namespace {

float float_below(double x) {
  float f = static_cast<float>(x);
  if (static_cast<double>(f) > x) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
  return f;
}
float float_above(double x) {
  float f = static_cast<float>(x);
  if (static_cast<double>(f) < x) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}

// Predicts the intersection work before doing it: the boxes of a fixed sample of triangles are
// collided with all boxes, giving the mean number of other boxes a triangle's box touches. The
// solid, boxes [0, solid_count), and the cut, the rest, are sampled apart and the larger mean is
// returned (OverlapSample).
double mean_box_overlaps(const std::vector<Box3>& boxes, std::size_t solid_count) {
  OverlapSample sample(boxes.size(), [&](std::size_t i) { return i < solid_count ? 0 : 1; });
  if (sample.boxes().empty()) return 0;
  auto done = for_each_overlapping_pair(
      boxes, &sample.boxes(), [&](const BoxPair* pairs, std::size_t n) { sample.count(pairs, n); });
  if (!done.ok()) throw std::runtime_error(done.error().message);
  return sample.mean();
}

}  // namespace

// The problem in the words of this kernel's messages, or "" for none.
const char* defect_text(MeshDefect d) {
  switch (d) {
    case MeshDefect::kNone:
      return "";
    case MeshDefect::kNoTriangles:
      return "it has no triangles";
    case MeshDefect::kPartialTriangle:
      return "its index count is not a multiple of 3";
    case MeshDefect::kIndexPastVertices:
      return "it has an index past its vertex count";
    case MeshDefect::kNonFinitePosition:
      return "it has a non-finite vertex position";
    case MeshDefect::kNormalCount:
      return "it has a normal count that is neither 0 nor its vertex count";
    case MeshDefect::kUvCount:
      return "it has a UV count that is neither 0 nor its vertex count";
    case MeshDefect::kTooManyVertices:
      return "it has more vertices than 32-bit indices can reach";
  }
  return "";
}


KernelError input_error(const char* port, const std::string& problem) {
  return invalid_input(port, std::string("The ") + port + " mesh cannot be carved: " + problem +
                                 ". Connect a closed solid (e.g. Sweep's tube or tunnel, after "
                                 "Noise).");
}

// The basic checks that come before welding: triangles, indices in range, finite positions.
std::optional<KernelError> check_arrays(const Mesh& m, const char* port) {
  MeshRequirements needs;
  needs.checks_uvs = true;
  const MeshDefect d = find_mesh_defect(m, needs);
  if (d != MeshDefect::kNone) return input_error(port, defect_text(d));
  return std::nullopt;
}



Combined combine(const Mesh& solid, const Mesh& cut) {
  Combined c;
  c.positions = solid.positions;
  c.positions.insert(c.positions.end(), cut.positions.begin(), cut.positions.end());
  c.weld = weld_identical_positions(c.positions);
  c.cut_base = static_cast<std::uint32_t>(solid.positions.size());
  c.group_position.resize(c.weld.group_count);
  for (std::size_t v = 0; v < c.positions.size(); ++v)
    c.group_position[c.weld.group[v]] = c.positions[v];
  // Solid triangles listed by their smallest corner (CSR); a cut triangle looks in its own
  // smallest corner's list for the same three corners in the opposite order.
  auto smallest = [](const Tri& t) { return std::min({t[0], t[1], t[2]}); };
  const Buckets by_corner =
      bucket_by(c.weld.group_count, solid.triangle_count(),
                [&](std::size_t t) { return smallest(c.corners(solid, t, false)); });
  c.solid_gone.assign(solid.triangle_count(), false);
  c.partner.assign(cut.triangle_count(), -1);
  for (std::size_t t = 0; t < cut.triangle_count(); ++t) {
    const Tri k = c.corners(cut, t, true);
    const Tri reversed = {k[0], k[2], k[1]};
    const std::uint32_t m = smallest(k);
    for (const std::uint32_t* it = by_corner.begin(m); it != by_corner.end(m); ++it) {
      const std::uint32_t candidate = *it;
      if (c.solid_gone[candidate]) continue;
      const Tri s = c.corners(solid, candidate, false);
      const bool is_opposite = (s == reversed) ||
                               (s == Tri{reversed[1], reversed[2], reversed[0]}) ||
                               (s == Tri{reversed[2], reversed[0], reversed[1]});
      if (!is_opposite) continue;
      c.solid_gone[candidate] = true;
      c.partner[t] = candidate;
      ++c.cancelled;
      break;
    }
  }
  return c;
}


// A problem with triangles on shared vertex ids, or "" when they form a closed, consistently
// oriented 2-manifold: every directed edge once and its reverse once, one umbrella of
// triangles per vertex. Linear time. Fills `table` (twins valid only on success).

PlaneSide::PlaneSide(const Point& p, const Point& q, const Point& r) : p_(p), q_(q), r_(r) {
  const double pqx = q.x() - p.x(), pqy = q.y() - p.y(), pqz = q.z() - p.z();
  const double prx = r.x() - p.x(), pry = r.y() - p.y(), prz = r.z() - p.z();
  nx_ = pqy * prz - pqz * pry;
  ny_ = pqz * prx - pqx * prz;
  nz_ = pqx * pry - pqy * prx;
  max_x_ = std::max(std::abs(pqx), std::abs(prx));
  max_y_ = std::max(std::abs(pqy), std::abs(pry));
  max_z_ = std::max(std::abs(pqz), std::abs(prz));
}

CGAL::Orientation PlaneSide::of(const Point& s) const {
  const double psx = s.x() - p_.x(), psy = s.y() - p_.y(), psz = s.z() - p_.z();
  const double det = (psx * nx_ + psy * ny_) + psz * nz_;
  const double mx = std::max(max_x_, std::abs(psx));
  const double my = std::max(max_y_, std::abs(psy));
  const double mz = std::max(max_z_, std::abs(psz));
  // Each of the determinant's six products of three differences goes through at most 8
  // roundings (3 differences, 2 in the cross product, 1 product, 2 sums), so the computed value
  // is within 6 * 8u / (1 - 8u) * mx * my * mz / (1 - u)^3 <= 5.33e-15 * mx * my * mz of the
  // exact one (u = 2^-53; Higham, "Accuracy and Stability of Numerical Algorithms", 3.1); the
  // bound below has margin for its own rounding. Like CGAL's own filter, it is not used where
  // products could underflow or overflow.
  const double smallest = std::min({mx, my, mz}), largest = std::max({mx, my, mz});
  if (smallest >= 1e-97 && largest < 1e102) {
    const double eps = 5.4e-15 * mx * my * mz;
    if (det > eps) return CGAL::POSITIVE;
    if (det < -eps) return CGAL::NEGATIVE;
  }
  return CGAL::orientation(p_, q_, r_, s);
}

// Whether triangles a and b (on one point array; shared corners are shared indices) intersect
// anywhere but in the corners they share. Exact predicates.
bool do_triangles_intersect(const std::vector<Point>& p, const Tri& a, const Tri& b) {
  int shared = 0;
  int ia = -1, ib = -1;  // a shared corner's position in a and in b
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (a[i] == b[j]) {
        ++shared;
        ia = i;
        ib = j;
      }
  if (shared == 0) {
    // Disjoint when one triangle lies strictly on one side of the other's plane (most pairs of
    // nearby triangles): that is CGAL's first test too, here with each plane computed once.
    auto is_apart = [&](const Tri& x, const Tri& y) {
      const PlaneSide side(p[x[0]], p[x[1]], p[x[2]]);
      const CGAL::Orientation o = side.of(p[y[0]]);
      return o != CGAL::COPLANAR && side.of(p[y[1]]) == o && side.of(p[y[2]]) == o;
    };
    if (is_apart(a, b) || is_apart(b, a)) return false;
    return CGAL::do_intersect(K::Triangle_3(p[a[0]], p[a[1]], p[a[2]]),
                              K::Triangle_3(p[b[0]], p[b[1]], p[b[2]]));
  }
  if (shared == 3) return true;  // the same triangle twice
  if (shared == 2) {
    // Sharing edge (u, v): they overlap only when coplanar with both others on one side.
    std::uint32_t ra = 0, rb = 0;
    for (std::uint32_t x : a)
      if (x != b[0] && x != b[1] && x != b[2]) ra = x;
    for (std::uint32_t x : b)
      if (x != a[0] && x != a[1] && x != a[2]) rb = x;
    std::uint32_t u = 0, v = 0;
    bool has_u = false;
    for (std::uint32_t x : a) {
      if (x == ra) continue;
      (has_u ? v : u) = x;
      has_u = true;
    }
    return CGAL::orientation(p[u], p[v], p[ra], p[rb]) == CGAL::COPLANAR &&
           CGAL::coplanar_orientation(p[u], p[v], p[ra], p[rb]) == CGAL::POSITIVE;
  }
  // Sharing one corner: when one triangle's other two corners lie strictly on one side of the
  // other's plane, they meet only there (the common case for neighbours on a smooth surface).
  // Otherwise they meet elsewhere exactly when an opposite edge meets the other triangle.
  const Point& a1 = p[a[(ia + 1) % 3]];
  const Point& a2 = p[a[(ia + 2) % 3]];
  const Point& b1 = p[b[(ib + 1) % 3]];
  const Point& b2 = p[b[(ib + 2) % 3]];
  const Point& v = p[a[ia]];
  const PlaneSide side_a(v, a1, a2);
  const CGAL::Orientation s1 = side_a.of(b1);
  if (s1 != CGAL::COPLANAR && s1 == side_a.of(b2)) return false;
  const PlaneSide side_b(v, b1, b2);
  const CGAL::Orientation s2 = side_b.of(a1);
  if (s2 != CGAL::COPLANAR && s2 == side_b.of(a2)) return false;
  const K::Segment_3 opposite_a(p[a[(ia + 1) % 3]], p[a[(ia + 2) % 3]]);
  const K::Segment_3 opposite_b(p[b[(ib + 1) % 3]], p[b[(ib + 2) % 3]]);
  return CGAL::do_intersect(opposite_a, K::Triangle_3(p[b[0]], p[b[1]], p[b[2]])) ||
         CGAL::do_intersect(opposite_b, K::Triangle_3(p[a[0]], p[a[1]], p[a[2]]));
}



bool is_simple_umbrella(const std::vector<Point>& p, const std::vector<Tri>& triangles,
                        std::uint32_t v, const std::uint32_t* around, std::size_t count) {
  if (count < 3 || count > kMostUmbrellaTriangles) return false;
  // Each triangle as its sector around v, from corner a to corner b (counter-clockwise).
  std::uint32_t a[kMostUmbrellaTriangles], b[kMostUmbrellaTriangles];
  for (std::size_t k = 0; k < count; ++k) {
    const Tri& t = triangles[around[k]];
    const int i = t[0] == v ? 0 : t[1] == v ? 1 : 2;
    if (t[i] != v) return false;
    a[k] = t[(i + 1) % 3];
    b[k] = t[(i + 2) % 3];
  }
  // One cycle through all of them, each sector starting where the one before ends.
  std::uint32_t order[kMostUmbrellaTriangles];
  bool is_used[kMostUmbrellaTriangles] = {};
  order[0] = 0;
  is_used[0] = true;
  for (std::size_t step = 1; step < count; ++step) {
    const std::uint32_t from = b[order[step - 1]];
    std::size_t found = count;
    for (std::size_t k = 0; k < count; ++k) {
      if (a[k] != from) continue;
      if (found != count || is_used[k]) return false;  // two sectors start there, or a loop
      found = k;
    }
    if (found == count) return false;
    order[step] = static_cast<std::uint32_t>(found);
    is_used[found] = true;
  }
  if (b[order[count - 1]] != a[order[0]]) return false;
  // Seen along the axis nearest the fan's normal, on the other two coordinates (x y, y z or
  // z x, so that a counter-clockwise turn about the axis stays one).
  double n[3] = {0, 0, 0};
  const Point& c = p[v];
  for (std::size_t k = 0; k < count; ++k) {
    const K::Vector_3 cross = CGAL::cross_product(p[a[k]] - c, p[b[k]] - c);
    n[0] += cross.x();
    n[1] += cross.y();
    n[2] += cross.z();
  }
  int axis = 0;
  for (int i = 1; i < 3; ++i)
    if (std::abs(n[i]) > std::abs(n[axis])) axis = i;
  if (!(std::abs(n[axis]) > 0)) return false;
  const int u = (axis + 1) % 3, w = (axis + 2) % 3;
  auto flat = [&](std::uint32_t x) { return K::Point_2(p[x][u], p[x][w]); };
  const CGAL::Orientation turn = n[axis] > 0 ? CGAL::LEFT_TURN : CGAL::RIGHT_TURN;
  const K::Point_2 centre = flat(v);
  // Every sector turns the same way, under half a turn (exact predicates)...
  for (std::size_t k = 0; k < count; ++k)
    if (CGAL::orientation(centre, flat(a[k]), flat(b[k])) != turn) return false;
  // ...and the fan closes after one turn: no sector but the first and the last reaches the first
  // sector's starting direction (on its rays counts). Then the sectors tile the turn once, the
  // projection is one-to-one on the fan, and its triangles meet only in v and their shared edges.
  const K::Point_2 start = flat(a[order[0]]);
  for (std::size_t step = 1; step + 1 < count; ++step) {
    const std::uint32_t k = order[step];
    if (CGAL::orientation(centre, flat(a[k]), start) != -turn &&
        CGAL::orientation(centre, start, flat(b[k])) != -turn)
      return false;
  }
  return true;
}

OverlapSample::OverlapSample(std::size_t box_count, const std::function<int(std::size_t)>& part_of)
    : part_of_(box_count, -1) {
  std::vector<std::uint32_t> members[2];
  for (std::size_t i = 0; i < box_count; ++i) {
    const int part = part_of(i);
    if (part == 0 || part == 1) members[part].push_back(static_cast<std::uint32_t>(i));
  }
  const std::size_t run = kOverlapSample / kOverlapRuns;
  for (int part = 0; part < 2; ++part) {
    const std::vector<std::uint32_t>& m = members[part];
    const std::size_t stride = std::max(run, m.size() / kOverlapRuns);
    for (std::size_t first = 0; first < m.size(); first += stride) {
      for (std::size_t k = first; k < std::min(first + run, m.size()); ++k) {
        boxes_.push_back(m[k]);
        part_of_[m[k]] = static_cast<std::int8_t>(part);
        ++sampled_[part];
      }
    }
  }
  std::sort(boxes_.begin(), boxes_.end());
}

void OverlapSample::count(const BoxPair* pairs, std::size_t n) {
  std::uint64_t found[2] = {0, 0};
  for (std::size_t k = 0; k < n; ++k)
    for (const std::uint32_t x : {pairs[k].first, pairs[k].second})
      if (part_of_[x] >= 0) ++found[part_of_[x]];
  for (int part = 0; part < 2; ++part)
    if (found[part] > 0) touching_[part].fetch_add(found[part], std::memory_order_relaxed);
}

double OverlapSample::mean() const {
  double most = 0;
  for (int part = 0; part < 2; ++part) {
    if (sampled_[part] > 0)
      most = std::max(
          most, static_cast<double>(touching_[part].load()) / static_cast<double>(sampled_[part]));
  }
  return most;
}

namespace {

// mark_intersecting (checks.hpp), with the broad phase's `preview` first when given (nothing
// when it stops).
std::optional<std::size_t> mark_pairs(const std::vector<Point>& points,
                                      const std::vector<Tri>& triangles,
                                      const std::vector<bool>* among, const Preview* preview,
                                      std::vector<bool>& marks,
                                      const std::vector<bool>* partners = nullptr) {
  std::vector<Box3> boxes(triangles.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, triangles.size()), [&](const auto& r) {
    for (std::size_t t = r.begin(); t < r.end(); ++t) {
      const CGAL::Bbox_3 b = points[triangles[t][0]].bbox() + points[triangles[t][1]].bbox() +
                             points[triangles[t][2]].bbox();
      boxes[t] = Box3{{float_below(b.xmin()), float_below(b.ymin()), float_below(b.zmin())},
                      {float_above(b.xmax()), float_above(b.ymax()), float_above(b.zmax())}};
    }
  });
  std::vector<std::uint32_t> first;
  if (among) {
    for (std::size_t t = 0; t < triangles.size(); ++t)
      if ((*among)[t]) first.push_back(static_cast<std::uint32_t>(t));
  }
  // Over all triangles, pairs that share a corner whose umbrella is simple need no test (most
  // pairs of neighbours on a smooth surface). With a small `among`, certifying every vertex
  // would cost more than it saves.
  std::vector<std::uint8_t> is_simple;
  if (!among) {
    const Buckets around = bucket_by(points.size(), 3 * triangles.size(),
                                     [&](std::size_t c) { return triangles[c / 3][c % 3]; });
    is_simple.assign(points.size(), 0);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size()), [&](const auto& r) {
      std::uint32_t incident[kMostUmbrellaTriangles];
      for (std::size_t v = r.begin(); v < r.end(); ++v) {
        const std::size_t count = around.end(v) - around.begin(v);
        if (count > kMostUmbrellaTriangles) continue;
        for (std::size_t k = 0; k < count; ++k) incident[k] = around.begin(v)[k] / 3;
        is_simple[v] = is_simple_umbrella(points, triangles, static_cast<std::uint32_t>(v),
                                          incident, count)
                           ? 1
                           : 0;
      }
    });
  }
  auto is_certified = [&](const Tri& x, const Tri& y) {
    if (is_simple.empty()) return false;
    int shared = 0;
    bool is_simple_shared = false;
    for (std::uint32_t i : x)
      if (i == y[0] || i == y[1] || i == y[2]) {
        ++shared;
        is_simple_shared = is_simple_shared || is_simple[i] != 0;
      }
    return shared < 3 && is_simple_shared;
  };
  std::vector<std::atomic<std::uint8_t>> hit(triangles.size());
  auto test = [&](const BoxPair* pairs, std::size_t n) {
    for (std::size_t k = 0; k < n; ++k) {
      const auto [s, t] = pairs[k];
      // Certified neighbours first: most pairs are, and both already marked is rare.
      if (is_certified(triangles[s], triangles[t])) continue;
      if (hit[s].load(std::memory_order_relaxed) && hit[t].load(std::memory_order_relaxed))
        continue;
      if (partners && among &&
          !(((*among)[s] && (*partners)[t]) || ((*among)[t] && (*partners)[s])))
        continue;
      if (!do_triangles_intersect(points, triangles[s], triangles[t])) continue;
      hit[s].store(1, std::memory_order_relaxed);
      hit[t].store(1, std::memory_order_relaxed);
    }
  };
  auto done = preview ? for_each_overlapping_pair(boxes, *preview, test)
                      : for_each_overlapping_pair(boxes, among ? &first : nullptr, test);
  if (!done.ok()) throw std::runtime_error(done.error().message);
  if (!done.value()) return std::nullopt;
  marks.assign(triangles.size(), false);
  std::size_t count = 0;
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    marks[t] = hit[t].load() != 0;
    count += marks[t] ? 1 : 0;
  }
  return count;
}

}  // namespace

std::size_t mark_intersecting(const std::vector<Point>& points, const std::vector<Tri>& triangles,
                              const std::vector<bool>* among, std::vector<bool>& marks,
                              const std::vector<bool>* partners) {
  return *mark_pairs(points, triangles, among, nullptr, marks, partners);
}

std::optional<std::size_t> mark_intersecting(const std::vector<Point>& points,
                                             const std::vector<Tri>& triangles,
                                             const Preview& preview, std::vector<bool>& marks) {
  return mark_pairs(points, triangles, nullptr, &preview, marks);
}

// One input on the combined weld: a closed, consistently oriented, outward 2-manifold without
// degenerate triangles.
std::optional<KernelError> validate(const Mesh& m, const Combined& c, bool is_cut,
                                    const char* port) {
  // The per-triangle tests run in parallel; each reports the lowest failing triangle, the one
  // a pass in triangle order would name.
  auto first_failing = [&](auto&& is_failing) {
    std::atomic<std::size_t> first{m.triangle_count()};
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, m.triangle_count()), [&](const auto& r) {
      for (std::size_t t = r.begin(); t < r.end(); ++t) {
        if (t > first.load(std::memory_order_relaxed)) return;
        if (!is_failing(t)) continue;
        std::size_t seen = first.load(std::memory_order_relaxed);
        while (t < seen && !first.compare_exchange_weak(seen, t)) {
        }
        return;
      }
    });
    return first.load();
  };
  std::vector<Tri> triangles(m.triangle_count());
  const std::size_t repeated = first_failing([&](std::size_t t) {
    const Tri k = c.corners(m, t, is_cut);
    triangles[t] = k;
    return k[0] == k[1] || k[1] == k[2] || k[0] == k[2];
  });
  if (repeated < triangles.size()) {
    return input_error(port,
                       "triangle " + std::to_string(repeated) + " has two corners at one position");
  }
  EdgeTable table;
  const std::string problem = manifold_problem(triangles, c.weld.group_count, table);
  if (!problem.empty()) return input_error(port, problem);
  auto point = [&](std::uint32_t g) {
    const glm::vec3& q = c.group_position[g];
    return Point(q.x, q.y, q.z);
  };
  const std::size_t flat = first_failing([&](std::size_t t) {
    return CGAL::collinear(point(triangles[t][0]), point(triangles[t][1]), point(triangles[t][2]));
  });
  if (flat < triangles.size()) {
    return input_error(
        port, "triangle " + std::to_string(flat) + " is degenerate (its corners are collinear)");
  }
  double volume = 0;  // summed in triangle order, so that its rounding does not vary
  const glm::dvec3 origin(c.group_position[triangles[0][0]]);
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const glm::vec3& a = c.group_position[triangles[t][0]];
    const glm::vec3& b = c.group_position[triangles[t][1]];
    const glm::vec3& d = c.group_position[triangles[t][2]];
    volume += glm::dot(glm::dvec3(a) - origin,
                       glm::cross(glm::dvec3(b) - origin, glm::dvec3(d) - origin)) /
              6.0;
  }
  if (!(volume > 0)) {
    return KernelError{KernelErrc::kInvalidInput, port,
                       std::string("The ") + port +
                           " mesh is inside out (its volume is not positive): its walls have "
                           "been pushed through each other, e.g. by a Noise amplitude far above "
                           "the wall thickness (outer_radius - inner_radius). Lower the Noise "
                           "amplitude, or connect a closed solid."};
  }
  return std::nullopt;
}


// mean_box_overlaps over the solid's uncancelled triangles and the cut's.
double estimate_overlaps(const Mesh& solid, const Mesh& cut, const Combined& combined) {
  std::vector<Box3> boxes;
  boxes.reserve(solid.triangle_count() + cut.triangle_count());
  auto add = [&](const Tri& t) {
    const glm::vec3& a = combined.group_position[t[0]];
    const glm::vec3& b = combined.group_position[t[1]];
    const glm::vec3& d = combined.group_position[t[2]];
    boxes.push_back(Box3{glm::min(a, glm::min(b, d)), glm::max(a, glm::max(b, d))});
  };
  for (std::size_t t = 0; t < solid.triangle_count(); ++t)
    if (!combined.solid_gone[t]) add(combined.corners(solid, t, false));
  const std::size_t solid_count = boxes.size();
  for (std::size_t t = 0; t < cut.triangle_count(); ++t) add(combined.corners(cut, t, true));
  return mean_box_overlaps(boxes, solid_count);
}

}  // namespace grotto::kernels::boolean_stages
