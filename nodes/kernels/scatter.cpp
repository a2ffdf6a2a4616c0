// Scatter's ray casts, on the cave's Embree scene (nodes/kernels/embree.hpp builds it).
#include "nodes/kernels/scatter.hpp"
#include "nodes/kernels/math.hpp"
#include "nodes/kernels/mesh_checks.hpp"

#include "graph/format.hpp"

#include "nodes/kernels/embree.hpp"
#include "nodes/kernels/parallel.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

namespace grotto::kernels {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr glm::dvec3 kUp{0.0, 1.0, 0.0};
// Below this many candidates the rays are cast on the calling thread.
constexpr std::size_t kParallelCandidates = 4096;
constexpr std::size_t kGrain = 512;
// Fewer origins than one per this many cave triangles: the scene holds only the triangles under
// them (triangles_under_points).
constexpr std::size_t kTrianglesPerOrigin = 8;

// f(c) for every candidate c, in parallel when they are many.
template <class F>
void for_each_candidate(std::size_t count, const F& f) {
  for_each_index(count, kParallelCandidates, kGrain, f);
}
const glm::vec3 kHitColor{0.9f, 0.1f, 0.1f};
const glm::vec3 kBackColor{0.9f, 0.8f, 0.1f};
const glm::vec3 kMissColor{0.2f, 0.3f, 0.9f};

std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// A uniform double in [0, 1) from the top 53 bits.
double uniform(std::uint64_t& state) {
  return static_cast<double>(splitmix64(state) >> 11) * (1.0 / 9007199254740992.0);
}

std::optional<KernelError> check_category(const ScatterCategoryParams& c, const std::string& name) {
  if (!(c.density >= 0.0 && c.density <= 1.0)) {
    return invalid_input(name + "_density", "The " + name + " density must be between 0 and 1.");
  }
  if (!(std::isfinite(c.scale_min) && std::isfinite(c.scale_max) && c.scale_min > 0.0)) {
    return invalid_input(name + "_scale", "The " + name + " scale range must be positive numbers.");
  }
  if (c.scale_min > c.scale_max) {
    return invalid_input(name + "_scale", "The " + name + " scale min " +
                                              graph::format_number(c.scale_min) +
                                              " is greater than its max " +
                                              graph::format_number(c.scale_max) +
                                              "; swap them.");
  }
  if (!(c.up_blend >= 0.0 && c.up_blend <= 1.0)) {
    return invalid_input(name + "_up_blend", "The " + name + " up blend must be between 0 and 1.");
  }
  if (!(c.max_slope_deg >= 0.0 && c.max_slope_deg <= 90.0)) {
    return invalid_input("max_slope_deg", "The max slope must be between 0 and 90 degrees.");
  }
  return std::nullopt;
}

std::optional<KernelError> check_mesh(const Mesh& mesh, const std::string& field,
                                      const std::string& what) {
  switch (find_mesh_defect(mesh)) {
    case MeshDefect::kNone:
      return std::nullopt;
    case MeshDefect::kIndexPastVertices:
      return invalid_input(field, "The " + what + " has a triangle index past its " +
                                      std::to_string(mesh.positions.size()) +
                                      " vertices; the mesh is corrupt upstream.");
    case MeshDefect::kNonFinitePosition:
      return invalid_input(field, "The " + what +
                                      " has a vertex that is not a finite number; check the "
                                      "params that shape it.");
    case MeshDefect::kNormalCount:
    case MeshDefect::kUvCount:
      return invalid_input(field, "The " + what + " has " +
                                      std::to_string(mesh.normals.size()) + " normals for " +
                                      std::to_string(mesh.positions.size()) +
                                      " vertices; the mesh is corrupt upstream.");
    case MeshDefect::kNoTriangles:
    case MeshDefect::kPartialTriangle:
    case MeshDefect::kTooManyVertices:
      break;
  }
  return invalid_input(field, "The " + what + " has no triangles; connect a mesh with faces.");
}

// The cave's BVH on the process's Embree device, released on every path.
class EmbreeScene {
 public:
  // Builds the BVH over the mesh's triangles, or only `triangles` (a hit's primitive is then its
  // index in them); false (with error()) when Embree fails.
  bool build(const Mesh& mesh, const std::vector<std::uint32_t>* triangles) {
    if (triangles && triangles->empty()) return true;  // nothing to hit: every cast misses
    scene_ = embree::new_scene();
    if (!scene_) return false;
    rtcSetSceneBuildQuality(scene_.get(), RTC_BUILD_QUALITY_MEDIUM);
    if (!embree::add_triangles(scene_.get(), mesh, 0, triangles)) return false;
    rtcCommitScene(scene_.get());
    return rtcGetDeviceError(embree::device()) == RTC_ERROR_NONE;
  }

