#include "nodes/kernels/overlap.hpp"

#include "nodes/kernels/embree.hpp"

namespace grotto::kernels {
namespace {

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

// A scene of user boxes; false when Embree fails.
bool build(const Geometry& g, std::size_t count, embree::Scene& out) {
  out = embree::new_scene();
  if (!out) return false;
  rtcSetSceneBuildQuality(out.get(), RTC_BUILD_QUALITY_LOW);
  RTCGeometry geometry = rtcNewGeometry(embree::device(), RTC_GEOMETRY_TYPE_USER);
  if (!geometry) return false;
  rtcSetGeometryUserPrimitiveCount(geometry, static_cast<unsigned>(count));
  rtcSetGeometryUserData(geometry, const_cast<Geometry*>(&g));
  rtcSetGeometryBoundsFunction(geometry, bounds, nullptr);
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(out.get(), geometry);
  rtcReleaseGeometry(geometry);
  rtcCommitScene(out.get());
  return rtcGetDeviceError(embree::device()) == RTC_ERROR_NONE;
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
  if (!embree::device()) {
    return KernelError{KernelErrc::kFailed, "", "Embree could not start (rtcNewDevice failed)"};
  }
  const Geometry all{&boxes, nullptr};
  embree::Scene all_scene;
  if (!build(all, boxes.size(), all_scene)) {
    return KernelError{KernelErrc::kFailed, "", "Embree could not build a box hierarchy."};
  }
  embree::Scene first_scene;
  const Geometry first{&boxes, among};
  if (among && !build(first, among->size(), first_scene)) {
    return KernelError{KernelErrc::kFailed, "", "Embree could not build a box hierarchy."};
  }
  const Query q{among ? &first : &all, &pair};
  rtcCollide(among ? first_scene.get() : all_scene.get(), all_scene.get(), collide,
             const_cast<Query*>(&q));
  if (rtcGetDeviceError(embree::device()) != RTC_ERROR_NONE) {
    return KernelError{KernelErrc::kFailed, "", "Embree could not intersect the box hierarchies."};
  }
  return true;
}

}  // namespace grotto::kernels
