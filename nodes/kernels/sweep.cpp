#include "nodes/kernels/sweep.hpp"
#include "nodes/kernels/math.hpp"

#include "graph/format.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <new>
#include <numbers>
#include <optional>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>

namespace grotto::kernels {
namespace {

// Below this many ring vertices a sweep is faster on one thread than the cost of forking.
constexpr std::size_t kParallelRingVertices = std::size_t{1} << 16;

// Vertex and index offsets of each block of the two meshes (paper §3.2). Tube: outer wall rings,
// inner wall rings, start cap (outer ring, inner ring), end cap (same). Tunnel: wall rings, then
// start and end discs, each a centre followed by its rim.
struct Layout {
  std::size_t samples = 0;  // S
  std::size_t resolution = 0;  // R: ring j = 0..R-1 plus the seam copy j = R on the walls
  std::size_t ring = 0;  // R + 1
  std::size_t tube_inner = 0, tube_start_cap = 0, tube_end_cap = 0, tube_vertices = 0;
  std::size_t tube_inner_indices = 0, tube_start_cap_indices = 0, tube_end_cap_indices = 0;
  std::size_t tube_indices = 0;
  std::size_t tunnel_start_disc = 0, tunnel_end_disc = 0, tunnel_vertices = 0;
  std::size_t tunnel_start_disc_indices = 0, tunnel_end_disc_indices = 0, tunnel_indices = 0;

