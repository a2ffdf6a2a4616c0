// Process-wide memory settings for programs that evaluate graphs (CLI, editor, benchmarks).
#pragma once

namespace grotto::graph {

// Node outputs are large, short-lived buffers (tens of MB per evaluation). By default glibc
// serves each from a fresh mmap and returns it on free, so the next evaluation page-faults every
// 4 KB again (measured: ~60% of a 128-point cave's evaluation time on this 2-core VM). This keeps
// freed memory in the process for reuse instead. Call once at start-up; harmless elsewhere.
void keep_freed_memory_for_reuse();

}  // namespace grotto::graph