  std::string error() const { return embree::error_text(); }

  // Nearest hit along +t from `origin`: the distance and the triangle, or primitive -1.
  struct Hit {
    float t = 0.0f;
    std::int64_t primitive = -1;
  };
  Hit cast(const glm::vec3& origin, const glm::vec3& direction) const {
    if (!scene_) return {};
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit rh{};
    rh.ray.org_x = origin.x;
    rh.ray.org_y = origin.y;
    rh.ray.org_z = origin.z;
    rh.ray.dir_x = direction.x;
    rh.ray.dir_y = direction.y;
    rh.ray.dir_z = direction.z;
    rh.ray.tnear = 0.0f;
    rh.ray.tfar = std::numeric_limits<float>::infinity();
    rh.ray.mask = 0xFFFFFFFFu;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene_.get(), &context, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return {};
    return {rh.ray.tfar, static_cast<std::int64_t>(rh.hit.primID)};
  }

 private:
  embree::Scene scene_;
};

// The curve interpolated at arc length s: position, unit tangent, unit frame normal, scale.
struct CurvePoint {
  glm::dvec3 position{0.0};
  glm::dvec3 tangent{0.0, 0.0, 1.0};
  glm::dvec3 normal{1.0, 0.0, 0.0};
  double scale = 1.0;
};

CurvePoint curve_at(const Curve& curve, double s) {
  const std::vector<float>& arc = curve.arc_lengths;
  std::size_t i = 0;
  if (curve.positions.size() > 1) {
    const auto it = std::upper_bound(arc.begin(), arc.end(), static_cast<float>(s));
    i = static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(it - arc.begin() - 1, 0,
                                                            static_cast<std::ptrdiff_t>(arc.size()) - 2));
  }
  const std::size_t j = std::min(i + 1, curve.positions.size() - 1);
  const double length = static_cast<double>(arc[j]) - arc[i];
  const double f = length > 0.0 ? std::clamp((s - arc[i]) / length, 0.0, 1.0) : 0.0;
  const glm::dquat q =
      glm::normalize(glm::slerp(glm::dquat(curve.rotations[i]), glm::dquat(curve.rotations[j]), f));
  CurvePoint c;
  c.position = glm::mix(glm::dvec3(curve.positions[i]), glm::dvec3(curve.positions[j]), f);
  c.tangent = q * glm::dvec3(0.0, 0.0, 1.0);
  c.normal = q * glm::dvec3(1.0, 0.0, 0.0);
  c.scale = glm::mix(static_cast<double>(curve.scales[i]), static_cast<double>(curve.scales[j]), f);
  return c;
}