  Layout(std::size_t s, std::size_t r) : samples(s), resolution(r), ring(r + 1) {
    tube_inner = s * ring;
    tube_start_cap = 2 * s * ring;
    tube_end_cap = tube_start_cap + 2 * r;
    tube_vertices = tube_end_cap + 2 * r;
    const std::size_t wall_indices = (s - 1) * r * 6;
    tube_inner_indices = wall_indices;
    tube_start_cap_indices = 2 * wall_indices;
    tube_end_cap_indices = tube_start_cap_indices + 6 * r;
    tube_indices = tube_end_cap_indices + 6 * r;
    tunnel_start_disc = s * ring;
    tunnel_end_disc = tunnel_start_disc + ring;
    tunnel_vertices = tunnel_end_disc + ring;
    tunnel_start_disc_indices = wall_indices;
    tunnel_end_disc_indices = wall_indices + 3 * r;
    tunnel_indices = tunnel_end_disc_indices + 3 * r;
  }
};

}  // namespace

std::optional<KernelError> check_sweep_params(const SweepParams& p) {
  if (p.resolution < 3) {
    return invalid_input("resolution", "Resolution is " + std::to_string(p.resolution) +
                                           "; a profile needs at least 3 vertices around.");
  }
  const auto inner = static_cast<float>(p.inner_radius);
  const auto outer = static_cast<float>(p.outer_radius);
  if (!std::isfinite(inner) || !(inner > 0.0f)) {
    return invalid_input("inner_radius", "Inner radius is " + graph::format_number(p.inner_radius) +
                                             " cm; it must be a finite number above 0.");
  }
  if (!std::isfinite(outer)) {
    return invalid_input("outer_radius", "Outer radius is " + graph::format_number(p.outer_radius) +
                                             " cm; it must be a finite number.");
  }
  if (!(inner < outer)) {
    return invalid_input("inner_radius", "Inner radius " + graph::format_number(p.inner_radius) +
                                             " cm is not below the outer radius " +
                                             graph::format_number(p.outer_radius) +
                                             " cm; make the inner radius smaller, the wall is "
                                             "the space between the two.");
  }
  if (!std::isfinite(p.texture_size) || !(p.texture_size > 0.0)) {
    return invalid_input("texture_size", "Texture size is " + graph::format_number(p.texture_size) +
                                             " cm; it must be a finite number above 0.");
  }
  // v must stay a whole number in float at the seam: at most 2^24 repeats around.
  if (2.0 * std::numbers::pi * p.outer_radius / p.texture_size > 16777216.0) {
    return invalid_input("texture_size", "Texture size " + graph::format_number(p.texture_size) +
                                             " cm is too small for an outer radius of " +
                                             graph::format_number(p.outer_radius) +
                                             " cm (over 16 million repeats around); use a "
                                             "larger texture size.");
  }
  return std::nullopt;
}

namespace {

std::optional<KernelError> validate_samples(const Curve& c, const SweepParams& p) {
  const std::size_t n = c.positions.size();
  if (c.rotations.size() != n || c.scales.size() != n || c.arc_lengths.size() != n) {
    return invalid_input("samples",
                         "The curve's positions, rotations, scales and arc lengths "
                         "have different lengths; regenerate the curve.");
  }
  if (n < 2) {
    return invalid_input("samples", "A sweep needs at least 2 curve samples, got " +
                                        std::to_string(n) + "; raise the spline subdivisions.");
  }
  for (std::size_t i = 0; i < n; ++i) {
    const glm::quat& q = c.rotations[i];
    const float q_norm = glm::dot(q, q);
    const bool is_bad = !is_finite(c.positions[i]) || !std::isfinite(q_norm) ||
                        std::abs(q_norm - 1.0f) > 1e-3f || !std::isfinite(c.arc_lengths[i]) ||
                        !(c.scales[i] > 0.0f) ||
                        !std::isfinite(static_cast<float>(p.outer_radius * c.scales[i]));
    if (is_bad) {
      return invalid_input("samples", "Curve sample " + std::to_string(i) +
                                          " has a non-finite position, a non-unit rotation, "
                                          "or a radius scale that is not above 0 and finite.");
    }
  }
  return std::nullopt;
}

// a * b + c > limit, for any sizes, without overflow.
bool exceeds(std::size_t a, std::size_t b, std::size_t c, std::size_t limit) {
  if (c > limit) return true;
  return a != 0 && b > (limit - c) / a;
}

// A whole number of texture repeats around a circle of radius r: v spans [0, repeats] so the
// seam copies at j = 0 and j = R both land on an integer.
double v_repeats(double radius, double texture_size) {
  return std::max(1.0, std::round(2.0 * std::numbers::pi * radius / texture_size));
}

struct Profile {
  std::vector<float> cos, sin;  // per j in [0, R]; j = R repeats j = 0 exactly
  std::vector<float> v_outer, v_inner;  // per j in [0, R]
};

Profile make_profile(std::size_t r, const SweepParams& p) {
  Profile profile;
  profile.cos.resize(r + 1);
  profile.sin.resize(r + 1);
  profile.v_outer.resize(r + 1);
  profile.v_inner.resize(r + 1);
  const double outer_repeats = v_repeats(p.outer_radius, p.texture_size);
  const double inner_repeats = v_repeats(p.inner_radius, p.texture_size);
  for (std::size_t j = 0; j <= r; ++j) {
    const double angle =
        2.0 * std::numbers::pi * static_cast<double>(j % r) / static_cast<double>(r);
    profile.cos[j] = static_cast<float>(std::cos(angle));
    profile.sin[j] = static_cast<float>(std::sin(angle));
    const double fraction = static_cast<double>(j) / static_cast<double>(r);
    profile.v_outer[j] = static_cast<float>(outer_repeats * fraction);
    profile.v_inner[j] = static_cast<float>(inner_repeats * fraction);
  }
  return profile;
}

// Where a bend is tighter than the tube is wide, consecutive cross-sections would cross on the
// inside of the bend and the wall would turn inside out there (a fold no Boolean can carve). Ring
// i must stay behind the plane of ring i + 1 and ahead of the plane of ring i - 1: in ring i's
// plane each neighbour gives a direction (towards the bend's centre) and a distance along it
// that no ring vertex may reach. Offsets past half that distance are eased (tanh) towards 0.9 of
// it, so the inside of a tight bend is pinched instead of folded; both radii are eased by the
// same increasing function, so the wall keeps a positive thickness.
struct FoldLimit {
  glm::vec3 direction[2];  // unit, in the ring's plane
  float distance[2];  // cm from the sample position, along direction
  int count = 0;
};

constexpr float kFoldKnee = 0.5f;  // offsets below this fraction of the limit are untouched
constexpr float kFoldReach = 0.9f;  // and none reaches past this fraction

struct FoldPlan {
  std::vector<FoldLimit> limits;  // per sample
  std::optional<std::size_t> cusp;  // a sample where the curve runs backwards past its neighbour
};

FoldPlan plan_folds(const Curve& c) {
  const std::size_t n = c.positions.size();
  FoldPlan plan;
  plan.limits.resize(n);
  auto tangent = [&](std::size_t i) { return glm::dvec3(glm::mat3_cast(c.rotations[i])[2]); };
  for (std::size_t i = 0; i < n; ++i) {
    const glm::dvec3 t = tangent(i);
    const glm::dvec3 p(c.positions[i]);
    for (int side = 0; side < 2; ++side) {
      if ((side == 0 && i == 0) || (side == 1 && i + 1 == n)) continue;
      const std::size_t k = side == 0 ? i - 1 : i + 1;
      const glm::dvec3 tk = tangent(k);
      const glm::dvec3 pk(c.positions[k]);
      // Ring i stays behind ring i+1's plane (side 1) or ahead of ring i-1's (side 0).
      const double sign = side == 0 ? -1.0 : 1.0;
      const double ahead = sign * glm::dot(pk - p, tk);
      const glm::dvec3 w = sign * (tk - glm::dot(tk, t) * t);
      const double tilt = glm::length(w);
      if (!(ahead > 0)) {
        if (!plan.cusp) plan.cusp = i;
        continue;
      }
      if (!(tilt > 1e-9)) continue;
      FoldLimit& limit = plan.limits[i];
      limit.direction[limit.count] = glm::vec3(w / tilt);
      limit.distance[limit.count] = static_cast<float>(ahead / tilt);
      ++limit.count;
    }
  }
  return plan;
}

// The offset from the sample position, eased where it would reach a fold limit; true if eased.
bool ease_fold(glm::vec3& offset, const FoldLimit& limit) {
  bool is_eased = false;
  for (int k = 0; k < limit.count; ++k) {
    const float along = glm::dot(offset, limit.direction[k]);
    const float knee = kFoldKnee * limit.distance[k];
    if (!(along > knee)) continue;
    const float room = (kFoldReach - kFoldKnee) * limit.distance[k];
    const float eased = knee + room * std::tanh((along - knee) / room);
    offset += (eased - along) * limit.direction[k];
    is_eased = true;
  }
  return is_eased;
}

class Sweeper {
 public:
  Sweeper(const Curve& c, const SweepParams& p, const Layout& l, const FoldPlan& folds,
          std::vector<char>& eased, SweepResult& out)
      : curve_(c),
        layout_(l),
        folds_(folds),
        eased_(eased),
        profile_(make_profile(l.resolution, p)),
        tube_(out.tube),
        tunnel_(out.tunnel),
        outer_radius_(p.outer_radius),
        inner_radius_(p.inner_radius),
        texture_size_(p.texture_size) {}

