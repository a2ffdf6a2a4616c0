// One loop shape the kernels share: f(i) for every i of [0, n), in parallel only when n is large
// enough for the threads to pay (a worker's wake-up costs more than a short loop).
#pragma once

#include <cstddef>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace grotto::kernels {

// On the calling thread when n < serial_below; else in TBB ranges of at least `grain` items.
template <class F>
void for_each_index(std::size_t n, std::size_t serial_below, std::size_t grain, const F& f) {
  if (n < serial_below) {
    for (std::size_t i = 0; i < n; ++i) f(i);
    return;
  }
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, grain),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t i = range.begin(); i != range.end(); ++i) f(i);
                    });
}

}  // namespace grotto::kernels
