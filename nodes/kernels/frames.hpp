// Rotation-minimising frames along a polyline (double reflection method, Wang et al. 2008).
#pragma once

#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

namespace grotto::kernels {

// One frame per sample: `tangents[i]` (unit) becomes local +Z, the normal local +X, the
// binormal local +Y. The first normal is `initial_normal` made orthogonal to the first tangent
// (any perpendicular if they are parallel). Each next frame is the previous one carried by two
// reflections, so the frame never twists about the tangent and never flips where the curve goes
// vertical or loops. Preconditions: positions.size() == tangents.size(), tangents unit length.
// Coincident consecutive positions keep the previous frame. Output quaternions are unit length.
std::vector<glm::quat> rotation_minimising_frames(const std::vector<glm::dvec3>& positions,
                                                  const std::vector<glm::dvec3>& tangents,
                                                  const glm::dvec3& initial_normal);

}  // namespace grotto::kernels