  void ring(std::size_t i) const {
    const std::size_t r = layout_.resolution;
    const glm::mat3 frame = glm::mat3_cast(curve_.rotations[i]);
    const glm::vec3 normal = frame[0];
    const glm::vec3 binormal = frame[1];
    const glm::vec3 tangent = frame[2];
    const glm::vec3 centre = curve_.positions[i];
    const double scale = curve_.scales[i];
    const auto outer = static_cast<float>(outer_radius_ * scale);
    const auto inner = static_cast<float>(inner_radius_ * scale);
    const auto u = static_cast<float>(curve_.arc_lengths[i] / texture_size_);

    const std::size_t o = i * layout_.ring;
    const std::size_t in = layout_.tube_inner + o;
    for (std::size_t j = 0; j < r; ++j) {
      const glm::vec3 d = profile_.cos[j] * normal + profile_.sin[j] * binormal;
      glm::vec3 outer_offset = outer * d;
      glm::vec3 inner_offset = inner * d;
      if (ease_fold(outer_offset, folds_.limits[i])) {
        ease_fold(inner_offset, folds_.limits[i]);
        eased_[i] = 1;
      }
      const glm::vec3 inner_position = centre + inner_offset;
      tube_.positions[o + j] = centre + outer_offset;
      tube_.normals[o + j] = d;
      tube_.uvs[o + j] = glm::vec2(u, profile_.v_outer[j]);
      tube_.positions[in + j] = inner_position;
      tube_.normals[in + j] = -d;
      tube_.uvs[in + j] = glm::vec2(u, profile_.v_inner[j]);
      tunnel_.positions[o + j] = inner_position;
      tunnel_.normals[o + j] = d;
      tunnel_.uvs[o + j] = glm::vec2(u, profile_.v_inner[j]);
    }
    // Seam: the j = R copies take j = 0's position and normal bit for bit, only v differs.
    tube_.positions[o + r] = tube_.positions[o];
    tube_.normals[o + r] = tube_.normals[o];
    tube_.uvs[o + r] = glm::vec2(u, profile_.v_outer[r]);
    tube_.positions[in + r] = tube_.positions[in];
    tube_.normals[in + r] = tube_.normals[in];
    tube_.uvs[in + r] = glm::vec2(u, profile_.v_inner[r]);
    tunnel_.positions[o + r] = tunnel_.positions[o];
    tunnel_.normals[o + r] = tunnel_.normals[o];
    tunnel_.uvs[o + r] = glm::vec2(u, profile_.v_inner[r]);
    const auto section = static_cast<std::uint32_t>(i);
    std::fill_n(tube_.sections.begin() + static_cast<std::ptrdiff_t>(o), r + 1, section);
    std::fill_n(tube_.sections.begin() + static_cast<std::ptrdiff_t>(in), r + 1, section);
    std::fill_n(tunnel_.sections.begin() + static_cast<std::ptrdiff_t>(o), r + 1, section);

    if (i == 0) caps(i, -tangent, outer, inner, true);
    if (i + 1 == layout_.samples) caps(i, tangent, outer, inner, false);
    if (i + 1 < layout_.samples) walls(i);
  }

