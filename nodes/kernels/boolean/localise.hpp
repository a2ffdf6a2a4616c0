// Boolean, stage 2 (docs/boolean.md, "Localisation"): which parts of the cave are carved. The
// triangles that intersect are found, widened to whole spans of cross-sections (Mesh::sections)
// plus a margin, and each span's triangles are gathered into a soup closed by temporary cone
// caps; spans whose boxes overlap are carved together (a cluster). Everything outside the spans
// is copied unchanged. Plain arrays and EPICK's predicates only: Surface_mesh stays in
// boolean.cpp. Internal to the Boolean kernel (nodes/kernels/boolean.hpp is its interface);
// declared here so that its steps can be read and tested on tiny inputs.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <utility>
#include <vector>

#include <CGAL/Bbox_3.h>

#include "nodes/kernels/boolean.hpp"
#include "nodes/kernels/boolean/checks.hpp"
#include "nodes/kernels/types.hpp"

namespace grotto::kernels::boolean_stages {

// The origin of a temporary cap triangle (real triangles' origins are >= 0).
constexpr std::int64_t kCapOrigin = -2;

// A triangle soup on its own compact vertex numbering, with an origin per triangle.
struct Soup {
  std::vector<Point> points;
  std::vector<std::uint32_t> keys;  // per point: its weld group, or a unique id past them (caps)
  std::vector<Tri> triangles;
  std::vector<std::int64_t> origins;
  std::vector<std::int32_t> spans;  // per triangle, on the localised route: its span
};

// Adds triangles given on weld groups, numbering the groups they use as they come.
class SoupBuilder {
 public:
  SoupBuilder(const Combined& c, Soup& soup)
      : c_(c), soup_(soup), local_(c.weld.group_count, kNone) {}
  void add(const Tri& groups, std::int64_t origin, std::int32_t span = -1) {
    Tri t;
    for (int k = 0; k < 3; ++k) {
      std::uint32_t& id = local_[groups[k]];
      if (id == kNone) {
        id = static_cast<std::uint32_t>(soup_.points.size());
        const glm::vec3& p = c_.group_position[groups[k]];
        soup_.points.emplace_back(p.x, p.y, p.z);
        soup_.keys.push_back(groups[k]);
      }
      t[k] = id;
    }
    soup_.triangles.push_back(t);
    soup_.origins.push_back(origin);
    soup_.spans.push_back(span);
  }

