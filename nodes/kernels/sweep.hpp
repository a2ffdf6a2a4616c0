// Sweep of an annular circular profile along oriented samples (paper §3.2).
#pragma once

#include <cstddef>
#include <optional>

#include "nodes/kernels/result.hpp"
#include "nodes/kernels/types.hpp"

namespace grotto::kernels {

struct SweepParams {
  int resolution = 32;  // profile vertices around the circle, >= 3 (paper Table 2: 32)
  double outer_radius = 300;  // cm, > inner_radius (paper: 300)
  double inner_radius = 250;  // cm, > 0; the walkable passage wall (paper: 250)
  double texture_size = 200;  // cm covered by one texture repeat, > 0
  // Tunnel ends. Open (false): the passage runs out through annular end caps, so Boolean's
  // result is one connected surface. Sealed (true): the tube is an outer skin with disc caps
  // plus a cavity skin facing the passage, whose ends sit one wall thickness in from the tube's
  // ends; the tunnel is that cavity, so Boolean's result is two closed surfaces.
  bool is_sealed = false;
  std::size_t max_vertex_count = 1u << 25;  // refuse (kTooLarge) if either mesh would exceed it
};

struct SweepResult {
  // Thick-walled tube: the solid between the two radii. Outer wall normals face away from the
  // axis, inner wall normals face the passage (towards the axis), annular end caps face out of
  // the ends. Closed and consistently oriented after welding identical positions.
  Mesh tube;
  // The passage volume: a closed tube at inner_radius with disc end caps, normals outward. Its
  // wall positions are bit-identical to the tube's inner wall (input for the Boolean node).
  Mesh tunnel;
  // Bends tighter than the tube: cross-sections whose inside was eased so that the wall does not
  // fold through itself (see sweep_annulus), and the arc length of the first, cm.
  std::size_t eased_section_count = 0;
  float first_eased_arc_length = 0;
};

// Each sample's profile is positioned, rotated by the sample frame and scaled by the sample
// scale. UVs are cylindrical: u = arc length / texture_size, v runs around the profile from 0 to
// a whole number of repeats (closest to circumference / texture_size, at least 1) so the
// duplicated seam vertices meet. Caps get planar UVs in the end frame.
// Tight bends (docs/sweep.md): where the bend's radius is less than about twice the tube's, the
// inside of each cross-section is pinched towards the bend's centre (eased, never past the line
// where consecutive cross-sections would cross), so the walls never turn inside out; the
// outside is unchanged. Where the passage comes back on itself (two legs of a hairpin overlap)
// the tube does intersect itself, as at any crossing, and Boolean merges the passages.
// Errors: kInvalidInput ("resolution", "inner_radius", "outer_radius", "texture_size", or
// "samples" for a curve with < 2 samples, mismatched arrays, or a cusp (the curve runs backwards
// between two samples); "ends" when sealed ends do not
// fit: the curve is shorter than twice the wall thickness); kTooLarge ("resolution").
// Cost: linear in samples x resolution; parallel above a few thousand samples.
KernelResult<SweepResult> sweep_annulus(const Curve& samples, const SweepParams& params);

// The parameter checks sweep_annulus runs that do not depend on the samples (resolution, radii,
// texture size): the first problem, or nullopt.
std::optional<KernelError> check_sweep_params(const SweepParams& params);

}  // namespace grotto::kernels