// Asset space -> world: +Y along `axis`, rotated by `angle` about it, uniformly scaled.
glm::mat4 placement(const glm::dvec3& anchor, const glm::dvec3& axis, double angle, double scale) {
  const glm::dvec3 reference = std::abs(axis.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 0, 1);
  const glm::dvec3 t = glm::normalize(glm::cross(axis, reference));
  const glm::dvec3 b = glm::cross(t, axis);
  const glm::dvec3 x = std::cos(angle) * b + std::sin(angle) * t;
  const glm::dvec3 z = glm::cross(x, axis);
  glm::dmat4 m(1.0);
  m[0] = glm::dvec4(x * scale, 0.0);
  m[1] = glm::dvec4(axis * scale, 0.0);
  m[2] = glm::dvec4(z * scale, 0.0);
  m[3] = glm::dvec4(anchor, 1.0);
  return glm::mat4(m);
}

// What one candidate produced: its two rays, and up to one instance per category.
struct CandidateOut {
  glm::vec3 origin{0.0f};
  glm::vec3 ends[2]{};      // down, up
  glm::vec3 colors[2]{};
  bool is_hit[2]{};         // front-face hit
  bool has_instance[2]{};   // floor, ceiling
  glm::mat4 transforms[2]{};
};

}  // namespace

std::optional<KernelError> check_scatter_params(const ScatterParams& p) {
  if (!(std::isfinite(p.spacing) && p.spacing > 0.0)) {
    return invalid_input("spacing", "Spacing must be a positive number of cm (paper: 200).");
  }
  if (p.candidates < 1 || p.candidates > 64) {
    return invalid_input("candidates", "Candidates must be between 1 and 64 per sample.");
  }
  if (!(std::isfinite(p.inner_radius) && p.inner_radius > 0.0)) {
    return invalid_input("inner_radius", "The inner radius must be a positive number of cm; use "
                                         "the Sweep's inner_radius.");
  }
  if (!(p.offset_fraction >= 0.0 && p.offset_fraction <= 1.0)) {
    return invalid_input("offset_fraction", "The offset fraction must be between 0 and 1.");
  }
  if (auto e = check_category(p.floor, "floor")) return e;
  if (auto e = check_category(p.ceiling, "ceiling")) return e;
  if (!(std::isfinite(p.miss_ray_length) && p.miss_ray_length > 0.0)) {
    return invalid_input("miss_ray_length", "The miss ray length must be a positive number of cm.");
  }
  return std::nullopt;
}