 private:
  static constexpr std::uint32_t kNone = ~std::uint32_t{0};
  const Combined& c_;
  Soup& soup_;
  std::vector<std::uint32_t> local_;
};

// Triangles that intersect another one anywhere but at shared corners: the solid's triangles
// and the cut's uncancelled ones (the end discs; the rest of the cut is the solid's inner wall).
// Sets stats.solid_self_intersections to how many were marked. First, on the same grid, the
// overlap estimate (estimate_overlaps' sample: the solid's uncancelled triangles, and the cut's,
// for whose cancelled ones the solid triangles they cancel stand, the same boxes) is taken into
// `overlaps`; when it is over kMaxMeanOverlaps nothing is marked and the result is false.
bool find_dirty(const Mesh& solid, const Mesh& cut, const Combined& c,
                std::vector<bool>& solid_dirty, std::vector<bool>& cut_dirty, BooleanStats& stats,
                double& overlaps);

// Where each weld group lies along its tube: its cross-section (Mesh::sections) and its
// connected component over both meshes (a tube and its tunnel share the tunnel wall's vertices),
// and each component's first and last station. It does not depend on what is dirty: computed
// once, and read by every find_spans call.
struct Stations {
  std::vector<std::uint32_t> station;  // per weld group
  std::vector<std::uint32_t> component;  // per weld group: its component's root group
  std::vector<std::uint32_t> first, last;  // per root group: its component's station range
};

// Empty when the sections are missing or inconsistent (a weld group on two stations).
std::optional<Stations> find_stations(const Mesh& solid, const Mesh& cut, const Combined& c);

struct Localisation {
  std::vector<std::int32_t> solid_span;  // per solid triangle: the carved span it is in, or -1
  std::vector<std::int32_t> cut_span;  // per cut triangle
  std::vector<std::uint32_t> margins;  // per span: the widest margin of its dirty triangles
  std::size_t span_count = 0;
};

// Which triangles lie in spans around the dirty ones, each dirty triangle widened by its own
// `margin_of(is_cut, triangle)` cross-sections on each side; intervals closer than the wider of
// their margins merge. Spans are numbered by connected component (over both meshes), then
// along it.
std::optional<Localisation> find_spans(
    const Mesh& solid, const Mesh& cut, const Combined& c, const Stations& stations,
    const std::vector<bool>& solid_dirty, const std::vector<bool>& cut_dirty,
    const std::function<std::uint32_t(bool is_cut, std::size_t triangle)>& margin_of);

// The same with one margin for every dirty triangle, and the stations found first.
std::optional<Localisation> find_spans(const Mesh& solid, const Mesh& cut, const Combined& c,
                                       const std::vector<bool>& solid_dirty,
                                       const std::vector<bool>& cut_dirty, std::uint32_t margin);

// Closes each border loop of the soup with a fan to an apex off the loop's centroid, along the
// loop's normal (outward for a bulge, inward otherwise) by a quarter of its mean radius. Cap
// triangles get kCapOrigin and the span of the loop's first triangle; their apexes get keys from
// `next_key` up. Returns the directed border edges (as key pairs) it closed, or nothing when the
// border is not a set of simple loops.
std::optional<std::vector<std::pair<std::uint32_t, std::uint32_t>>> close_with_caps(
    Soup& soup, bool is_bulge, std::uint32_t& next_key);

// The spans (in order, each once) with a cap triangle, in either soup, that meets another
// triangle of either soup anywhere but at shared corners (points are shared by key). Empty when
// every cap is clear. With `changed` (per span: not the same as in a try whose caps were all
// clear but those of changed spans), only the caps that a changed span's triangles can reach
// are tested: those of the spans whose boxes overlap a changed span's; and only against the
// triangles of spans whose boxes overlap theirs (no others can meet them).
std::vector<std::int32_t> spans_with_touching_caps(const Soup& hull, const Soup& cut,
                                                   const std::vector<char>* changed = nullptr);

// Each span's bounding box over the triangles (caps included) of both soups.
std::vector<CGAL::Bbox_3> span_boxes(const Soup& hull, const Soup& cut, std::size_t span_count);

// Per span: whether its box overlaps the box of a span marked in `marked` (itself included).
std::vector<char> near_marked(const std::vector<CGAL::Bbox_3>& boxes,
                              const std::vector<char>& marked);

// Whether one span of a soup (with its caps) is free of flat triangles and of triangles that
// meet, known without testing all of it once spans_with_touching_caps and find_dirty have run:
// input triangles are never flat (validate), caps meet no triangle (spans_with_touching_caps), and
// two input triangles can only meet where both are marked dirty (find_dirty, on the same points).
// So only the caps' flatness and the pairs among the triangles whose origin `is_dirty` are tested.
bool is_clean_span(const Soup& span, const std::function<bool(std::int64_t)>& is_dirty);

// Spans whose triangles (caps included) have overlapping bounding boxes are carved together;
// the groups are numbered by their smallest span. Returns each span's cluster.
std::vector<std::int32_t> cluster_spans(const Soup& hull, const Soup& cut, std::size_t span_count);

// The soup's triangles by cluster (`cluster` per span), each part on its own compact numbering
// in the order the triangles come.
void split_by_cluster(const Soup& soup, const std::vector<std::int32_t>& cluster,
                      std::vector<Soup>& parts);

}  // namespace grotto::kernels::boolean_stages
