#include "nodes/kernels/boolean/localise.hpp"

#include <algorithm>
#include <map>
#include <tuple>
#include <unordered_map>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <CGAL/Bbox_3.h>
#include <glm/geometric.hpp>

#include "nodes/kernels/union_find.hpp"

namespace grotto::kernels::boolean_stages {
namespace {

constexpr std::uint32_t kNoStation = ~std::uint32_t{0};

}  // namespace

std::optional<std::vector<std::pair<std::uint32_t, std::uint32_t>>> close_with_caps(
    Soup& soup, bool is_bulge, std::uint32_t& next_key) {
  // Every directed edge, by its ends in order (low, high) and its direction, so that after one
  // sort an edge and its reverse are neighbours; a border edge is one without its reverse.
  struct Edge {
    std::uint64_t ends;  // low << 32 | high
    std::uint32_t is_reversed;  // the edge runs from high to low
    std::uint32_t triangle;
  };
  std::vector<Edge> edges(3 * soup.triangles.size());
  for (std::size_t t = 0; t < soup.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t u = soup.triangles[t][k], v = soup.triangles[t][(k + 1) % 3];
      edges[3 * t + static_cast<std::size_t>(k)] =
          Edge{(std::uint64_t{std::min(u, v)} << 32) | std::max(u, v), u > v ? 1u : 0u,
               static_cast<std::uint32_t>(t)};
    }
  std::sort(edges.begin(), edges.end(), [](const Edge& a, const Edge& b) {
    return a.ends != b.ends ? a.ends < b.ends : a.is_reversed < b.is_reversed;
  });
  // Border edge u -> v and its triangle, ordered by u for determinism.
  std::map<std::uint32_t, std::pair<std::uint32_t, std::uint32_t>> next;
  for (std::size_t i = 0, j = 0; i < edges.size(); i = j) {
    for (j = i + 1; j < edges.size() && edges[j].ends == edges[i].ends; ++j)
      if (edges[j].is_reversed == edges[j - 1].is_reversed) return std::nullopt;  // twice
    const auto low = static_cast<std::uint32_t>(edges[i].ends >> 32);
    const auto high = static_cast<std::uint32_t>(edges[i].ends);
    if (j - i > 1 || low == high) continue;  // both ways, or its own reverse
    const std::uint32_t u = edges[i].is_reversed ? high : low, v = edges[i].is_reversed ? low : high;
    if (!next.emplace(u, std::pair{v, edges[i].triangle}).second) return std::nullopt;
  }
  std::vector<std::pair<std::uint32_t, std::uint32_t>> closed;
  std::vector<bool> is_used(soup.points.size(), false);
  for (const auto& [first, unused] : next) {
    if (is_used[first]) continue;
    std::vector<std::uint32_t> loop;
    for (std::uint32_t u = first; !is_used[u];) {
      is_used[u] = true;
      loop.push_back(u);
      auto it = next.find(u);
      if (it == next.end()) return std::nullopt;
      u = it->second.first;
      if (is_used[u] && u != first) return std::nullopt;
    }
    if (loop.size() < 3) return std::nullopt;
    glm::dvec3 centre(0.0);
    for (std::uint32_t u : loop) {
      const Point& p = soup.points[u];
      centre += glm::dvec3(p.x(), p.y(), p.z());
    }
    centre /= static_cast<double>(loop.size());
    glm::dvec3 normal(0.0);
    double radius = 0;
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const Point& a = soup.points[loop[i]];
      const Point& b = soup.points[loop[(i + 1) % loop.size()]];
      const glm::dvec3 pa = glm::dvec3(a.x(), a.y(), a.z()) - centre;
      const glm::dvec3 pb = glm::dvec3(b.x(), b.y(), b.z()) - centre;
      normal += glm::cross(pb, pa);
      radius += glm::length(pa);
    }
    radius /= static_cast<double>(loop.size());
    const double length = glm::length(normal);
    if (!(length > 0) || !(radius > 0)) return std::nullopt;
    const glm::dvec3 apex = centre + (is_bulge ? 0.25 : -0.25) * radius * normal / length;
    const auto a = static_cast<std::uint32_t>(soup.points.size());
    soup.points.emplace_back(apex.x, apex.y, apex.z);
    soup.keys.push_back(next_key++);
    const std::int32_t span = soup.spans[next.at(loop[0]).second];
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const std::uint32_t u = loop[i], v = loop[(i + 1) % loop.size()];
      soup.triangles.push_back(Tri{v, u, a});
      soup.origins.push_back(kCapOrigin);
      soup.spans.push_back(span);
      closed.emplace_back(soup.keys[u], soup.keys[v]);
    }
  }
  return closed;
}

