#include "nodes/kernels/noise.hpp"
#include "nodes/kernels/math.hpp"
#include "nodes/kernels/mesh_checks.hpp"

#include "graph/format.hpp"

#include <algorithm>
#include <cmath>
#include <new>
#include <numeric>
#include <optional>
#include <string>

#include <glm/geometric.hpp>

#include "nodes/kernels/parallel.hpp"
#include "nodes/kernels/topology.hpp"
#include "nodes/kernels/weld.hpp"

namespace grotto::kernels {
namespace {

constexpr std::size_t kParallelCount = std::size_t{1} << 14;
constexpr std::size_t kGrain = 4096;
constexpr int kMaxOctaves = 8;
// Same-position vertices whose current normals are closer than 60 degrees are one smooth
// surface (a UV seam); further apart they meet at a crease (a cap rim) and stay separate.
constexpr float kSmoothCos = 0.5f;

// Each channel of D(p) reads the fBm at its own far, non-integer offset so the three are
// decorrelated and none sits on the lattice where the noise vanishes (paper §3.3).
constexpr glm::dvec3 kChannelOffsets[3] = {
    {31.416, 47.853, 12.791}, {-83.219, 19.507, 66.343}, {54.677, -71.129, -38.961}};

template <class F>
void for_each_index(std::size_t n, const F& f) {
  kernels::for_each_index(n, kParallelCount, kGrain, f);
}

std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double fade(double t) { return t * t * t * (t * (t * 6.0 - 15.0) + 10.0); }
double lerp(double t, double a, double b) { return a + t * (b - a); }

// Perlin 2002's grad(): hash & 15 picks one of the 12 cube-edge gradients (4 repeated). Written
// as a table so the eight lookups per sample do not branch; x*gx + y*gy + z*gz with gradient
// components in {-1, 0, 1} gives the reference's u + v bit for bit.
struct Gradients {
  double x[16], y[16], z[16];
};
constexpr Gradients kGradients = {{1, -1, 1, -1, 1, -1, 1, -1, 0, 0, 0, 0, 1, 0, -1, 0},
                                  {1, 1, -1, -1, 0, 0, 0, 0, 1, -1, 1, -1, 1, -1, 1, -1},
                                  {0, 0, 0, 0, 1, 1, -1, -1, 1, 1, -1, -1, 0, 1, 0, -1}};

double grad(int hash, double x, double y, double z) {
  const int h = hash & 15;
  return x * kGradients.x[h] + y * kGradients.y[h] + z * kGradients.z[h];
}

// Splits x into its lattice cell (mod 256) and the fraction within it. The noise has period
// 256, so large inputs are first wrapped into [0, 256) where an int conversion is safe.
void lattice(double x, int& cell, double& fraction) {
  if (!(std::abs(x) < 1e9)) x = std::isfinite(x) ? x - 256.0 * std::floor(x / 256.0) : 0.0;
  const int truncated = static_cast<int>(x);
  const int floor = truncated - (x < truncated ? 1 : 0);
  cell = floor & 255;
  fraction = x - floor;
}

double fbm(const PerlinNoise& noise, glm::dvec3 p, int octaves) {
  double sum = 0.0;
  double weight = 1.0;
  double total = 0.0;
  for (int o = 0; o < octaves; ++o) {
    sum += weight * noise.at(p);
    total += weight;
    weight *= 0.5;
    p *= 2.0;
  }
  return sum / total;
}

std::optional<KernelError> check_mesh(const Mesh& mesh) {
  MeshRequirements needs;
  needs.needs_triangles = false;  // an empty mesh displaces to an empty mesh
  needs.needs_normals = true;
  switch (find_mesh_defect(mesh, needs)) {
    case MeshDefect::kNone:
    case MeshDefect::kNoTriangles:
    case MeshDefect::kTooManyVertices:
    case MeshDefect::kUvCount:
      break;
    case MeshDefect::kNormalCount:
      return invalid_input("mesh", "The mesh has " + std::to_string(mesh.normals.size()) +
                                       " normals for " + std::to_string(mesh.positions.size()) +
                                       " vertices; compute normals before displacing it.");
    case MeshDefect::kPartialTriangle:
    case MeshDefect::kIndexPastVertices:
      return invalid_input("mesh",
                           "The mesh's triangle indices are incomplete or point past its "
                           "vertices; regenerate the mesh.");
    case MeshDefect::kNonFinitePosition:
      return invalid_input("mesh",
                           "The mesh has a vertex with a non-finite position; fix the "
                           "step that produced it.");
  }
  return std::nullopt;
}

// Vertices of each weld group, in vertex order.
Buckets group_members(const Weld& weld) {
  return bucket_by(weld.group_count, weld.group.size(),
                   [&](std::size_t v) { return weld.group[v]; });
}

bool agree(const glm::vec3& a, const glm::vec3& b) {
  return glm::dot(a, b) > kSmoothCos * std::sqrt(glm::dot(a, a) * glm::dot(b, b));
}

bool is_usable(const glm::vec3& v) {
  const float len2 = glm::dot(v, v);
  return len2 > 0.0f && std::isfinite(len2);
}

bool normalise(const glm::vec3& v, glm::vec3& out) {
  const float len = glm::length(v);
  if (!(len > 0.0f) || !std::isfinite(len)) return false;
  out = v / len;
  return true;
}

// Area-weighted normals of the triangles over `positions`, with creases told apart by the
// `current` normals (when there are none, every same-position group is one smooth sheet).
std::vector<glm::vec3> area_weighted_normals(const std::vector<glm::vec3>& positions,
                                             const std::vector<std::uint32_t>& indices,
                                             const std::vector<glm::vec3>& current,
                                             const Buckets& groups) {
  const std::size_t n = positions.size();
  const bool has_normals = current.size() == n;
  std::vector<glm::vec3> sums(n, glm::vec3(0.0f));  // face sums, normalised in place below
  for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
    const std::uint32_t a = indices[t], b = indices[t + 1], c = indices[t + 2];
    // Unnormalised, so each face weighs by twice its area.
    const glm::vec3 face = glm::cross(positions[b] - positions[a], positions[c] - positions[a]);
    if (!is_finite(face)) continue;
    sums[a] += face;
    sums[b] += face;
    sums[c] += face;
  }
  const auto finish = [&](std::uint32_t v, const glm::vec3& sum) {
    if (!normalise(sum, sums[v])) sums[v] = has_normals ? current[v] : glm::vec3(0.0f);
  };

