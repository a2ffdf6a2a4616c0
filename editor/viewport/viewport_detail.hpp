// Helpers shared by the viewport's part files (viewport*.cpp); not for other layers.
#pragma once

#include <glm/vec3.hpp>

#include "graph/param.hpp"

namespace grotto::editor::viewport_detail {

inline glm::vec3 to_glm(const graph::Vec3& v) {
  return {static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z)};
}

// Hermite tangent handles are drawn at P + T/3, where a Bézier control point would be.
constexpr float kTangentHandle = 1.0f / 3.0f;

}  // namespace grotto::editor::viewport_detail
