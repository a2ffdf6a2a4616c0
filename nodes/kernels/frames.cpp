#include "nodes/kernels/frames.hpp"

#include <cassert>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

namespace grotto::kernels {
namespace {

// Any unit vector perpendicular to the unit vector t: crossed with the world axis it is least
// aligned with, so the result is well conditioned.
glm::dvec3 any_perpendicular(const glm::dvec3& t) {
  const glm::dvec3 a = glm::abs(t);
  const glm::dvec3 axis = a.x <= a.y && a.x <= a.z ? glm::dvec3(1, 0, 0)
                          : a.y <= a.z             ? glm::dvec3(0, 1, 0)
                                                   : glm::dvec3(0, 0, 1);
  return glm::normalize(glm::cross(t, axis));
}

// Writes the component of v orthogonal to unit t, normalised, to `out`; false (and `out`
// untouched) when v is (nearly) parallel to t or not finite.
bool orthonormalise(const glm::dvec3& v, const glm::dvec3& t, glm::dvec3& out) {
  const glm::dvec3 r = v - glm::dot(v, t) * t;
  const double len = glm::length(r);
  if (!std::isfinite(len) || len <= 1e-9 * glm::length(v)) return false;
  out = r / len;
  return true;
}

glm::quat frame_quaternion(const glm::dvec3& normal, const glm::dvec3& tangent) {
  const glm::dvec3 binormal = glm::cross(tangent, normal);
  const glm::dquat q = glm::quat_cast(glm::dmat3(normal, binormal, tangent));
  return glm::normalize(glm::quat(q));
}

}  // namespace

std::vector<glm::quat> rotation_minimising_frames(const std::vector<glm::dvec3>& positions,
                                                  const std::vector<glm::dvec3>& tangents,
                                                  const glm::dvec3& initial_normal) {
  assert(positions.size() == tangents.size() && "one tangent per position expected");
  const std::size_t n = positions.size();
  std::vector<glm::quat> frames(n);
  if (n == 0) return frames;

  glm::dvec3 normal;
  if (!orthonormalise(initial_normal, tangents[0], normal)) normal = any_perpendicular(tangents[0]);
  frames[0] = frame_quaternion(normal, tangents[0]);

  for (std::size_t i = 1; i < n; ++i) {
    const glm::dvec3& t0 = tangents[i - 1];
    const glm::dvec3& t1 = tangents[i];
    const glm::dvec3 v1 = positions[i] - positions[i - 1];
    const double c1 = glm::dot(v1, v1);
    glm::dvec3 next = normal;
    if (c1 > 0.0) {
      // Wang et al. 2008, Algorithm 1: reflect the frame in the plane bisecting the chord, then
      // in the plane that takes the reflected tangent onto the next tangent.
      const glm::dvec3 r_l = normal - (2.0 / c1) * glm::dot(v1, normal) * v1;
      const glm::dvec3 t_l = t0 - (2.0 / c1) * glm::dot(v1, t0) * v1;
      const glm::dvec3 v2 = t1 - t_l;
      const double c2 = glm::dot(v2, v2);
      next = c2 > 0.0 ? r_l - (2.0 / c2) * glm::dot(v2, r_l) * v2 : r_l;
    }
    // Re-orthonormalising each step stops rounding drift over long curves. If the previous
    // normal became parallel to the new tangent (a coincident sample with a 90 degree turn), the
    // previous binormal is perpendicular to it instead.
    if (!orthonormalise(next, t1, normal) && !orthonormalise(glm::cross(t0, normal), t1, normal)) {
      normal = any_perpendicular(t1);
    }
    frames[i] = frame_quaternion(normal, t1);
    // q and -q are the same rotation; keep consecutive ones in one hemisphere so that
    // interpolating between samples takes the short way.
    if (glm::dot(frames[i], frames[i - 1]) < 0.0f) frames[i] = -frames[i];
  }
  return frames;
}

}  // namespace grotto::kernels
