// Embree's shared library, loaded on first use instead of when a program starts.
//
// libembree3 is 44 MB: mapping, relocating and constructing it cost ~2.2 ms of every `grotto`
// process on the development VM (docs/scaling.md), `grotto validate` and graphs without Scatter
// or Render included. So Grotto does not link it. This file defines the Embree functions the
// kernels call, each forwarding to the library's own, which dlopen finds on the first call. The
// kernels include <embree3/rtcore.h> and call Embree as usual; a call to a function not defined
// here is a link error, which is where to add it.
//
// When the library cannot be loaded, rtcNewDevice returns null and the kernels refuse as they
// would for a device that cannot start (embree::device(), embree::error_text()).
#include "nodes/kernels/embree.hpp"

#include <dlfcn.h>

#include <cstring>
#include <string>

// The functions the kernels use, each once.
#define GROTTO_EMBREE_FUNCTIONS(X)    \
  X(rtcAttachGeometry)                \
  X(rtcAttachGeometryByID)            \
  X(rtcCollide)                       \
  X(rtcCommitGeometry)                \
  X(rtcCommitScene)                   \
  X(rtcGetDeviceError)                \
  X(rtcGetSceneBounds)                \
  X(rtcIntersect1)                    \
  X(rtcNewDevice)                     \
  X(rtcNewGeometry)                   \
  X(rtcNewScene)                      \
  X(rtcOccluded1)                     \
  X(rtcReleaseDevice)                 \
  X(rtcReleaseGeometry)               \
  X(rtcReleaseScene)                  \
  X(rtcSetGeometryBoundsFunction)     \
  X(rtcSetGeometryInstancedScene)     \
  X(rtcSetGeometryTransform)          \
  X(rtcSetGeometryUserData)           \
  X(rtcSetGeometryUserPrimitiveCount) \
  X(rtcSetNewGeometryBuffer)          \
  X(rtcSetSceneBuildQuality)          \
  X(rtcSetSceneFlags)

