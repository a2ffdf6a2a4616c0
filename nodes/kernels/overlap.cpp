#include "nodes/kernels/overlap.hpp"

#include <memory>

#include <embree3/rtcore.h>

namespace grotto::kernels {
namespace {

// One Embree device for the process: starting one costs more than a small collision query.
RTCDevice device() {
  static const std::unique_ptr<RTCDeviceTy, void (*)(RTCDevice)> d(rtcNewDevice(nullptr),
                                                                    [](RTCDevice x) {
                                                                      if (x) rtcReleaseDevice(x);
                                                                    });
  return d.get();
}

struct Geometry {
  const std::vector<Box3>* boxes;
  const std::vector<std::uint32_t>* ids;  // primitive -> box index; null: the identity
};

void bounds(const RTCBoundsFunctionArguments* args) {
  const auto* g = static_cast<const Geometry*>(args->geometryUserPtr);
  const std::uint32_t i = g->ids ? (*g->ids)[args->primID] : args->primID;
  const Box3& b = (*g->boxes)[i];
  *args->bounds_o = RTCBounds{b.lo.x, b.lo.y, b.lo.z, 0.0f, b.hi.x, b.hi.y, b.hi.z, 0.0f};
}

struct Scene {
  RTCScene scene = nullptr;
  ~Scene() {
    if (scene) rtcReleaseScene(scene);
  }
};

bool build(RTCDevice d, const Geometry& g, std::size_t count, Scene& out) {
  out.scene = rtcNewScene(d);
  if (!out.scene) return false;
  rtcSetSceneBuildQuality(out.scene, RTC_BUILD_QUALITY_LOW);
  RTCGeometry geometry = rtcNewGeometry(d, RTC_GEOMETRY_TYPE_USER);
  if (!geometry) return false;
  rtcSetGeometryUserPrimitiveCount(geometry, static_cast<unsigned>(count));
  rtcSetGeometryUserData(geometry, const_cast<Geometry*>(&g));
  rtcSetGeometryBoundsFunction(geometry, bounds, nullptr);
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(out.scene, geometry);
  rtcReleaseGeometry(geometry);
  rtcCommitScene(out.scene);
  return rtcGetDeviceError(d) == RTC_ERROR_NONE;
}

struct Query {
  const Geometry* first;
  const std::function<void(std::uint32_t, std::uint32_t)>* pair;
};

void collide(void* user, RTCCollision* collisions, unsigned count) {
  const auto* q = static_cast<const Query*>(user);
  for (unsigned k = 0; k < count; ++k) {
    const std::uint32_t s = q->first->ids ? (*q->first->ids)[collisions[k].primID0] : collisions[k].primID0;
    const std::uint32_t t = collisions[k].primID1;
    if (s != t) (*q->pair)(s, t);
  }
}

}  // namespace

KernelResult<bool> for_each_overlapping_pair(
    const std::vector<Box3>& boxes, const std::vector<std::uint32_t>* among,
    const std::function<void(std::uint32_t, std::uint32_t)>& pair) {
  if (boxes.empty() || (among && among->empty())) return true;
  RTCDevice d = device();
  if (!d) return KernelError{KernelErrc::kFailed, "", "Embree could not start (rtcNewDevice failed)"};
  const Geometry all{&boxes, nullptr};
  Scene all_scene;
  if (!build(d, all, boxes.size(), all_scene)) {
    return KernelError{KernelErrc::kFailed, "", "Embree could not build a box hierarchy."};
  }
  Scene first_scene;
  const Geometry first{&boxes, among};
  if (among && !build(d, first, among->size(), first_scene)) {
    return KernelError{KernelErrc::kFailed, "", "Embree could not build a box hierarchy."};
  }
  const Query q{among ? &first : &all, &pair};
  rtcCollide(among ? first_scene.scene : all_scene.scene, all_scene.scene, collide, const_cast<Query*>(&q));
  if (rtcGetDeviceError(d) != RTC_ERROR_NONE) {
    return KernelError{KernelErrc::kFailed, "", "Embree could not intersect the box hierarchies."};
  }
  return true;
}

}  // namespace grotto::kernels
