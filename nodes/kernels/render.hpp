// Ray-cast preview pictures of a cave (issue 6): a pinhole camera, a point light at the camera
// with distance falloff (a flashlight walk), and short-range ambient occlusion. Embree does the
// ray casting; it is used in render.cpp only.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "nodes/kernels/result.hpp"
#include "nodes/kernels/types.hpp"

namespace grotto::kernels {

enum class CameraMode {
  kInside,   // in the passage near the start of the curve, looking along it
  kAlong,    // at a fraction of the curve's arc length, looking down the passage
  kOutside,  // outside the cave, framing the whole mesh's bounds
};

struct CameraParams {
  CameraMode mode = CameraMode::kInside;
  double t = 0;                 // kAlong: fraction of the curve's arc length, 0..1
  double fov_deg = 70;          // vertical field of view, degrees, in (0, 170)
  double aspect = 16.0 / 9.0;   // width / height, > 0
  double look_ahead = 400;      // cm along the curve used to aim the camera, > 0
  double light_range = 350;     // cm at which the light has fallen to half, > 0 (inside/along)
};

struct Camera {
  glm::vec3 eye{0};             // world position, cm
  glm::vec3 forward{0, 0, -1};  // unit view direction
  glm::vec3 up{0, 1, 0};        // unit, orthogonal to forward
  float fov_deg = 70;           // vertical field of view, degrees
  float light_range = 600;      // cm at which the light has fallen to half
  glm::vec3 light_position{0};  // world position of the lamp, cm: near the eye (a head torch)
};

// Places the camera. kInside and kAlong need `curve` (>= 2 samples, length > 0); kInside sits
// at a tenth of the length (at most 2 x look_ahead in). The view direction is the chord from
// look_ahead behind to look_ahead ahead, so it follows bends smoothly and stays valid at both
// ends; up is world +Y unless the passage is near vertical (then the curve's frame normal).
// kOutside looks at the centre of the mesh's bounds from above one side, just far enough that
// every vertex is in view; its light range grows with the distance. The lamp sits a little above
// the eye (inside) or high above and to the side (outside) so that shapes read; it moves with
// the camera.
// Errors: kInvalidInput "curve" (missing, too short, mismatched arrays), "mesh" (empty or
// non-finite positions), or the params field at fault ("t", "fov_deg", "aspect", ...).
KernelResult<Camera> place_camera(const Mesh& mesh, const Curve* curve, const CameraParams& params);

struct RenderParams {
  int width = 640;              // pixels, 1..16384
  int height = 360;             // pixels, 1..16384
  Camera camera;
  int ao_samples = 6;           // ambient-occlusion rays per hit, 0..256 (0 = no occlusion)
  double ao_radius = 150;       // cm; geometry further than this does not occlude, > 0
  std::int64_t max_pixel_count = std::int64_t{1} << 24;  // refuse (kTooLarge) above this;
                                                         // ~44 bytes per pixel while rendering
  // Optional: called with the fraction done (0..1) from worker threads, a few hundred times at
  // most. Must be thread-safe.
  std::function<void(double)> on_progress;
  // Optional: polled between tiles; returning true stops the render with a kFailed error.
  std::function<bool()> is_cancelled;
};

struct RenderScene {
  const Mesh* mesh = nullptr;                // the cave; required, indexed triangles
  std::vector<const Instances*> instances;   // placed assets, each drawn with its own mesh
};

struct RenderResult {
  Image image;                          // rgb filled, png empty
  std::int64_t geometry_pixel_count = 0;  // pixels whose primary ray hit something
};

// Casts one primary ray per pixel through its centre. A hit is shaded from its interpolated
// vertex normal (the geometric normal when the mesh has none), turned to face the camera, so
// both sides of a wall are lit: albedo x (diffuse and a little specular from the light at the
// camera, plus ambient), both fading as 1 / (1 + (d / light_range)^2), scaled by occlusion
// averaged over a 5 x 5 window of pixels on the same surface, tone-mapped, then sRGB-encoded. Misses get a dark background colour. Occlusion rays are cosine-distributed,
// stratified, and seeded from the pixel coordinates only, so the picture is the same bytes for
// any number of threads. Work is split into 16 x 16 tiles across all cores (tbb).
// Errors: kInvalidInput "mesh" (missing, no triangles, bad indices, non-finite positions),
// "instances" (an asset index or transform out of range), "width"/"height"/"ao_samples"/
// "ao_radius"; kTooLarge "width" for a picture above max_pixel_count; kFailed when Embree cannot
// build the scene or the render was cancelled.
KernelResult<RenderResult> render_image(const RenderScene& scene, const RenderParams& params);

}  // namespace grotto::kernels
