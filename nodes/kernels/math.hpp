// Small numeric helpers shared by the kernels.
#pragma once

#include <cmath>

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace grotto::kernels {

// True when every component is a finite number (no NaN, no infinity). For any glm vector or
// matrix of float or double.
template <glm::length_t L, class T, glm::qualifier Q>
bool is_finite(const glm::vec<L, T, Q>& v) {
  for (glm::length_t i = 0; i < L; ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}
template <glm::length_t C, glm::length_t R, class T, glm::qualifier Q>
bool is_finite(const glm::mat<C, R, T, Q>& m) {
  for (glm::length_t c = 0; c < C; ++c) {
    if (!is_finite(m[c])) return false;
  }
  return true;
}

}  // namespace grotto::kernels
