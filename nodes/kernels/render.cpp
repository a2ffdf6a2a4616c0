// The renderer's rays, on Embree scenes of the cave and its instanced assets (built through
// nodes/kernels/embree.hpp); scenes and rays never leave this file.
#include "nodes/kernels/render.hpp"
#include "nodes/kernels/math.hpp"
#include "nodes/kernels/mesh_checks.hpp"

#include "nodes/kernels/embree.hpp"
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <new>
#include <numbers>
#include <optional>
#include <string>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>

namespace grotto::kernels {
namespace {

constexpr int kTile = 16;
constexpr float kPi = std::numbers::pi_v<float>;

// Linear-light colours. The cave is a warm limestone, assets a cooler grey so they read apart.
constexpr glm::vec3 kCaveAlbedo{0.62f, 0.52f, 0.42f};
constexpr glm::vec3 kAssetAlbedo{0.55f, 0.56f, 0.58f};
constexpr glm::vec3 kBackground{0.012f, 0.016f, 0.026f};
constexpr glm::vec3 kLightColour{1.0f, 0.93f, 0.82f};  // a slightly warm flashlight
constexpr float kDiffuse = 1.0f, kAmbient = 0.25f, kSpecular = 0.15f, kShininess = 30.0f, kExposure = 2.0f;
constexpr float kHazeRanges = 3.0f;  // haze halves the colour every ~2 light ranges

struct Bounds {
  glm::vec3 lo{std::numeric_limits<float>::max()}, hi{-std::numeric_limits<float>::max()};
};

std::optional<KernelError> check_mesh(const Mesh& mesh, const std::string& field) {
  switch (find_mesh_defect(mesh)) {
    case MeshDefect::kNone:
      return std::nullopt;
    case MeshDefect::kIndexPastVertices:
      return invalid_input(field, "the mesh has a triangle index beyond its vertices");
    case MeshDefect::kNonFinitePosition:
      return invalid_input(field, "the mesh has a non-finite vertex position");
    case MeshDefect::kNormalCount:
    case MeshDefect::kUvCount:
      return invalid_input(field, "the mesh has a different number of normals and positions");
    case MeshDefect::kNoTriangles:
    case MeshDefect::kPartialTriangle:
    case MeshDefect::kTooManyVertices:
      break;
  }
  return invalid_input(field, "the mesh has no triangles; connect a cave mesh");
}

Bounds bounds_of(const Mesh& mesh) {
  Bounds b;
  for (const auto& p : mesh.positions) {
    b.lo = glm::min(b.lo, p);
    b.hi = glm::max(b.hi, p);
  }
  return b;
}

// ---- Camera --------------------------------------------------------------------------------

// Position and frame at arc length s, linearly between samples.
struct CurvePoint {
  glm::vec3 position;
  glm::quat rotation;
};

CurvePoint point_at(const Curve& c, float s) {
  const auto& a = c.arc_lengths;
  s = std::clamp(s, a.front(), a.back());
  const auto it = std::upper_bound(a.begin(), a.end(), s);
  const std::size_t i1 = std::min<std::size_t>(static_cast<std::size_t>(it - a.begin()), a.size() - 1);
  const std::size_t i0 = i1 == 0 ? 0 : i1 - 1;
  const float span = a[i1] - a[i0];
  const float f = span > 0 ? (s - a[i0]) / span : 0.0f;
  return {glm::mix(c.positions[i0], c.positions[i1], f), glm::slerp(c.rotations[i0], c.rotations[i1], f)};
}

std::optional<KernelError> check_camera_params(const CameraParams& p) {
  if (!(p.t >= 0 && p.t <= 1)) return invalid_input("t", "t must be between 0 and 1");
  if (!(p.fov_deg > 0 && p.fov_deg < 170))
    return invalid_input("fov_deg", "the field of view must be between 0 and 170 degrees");
  if (!(p.aspect > 0 && std::isfinite(p.aspect)))
    return invalid_input("aspect", "the width/height ratio must be positive");
  if (!(p.look_ahead > 0 && std::isfinite(p.look_ahead)))
    return invalid_input("look_ahead", "look_ahead must be positive");
  if (!(p.light_range > 0 && std::isfinite(p.light_range)))
    return invalid_input("light_range", "light_range must be positive");
  return std::nullopt;
}

}  // namespace

KernelResult<Camera> place_camera(const Mesh& mesh, const Curve* curve, const CameraParams& params) {
  if (auto e = check_camera_params(params)) return *e;
  Camera cam;
  cam.fov_deg = static_cast<float>(params.fov_deg);
  cam.light_range = static_cast<float>(params.light_range);

  if (params.mode == CameraMode::kOutside) {
    if (mesh.positions.empty()) return invalid_input("mesh", "the mesh is empty; nothing to frame");
    const Bounds b = bounds_of(mesh);
    if (!is_finite(b.lo) || !is_finite(b.hi))
      return invalid_input("mesh", "the mesh has a non-finite vertex position");
    const glm::vec3 centre = 0.5f * (b.lo + b.hi);
    cam.forward = -glm::normalize(glm::vec3(0.45f, 0.75f, 1.0f));
    cam.up = glm::normalize(cam.up - glm::dot(cam.up, cam.forward) * cam.forward);
    const glm::vec3 right = glm::cross(cam.forward, cam.up);
    // The nearest eye distance from the centre at which each vertex projects inside the frame.
    const float tan_v = static_cast<float>(std::tan(params.fov_deg * std::numbers::pi / 360.0));
    const float tan_h = tan_v * static_cast<float>(params.aspect);
    float distance = 1.0f;
    for (const auto& p : mesh.positions) {
      const glm::vec3 q = p - centre;
      const float ahead = glm::dot(q, cam.forward);  // towards the far side of the cave
      distance = std::max({distance, std::abs(glm::dot(q, right)) / tan_h - ahead,
                           std::abs(glm::dot(q, cam.up)) / tan_v - ahead});
    }
    distance *= 1.08f;  // a margin around the silhouette
    cam.eye = centre - cam.forward * distance;
    cam.light_range = std::max(cam.light_range, distance);
    cam.light_position = cam.eye + distance * (0.6f * cam.up + 0.35f * right);
  } else {
    if (!curve || curve->positions.size() < 2 || curve->arc_lengths.size() != curve->positions.size() ||
        curve->rotations.size() != curve->positions.size())
      return invalid_input("curve", "this camera needs the spline's curve (at least 2 samples); "
                                    "connect it or use the outside camera");
    const float length = curve->arc_lengths.back() - curve->arc_lengths.front();
    if (!(length > 0) || !std::isfinite(length))
      return invalid_input("curve", "the curve has no length; move its control points apart");
    const float look = static_cast<float>(params.look_ahead);
    const float s = curve->arc_lengths.front() +
                    (params.mode == CameraMode::kInside ? std::min(0.1f * length, 2 * look)
                                                        : static_cast<float>(params.t) * length);
    const CurvePoint here = point_at(*curve, s);
    glm::vec3 dir = point_at(*curve, s + look).position - point_at(*curve, s - look).position;
    if (!(glm::length(dir) > 1e-6f) || !is_finite(dir)) dir = here.rotation * glm::vec3(0, 0, 1);
    cam.eye = here.position;
    cam.forward = glm::normalize(dir);
    if (std::abs(cam.forward.y) > 0.95f) cam.up = glm::normalize(here.rotation * glm::vec3(1, 0, 0));
    cam.light_position = cam.eye;  // raised once up is final, below
  }
  // Gram-Schmidt: up orthogonal to forward; fall back to another axis when they are parallel.
  glm::vec3 up = cam.up - glm::dot(cam.up, cam.forward) * cam.forward;
  if (glm::length(up) < 1e-4f) up = glm::vec3(1, 0, 0) - cam.forward.x * cam.forward;
  cam.up = glm::normalize(up);
  if (params.mode != CameraMode::kOutside) cam.light_position = cam.eye + 0.06f * cam.light_range * cam.up;
  if (!is_finite(cam.eye) || !is_finite(cam.forward) || !is_finite(cam.up) || !is_finite(cam.light_position))
    return invalid_input(params.mode == CameraMode::kOutside ? "mesh" : "curve",
                         "the camera could not be placed: the input has non-finite coordinates");
  return cam;
}

namespace {

// ---- Embree scene --------------------------------------------------------------------------

// What a hit refers to: the cave mesh, or one instance of an asset.
struct Placed {
  const Mesh* mesh;
  glm::mat3 normal_matrix;  // asset normal -> world normal (inverse transpose), identity for the cave
  glm::mat4 transform;      // asset -> world
  bool is_asset;
};

struct World {
  std::vector<embree::Scene> asset_scenes;
  embree::Scene scene;
  std::vector<Placed> placed;  // by top-level geometry id
  float epsilon = 0.01f;       // cm: ray offset off surfaces, relative to the scene size
};

std::optional<KernelError> build_world(const RenderScene& in, World& w) {
  w.scene = embree::new_scene();
  if (!w.scene) return KernelError{KernelErrc::kFailed, "", embree::error_text()};
  rtcSetSceneFlags(w.scene.get(), RTC_SCENE_FLAG_ROBUST);
  if (!embree::add_triangles(w.scene.get(), *in.mesh, 0))
    return KernelError{KernelErrc::kFailed, "mesh", "Embree could not take the cave mesh"};
  w.placed.push_back({in.mesh, glm::mat3(1), glm::mat4(1), false});

  for (std::size_t k = 0; k < in.instances.size(); ++k) {
    const Instances& inst = *in.instances[k];
    const std::string field = "instances[" + std::to_string(k) + "]";
    if (inst.asset_index.size() != inst.transforms.size())
      return invalid_input(field, "the instances have different numbers of asset indices and transforms");
    const std::size_t first_scene = w.asset_scenes.size();
    for (std::size_t a = 0; a < inst.assets.size(); ++a) {
      if (!inst.assets[a]) return invalid_input(field, "an instanced asset has no mesh");
      if (auto e = check_mesh(*inst.assets[a], field)) return *e;
      embree::Scene child = embree::new_scene();
      if (!child || !embree::add_triangles(child.get(), *inst.assets[a], 0))
        return KernelError{KernelErrc::kFailed, field, "Embree could not take an asset mesh"};
      rtcCommitScene(child.get());
      w.asset_scenes.push_back(std::move(child));
    }
    for (std::size_t i = 0; i < inst.transforms.size(); ++i) {
      const std::uint32_t a = inst.asset_index[i];
      const glm::mat4& m = inst.transforms[i];
      if (a >= inst.assets.size()) return invalid_input(field, "an instance names an asset that does not exist");
      const glm::mat3 linear(m);
      const float det = glm::determinant(linear);
      if (!(std::abs(det) > 1e-12f) || !std::isfinite(det))
        return invalid_input(field, "an instance has a degenerate or non-finite transform");
      RTCGeometry geom = rtcNewGeometry(embree::device(), RTC_GEOMETRY_TYPE_INSTANCE);
      if (!geom) return KernelError{KernelErrc::kFailed, field, "Embree could not create an instance"};
      rtcSetGeometryInstancedScene(geom, w.asset_scenes[first_scene + a].get());
      rtcSetGeometryTransform(geom, 0, RTC_FORMAT_FLOAT4X4_COLUMN_MAJOR, &m[0][0]);
      rtcCommitGeometry(geom);
      rtcAttachGeometryByID(w.scene.get(), geom, static_cast<unsigned>(w.placed.size()));
      rtcReleaseGeometry(geom);
      w.placed.push_back({inst.assets[a].get(), glm::transpose(glm::inverse(linear)), m, true});
    }
  }
  rtcCommitScene(w.scene.get());
  if (rtcGetDeviceError(embree::device()) != RTC_ERROR_NONE)
    return KernelError{KernelErrc::kFailed, "", "Embree could not build the scene (out of memory?)"};
  RTCBounds b;
  rtcGetSceneBounds(w.scene.get(), &b);
  const float extent = std::max({b.upper_x - b.lower_x, b.upper_y - b.lower_y, b.upper_z - b.lower_z, 1.0f});
  w.epsilon = std::max(1e-5f * extent, 1e-3f);
  return std::nullopt;
}

// ---- Shading -------------------------------------------------------------------------------

// A 32-bit integer hash (a PCG output permutation): the only source of the occlusion samples.
std::uint32_t hash32(std::uint32_t v) {
  v = v * 747796405u + 2891336453u;
  const std::uint32_t w = ((v >> ((v >> 28u) + 4u)) ^ v) * 277803737u;
  return (w >> 22u) ^ w;
}
float unit_float(std::uint32_t v) { return static_cast<float>(v >> 8) * (1.0f / 16777216.0f); }

// An orthonormal basis around unit n (Duff et al. 2017, branchless).
void basis(const glm::vec3& n, glm::vec3& b1, glm::vec3& b2) {
  const float sign = std::copysign(1.0f, n.z);
  const float a = -1.0f / (sign + n.z);
  const float b = n.x * n.y * a;
  b1 = {1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x};
  b2 = {b, sign + n.y * n.y * a, -n.y};
}

float to_srgb(float c) {
  c = std::clamp(c, 0.0f, 1.0f);
  return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

// What pass 1 records per pixel.
struct Sample {
  bool is_hit = false;
  float depth = 0;           // cm along the primary ray
  glm::vec3 normal{0};       // unit, facing the camera
  glm::vec3 direct{0};       // light from the camera's lamp, before occlusion
  glm::vec3 ambient{0};      // ambient light, before occlusion
  float ao = 1;              // fraction of occlusion rays that escaped
  float haze = 1;            // 1 near the camera, towards 0 far away: depth reads as darkness
};

struct Shader {
  const World& world;
  const RenderParams& params;

  // World-space normal at the hit, from vertex normals when present.
  glm::vec3 normal(const Placed& p, unsigned prim, float u, float v) const {
    const Mesh& m = *p.mesh;
    const std::uint32_t i0 = m.indices[3 * prim], i1 = m.indices[3 * prim + 1], i2 = m.indices[3 * prim + 2];
    glm::vec3 n;
    if (!m.normals.empty()) {
      n = (1 - u - v) * m.normals[i0] + u * m.normals[i1] + v * m.normals[i2];
    } else {
      n = glm::cross(m.positions[i1] - m.positions[i0], m.positions[i2] - m.positions[i0]);
    }
    if (p.is_asset) n = p.normal_matrix * n;
    const float len = glm::length(n);
    return len > 0 && std::isfinite(len) ? n / len : glm::vec3(0, 1, 0);
  }

  float occlusion(const glm::vec3& pos, const glm::vec3& n, std::uint32_t pixel_seed) const {
    const int count = params.ao_samples;
    if (count == 0) return 1.0f;
    glm::vec3 b1, b2;
    basis(n, b1, b2);
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    const glm::vec3 origin = pos + n * world.epsilon;
    int open = 0;
    for (int i = 0; i < count; ++i) {
      // Stratified in the first dimension: sample i covers [i, i+1) / count.
      const std::uint32_t h = hash32(pixel_seed ^ hash32(static_cast<std::uint32_t>(i) + 0x9e3779b9u));
      const float r1 = (static_cast<float>(i) + unit_float(h)) / static_cast<float>(count);
      const float r2 = unit_float(hash32(h));
      const float radius = std::sqrt(r1), phi = 2 * kPi * r2;
      const glm::vec3 d = radius * std::cos(phi) * b1 + radius * std::sin(phi) * b2 +
                          std::sqrt(std::max(0.0f, 1 - r1)) * n;
      RTCRay ray{};
      ray.org_x = origin.x, ray.org_y = origin.y, ray.org_z = origin.z;
      ray.dir_x = d.x, ray.dir_y = d.y, ray.dir_z = d.z;
      ray.tnear = world.epsilon;
      ray.tfar = static_cast<float>(params.ao_radius);
      ray.mask = 0xffffffffu;
      ray.flags = 0;
      rtcOccluded1(world.scene.get(), &context, &ray);
      open += ray.tfar >= 0 ? 1 : 0;  // Embree sets tfar to -inf when occluded
    }
    return static_cast<float>(open) / static_cast<float>(count);
  }

  // Pass 1 for pixel (x, y): the primary hit, its lighting and raw occlusion.
  Sample trace(int x, int y) const {
    const Camera& cam = params.camera;
    const glm::vec3 right = glm::normalize(glm::cross(cam.forward, cam.up));
    const float tan_half = std::tan(cam.fov_deg * kPi / 360.0f);
    const float aspect = static_cast<float>(params.width) / static_cast<float>(params.height);
    const float sx = (2 * (static_cast<float>(x) + 0.5f) / static_cast<float>(params.width) - 1) * tan_half * aspect;
    const float sy = (1 - 2 * (static_cast<float>(y) + 0.5f) / static_cast<float>(params.height)) * tan_half;
    const glm::vec3 dir = glm::normalize(cam.forward + sx * right + sy * cam.up);

    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    RTCRayHit rh{};
    rh.ray.org_x = cam.eye.x, rh.ray.org_y = cam.eye.y, rh.ray.org_z = cam.eye.z;
    rh.ray.dir_x = dir.x, rh.ray.dir_y = dir.y, rh.ray.dir_z = dir.z;
    rh.ray.tnear = 0;
    rh.ray.tfar = std::numeric_limits<float>::infinity();
    rh.ray.mask = 0xffffffffu;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(world.scene.get(), &context, &rh);
    Sample out;
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return out;

    const unsigned top = rh.hit.instID[0] != RTC_INVALID_GEOMETRY_ID ? rh.hit.instID[0] : rh.hit.geomID;
    const Placed& placed = world.placed[top];
    glm::vec3 n = normal(placed, rh.hit.primID, rh.hit.u, rh.hit.v);
    if (glm::dot(n, dir) > 0) n = -n;  // two-sided: face the camera
    const float t = rh.ray.tfar;
    const glm::vec3 pos = cam.eye + t * dir;

    const std::uint32_t seed = hash32(static_cast<std::uint32_t>(x) * 73856093u ^
                                      hash32(static_cast<std::uint32_t>(y) * 19349663u));
    glm::vec3 to_light = cam.light_position - pos;
    const float d_light = glm::length(to_light);
    to_light = d_light > 0 ? to_light / d_light : -dir;
    const float lambert = std::max(0.0f, glm::dot(n, to_light));
    const glm::vec3 half = glm::normalize(to_light - dir);
    const float spec = lambert > 0 ? std::pow(std::max(0.0f, glm::dot(n, half)), kShininess) : 0.0f;
    const float r = d_light / cam.light_range;
    const float falloff = 1.0f / (1.0f + r * r);
    const glm::vec3 albedo = placed.is_asset ? kAssetAlbedo : kCaveAlbedo;
    out.is_hit = true;
    out.depth = t;
    out.normal = n;
    out.direct = kLightColour * falloff * (albedo * (kDiffuse * lambert) + glm::vec3(kSpecular * spec));
    out.ambient = kLightColour * falloff * albedo * kAmbient;
    out.ao = occlusion(pos, n, seed);
    out.haze = std::exp(-t / (kHazeRanges * cam.light_range));
    return out;
  }
};

// Pass 2: occlusion averaged over a 5 x 5 window of pixels on the same surface (similar depth
// and normal), which turns a few noisy rays per pixel into a smooth term without blurring
// across silhouettes; then the pixel colour, tone-mapped.
glm::vec3 compose(const std::vector<Sample>& samples, int w, int h, int x, int y) {
  const Sample& c = samples[static_cast<std::size_t>(y) * w + x];
  if (!c.is_hit) return kBackground;
  float sum = 0, weight = 0;
  for (int dy = -2; dy <= 2; ++dy)
    for (int dx = -2; dx <= 2; ++dx) {
      const int nx = x + dx, ny = y + dy;
      if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
      const Sample& o = samples[static_cast<std::size_t>(ny) * w + nx];
      if (!o.is_hit || std::abs(o.depth - c.depth) > 0.05f * c.depth || glm::dot(o.normal, c.normal) < 0.8f)
        continue;
      const float wgt = (dx == 0 && dy == 0) ? 2.0f : 1.0f;
      sum += wgt * o.ao;
      weight += wgt;
    }
  const float ao = sum / weight;
  const glm::vec3 linear = c.direct * (0.4f + 0.6f * ao) + c.ambient * ao;
  const glm::vec3 mapped = glm::vec3(1.0f) - glm::exp(-kExposure * linear);  // soft shoulder
  return glm::mix(kBackground, mapped, c.haze);
}

std::optional<KernelError> check_render_params(const RenderParams& p) {
  if (p.width < 1 || p.width > 16384) return invalid_input("width", "width must be 1..16384 pixels");
  if (p.height < 1 || p.height > 16384) return invalid_input("height", "height must be 1..16384 pixels");
  if (static_cast<std::int64_t>(p.width) * p.height > p.max_pixel_count)
    return too_large("width", "the picture has too many pixels; render a smaller one");
  if (p.ao_samples < 0 || p.ao_samples > 256) return invalid_input("ao_samples", "ao_samples must be 0..256");
  if (!(p.ao_radius > 0) || !std::isfinite(p.ao_radius)) return invalid_input("ao_radius", "ao_radius must be positive");
  const Camera& c = p.camera;
  if (!is_finite(c.eye) || !is_finite(c.forward) || !is_finite(c.up) || !(c.fov_deg > 0 && c.fov_deg < 170) ||
      !(c.light_range > 0))
    return invalid_input("camera", "the camera is not valid; place it with place_camera");
  return std::nullopt;
}

}  // namespace

KernelResult<RenderResult> render_image(const RenderScene& scene, const RenderParams& params) {
  if (!scene.mesh) return invalid_input("mesh", "connect the cave mesh to render");
  if (auto e = check_mesh(*scene.mesh, "mesh")) return *e;
  for (std::size_t k = 0; k < scene.instances.size(); ++k)
    if (!scene.instances[k]) return invalid_input("instances[" + std::to_string(k) + "]", "no instances value");
  if (auto e = check_render_params(params)) return *e;

  RenderResult out;
  out.image.width = params.width;
  out.image.height = params.height;
  try {
    out.image.rgb.assign(static_cast<std::size_t>(params.width) * params.height * 3, 0);
    std::vector<Sample> samples(static_cast<std::size_t>(params.width) * params.height);
    World world;
    if (auto e = build_world(scene, world)) return *e;

    const int tiles_x = (params.width + kTile - 1) / kTile, tiles_y = (params.height + kTile - 1) / kTile;
    const int tile_count = tiles_x * tiles_y;
    const int report_every = std::max(1, tile_count / 200);
    std::atomic<int> done{0};
    std::atomic<std::int64_t> hits{0};
    std::atomic<bool> is_stopped{false};
    const Shader shader{world, params};
    tbb::parallel_for(tbb::blocked_range<int>(0, tile_count, 1), [&](const tbb::blocked_range<int>& r) {
      for (int tile = r.begin(); tile != r.end(); ++tile) {
        if (is_stopped.load(std::memory_order_relaxed)) return;
        if (params.is_cancelled && params.is_cancelled()) {
          is_stopped = true;
          return;
        }
        const int x0 = (tile % tiles_x) * kTile, y0 = (tile / tiles_x) * kTile;
        std::int64_t tile_hits = 0;
        for (int y = y0; y < std::min(y0 + kTile, params.height); ++y)
          for (int x = x0; x < std::min(x0 + kTile, params.width); ++x) {
            Sample& sample = samples[static_cast<std::size_t>(y) * params.width + x];
            sample = shader.trace(x, y);
            tile_hits += sample.is_hit;
          }
        hits += tile_hits;
        const int n = ++done;
        if (params.on_progress && (n % report_every == 0 || n == tile_count))
          params.on_progress(0.97 * n / tile_count);
      }
    });
    if (is_stopped) return KernelError{KernelErrc::kFailed, "", "the render was cancelled"};
    tbb::parallel_for(tbb::blocked_range<int>(0, params.height), [&](const tbb::blocked_range<int>& r) {
      for (int y = r.begin(); y != r.end(); ++y)
        for (int x = 0; x < params.width; ++x) {
          const glm::vec3 c = compose(samples, params.width, params.height, x, y);
          std::uint8_t* px = &out.image.rgb[(static_cast<std::size_t>(y) * params.width + x) * 3];
          for (int k = 0; k < 3; ++k) px[k] = static_cast<std::uint8_t>(std::lround(to_srgb(c[k]) * 255.0f));
        }
    });
    if (params.on_progress) params.on_progress(1.0);
    out.geometry_pixel_count = hits.load();
  } catch (const std::bad_alloc&) {
    return too_large("width", "not enough memory to render this picture; render a smaller one");
  }
  return out;
}

}  // namespace grotto::kernels
