// Improved Perlin noise (Perlin 2002) and mesh displacement by it (paper §3.3).
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include <glm/vec3.hpp>

#include "nodes/kernels/result.hpp"
#include "nodes/kernels/types.hpp"

namespace grotto::kernels {

// Improved Perlin noise with a permutation table shuffled from a seed. Same seed, same values,
// on every platform (own PRNG, no std distributions).
class PerlinNoise {
 public:
  explicit PerlinNoise(std::uint64_t seed);
  // Noise at p, in [-1, 1], smooth (C2), 0 at integer lattice points, period 256.
  double at(const glm::dvec3& p) const;

 private:
  std::array<std::uint8_t, 512> perm_{};
};

struct NoiseParams {
  double amplitude = 1.0;    // cm, >= 0: the largest displacement any vertex gets
  double scale = 0.01;       // spatial frequency, 1/cm, >= 0 (0 gives no displacement)
  std::uint64_t seed = 0;    // reproducible variation
  int octaves = 1;           // fBm octaves, 1..8; each doubles frequency and halves weight
};

// Displacement field: a vector field of position D(p) made of three decorrelated fBm channels.
// A vertex with normal n moves by (D(p).n) n, clamped to `amplitude` in length. Because the
// amount depends only on position and on the normal's line (not its sign), two meshes that share
// a surface (the tube's inner wall and the tunnel volume, whose normals are opposite) move
// identically, so later booleans meet cleanly.
glm::dvec3 displacement_at(const PerlinNoise& noise, const NoiseParams& params,
                           const glm::dvec3& position, const glm::dvec3& unit_normal);

// Displaces every vertex along its normal by the field above. Vertices with bit-identical
// positions (seams, creases) move together, so a closed mesh stays closed: along the normalised
// sum of the normals that agree (dot > 0.5) with the first such vertex's, so the far side of a
// crease (a cap rim) does not tilt a wall, and a wall shared with negated normals (tube inner
// wall and tunnel) moves bit-identically. Normals are then recomputed (area-weighted; seams
// shared, creases kept). UVs and indices are unchanged. Precondition: mesh.normals has one
// entry per vertex.
// Errors: kInvalidInput ("amplitude", "scale", "octaves", or "mesh" without normals).
KernelResult<Mesh> displace_mesh(const Mesh& mesh, const NoiseParams& params);

// The parameter checks displace_mesh runs (amplitude, scale, octaves): first problem or nullopt.
std::optional<KernelError> check_noise_params(const NoiseParams& params);

// Area-weighted vertex normals. Vertices with bit-identical positions share the sum of their
// faces when their current normals agree (dot > 0.5), so UV seams stay smooth and hard creases
// (cap rims) stay sharp. Degenerate faces contribute nothing; isolated vertices keep their
// normal. Precondition: normals has one entry per vertex (used to detect creases).
std::vector<glm::vec3> recompute_normals(const Mesh& mesh);

}  // namespace grotto::kernels
