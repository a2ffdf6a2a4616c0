// Process-wide memory settings for programs that evaluate graphs (CLI, editor, benchmarks).
#pragma once

namespace grotto::graph {

// Node outputs are large, short-lived buffers (tens of MB per evaluation). By default glibc
// serves each from a fresh mmap and returns it on free, so the next evaluation page-faults every
// 4 KB again (measured: ~60% of a 128-point cave's evaluation time on this 2-core VM). This keeps
// freed memory in the process for reuse instead. Call once at start-up; harmless elsewhere.
void keep_freed_memory_for_reuse();

// The page faults left are the first touch of each 4 KB page of the heap (~20% of a 128-point
// cave's CPU time here). glibc backs its heaps with transparent huge pages when the tunable
// glibc.malloc.hugetlb=1 is set, but it reads tunables only when a process starts. So, called
// first thing in main: when the tunable is not set (and GROTTO_HUGE_PAGES is not "0"), this
// execs the same program again with it added to GLIBC_TUNABLES, once (the new process sees the
// tunable and goes on). Returns only when no restart happened (already set, opted out, not
// glibc, or the exec failed); the output never depends on it.
void restart_with_huge_pages(char** argv);

}  // namespace grotto::graph
