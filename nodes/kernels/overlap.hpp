// Broad phase for pairwise tests on many small boxes (Boolean's intersection tests): which boxes
// overlap, found by intersecting Embree BVHs on all cores.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include <glm/vec3.hpp>

#include "nodes/kernels/result.hpp"

namespace grotto::kernels {

struct Box3 {
  glm::vec3 lo, hi;  // closed box, lo <= hi per axis
};

// Closed boxes that overlap or touch: the exact test behind the broad phase's candidates.
inline bool boxes_touch(const Box3& a, const Box3& b) {
  return a.lo.x <= b.hi.x && b.lo.x <= a.hi.x && a.lo.y <= b.hi.y && b.lo.y <= a.hi.y &&
         a.lo.z <= b.hi.z && b.lo.z <= a.hi.z;
}

// Calls `pair(s, t)` for pairs of distinct boxes that may overlap: every pair whose boxes overlap
// (touching counts) is passed at least once, possibly more often and in either order, along
// with some pairs that do not overlap; the caller tests each pair exactly. With `among`
// (indices into `boxes`), only pairs with at least one box in `among` are passed. `pair` is
// called from several threads at once and must be thread-safe. Errors: kFailed when Embree
// cannot start.
KernelResult<bool> for_each_overlapping_pair(
    const std::vector<Box3>& boxes, const std::vector<std::uint32_t>* among,
    const std::function<void(std::uint32_t, std::uint32_t)>& pair);

}  // namespace grotto::kernels