std::vector<CGAL::Bbox_3> span_boxes(const Soup& hull, const Soup& cut, std::size_t span_count) {
  std::vector<CGAL::Bbox_3> boxes(span_count);
  for (const Soup* soup : {&hull, &cut})
    for (std::size_t t = 0; t < soup->triangles.size(); ++t)
      for (std::uint32_t v : soup->triangles[t])
        boxes[static_cast<std::size_t>(soup->spans[t])] += soup->points[v].bbox();
  return boxes;
}

std::vector<char> near_marked(const std::vector<CGAL::Bbox_3>& boxes,
                              const std::vector<char>& marked) {
  std::vector<char> near(boxes.size(), 0);
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    if (!marked[i]) continue;
    for (std::size_t j = 0; j < boxes.size(); ++j)
      if (!near[j] && CGAL::do_overlap(boxes[i], boxes[j])) near[j] = 1;
  }
  return near;
}

std::vector<std::int32_t> spans_with_touching_caps(const Soup& hull, const Soup& cut,
                                                   const std::vector<char>* changed) {
  std::vector<char> is_checked, is_relevant;  // per span: its caps tested; its triangles read
  if (changed) {
    const std::vector<CGAL::Bbox_3> boxes = span_boxes(hull, cut, changed->size());
    is_checked = near_marked(boxes, *changed);
    is_relevant = near_marked(boxes, is_checked);
  }
  // Points by key: weld groups, then the caps' apexes just past them, so an array indexes them.
  std::uint32_t key_count = 0;
  for (const Soup* soup : {&hull, &cut})
    for (std::uint32_t key : soup->keys) key_count = std::max(key_count, key + 1);
  constexpr std::uint32_t kNone = ~std::uint32_t{0};
  std::vector<std::uint32_t> index(key_count, kNone);  // key -> position in `points`
  std::vector<Point> points;
  std::vector<Tri> triangles;
  std::vector<bool> is_cap;
  std::vector<std::int32_t> span;
  triangles.reserve(hull.triangles.size() + cut.triangles.size());
  is_cap.reserve(triangles.capacity());
  span.reserve(triangles.capacity());
  for (const Soup* soup : {&hull, &cut}) {
    for (std::size_t t = 0; t < soup->triangles.size(); ++t) {
      const auto s = static_cast<std::size_t>(soup->spans[t]);
      if (changed && !is_relevant[s]) continue;
      Tri tri;
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t v = soup->triangles[t][k];
        std::uint32_t& at = index[soup->keys[v]];
        if (at == kNone) {
          at = static_cast<std::uint32_t>(points.size());
          points.push_back(soup->points[v]);
        }
        tri[k] = at;
      }
      triangles.push_back(tri);
      is_cap.push_back(soup->origins[t] == kCapOrigin && (!changed || is_checked[s]));
      span.push_back(soup->spans[t]);
    }
  }
  std::vector<bool> marks;
  std::vector<std::int32_t> touching;
  if (mark_intersecting(points, triangles, &is_cap, marks) == 0) return touching;
  for (std::size_t t = 0; t < triangles.size(); ++t)
    if (marks[t] && is_cap[t]) touching.push_back(span[t]);
  std::sort(touching.begin(), touching.end());
  touching.erase(std::unique(touching.begin(), touching.end()), touching.end());
  return touching;
}