namespace grotto::kernels::embree {
namespace {

// The library's functions; all null when it did not load (with `error` saying why).
struct Library {
#define GROTTO_EMBREE_POINTER(name) decltype(&::name) name = nullptr;
  GROTTO_EMBREE_FUNCTIONS(GROTTO_EMBREE_POINTER)
#undef GROTTO_EMBREE_POINTER
  std::string error;
};

template <class Function>
Function symbol(void* handle, const char* name) {
  void* const address = ::dlsym(handle, name);
  Function f = nullptr;
  static_assert(sizeof f == sizeof address);
  std::memcpy(&f, &address, sizeof f);  // POSIX: a function's address, as dlsym returns it
  return f;
}

Library load() {
  Library lib;
  // The library this build was compiled against first (CMake's path), then by its soname (a
  // build moved to another machine).
  void* handle = ::dlopen(GROTTO_EMBREE_LIBRARY, RTLD_LAZY | RTLD_LOCAL);
  if (!handle) handle = ::dlopen("libembree3.so.3", RTLD_LAZY | RTLD_LOCAL);
  if (!handle) {
    const char* why = ::dlerror();
    lib.error = std::string("cannot load libembree3.so.3: ") + (why ? why : "unknown error") +
                " (install Embree 3: apt-get install libembree3-3)";
    return lib;
  }
  std::string missing;
#define GROTTO_EMBREE_RESOLVE(name)                     \
  lib.name = symbol<decltype(lib.name)>(handle, #name); \
  if (!lib.name) missing += (missing.empty() ? "" : ", ") + std::string(#name);
  GROTTO_EMBREE_FUNCTIONS(GROTTO_EMBREE_RESOLVE)
#undef GROTTO_EMBREE_RESOLVE
  if (!missing.empty()) {
    lib = Library{};
    lib.error = "libembree3.so.3 lacks " + missing + " (an Embree 3 older than 3.13?)";
  }
  return lib;  // loaded for good: devices and scenes live until the process ends
}

const Library& library() {
  static const Library lib = load();
  return lib;
}

}  // namespace

std::string library_error() { return library().error; }

}  // namespace grotto::kernels::embree

// ---- The forwarding definitions -------------------------------------------------------------
// Each returns what Embree's own returns for a null handle when the library did not load
// (kernels never get that far: they stop at the null device).
namespace {
using grotto::kernels::embree::library;
}  // namespace

#define GROTTO_EMBREE_RETURN(Ret, name, params, args, otherwise) \
  Ret name params {                                              \
    const auto f = library().name;                               \
    return f ? f args : otherwise;                               \
  }
#define GROTTO_EMBREE_CALL(name, params, args) \
  void name params {                           \
    if (const auto f = library().name) f args; \
  }

extern "C" {
GROTTO_EMBREE_RETURN(RTCDevice, rtcNewDevice, (const char* config), (config), nullptr)
GROTTO_EMBREE_CALL(rtcReleaseDevice, (RTCDevice device), (device))
GROTTO_EMBREE_RETURN(RTCError, rtcGetDeviceError, (RTCDevice device), (device), RTC_ERROR_UNKNOWN)
GROTTO_EMBREE_RETURN(RTCScene, rtcNewScene, (RTCDevice device), (device), nullptr)
GROTTO_EMBREE_CALL(rtcReleaseScene, (RTCScene scene), (scene))
GROTTO_EMBREE_CALL(rtcSetSceneBuildQuality, (RTCScene scene, RTCBuildQuality quality),
                   (scene, quality))
GROTTO_EMBREE_CALL(rtcSetSceneFlags, (RTCScene scene, RTCSceneFlags flags), (scene, flags))
GROTTO_EMBREE_CALL(rtcCommitScene, (RTCScene scene), (scene))
GROTTO_EMBREE_CALL(rtcGetSceneBounds, (RTCScene scene, RTCBounds* bounds), (scene, bounds))
GROTTO_EMBREE_RETURN(RTCGeometry, rtcNewGeometry, (RTCDevice device, RTCGeometryType type),
                     (device, type), nullptr)
GROTTO_EMBREE_CALL(rtcReleaseGeometry, (RTCGeometry geometry), (geometry))
GROTTO_EMBREE_CALL(rtcCommitGeometry, (RTCGeometry geometry), (geometry))
GROTTO_EMBREE_RETURN(unsigned int, rtcAttachGeometry, (RTCScene scene, RTCGeometry geometry),
                     (scene, geometry), RTC_INVALID_GEOMETRY_ID)
GROTTO_EMBREE_CALL(rtcAttachGeometryByID, (RTCScene scene, RTCGeometry geometry, unsigned int id),
                   (scene, geometry, id))
GROTTO_EMBREE_RETURN(void*, rtcSetNewGeometryBuffer,
                     (RTCGeometry geometry, RTCBufferType type, unsigned int slot, RTCFormat format,
                      size_t stride, size_t count),
                     (geometry, type, slot, format, stride, count), nullptr)
GROTTO_EMBREE_CALL(rtcSetGeometryUserData, (RTCGeometry geometry, void* user), (geometry, user))
GROTTO_EMBREE_CALL(rtcSetGeometryUserPrimitiveCount, (RTCGeometry geometry, unsigned int count),
                   (geometry, count))
GROTTO_EMBREE_CALL(rtcSetGeometryBoundsFunction,
                   (RTCGeometry geometry, RTCBoundsFunction bounds, void* user),
                   (geometry, bounds, user))
GROTTO_EMBREE_CALL(rtcSetGeometryInstancedScene, (RTCGeometry geometry, RTCScene scene),
                   (geometry, scene))
GROTTO_EMBREE_CALL(rtcSetGeometryTransform,
                   (RTCGeometry geometry, unsigned int step, RTCFormat format, const void* xfm),
                   (geometry, step, format, xfm))
GROTTO_EMBREE_CALL(rtcIntersect1, (RTCScene scene, RTCIntersectContext* context, RTCRayHit* rayhit),
                   (scene, context, rayhit))
GROTTO_EMBREE_CALL(rtcOccluded1, (RTCScene scene, RTCIntersectContext* context, RTCRay* ray),
                   (scene, context, ray))
GROTTO_EMBREE_CALL(rtcCollide,
                   (RTCScene scene0, RTCScene scene1, RTCCollideFunc callback, void* user),
                   (scene0, scene1, callback, user))
}  // extern "C"
