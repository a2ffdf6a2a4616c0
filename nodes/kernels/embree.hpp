// Embree, once: the process's device and owning handles for scenes, shared by the kernels that
// cast rays (scatter, render) or collide boxes (overlap). Starting a device costs more than a
// small query (it sets up Embree's task scheduler), so every kernel uses the same one; a device
// is thread-safe for building and querying scenes. The library itself is loaded on first use
// (embree_library.cpp), not when the program starts.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <embree3/rtcore.h>

#include "nodes/kernels/types.hpp"

namespace grotto::kernels::embree {

// The process's device, started on first use (loading the library); nullptr when Embree cannot
// start. Thread-safe: a second caller waits for the first.
RTCDevice device();

// Why the library could not be loaded; empty when it was (or has not been tried).
std::string library_error();

struct SceneDeleter {
  void operator()(RTCSceneTy* s) const { rtcReleaseScene(s); }
};
using Scene = std::unique_ptr<RTCSceneTy, SceneDeleter>;

// A new empty scene on device(); null when there is no device.
Scene new_scene();

// Adds the mesh's triangles (or only `triangles`, by index, when given) to `scene` under
// geometry `id`, copied into Embree-owned buffers (they carry the padding Embree's SIMD loads
// need past the last vertex); a hit's primitive is the triangle's place in what was added.
// False when Embree refuses them.
bool add_triangles(RTCScene scene, const Mesh& mesh, unsigned id,
                   const std::vector<std::uint32_t>* triangles = nullptr);

// "Embree could not start" (with the library's error when it did not load) or "Embree error N",
// for messages after a failed call.
std::string error_text();

}  // namespace grotto::kernels::embree