std::optional<Stations> find_stations(const Mesh& solid, const Mesh& cut, const Combined& c) {
  const std::uint32_t groups = c.weld.group_count;
  Stations out;
  out.station.assign(groups, kNoStation);
  for (std::size_t v = 0; v < c.positions.size(); ++v) {
    const std::uint32_t s = v < c.cut_base ? solid.sections[v] : cut.sections[v - c.cut_base];
    std::uint32_t& g = out.station[c.weld.group[v]];
    if (g == kNoStation) g = s;
    if (g != s || s == kNoStation) return std::nullopt;
  }
  // Each group's component is its set's root, read once so that what follows only reads.
  out.component.resize(groups);
  {
    UnionFind connected(groups);
    auto unite = [&](const Tri& t) {
      connected.unite(t[0], t[1]);
      connected.unite(t[0], t[2]);
    };
    for (std::size_t t = 0; t < solid.triangle_count(); ++t) unite(c.corners(solid, t, false));
    for (std::size_t t = 0; t < cut.triangle_count(); ++t) unite(c.corners(cut, t, true));
    for (std::uint32_t g = 0; g < groups; ++g) out.component[g] = connected.find(g);
  }
  out.first.assign(groups, kNoStation);
  out.last.assign(groups, 0);
  for (std::uint32_t g = 0; g < groups; ++g) {
    const std::uint32_t k = out.component[g];
    out.first[k] = std::min(out.first[k], out.station[g]);
    out.last[k] = std::max(out.last[k], out.station[g]);
  }
  return out;
}

std::optional<Localisation> find_spans(const Mesh& solid, const Mesh& cut, const Combined& c,
                                       const std::vector<bool>& solid_dirty,
                                       const std::vector<bool>& cut_dirty, std::uint32_t margin) {
  const auto stations = find_stations(solid, cut, c);
  if (!stations) return std::nullopt;
  return find_spans(solid, cut, c, *stations, solid_dirty, cut_dirty,
                    [margin](bool, std::size_t) { return margin; });
}