  // Each member joins the smooth sheet of the first sheet leader it agrees with, or leads a new
  // one. Sheets sum their members in vertex order and every member takes the one result, so
  // seam copies share their normal bit for bit. Unit normals admit at most 12 leaders 60
  // degrees or more apart; a member without a usable normal stays on its own.
  constexpr int kMaxSheets = 16;
  constexpr std::uint8_t kAlone = 0xff;
  for_each_index(groups.bucket_count(), [&](std::size_t g) {
    const std::uint32_t* first = groups.begin(g);
    const auto count = static_cast<std::size_t>(groups.end(g) - first);
    if (count == 1) return finish(*first, sums[*first]);
    std::uint32_t leader[kMaxSheets];
    glm::vec3 sheet_sum[kMaxSheets];
    int sheet_count = 0;
    std::uint8_t small_sheet_of[64];
    std::vector<std::uint8_t> large_sheet_of(count > 64 ? count : 0);
    std::uint8_t* sheet_of = count > 64 ? large_sheet_of.data() : small_sheet_of;
    for (std::size_t k = 0; k < count; ++k) {
      const std::uint32_t m = first[k];
      int sheet = -1;
      for (int l = 0; l < sheet_count && sheet < 0; ++l) {
        if (!has_normals || agree(current[leader[l]], current[m])) sheet = l;
      }
      if (sheet < 0 && sheet_count < kMaxSheets && (!has_normals || is_usable(current[m]))) {
        sheet = sheet_count++;
        leader[sheet] = m;
        sheet_sum[sheet] = glm::vec3(0.0f);
      }
      sheet_of[k] = sheet < 0 ? kAlone : static_cast<std::uint8_t>(sheet);
      if (sheet >= 0) sheet_sum[sheet] += sums[m];
    }
    for (std::size_t k = 0; k < count; ++k) {
      finish(first[k], sheet_of[k] == kAlone ? sums[first[k]] : sheet_sum[sheet_of[k]]);
    }
  });
  return sums;
}

}  // namespace

std::optional<KernelError> check_noise_params(const NoiseParams& p) {
  if (!std::isfinite(p.amplitude) || p.amplitude < 0.0) {
    return invalid_input("amplitude", "Amplitude is " + graph::format_number(p.amplitude) +
                                          " cm; it must be a finite number, 0 or more.");
  }
  if (!std::isfinite(p.scale) || p.scale < 0.0) {
    return invalid_input("scale", "Scale is " + graph::format_number(p.scale) +
                                      " per cm; it must be a finite number, 0 or more.");
  }
  if (p.octaves < 1 || p.octaves > kMaxOctaves) {
    return invalid_input(
        "octaves", "Octaves is " + std::to_string(p.octaves) + "; use a whole number from 1 to 8.");
  }
  return std::nullopt;
}

PerlinNoise::PerlinNoise(std::uint64_t seed) {
  std::array<std::uint8_t, 256> p;
  std::iota(p.begin(), p.end(), std::uint8_t{0});
  std::uint64_t state = seed;
  for (std::size_t i = p.size() - 1; i > 0; --i) {
    const std::size_t j = splitmix64(state) % (i + 1);
    std::swap(p[i], p[j]);
  }
  for (std::size_t i = 0; i < 512; ++i) perm_[i] = p[i & 255];
}