KernelResult<ScatterResult> scatter(const Mesh& cave, const Curve& curve,
                                    const ScatterAssets& assets, const ScatterParams& p) {
  if (auto e = check_scatter_params(p)) return *e;
  if (auto e = check_mesh(cave, "cave", "cave mesh")) return *e;
  if (curve.positions.empty() || curve.arc_lengths.size() != curve.positions.size() ||
      curve.rotations.size() != curve.positions.size() ||
      curve.scales.size() != curve.positions.size()) {
    return invalid_input("curve", "The curve has no samples; connect the Spline's curve.");
  }
  if (assets.floor) {
    if (auto e = check_mesh(*assets.floor, "floor_asset", "floor asset")) return *e;
  }
  if (assets.ceiling) {
    if (auto e = check_mesh(*assets.ceiling, "ceiling_asset", "ceiling asset")) return *e;
  }

  // Bound the work before allocating anything (an absurdly small spacing).
  const double length = std::max(0.0, static_cast<double>(curve.arc_lengths.back()));
  const double sample_count_d = std::floor(length / p.spacing) + 1.0;
  const double candidate_count_d = sample_count_d * p.candidates;
  if (!(candidate_count_d <= static_cast<double>(p.max_candidate_count))) {
    const double min_spacing =
        length * p.candidates / std::max(1.0, static_cast<double>(p.max_candidate_count) - p.candidates);
    return too_large("spacing", "Spacing " + graph::format_number(p.spacing) + " cm along this " +
                                    graph::format_number(std::round(length)) + " cm cave gives " +
                                    graph::format_number(candidate_count_d) +
                                    " ray origins, more than the " +
                                    std::to_string(p.max_candidate_count) +
                                    " allowed; raise spacing to at least " +
                                    graph::format_number(std::ceil(min_spacing)) +
                                    " cm or lower candidates.");
  }
  const auto sample_count = static_cast<std::size_t>(sample_count_d);
  const auto per_sample = static_cast<std::size_t>(p.candidates);
  const std::size_t candidate_count = sample_count * per_sample;

  const ScatterCategoryParams* categories[2] = {&p.floor, &p.ceiling};
  const bool has_asset[2] = {assets.floor != nullptr, assets.ceiling != nullptr};
  const double slope_cos[2] = {std::cos(p.floor.max_slope_deg * kPi / 180.0),
                               std::cos(p.ceiling.max_slope_deg * kPi / 180.0)};
  // Seven draws per candidate, always, so one category's params never shift the other's: the
  // lateral offset, then three per category.
  struct Draws {
    double lateral;
    double category[2][3];
  };
  const auto draws_of = [&](std::size_t c) {
    const std::size_t sample = c / per_sample;
    const std::size_t k = c % per_sample;
    std::uint64_t state = p.seed ^ (0xA0761D6478BD642Full * (sample + 1)) ^
                          (0xE7037ED1A0B428DBull * (k + 1));
    splitmix64(state);
    Draws d;
    d.lateral = uniform(state);
    for (auto& category : d.category) {
      for (double& v : category) v = uniform(state);
    }
    return d;
  };
  std::vector<CandidateOut> out(candidate_count);
  std::vector<glm::dvec3> origins(candidate_count);
  const auto place = [&](std::size_t c) {
    const CurvePoint at = curve_at(curve, static_cast<double>(c / per_sample) * p.spacing);
    glm::dvec3 side = glm::cross(at.tangent, kUp);
    side = glm::length(side) > 1e-6 ? glm::normalize(side) : at.normal;
    const double bound = p.offset_fraction * p.inner_radius * at.scale;
    origins[c] = at.position + side * ((2.0 * draws_of(c).lateral - 1.0) * bound);
    out[c].origin = glm::vec3(origins[c]);
  };
  for_each_candidate(candidate_count, place);

  // The rays are vertical lines through the origins: only the triangles under them can be hit,
  // and the scene holds those alone (7 % of the N = 8 looping cave's triangles, 6 % at N = 512;
  // Embree's build of the whole cave took 2.4 ms of the node's 5). With origins dense beside the
  // triangles (a few per triangle or more) nearly every triangle is under one, and the whole cave
  // goes in.
  const bool is_culled = candidate_count * kTrianglesPerOrigin < cave.triangle_count();
  std::vector<std::uint32_t> under;
  if (is_culled) {
    std::vector<glm::vec2> ray_xz(candidate_count);
    for (std::size_t c = 0; c < candidate_count; ++c)
      ray_xz[c] = {out[c].origin.x, out[c].origin.z};
    under = triangles_under_points(cave, ray_xz);
  }
  EmbreeScene scene;
  if (!scene.build(cave, is_culled ? &under : nullptr)) {
    return KernelError{
        KernelErrc::kFailed, "cave",
        "Building the ray-tracing scene for the cave failed (" + scene.error() + ")."};
  }

  const auto run = [&](std::size_t c) {
    const Draws d = draws_of(c);
    const auto& draws = d.category;
    const glm::dvec3& origin = origins[c];
    CandidateOut& o = out[c];
    glm::dvec3 hit_point[2];
    glm::dvec3 hit_normal[2];
    for (int r = 0; r < 2; ++r) {
      const glm::dvec3 dir = r == 0 ? -kUp : kUp;
      const EmbreeScene::Hit hit = scene.cast(o.origin, glm::vec3(dir));
      if (hit.primitive < 0) {
        o.ends[r] = glm::vec3(origin + dir * p.miss_ray_length);
        o.colors[r] = kMissColor;
        continue;
      }
      const auto hit_triangle = static_cast<std::size_t>(hit.primitive);
      const std::size_t t = 3 * (is_culled ? std::size_t{under[hit_triangle]} : hit_triangle);
      const glm::dvec3 a(cave.positions[cave.indices[t]]);
      const glm::dvec3 b(cave.positions[cave.indices[t + 1]]);
      const glm::dvec3 cc(cave.positions[cave.indices[t + 2]]);
      const glm::dvec3 n = glm::cross(b - a, cc - a);
      const double n_length = glm::length(n);
      hit_point[r] = origin + dir * static_cast<double>(hit.t);
      o.ends[r] = glm::vec3(hit_point[r]);
      o.is_hit[r] = n_length > 0.0 && glm::dot(n, dir) < 0.0;
      o.colors[r] = o.is_hit[r] ? kHitColor : kBackColor;
      if (o.is_hit[r]) hit_normal[r] = n / n_length;
    }
    if (!(o.is_hit[0] && o.is_hit[1])) return;  // the origin is not inside the passage
    for (int r = 0; r < 2; ++r) {
      const ScatterCategoryParams& cat = *categories[r];
      if (!has_asset[r] || draws[r][0] >= cat.density) continue;
      // Facing the origin, so a floor normal points up and a ceiling normal down.
      const glm::dvec3& n = hit_normal[r];
      const glm::dvec3 away = r == 0 ? kUp : -kUp;
      if (glm::dot(n, away) < slope_cos[r] - 1e-12) continue;
      glm::dvec3 axis = glm::mix(n, away, cat.up_blend);
      axis = glm::length(axis) > 1e-9 ? glm::normalize(axis) : n;
      const double scale = cat.scale_min + draws[r][1] * (cat.scale_max - cat.scale_min);
      o.has_instance[r] = true;
      o.transforms[r] = placement(hit_point[r], axis, draws[r][2] * 2.0 * kPi, scale);
    }
  };
  for_each_candidate(candidate_count, run);

  ScatterResult result;
  Instances& inst = result.instances;
  std::uint32_t asset_of[2] = {0, 0};
  if (assets.floor) {
    inst.assets.push_back(assets.floor);
    inst.asset_names.push_back(assets.floor_name);
  }
  if (assets.ceiling) {
    if (assets.ceiling == assets.floor) {
      asset_of[1] = 0;
    } else {
      asset_of[1] = static_cast<std::uint32_t>(inst.assets.size());
      inst.assets.push_back(assets.ceiling);
      inst.asset_names.push_back(assets.ceiling_name);
    }
  }
  result.rays.positions.reserve(candidate_count * 4);
  result.rays.colors.reserve(candidate_count * 4);
  for (const CandidateOut& o : out) {
    for (int r = 0; r < 2; ++r) {
      result.rays.positions.push_back(o.origin);
      result.rays.positions.push_back(o.ends[r]);
      result.rays.colors.push_back(o.colors[r]);
      result.rays.colors.push_back(o.colors[r]);
      result.hit_count += o.is_hit[r] ? 1 : 0;
      if (!o.has_instance[r]) continue;
      inst.asset_index.push_back(asset_of[r]);
      inst.transforms.push_back(o.transforms[r]);
      inst.categories.push_back(r == 0 ? kFloorCategory : kCeilingCategory);
    }
  }
  result.ray_count = candidate_count * 2;
  return result;
}