std::optional<Localisation> find_spans(
    const Mesh& solid, const Mesh& cut, const Combined& c, const Stations& stations,
    const std::vector<bool>& solid_dirty, const std::vector<bool>& cut_dirty,
    const std::function<std::uint32_t(bool is_cut, std::size_t triangle)>& margin_of) {
  const std::uint32_t groups = c.weld.group_count;
  const std::vector<std::uint32_t>& station = stations.station;
  const std::vector<std::uint32_t>& component = stations.component;
  const std::vector<std::uint32_t>& first = stations.first;
  const std::vector<std::uint32_t>& last = stations.last;
  auto stations_of = [&](const Tri& t) {
    return std::pair{std::min({station[t[0]], station[t[1]], station[t[2]]}),
                     std::max({station[t[0]], station[t[1]], station[t[2]]})};
  };
  // The stations that must be carved, as (component, first, last) and the margin they were
  // widened by, in component order.
  struct Interval {
    std::uint32_t component, lo, hi, margin;
    bool operator<(const Interval& o) const {
      return std::tie(component, lo, hi, margin) < std::tie(o.component, o.lo, o.hi, o.margin);
    }
  };
  std::vector<Interval> wanted;
  auto want = [&](const Tri& t, std::uint32_t margin) {
    const std::uint32_t k = component[t[0]];
    const auto [lo, hi] = stations_of(t);
    wanted.push_back(
        {k, lo - std::min(margin, lo - first[k]), std::min(hi + margin, last[k]), margin});
  };
  for (std::size_t t = 0; t < solid.triangle_count(); ++t)
    if (solid_dirty[t]) want(c.corners(solid, t, false), margin_of(false, t));
  for (std::size_t t = 0; t < cut.triangle_count(); ++t)
    if (cut_dirty[t]) want(c.corners(cut, t, true), margin_of(true, t));
  std::sort(wanted.begin(), wanted.end());
  // Merge overlapping or nearly touching intervals into spans, numbered in component order, then
  // along the component; a component's spans are spans[span_begin[k], span_begin[k] + count).
  std::vector<std::pair<std::uint32_t, std::uint32_t>> spans;
  std::vector<std::uint32_t> span_component;
  Localisation out;
  for (const Interval& i : wanted) {
    if (!spans.empty() && span_component.back() == i.component &&
        i.lo <= spans.back().second + std::max(out.margins.back(), i.margin)) {
      spans.back().second = std::max(spans.back().second, i.hi);
      out.margins.back() = std::max(out.margins.back(), i.margin);
    } else {
      spans.emplace_back(i.lo, i.hi);
      span_component.push_back(i.component);
      out.margins.push_back(i.margin);
    }
  }
  out.span_count = spans.size();
  constexpr std::uint32_t kNoSpan = ~std::uint32_t{0};
  std::vector<std::uint32_t> span_begin(groups, kNoSpan);
  for (std::size_t i = spans.size(); i-- > 0;)
    span_begin[span_component[i]] = static_cast<std::uint32_t>(i);
  std::vector<std::uint32_t> span_end(groups, 0);
  for (std::size_t i = 0; i < spans.size(); ++i)
    span_end[span_component[i]] = static_cast<std::uint32_t>(i + 1);
  // A component's spans are disjoint and in station order, so the only one that can hold a
  // triangle is the last that starts at or before its lowest station: a binary search, where a
  // scan would cost O(spans) for each of the cave's triangles.
  auto span_of = [&](const Tri& t) -> std::int32_t {
    const std::uint32_t k = component[t[0]];
    if (span_begin[k] == kNoSpan) return -1;
    const auto [lo, hi] = stations_of(t);
    const auto begin = spans.begin() + span_begin[k], end = spans.begin() + span_end[k];
    const auto after = std::upper_bound(
        begin, end, lo, [](std::uint32_t s, const auto& span) { return s < span.first; });
    if (after == begin) return -1;
    const auto i = after - 1;
    return hi <= i->second ? static_cast<std::int32_t>(i - spans.begin()) : -1;
  };
  out.solid_span.resize(solid.triangle_count());
  out.cut_span.resize(cut.triangle_count());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, solid.triangle_count()), [&](const auto& r) {
    for (std::size_t t = r.begin(); t < r.end(); ++t)
      out.solid_span[t] = span_of(c.corners(solid, t, false));
  });
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, cut.triangle_count()), [&](const auto& r) {
    for (std::size_t t = r.begin(); t < r.end(); ++t)
      out.cut_span[t] = span_of(c.corners(cut, t, true));
  });
  return out;
}

