// What the glTF writer and reader share. Internal to the glTF kernel files.
#pragma once

#include <cmath>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

namespace grotto::kernels::gltf {

constexpr const char* kGpuInstancing = "EXT_mesh_gpu_instancing";

// A normal whose length is this close to 1 is unit up to float rounding: keep its bits.
constexpr double kUnitLengthTolerance = 1e-6;

// `n` scaled to unit length, or `n` itself when it is unit up to float rounding, so that its
// bits survive a round trip. Zero stays zero.
inline glm::vec3 to_unit(const glm::vec3& n) {
  const glm::dvec3 d(n);
  const double length = glm::length(d);
  if (std::abs(length - 1.0) <= kUnitLengthTolerance || length == 0.0) return n;
  return glm::vec3(d / length);
}

}  // namespace grotto::kernels::gltf
