// Procedural scatter assets (paper §3.4): rocks and stalactites as small closed meshes.
//
// Asset convention shared with Scatter: the origin is the point that touches the cave surface
// and asset +Y points away from that surface (up for a floor rock, down for a ceiling
// stalactite once Scatter places it). Both assets are closed 2-manifolds with outward normals,
// counter-clockwise front faces, no UVs.
#pragma once

#include <cstdint>
#include <optional>

#include "nodes/kernels/result.hpp"
#include "nodes/kernels/types.hpp"

namespace grotto::kernels {

enum class RockShape {
  kBoulder,  // roughly round
  kSlab,     // flattened and wide, like a fallen plate
  kShard,    // tall, with sharper, higher-frequency relief
};

struct RockParams {
  double radius = 40.0;          // cm, > 0: radius of the undeformed sphere before shaping
  int subdivisions = 3;          // icosphere subdivisions, 0..6 (20 * 4^n triangles)
  double roughness = 0.3;        // 0..1: largest radial displacement as a fraction of radius
  double feature_count = 2.0;    // noise features across one radius, > 0 (spatial frequency)
  RockShape shape = RockShape::kBoulder;
  double embed = 0.2;            // 0..1: fraction of the rock's height below the origin (sunk in)
  std::uint64_t seed = 0;        // reproducible variation
};

// An icosphere displaced radially by 3-octave improved-Perlin fBm, stretched by `shape`, then
// moved so `embed` of its height lies below y = 0. Deterministic for the same params.
// Errors: kInvalidInput naming "radius", "subdivisions", "roughness", "feature_count" or
// "embed".
KernelResult<Mesh> make_rock(const RockParams& params);
std::optional<KernelError> check_rock_params(const RockParams& params);

struct StalactiteParams {
  double length = 120.0;       // cm, > 0: from the base (y = 0) to the tip along +Y
  double base_radius = 22.0;   // cm, > 0: radius at the base
  int radial_segments = 12;    // vertices around each ring, 3..256
  int rings = 10;              // rings between base and tip, 1..512
  double taper = 1.6;          // 0.2..8: radius shrinks as (1 - t)^taper along the length
  double roughness = 0.2;      // 0..1: radial noise as a fraction of the local radius
  std::uint64_t seed = 0;      // reproducible variation
};

// A tapered cone along +Y with a flat base cap at y = -0.05 * length (slightly sunk into the
// ceiling) and a single tip vertex, its rings displaced by improved-Perlin noise.
// Errors: kInvalidInput naming "length", "base_radius", "radial_segments", "rings", "taper" or
// "roughness".
KernelResult<Mesh> make_stalactite(const StalactiteParams& params);
std::optional<KernelError> check_stalactite_params(const StalactiteParams& params);

}  // namespace grotto::kernels