bool find_dirty(const Mesh& solid, const Mesh& cut, const Combined& c,
                std::vector<bool>& solid_dirty, std::vector<bool>& cut_dirty, BooleanStats& stats,
                double& overlaps) {
  // On the weld groups directly: every group is a point (unused ones cost nothing but a copy).
  std::vector<Point> points(c.group_position.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size()), [&](const auto& r) {
    for (std::size_t g = r.begin(); g < r.end(); ++g) {
      const glm::vec3& q = c.group_position[g];
      points[g] = Point(q.x, q.y, q.z);
    }
  });
  std::vector<std::size_t> discs;
  for (std::size_t t = 0; t < cut.triangle_count(); ++t)
    if (c.partner[t] < 0) discs.push_back(t);
  std::vector<Tri> triangles(solid.triangle_count() + discs.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, solid.triangle_count()), [&](const auto& r) {
    for (std::size_t t = r.begin(); t < r.end(); ++t) triangles[t] = c.corners(solid, t, false);
  });
  for (std::size_t i = 0; i < discs.size(); ++i)
    triangles[solid.triangle_count() + i] = c.corners(cut, discs[i], true);
  const std::size_t solid_count = solid.triangle_count();
  OverlapSample sample(triangles.size(),
                       [&](std::size_t i) { return i < solid_count && !c.solid_gone[i] ? 0 : 1; });
  Preview preview;
  preview.sample = &sample.boxes();
  preview.batch = [&](const BoxPair* pairs, std::size_t n) { sample.count(pairs, n); };
  preview.go_on = [&] {
    overlaps = sample.mean();
    return overlaps <= kMaxMeanOverlaps;
  };
  std::vector<bool> marks;
  const auto marked = mark_intersecting(points, triangles, preview, marks);
  if (!marked) return false;
  stats.solid_self_intersections = *marked;
  solid_dirty.assign(marks.begin(),
                     marks.begin() + static_cast<std::ptrdiff_t>(solid.triangle_count()));
  cut_dirty.assign(cut.triangle_count(), false);
  for (std::size_t i = 0; i < discs.size(); ++i)
    cut_dirty[discs[i]] = marks[solid.triangle_count() + i];
  return true;
}

bool is_clean_span(const Soup& span, const std::function<bool(std::int64_t)>& is_dirty) {
  std::vector<Tri> dirty;
  for (std::size_t t = 0; t < span.triangles.size(); ++t) {
    const Tri& tri = span.triangles[t];
    if (span.origins[t] == kCapOrigin) {
      if (CGAL::collinear(span.points[tri[0]], span.points[tri[1]], span.points[tri[2]]))
        return false;
    } else if (span.origins[t] < 0 || is_dirty(span.origins[t])) {
      dirty.push_back(tri);
    }
  }
  std::vector<bool> marks;
  return dirty.size() < 2 || mark_intersecting(span.points, dirty, nullptr, marks) == 0;
}

std::vector<std::int32_t> cluster_spans(const Soup& hull, const Soup& cut, std::size_t span_count) {
  const std::vector<CGAL::Bbox_3> boxes = span_boxes(hull, cut, span_count);
  UnionFind groups(span_count);
  for (std::uint32_t i = 0; i < span_count; ++i)
    for (std::uint32_t j = i + 1; j < span_count; ++j)
      if (CGAL::do_overlap(boxes[i], boxes[j])) groups.unite(i, j);
  std::vector<std::int32_t> cluster(span_count, -1), number(span_count, -1);
  std::int32_t next = 0;
  for (std::uint32_t i = 0; i < span_count; ++i) {
    const std::size_t root = groups.find(i);
    if (number[root] < 0) number[root] = next++;
    cluster[i] = number[root];
  }
  return cluster;
}

void split_by_cluster(const Soup& soup, const std::vector<std::int32_t>& cluster,
                      std::vector<Soup>& parts) {
  const std::int32_t count =
      cluster.empty() ? 0 : *std::max_element(cluster.begin(), cluster.end()) + 1;
  parts.assign(static_cast<std::size_t>(count), Soup{});
  std::vector<std::unordered_map<std::uint32_t, std::uint32_t>> local(parts.size());
  for (std::size_t t = 0; t < soup.triangles.size(); ++t) {
    const auto k = static_cast<std::size_t>(cluster[static_cast<std::size_t>(soup.spans[t])]);
    Soup& part = parts[k];
    Tri tri;
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t v = soup.triangles[t][i];
      auto [it, is_new] = local[k].try_emplace(v, static_cast<std::uint32_t>(part.points.size()));
      if (is_new) {
        part.points.push_back(soup.points[v]);
        part.keys.push_back(soup.keys[v]);
      }
      tri[i] = it->second;
    }
    part.triangles.push_back(tri);
    part.origins.push_back(soup.origins[t]);
    part.spans.push_back(soup.spans[t]);
  }
}

}  // namespace grotto::kernels::boolean_stages
