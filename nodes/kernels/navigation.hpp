// Is the cave playable? A navigation mesh of the walkable floor (Recast) and paths between the
// ends of the passages (Detour). Recast and Detour are used only in navigation.cpp.
//
// World up is +Y, units are centimetres. The cave mesh follows the Mesh contract: the tube's
// inner wall faces the passage (counter-clockwise seen from inside), so the passage floor faces
// up and its ceiling faces down; Recast's slope test (the triangle's counter-clockwise normal
// within max_slope_deg of +Y) keeps the floor and drops the ceiling and the steep walls.
// The outer hull's top also faces up, towards the open sky: a walkable span with nothing above
// it in its voxel column is dropped, so only surfaces under a roof (the passage floor, or a
// ledge under another passage) stay walkable. Obstacles (placed instances) are rasterised as
// solid columns from their lowest to their highest point at each cell centre their outline
// covers, so an agent can neither walk through nor under a rock, but may step onto a low one
// (max_climb).
//
// Ends: the first and the last sample of every curve. Curve samples sit on the passage's axis;
// each is projected down onto the navmesh (the nearest polygon in a box probe_half_width wide
// around the sample and probe_height deep). A curve end that does not project (a sealed end
// sits in the wall) moves inwards along the curve, sample by sample, up to end_search_cm.
// Routes: one between every pair of ends. The cave is passable when every route is.
//
// Clearance: at every curve sample between the ends that projects onto the component of the
// first end, Detour rays go across the passage (horizontal, square to the curve) both ways
// along the navmesh; clearance is half the walkable width they span plus the agent radius the
// floor was eroded by: the room an agent walking down the middle has on each side before the
// floor stops being walkable (a wall steeper than max_slope_deg, a ledge, a low roof, an
// obstacle). Measured on the curve, not the string-pulled path, which touches the eroded edge
// at every bend; samples where the curve is near vertical, or within end_margin_cm of an end
// (where the floor stops at an open entrance), are skipped.
//
// Tiled: the cave's bounding box is cut into tiles of 128 x 128 cells; only the tiles the cave's
// triangles touch are built (each with a border of agent_radius + 3 cells, so erosion and
// regions see across its edges), on every core, and joined into one Detour navmesh. A
// meandering cave costs what its passage covers, not its bounding box: about 0.35 s of CPU for
// long-cave-128 with its 3,774 rocks (docs/benchmarks.md).
// Deterministic: every tile reads only the input and writes its own slot, tiles are joined in
// grid order, no unordered iteration: the same input gives the same bytes on any thread count.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "nodes/kernels/result.hpp"
#include "nodes/kernels/types.hpp"

namespace grotto::kernels {

struct NavigationParams {
  double agent_radius = 40.0;  // cm, > 0: erodes the walkable floor by this much
  double agent_height = 180.0;  // cm, > 0: floor under a lower roof is not walkable
  double max_climb = 40.0;  // cm, >= 0: highest step (ledge, rock) the agent walks over
  double max_slope_deg = 45.0;  // degrees, in (0, 90): steeper triangles are not floor
  double cell_size = 20.0;  // cm, > 0: voxel width; at most agent_radius, radius / 2 to / 3
  double cell_height = 10.0;  // cm, > 0: voxel height; at most max_climb when it is > 0
  double end_search_cm = 1500.0;  // cm of arc length searched inwards from an unprojected end
  double end_margin_cm = 300.0;  // cm of arc length at each end with no clearance samples
  double probe_half_width = 80.0;  // cm, > 0: horizontal half size of the projection box
  double probe_height = 800.0;  // cm, > 0: vertical half size of the projection box
  // Columns in the tiles built (border included); above it kTooLarge naming "cell_size".
  std::size_t max_cell_count = std::size_t{1} << 27;
};

// Where a route starts or ends.
struct NavigationEnd {
  std::size_t curve = 0;  // index into the curves
  bool is_curve_start = true;  // the curve's first (true) or last (false) sample
  std::size_t sample = 0;  // the sample that was projected (moved inwards if needed)
  glm::vec3 position{0.0f};  // on the navmesh when is_on_navmesh, else the sample, cm
  bool is_on_navmesh = false;  // false: no walkable floor within end_search_cm of the end
};

// One route between two ends (indices into NavigationReport::ends), from < to.
struct NavigationRoute {
  std::size_t from = 0, to = 0;
  bool is_reachable = false;  // Detour found a complete path
  double length_cm = 0.0;  // length of the straight path (partial when not reachable)
};

struct NavigationReport {
  bool is_passable = false;  // every route is reachable (and there are at least two ends)
  double path_length_cm = 0.0;  // route from the first curve's start to its end
  double spline_length_cm = 0.0;  // arc length of the first curve between its two ends
  double length_ratio = 0.0;  // path_length_cm / spline_length_cm (0 when either is 0)
  // Narrowest clearance (see above) and where: 0 at blocked_position when not passable.
  double clearance_min_cm = 0.0;
  std::size_t clearance_curve = 0;  // curve index of the narrowest sample
  double clearance_arc_cm = 0.0;  // its arc length along that curve, cm
  glm::vec3 clearance_position{0.0f};  // on the navmesh, cm
  // Where the walk from the first end is lost for good (only when not passable): the first
  // sample after the last one that projects onto the first end's component, on the first curve
  // that has such a sample.
  bool is_blocked = false;
  std::size_t blocked_curve = 0;
  double blocked_arc_cm = 0.0;  // arc length along that curve, cm
  glm::vec3 blocked_position{0.0f};  // the curve sample (on the passage axis), cm
  double walkable_area_m2 = 0.0;  // area of the navmesh, square metres
  std::size_t island_count = 0;  // connected components of the navmesh
  std::size_t polygon_count = 0;  // navmesh polygons
  std::vector<NavigationEnd> ends;  // curve by curve: start, then end
  std::vector<NavigationRoute> routes;  // every pair of ends, in (from, to) order
};

struct NavigationResult {
  // The navmesh's detail triangles, counter-clockwise seen from above (normals up), no UVs.
  Mesh navmesh;
  // Every route's straight path: green when reachable, red when partial; a red vertical mark
  // (agent_height tall) at the blocked position, and a yellow one at the narrowest clearance.
  Lines path;
  NavigationReport report;
};

// Errors: kInvalidInput naming "cave" (no triangles, bad indices, non-finite positions),
// "curves" (none, or a curve without samples), "instances" (an asset index out of range) or a
// param ("agent_radius", "agent_height", "max_climb", "max_slope_deg", "cell_size",
// "cell_height", ...); kTooLarge naming "cell_size" when the tiles exceed max_cell_count or
// Detour's 32-bit polygon references, or "cell_height" when the cave is too tall for Recast's
// spans; kFailed when Recast or Detour fail.
KernelResult<NavigationResult> navigate(const Mesh& cave,
                                        const std::vector<const Instances*>& obstacles,
                                        const std::vector<const Curve*>& curves,
                                        const NavigationParams& params);

// The param checks navigate runs first: the first problem, or nullopt.
std::optional<KernelError> check_navigation_params(const NavigationParams& params);

}  // namespace grotto::kernels