 private:
  // Quads between ring i and ring i + 1. The outer wall and the tunnel wall wind
  // counter-clockwise seen from outside (d x tangent faces out); the inner wall is reversed.
  void walls(std::size_t i) const {
    const std::size_t r = layout_.resolution;
    const std::size_t a0 = i * layout_.ring;
    const std::size_t b0 = a0 + layout_.ring;
    std::uint32_t* outer = tube_.indices.data() + i * r * 6;
    std::uint32_t* inner = tube_.indices.data() + layout_.tube_inner_indices + i * r * 6;
    std::uint32_t* tunnel = tunnel_.indices.data() + i * r * 6;
    const auto in = static_cast<std::uint32_t>(layout_.tube_inner);
    for (std::size_t j = 0; j < r; ++j) {
      const auto a = static_cast<std::uint32_t>(a0 + j);
      const auto b = static_cast<std::uint32_t>(b0 + j);
      const std::uint32_t quad[6] = {a, a + 1, b + 1, a, b + 1, b};
      const std::uint32_t reversed[6] = {a, b + 1, a + 1, a, b, b + 1};
      for (int k = 0; k < 6; ++k) {
        outer[6 * j + k] = quad[k];
        tunnel[6 * j + k] = quad[k];
        inner[6 * j + k] = reversed[k] + in;
      }
    }
  }