double PerlinNoise::at(const glm::dvec3& p) const {
  int xi, yi, zi;
  double x, y, z;
  lattice(p.x, xi, x);
  lattice(p.y, yi, y);
  lattice(p.z, zi, z);
  const double u = fade(x), v = fade(y), w = fade(z);
  const auto& q = perm_;
  const int a = q[xi] + yi, aa = q[a] + zi, ab = q[a + 1] + zi;
  const int b = q[xi + 1] + yi, ba = q[b] + zi, bb = q[b + 1] + zi;
  const double value =
      lerp(w,
           lerp(v, lerp(u, grad(q[aa], x, y, z), grad(q[ba], x - 1, y, z)),
                lerp(u, grad(q[ab], x, y - 1, z), grad(q[bb], x - 1, y - 1, z))),
           lerp(v, lerp(u, grad(q[aa + 1], x, y, z - 1), grad(q[ba + 1], x - 1, y, z - 1)),
                lerp(u, grad(q[ab + 1], x, y - 1, z - 1), grad(q[bb + 1], x - 1, y - 1, z - 1))));
  // The 12-gradient noise peaks at about +/-1.04 in rare spots; clamp to the documented range.
  return std::clamp(value, -1.0, 1.0);
}

glm::dvec3 displacement_at(const PerlinNoise& noise, const NoiseParams& params,
                           const glm::dvec3& position, const glm::dvec3& unit_normal) {
  if (params.amplitude == 0.0 || params.scale == 0.0) return glm::dvec3(0.0);
  const glm::dvec3 p = position * params.scale;
  const glm::dvec3 field(fbm(noise, p + kChannelOffsets[0], params.octaves),
                         fbm(noise, p + kChannelOffsets[1], params.octaves),
                         fbm(noise, p + kChannelOffsets[2], params.octaves));
  // Flipping the normal flips both the dot product and the direction, so the result depends
  // only on the normal's line: bit for bit, as negation is exact.
  const double amount = std::clamp(glm::dot(field, unit_normal) * params.amplitude,
                                   -params.amplitude, params.amplitude);
  return amount * unit_normal;
}

namespace {

Mesh displace_checked(const Mesh& mesh, const NoiseParams& params) {
  const Weld weld = weld_identical_positions(mesh.positions);
  const Buckets groups = group_members(weld);
  const PerlinNoise noise(params.seed);
  Mesh out;
  out.positions.resize(mesh.positions.size());
  std::vector<glm::vec3> moved(weld.group_count);
  for_each_index(weld.group_count, [&](std::size_t g) {
    // A group moves once, along the summed normal of the members on the first member's smooth
    // sheet: a cap rim copy (a crease) does not tilt the wall it sits on, so a tube's inner
    // wall and the tunnel (same positions, negated normals) stay bit-identical.
    const std::uint32_t* first = groups.begin(g);
    const std::uint32_t* last = groups.end(g);
    const glm::vec3& lead = mesh.normals[*first];
    glm::vec3 sum = lead;
    for (const std::uint32_t* m = first + 1; m != last; ++m) {
      if (agree(lead, mesh.normals[*m])) sum += mesh.normals[*m];
    }
    glm::vec3 direction;
    const glm::vec3& p = mesh.positions[*first];
    if (!normalise(sum, direction) && !normalise(lead, direction)) {
      moved[g] = p;
      return;
    }
    moved[g] = glm::vec3(glm::dvec3(p) + displacement_at(noise, params, p, direction));
  });
  for_each_index(mesh.positions.size(),
                 [&](std::size_t v) { out.positions[v] = moved[weld.group[v]]; });

  out.normals = area_weighted_normals(out.positions, mesh.indices, mesh.normals, groups);
  out.uvs = mesh.uvs;
  out.sections = mesh.sections;
  out.indices = mesh.indices;
  return out;
}

}  // namespace

KernelResult<Mesh> displace_mesh(const Mesh& mesh, const NoiseParams& params) {
  if (auto error = check_noise_params(params)) return *error;
  if (auto error = check_mesh(mesh)) return *error;
  try {
    if (params.amplitude == 0.0 || params.scale == 0.0) return mesh;
    return displace_checked(mesh, params);
  } catch (const std::bad_alloc&) {
    return too_large("mesh", "Not enough memory to displace " +
                                 std::to_string(mesh.vertex_count()) +
                                 " vertices; lower the sweep resolution or subdivisions.");
  }
}

std::vector<glm::vec3> recompute_normals(const Mesh& mesh) {
  return area_weighted_normals(mesh.positions, mesh.indices, mesh.normals,
                               group_members(weld_identical_positions(mesh.positions)));
}

}  // namespace grotto::kernels