std::vector<std::uint32_t> triangles_under_points(const Mesh& mesh,
                                                  const std::vector<glm::vec2>& xz) {
  const std::size_t n = mesh.triangle_count();
  if (n == 0 || xz.empty()) return {};
  // Each triangle's bounds in x and z, widened by a few float steps at its size of coordinate
  // (a ray along an edge or through a corner can meet the triangle by rounding).
  std::vector<std::array<float, 4>> bounds(n);  // x0, z0, x1, z1
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096), [&](const auto& r) {
    for (std::size_t t = r.begin(); t < r.end(); ++t) {
      const glm::vec3& a = mesh.positions[mesh.indices[3 * t]];
      const glm::vec3& b = mesh.positions[mesh.indices[3 * t + 1]];
      const glm::vec3& c = mesh.positions[mesh.indices[3 * t + 2]];
      const float x0 = std::min({a.x, b.x, c.x}), x1 = std::max({a.x, b.x, c.x});
      const float z0 = std::min({a.z, b.z, c.z}), z1 = std::max({a.z, b.z, c.z});
      const float size = std::max({std::abs(x0), std::abs(x1), std::abs(z0), std::abs(z1), 1.0f});
      const float margin = size * 0x1p-20f;  // 8 float steps
      bounds[t] = {x0 - margin, z0 - margin, x1 + margin, z1 + margin};
    }
  });
  // The points in square cells about twice a triangle's mean width, sorted by cell: a
  // triangle's bounds then cover one to four cells. Wider ones (past kMostCells) are kept.
  constexpr std::int64_t kMostCells = 64;
  // The mesh's own bounds, too: only points within them can be under a triangle (and a point
  // that is not finite is under none), and the others are left out, so that every cell index
  // stays small.
  double width = 0;
  std::array<float, 4> all = bounds[0];
  for (const auto& b : bounds) {
    width += std::max(b[2] - b[0], b[3] - b[1]);
    all = {std::min(all[0], b[0]), std::min(all[1], b[1]), std::max(all[2], b[2]),
           std::max(all[3], b[3])};
  }
  const double cell = std::max(2.0 * width / static_cast<double>(n), 1e-3);
  const auto cell_of = [cell](float v) {
    return static_cast<std::int64_t>(std::floor(static_cast<double>(v) / cell));
  };
  const auto key_of = [](std::int64_t cx, std::int64_t cz) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(cx)) << 32) |
           static_cast<std::uint32_t>(cz);
  };
  std::vector<std::pair<std::uint64_t, std::uint32_t>> points;  // (cell, point)
  points.reserve(xz.size());
  for (std::size_t i = 0; i < xz.size(); ++i) {
    const glm::vec2& q = xz[i];
    if (!(q.x >= all[0] && q.x <= all[2] && q.y >= all[1] && q.y <= all[3])) continue;
    points.emplace_back(key_of(cell_of(q.x), cell_of(q.y)), static_cast<std::uint32_t>(i));
  }
  if (points.empty()) return {};
  std::sort(points.begin(), points.end());
  std::vector<char> is_under(n, 0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096), [&](const auto& r) {
    for (std::size_t t = r.begin(); t < r.end(); ++t) {
      const auto& b = bounds[t];
      const std::int64_t cx0 = cell_of(b[0]), cz0 = cell_of(b[1]);
      const std::int64_t cx1 = cell_of(b[2]), cz1 = cell_of(b[3]);
      if ((cx1 - cx0 + 1) * (cz1 - cz0 + 1) > kMostCells) {
        is_under[t] = 1;
        continue;
      }
      for (std::int64_t cx = cx0; cx <= cx1 && !is_under[t]; ++cx) {
        for (std::int64_t cz = cz0; cz <= cz1 && !is_under[t]; ++cz) {
          const std::uint64_t key = key_of(cx, cz);
          auto it = std::lower_bound(points.begin(), points.end(), std::make_pair(key, 0u));
          for (; it != points.end() && it->first == key; ++it) {
            const glm::vec2& q = xz[it->second];
            if (q.x >= b[0] && q.x <= b[2] && q.y >= b[1] && q.y <= b[3]) {
              is_under[t] = 1;
              break;
            }
          }
        }
      }
    }
  });
  std::vector<std::uint32_t> out;
  for (std::size_t t = 0; t < n; ++t)
    if (is_under[t]) out.push_back(static_cast<std::uint32_t>(t));
  return out;
}

}  // namespace grotto::kernels