  // The annular tube cap and the tunnel disc at sample i, facing `facing` (-T at the start, +T
  // at the end). Cap vertices copy the ring positions; their UVs are planar in the end frame.
  void caps(std::size_t i, const glm::vec3& facing, float outer, float inner, bool is_start) const {
    const std::size_t r = layout_.resolution;
    const std::size_t ring_outer = i * layout_.ring;
    const std::size_t ring_inner = layout_.tube_inner + ring_outer;
    const std::size_t cap = is_start ? layout_.tube_start_cap : layout_.tube_end_cap;
    const std::size_t disc = is_start ? layout_.tunnel_start_disc : layout_.tunnel_end_disc;
    const auto texel = static_cast<float>(1.0 / texture_size_);
    for (std::size_t j = 0; j < r; ++j) {
      const glm::vec2 planar(profile_.cos[j] * texel, profile_.sin[j] * texel);
      tube_.positions[cap + j] = tube_.positions[ring_outer + j];
      tube_.normals[cap + j] = facing;
      tube_.uvs[cap + j] = outer * planar;
      tube_.positions[cap + r + j] = tube_.positions[ring_inner + j];
      tube_.normals[cap + r + j] = facing;
      tube_.uvs[cap + r + j] = inner * planar;
      tunnel_.positions[disc + 1 + j] = tunnel_.positions[ring_outer + j];
      tunnel_.normals[disc + 1 + j] = facing;
      tunnel_.uvs[disc + 1 + j] = inner * planar;
    }
    tunnel_.positions[disc] = curve_.positions[i];
    tunnel_.normals[disc] = facing;
    tunnel_.uvs[disc] = glm::vec2(0.0f);
    const auto section = static_cast<std::uint32_t>(i);
    std::fill_n(tube_.sections.begin() + static_cast<std::ptrdiff_t>(cap), 2 * r, section);
    std::fill_n(tunnel_.sections.begin() + static_cast<std::ptrdiff_t>(disc), r + 1, section);

    std::uint32_t* tube_out = tube_.indices.data() + (is_start ? layout_.tube_start_cap_indices
                                                               : layout_.tube_end_cap_indices);
    std::uint32_t* disc_out = tunnel_.indices.data() + (is_start ? layout_.tunnel_start_disc_indices
                                                                 : layout_.tunnel_end_disc_indices);
    const auto c = static_cast<std::uint32_t>(cap);
    const auto centre = static_cast<std::uint32_t>(disc);
    for (std::size_t j = 0; j < r; ++j) {
      const auto j0 = static_cast<std::uint32_t>(j);
      const auto j1 = static_cast<std::uint32_t>((j + 1) % r);
      const auto ro = static_cast<std::uint32_t>(r);
      // Seen from `facing`, the profile angle runs clockwise at the start and counter-clockwise
      // at the end, so the two caps use mirrored windings.
      const std::uint32_t start[9] = {c + j0,      c + ro + j0,     c + j1,
                                      c + ro + j0, c + ro + j1,     c + j1,
                                      centre,      centre + 1 + j1, centre + 1 + j0};
      const std::uint32_t end[9] = {c + j0,      c + j1, c + ro + j0,     c + ro + j0,    c + j1,
                                    c + ro + j1, centre, centre + 1 + j0, centre + 1 + j1};
      const std::uint32_t* tri = is_start ? start : end;
      for (int k = 0; k < 6; ++k) tube_out[6 * j + k] = tri[k];
      for (int k = 0; k < 3; ++k) disc_out[3 * j + k] = tri[6 + k];
    }
  }

