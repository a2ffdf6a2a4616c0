// Broad phase for pairwise tests on many small boxes (Boolean's intersection tests): which boxes
// overlap, found on a uniform grid, or by intersecting Embree BVHs where a grid does not suit, on
// all cores.
#pragma once

#include <cstddef>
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

// Two boxes, by index, whose boxes overlap or touch (in either order).
struct BoxPair {
  std::uint32_t first, second;
};

// Receives the broad phase's pairs a batch at a time (up to a few hundred), from several
// threads at once: it must be thread-safe.
using PairBatch = std::function<void(const BoxPair* pairs, std::size_t count)>;

// Calls `batch` with every pair of distinct boxes that overlap (touching counts) at least once,
// possibly more often and in either order, and with no other pairs; the caller tests each pair
// exactly. With `among` (indices into `boxes`), only pairs with at least one box in `among` are
// passed. Errors: kFailed when Embree cannot start (boxes that do not suit a grid go to its
// BVH).
KernelResult<bool> for_each_overlapping_pair(const std::vector<Box3>& boxes,
                                             const std::vector<std::uint32_t>* among,
                                             const PairBatch& batch);

// A look at part of the work before all of it, on the same grid: the pairs of `sample`'s boxes
// (indices into `boxes`, as `among`) go to `batch` first, then `go_on` says whether the full
// pass runs. A cost estimate from a sample then needs no grid of its own.
struct Preview {
  const std::vector<std::uint32_t>* sample = nullptr;
  PairBatch batch;
  std::function<bool()> go_on;
};

// for_each_overlapping_pair over all pairs, after `preview`: true when the full pass ran, false
// when `preview.go_on` stopped it.
KernelResult<bool> for_each_overlapping_pair(const std::vector<Box3>& boxes, const Preview& preview,
                                             const PairBatch& batch);

}  // namespace grotto::kernels
