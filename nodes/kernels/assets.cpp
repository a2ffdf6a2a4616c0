#include "nodes/kernels/assets.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <string>
#include <utility>

#include <glm/geometric.hpp>

#include "nodes/kernels/noise.hpp"

namespace grotto::kernels {
namespace {

constexpr int kMaxIcosphereSubdivisions = 6;
constexpr int kFbmOctaves = 3;
constexpr double kPi = 3.14159265358979323846;
// The stalactite's base sits this fraction of its length above the origin's plane, inside the
// ceiling, so the noisy rock surface does not leave a gap under its rim.
constexpr double kStalactiteSink = 0.05;
// Far, non-integer offset so the asset field is not the cave's field and avoids the lattice.
constexpr glm::dvec3 kAssetNoiseOffset{17.31, -41.77, 93.13};

// 3-octave fBm in [-1, 1].
double fbm(const PerlinNoise& noise, const glm::dvec3& p) {
  double sum = 0.0, weight = 1.0, norm = 0.0, frequency = 1.0;
  for (int o = 0; o < kFbmOctaves; ++o) {
    sum += weight * noise.at(p * frequency + kAssetNoiseOffset);
    norm += weight;
    weight *= 0.5;
    frequency *= 2.0;
  }
  return sum / norm;
}

// Area-weighted vertex normals; every vertex here belongs to one smooth surface patch.
std::vector<glm::vec3> area_normals(const Mesh& mesh) {
  std::vector<glm::dvec3> sum(mesh.positions.size(), glm::dvec3(0.0));
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const std::uint32_t a = mesh.indices[t], b = mesh.indices[t + 1], c = mesh.indices[t + 2];
    const glm::dvec3 pa(mesh.positions[a]), pb(mesh.positions[b]), pc(mesh.positions[c]);
    const glm::dvec3 n = glm::cross(pb - pa, pc - pa);
    sum[a] += n;
    sum[b] += n;
    sum[c] += n;
  }
  std::vector<glm::vec3> out(sum.size());
  for (std::size_t i = 0; i < sum.size(); ++i) {
    const double length = glm::length(sum[i]);
    out[i] = length > 0.0 ? glm::vec3(sum[i] / length) : glm::vec3(0.0f, 1.0f, 0.0f);
  }
  return out;
}

// Unit icosphere: shared vertices, counter-clockwise seen from outside.
Mesh icosphere(int subdivisions) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<glm::dvec3> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                               {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                               {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (glm::dvec3& p : v) p = glm::normalize(p);
  std::vector<std::uint32_t> f = {0, 11, 5, 0, 5,  1,  0, 1, 7, 0, 7,  10, 0, 10, 11,
                                  1, 5,  9, 5, 11, 4,  11, 10, 2, 10, 7, 6, 7, 1,  8,
                                  3, 9,  4, 3, 4,  2,  3, 2, 6, 3, 6,  8,  3, 8,  9,
                                  4, 9,  5, 2, 4,  11, 6, 2, 10, 8, 6, 7, 9, 8,  1};
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoints;
    const auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      const auto [it, is_new] = midpoints.try_emplace({key.first, key.second}, 0u);
      if (is_new) {
        it->second = static_cast<std::uint32_t>(v.size());
        v.push_back(glm::normalize(v[a] + v[b]));
      }
      return it->second;
    };
    std::vector<std::uint32_t> next;
    next.reserve(f.size() * 4);
    for (std::size_t k = 0; k < f.size(); k += 3) {
      const std::uint32_t a = f[k], b = f[k + 1], c = f[k + 2];
      const std::uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      next.insert(next.end(), {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca});
    }
    f = std::move(next);
  }
  Mesh mesh;
  mesh.positions.reserve(v.size());
  for (const glm::dvec3& p : v) mesh.positions.emplace_back(p);
  mesh.indices = std::move(f);
  return mesh;
}

std::optional<KernelError> positive(const char* field, double value, const char* what) {
  if (std::isfinite(value) && value > 0.0) return std::nullopt;
  return invalid_input(field, std::string(what) + " must be a positive number of cm.");
}
std::optional<KernelError> unit_interval(const char* field, double value, const char* what) {
  if (std::isfinite(value) && value >= 0.0 && value <= 1.0) return std::nullopt;
  return invalid_input(field, std::string(what) + " must be between 0 and 1.");
}

}  // namespace

std::optional<KernelError> check_rock_params(const RockParams& p) {
  if (auto e = positive("radius", p.radius, "The rock radius")) return e;
  if (p.subdivisions < 0 || p.subdivisions > kMaxIcosphereSubdivisions) {
    return invalid_input("subdivisions", "Subdivisions must be between 0 and " +
                                             std::to_string(kMaxIcosphereSubdivisions) + ".");
  }
  if (auto e = unit_interval("roughness", p.roughness, "Roughness")) return e;
  if (!(std::isfinite(p.feature_count) && p.feature_count > 0.0)) {
    return invalid_input("feature_count", "The feature count must be a positive number.");
  }
  if (auto e = unit_interval("embed", p.embed, "Embed")) return e;
  return std::nullopt;
}

