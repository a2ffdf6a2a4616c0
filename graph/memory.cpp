#include "graph/memory.hpp"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace grotto::graph {

void keep_freed_memory_for_reuse() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // serve buffers up to 32 MB (glibc's maximum) from the heap
  mallopt(M_TRIM_THRESHOLD, 1 << 30);    // and keep up to 1 GB of freed heap for reuse
#endif
}

}  // namespace grotto::graph
