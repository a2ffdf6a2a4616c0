// Ray-cast placement of assets on the cave's floor and ceiling (paper §3.4, Figure 4).
//
// World up is +Y (glTF). Along the curve, every `spacing` cm of arc length, `candidates` ray
// origins are spread sideways (horizontal, across the passage) within offset_fraction × the
// local passage radius (inner_radius × the sample's radius scale). From each origin one ray is
// cast straight up and one straight down against the cave mesh.
//
// Inside test: a candidate counts only when both of its rays first hit a front face (the
// triangle's counter-clockwise side faces the origin). Under the Mesh contract (the tube's inner
// wall faces the passage, solids face outward) that holds exactly when the origin is in the
// passage: from inside the wall solid the first hit is a back face, from outside the cave one
// of the two rays misses or hits a back face. So every anchor lies on the passage wall.
//
// Placement: the down hit may spawn a floor instance and the up hit a ceiling instance, each
// with its category's probability, when the surface is within max_slope_deg of horizontal. The
// instance transform maps asset space to world: asset origin -> hit point (the anchor, which is
// the transform's translation), asset +Y -> the surface normal blended towards the vertical
// away from the surface (up for the floor, down for the ceiling) by up_blend, a random rotation
// about that axis, and a random uniform scale in [scale_min, scale_max].
// (Asset convention: see assets.hpp; origin touches the surface, +Y points away from it.)
//
// Deterministic: every candidate draws its random numbers from its own stream seeded by
// (seed, sample index, candidate index), so results are identical for any thread count and
// changing one category's params does not reshuffle the other. Cost: one Embree BVH build
// over the cave's triangles under the ray origins (all of them when the origins are dense;
// triangles_under_points) plus two rays per candidate.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec2.hpp>

#include "nodes/kernels/result.hpp"
#include "nodes/kernels/types.hpp"

namespace grotto::kernels {

inline constexpr std::uint8_t kFloorCategory = 0;    // Instances::categories value
inline constexpr std::uint8_t kCeilingCategory = 1;  // Instances::categories value

struct ScatterCategoryParams {
  double density = 0.5;        // 0..1: probability that an accepted hit spawns an instance
  double scale_min = 0.8;      // > 0, <= scale_max: uniform scale range (paper Table 2: 0.8-1.5)
  double scale_max = 1.5;
  double up_blend = 0.0;       // 0..1: 0 aligns asset +Y to the surface normal, 1 to the vertical
  double max_slope_deg = 60.0; // 0..90: hits on surfaces steeper than this are skipped
};

struct ScatterParams {
  double spacing = 200.0;        // cm of arc length between samples, > 0 (paper Table 2: 200)
  int candidates = 4;            // ray origins per sample, 1..64
  double inner_radius = 250.0;   // cm, > 0: the passage radius at scale 1 (Sweep's inner_radius)
  double offset_fraction = 0.8;  // 0..1: sideways offsets stay within this × the local radius
  ScatterCategoryParams floor;   // down hits
  ScatterCategoryParams ceiling{0.5, 0.8, 1.5, 1.0, 60.0};  // up hits; up_blend 1: hang vertically
  std::uint64_t seed = 0;
  double miss_ray_length = 500.0;  // cm, > 0: length of a missed ray in the debug lines
  std::size_t max_candidate_count = std::size_t{1} << 16;  // refused (kTooLarge, "spacing") above
};

// A category whose asset is null gets no instances (its rays are still cast and drawn).
struct ScatterAssets {
  std::shared_ptr<const Mesh> floor;    // null, or a mesh with triangles
  std::shared_ptr<const Mesh> ceiling;  // null, or a mesh with triangles; may equal floor
  std::string floor_name = "floor_asset";      // glTF mesh name
  std::string ceiling_name = "ceiling_asset";  // glTF mesh name
};

struct ScatterResult {
  Instances instances;         // in sample order, candidate order, floor before ceiling
  Lines rays;                  // every cast ray: red hit a front face, yellow a back face, blue miss
  std::size_t ray_count = 0;   // rays cast
  std::size_t hit_count = 0;   // rays that hit a front face
};

// Errors: kInvalidInput naming "cave" (no triangles, bad indices, non-finite positions),
// "curve" (no samples), "floor_asset"/"ceiling_asset" (a mesh without triangles), or a param
// ("spacing", "candidates", "inner_radius", "offset_fraction", "floor_density",
// "floor_scale", "floor_up_blend", "max_slope_deg", the ceiling_ ones, "miss_ray_length");
// kTooLarge naming "spacing" when the sample count × candidates exceeds max_candidate_count;
// kFailed when Embree reports an error.
KernelResult<ScatterResult> scatter(const Mesh& cave, const Curve& curve,
                                    const ScatterAssets& assets, const ScatterParams& params);

// The param checks scatter runs first: the first problem, or nullopt.
std::optional<KernelError> check_scatter_params(const ScatterParams& params);

// The triangles of `mesh` (indices, ascending) whose bounds in x and z, widened by a few float
// steps, hold one of `xz`: every triangle a vertical line through one of those points can meet.
// Scatter's rays are such lines; it builds its ray-tracing scene from these alone.
std::vector<std::uint32_t> triangles_under_points(const Mesh& mesh,
                                                  const std::vector<glm::vec2>& xz);

}  // namespace grotto::kernels