KernelResult<Mesh> make_rock(const RockParams& p) {
  if (auto e = check_rock_params(p)) return *e;
  Mesh mesh = icosphere(p.subdivisions);
  const PerlinNoise noise(p.seed);
  glm::dvec3 stretch(1.0);
  double frequency = p.feature_count;
  double roughness = p.roughness;
  switch (p.shape) {
    case RockShape::kBoulder:
      stretch = {1.0, 0.8, 1.0};
      break;
    case RockShape::kSlab:
      stretch = {1.3, 0.45, 1.1};
      break;
    case RockShape::kShard:
      stretch = {0.7, 1.4, 0.8};
      frequency *= 1.8;
      roughness = std::min(1.0, roughness * 1.5);
      break;
  }
  for (glm::vec3& q : mesh.positions) {
    const glm::dvec3 unit(q);
    // Roughness 1 with fBm -1 would collapse a vertex onto the centre; keep 10% of the radius.
    const double r = p.radius * std::max(0.1, 1.0 + roughness * fbm(noise, unit * frequency));
    q = glm::vec3(unit * r * stretch);
  }
  float lo = mesh.positions[0].y, hi = lo;
  for (const glm::vec3& q : mesh.positions) {
    lo = std::min(lo, q.y);
    hi = std::max(hi, q.y);
  }
  const float shift = -lo - static_cast<float>(p.embed) * (hi - lo);
  for (glm::vec3& q : mesh.positions) q.y += shift;
  mesh.normals = area_normals(mesh);
  return mesh;
}

std::optional<KernelError> check_stalactite_params(const StalactiteParams& p) {
  if (auto e = positive("length", p.length, "The stalactite length")) return e;
  if (auto e = positive("base_radius", p.base_radius, "The base radius")) return e;
  if (p.radial_segments < 3 || p.radial_segments > 256) {
    return invalid_input("radial_segments", "Radial segments must be between 3 and 256.");
  }
  if (p.rings < 1 || p.rings > 512) return invalid_input("rings", "Rings must be between 1 and 512.");
  if (!(std::isfinite(p.taper) && p.taper >= 0.2 && p.taper <= 8.0)) {
    return invalid_input("taper", "Taper must be between 0.2 and 8.");
  }
  if (auto e = unit_interval("roughness", p.roughness, "Roughness")) return e;
  return std::nullopt;
}

KernelResult<Mesh> make_stalactite(const StalactiteParams& p) {
  if (auto e = check_stalactite_params(p)) return *e;
  const PerlinNoise noise(p.seed);
  const auto n = static_cast<std::uint32_t>(p.radial_segments);
  const auto rings = static_cast<std::uint32_t>(p.rings);
  const double base_y = -kStalactiteSink * p.length;
  // Noise features about one base radius across.
  const double frequency = 1.0 / p.base_radius;
  Mesh mesh;
  // Ring k (0 = base) has n vertices at k * n; then the tip, then the base cap (a copy of ring 0
  // so the rim is a crease) and its centre.
  for (std::uint32_t k = 0; k < rings; ++k) {
    const double t = static_cast<double>(k) / rings;
    const double y = base_y + t * (p.length - base_y);
    const double radius = p.base_radius * std::pow(1.0 - t, p.taper);
    for (std::uint32_t j = 0; j < n; ++j) {
      const double angle = 2.0 * kPi * j / n;
      const glm::dvec3 dir(std::cos(angle), 0.0, -std::sin(angle));
      const glm::dvec3 at = dir * p.base_radius + glm::dvec3(0.0, y, 0.0);
      const double r = radius * (1.0 + p.roughness * fbm(noise, at * frequency));
      mesh.positions.emplace_back(dir * r + glm::dvec3(0.0, y, 0.0));
    }
  }
  const std::uint32_t tip = rings * n;
  mesh.positions.emplace_back(0.0f, static_cast<float>(p.length), 0.0f);
  const std::uint32_t cap = tip + 1;
  for (std::uint32_t j = 0; j < n; ++j) mesh.positions.push_back(mesh.positions[j]);
  const std::uint32_t centre = cap + n;
  mesh.positions.emplace_back(0.0f, static_cast<float>(base_y), 0.0f);

  // Angles grow counter-clockwise seen from +Y (x = cos, z = -sin), so (j, j+1, up) is CCW
  // seen from outside.
  for (std::uint32_t k = 0; k + 1 < rings; ++k) {
    for (std::uint32_t j = 0; j < n; ++j) {
      const std::uint32_t a = k * n + j, b = k * n + (j + 1) % n;
      const std::uint32_t c = a + n, d = b + n;
      mesh.indices.insert(mesh.indices.end(), {a, b, d, a, d, c});
    }
  }
  const std::uint32_t last = (rings - 1) * n;
  for (std::uint32_t j = 0; j < n; ++j) {
    mesh.indices.insert(mesh.indices.end(), {last + j, last + (j + 1) % n, tip});
    mesh.indices.insert(mesh.indices.end(), {centre, cap + (j + 1) % n, cap + j});
  }
  mesh.normals = area_normals(mesh);
  return mesh;
}

}  // namespace grotto::kernels