  const Curve& curve_;
  const Layout& layout_;
  const FoldPlan& folds_;
  std::vector<char>& eased_;  // per sample, written only by the task that sweeps it
  const Profile profile_;
  Mesh& tube_;
  Mesh& tunnel_;
  const double outer_radius_, inner_radius_, texture_size_;
};

void allocate(Mesh& mesh, std::size_t vertices, std::size_t indices) {
  mesh.positions.resize(vertices);
  mesh.normals.resize(vertices);
  mesh.uvs.resize(vertices);
  mesh.sections.resize(vertices);
  mesh.indices.resize(indices);
}

// Drops vertices no triangle uses (all attributes and sections with them), keeping order.
void compact(Mesh& m) {
  std::vector<std::uint32_t> remap(m.positions.size(), ~std::uint32_t{0});
  for (std::uint32_t i : m.indices) remap[i] = 0;
  std::uint32_t next = 0;
  for (std::size_t v = 0; v < remap.size(); ++v) {
    if (remap[v] != 0) continue;
    remap[v] = next;
    m.positions[next] = m.positions[v];
    m.normals[next] = m.normals[v];
    m.uvs[next] = m.uvs[v];
    m.sections[next] = m.sections[v];
    ++next;
  }
  for (std::uint32_t& i : m.indices) i = remap[i];
  m.positions.resize(next);
  m.normals.resize(next);
  m.uvs.resize(next);
  m.sections.resize(next);
}

// Appends a disc fan over `rim` (R ring vertices of `from`, copied) around `centre`, facing
// `facing`; `is_start` picks the winding the open caps use at the start (mirrored at the end).
void add_disc(Mesh& m, const Mesh& from, std::size_t rim, std::size_t r, const glm::vec3& centre,
              const glm::vec3& facing, float radius, double texture_size, std::uint32_t section,
              bool is_start) {
  const auto c = static_cast<std::uint32_t>(m.positions.size());
  const auto texel = static_cast<float>(1.0 / texture_size);
  m.positions.push_back(centre);
  m.normals.push_back(facing);
  m.uvs.emplace_back(0.0f);
  m.sections.push_back(section);
  for (std::size_t j = 0; j < r; ++j) {
    const double angle = 2.0 * std::numbers::pi * static_cast<double>(j) / static_cast<double>(r);
    m.positions.push_back(from.positions[rim + j]);
    m.normals.push_back(facing);
    m.uvs.emplace_back(radius * texel * static_cast<float>(std::cos(angle)),
                       radius * texel * static_cast<float>(std::sin(angle)));
    m.sections.push_back(section);
  }
  for (std::size_t j = 0; j < r; ++j) {
    const auto j0 = static_cast<std::uint32_t>(j), j1 = static_cast<std::uint32_t>((j + 1) % r);
    const std::uint32_t start[3] = {c, c + 1 + j1, c + 1 + j0};
    const std::uint32_t end[3] = {c, c + 1 + j0, c + 1 + j1};
    m.indices.insert(m.indices.end(), is_start ? start : end, (is_start ? start : end) + 3);
  }
}

// Sealed ends from the open sweep: the tube becomes an outer skin (outer wall, disc caps) and a
// cavity skin facing the passage (inner wall and discs, pulled in by the wall thickness at each
// end); the tunnel is that cavity as a solid, bit-identical to the cavity skin reversed.
std::optional<KernelError> seal_ends(const Curve& curve, const SweepParams& p, const Layout& l,
                                     SweepResult& out) {
  const std::size_t s = l.samples, r = l.resolution;
  const double total = curve.arc_lengths.back();
  std::size_t k0 = 0, k1 = s - 1;
  while (k0 < s && curve.arc_lengths[k0] < (p.outer_radius - p.inner_radius) * curve.scales[k0])
    ++k0;
  while (k1 > 0 &&
         total - curve.arc_lengths[k1] < (p.outer_radius - p.inner_radius) * curve.scales[k1])
    --k1;
  if (k0 >= k1) {
    return invalid_input(
        "ends", "Sealed ends need a passage longer than twice the wall thickness (" +
                    graph::format_number(2 * (p.outer_radius - p.inner_radius)) +
                    " cm); this one is " +
                    graph::format_number(total) + " cm. Lengthen the spline or use open ends.");
  }
  const std::size_t wall = (s - 1) * r * 6;
  auto frame_tangent = [&](std::size_t i) { return glm::mat3_cast(curve.rotations[i])[2]; };
  auto inner_radius = [&](std::size_t i) {
    return static_cast<float>(p.inner_radius * curve.scales[i]);
  };
  auto outer_radius = [&](std::size_t i) {
    return static_cast<float>(p.outer_radius * curve.scales[i]);
  };

  Mesh tube = out.tube, tunnel = out.tunnel;
  tube.indices.assign(out.tube.indices.begin(),
                      out.tube.indices.begin() + static_cast<std::ptrdiff_t>(wall));
  const auto inner_begin =
      out.tube.indices.begin() + static_cast<std::ptrdiff_t>(l.tube_inner_indices);
  tube.indices.insert(tube.indices.end(), inner_begin + static_cast<std::ptrdiff_t>(k0 * r * 6),
                      inner_begin + static_cast<std::ptrdiff_t>(k1 * r * 6));
  tunnel.indices.assign(out.tunnel.indices.begin() + static_cast<std::ptrdiff_t>(k0 * r * 6),
                        out.tunnel.indices.begin() + static_cast<std::ptrdiff_t>(k1 * r * 6));
  const auto first = static_cast<std::uint32_t>(0), last = static_cast<std::uint32_t>(s - 1);
  add_disc(tube, out.tube, 0, r, curve.positions[0], -frame_tangent(0), outer_radius(0),
           p.texture_size, first, true);
  add_disc(tube, out.tube, (s - 1) * l.ring, r, curve.positions[s - 1], frame_tangent(s - 1),
           outer_radius(s - 1), p.texture_size, last, false);
  // The cavity's discs face into the passage: the tunnel's discs reversed.
  const auto a = static_cast<std::uint32_t>(k0), b = static_cast<std::uint32_t>(k1);
  add_disc(tube, out.tube, l.tube_inner + k0 * l.ring, r, curve.positions[k0], frame_tangent(k0),
           inner_radius(k0), p.texture_size, a, false);
  add_disc(tube, out.tube, l.tube_inner + k1 * l.ring, r, curve.positions[k1], -frame_tangent(k1),
           inner_radius(k1), p.texture_size, b, true);
  add_disc(tunnel, out.tunnel, k0 * l.ring, r, curve.positions[k0], -frame_tangent(k0),
           inner_radius(k0), p.texture_size, a, true);
  add_disc(tunnel, out.tunnel, k1 * l.ring, r, curve.positions[k1], frame_tangent(k1),
           inner_radius(k1), p.texture_size, b, false);
  compact(tube);
  compact(tunnel);
  out.tube = std::move(tube);
  out.tunnel = std::move(tunnel);
  return std::nullopt;
}

}  // namespace

KernelResult<SweepResult> sweep_annulus(const Curve& samples, const SweepParams& params) {
  if (auto error = check_sweep_params(params)) return *error;
  if (auto error = validate_samples(samples, params)) return *error;

  const std::size_t s = samples.positions.size();
  const auto r = static_cast<std::size_t>(params.resolution);
  // The tube is the larger mesh: 2 S (R + 1) + 4 R vertices against (S + 2)(R + 1).
  const std::size_t limit =
      std::min<std::size_t>(params.max_vertex_count, std::numeric_limits<std::uint32_t>::max());
  if (exceeds(s, 2 * (r + 1), 4 * r, limit)) {
    return too_large("resolution",
                     "A resolution of " + std::to_string(r) + " over " + std::to_string(s) +
                         " samples needs more than " + std::to_string(limit) +
                         " vertices; lower the resolution or the spline subdivisions.");
  }

  const Layout layout(s, r);
  SweepResult out;
  try {
    allocate(out.tube, layout.tube_vertices, layout.tube_indices);
    allocate(out.tunnel, layout.tunnel_vertices, layout.tunnel_indices);
  } catch (const std::bad_alloc&) {
    return too_large("resolution", "Not enough memory for " + std::to_string(layout.tube_vertices) +
                                       " tube vertices; lower the resolution or the spline "
                                       "subdivisions.");
  }
  const FoldPlan folds = plan_folds(samples);
  if (folds.cusp) {
    return invalid_input("samples", "The curve runs backwards at " +
                                        graph::format_number(samples.arc_lengths[*folds.cusp]) +
                                        " cm along it (a cusp: a control point's tangent is "
                                        "zero or points back); move that point or its tangent.");
  }
  std::vector<char> eased(s, 0);
  const Sweeper sweeper(samples, params, layout, folds, eased, out);
  // Rings are independent and each is written by exactly one task, so the output does not
  // depend on the thread count or the partition.
  if (s * layout.ring >= kParallelRingVertices) {
    const std::size_t grain = std::max<std::size_t>(1, 4096 / layout.ring);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, s, grain),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        for (std::size_t i = range.begin(); i != range.end(); ++i) sweeper.ring(i);
                      });
  } else {
    for (std::size_t i = 0; i < s; ++i) sweeper.ring(i);
  }
  if (params.is_sealed) {
    if (auto error = seal_ends(samples, params, layout, out)) return *error;
  }
  for (std::size_t i = 0; i < s; ++i) {
    if (!eased[i]) continue;
    if (out.eased_section_count++ == 0) out.first_eased_arc_length = samples.arc_lengths[i];
  }
  return out;
}

}  // namespace grotto::kernels
