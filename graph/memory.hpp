// Process-wide memory settings for programs that evaluate graphs (CLI, editor, benchmarks).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace grotto::graph {

// Node outputs are large, short-lived buffers (tens of MB per evaluation). By default glibc
// serves each from a fresh mmap and returns it on free, so the next evaluation page-faults every
// 4 KB again (measured: ~60% of a 128-point cave's evaluation time on this 2-core VM). This keeps
// freed memory in the process for reuse instead, and grows each heap 32 MB at a time (address
// space, not memory) so that with huge pages (below) its first megabytes are huge pages too.
// Call once at start-up; harmless elsewhere.
void keep_freed_memory_for_reuse();

// The page faults left are the first touch of each 4 KB page of the heap (~20% of a 128-point
// cave's CPU time here). glibc backs its heaps with transparent huge pages when the tunable
// glibc.malloc.hugetlb=1 is set, but it reads tunables only when a process starts. So this
// execs the same program again (/proc/self/exe, same argv) with the tunable added to
// GLIBC_TUNABLES, once: the new process sees the tunable and goes on. Returns only when no
// restart happened (already set, GROTTO_HUGE_PAGES is "0", not glibc, or the exec failed); the
// process's own environment is never changed, and the output never depends on it.
// `envp` is the environment to pass on (`environ` in main). Call it as early as possible: the
// first process's work is lost. From main() a restart cost 8.8 ms (`grotto --version`: 19.8 ms
// against 11.0 ms with GROTTO_HUGE_PAGES=0, most of it the shared libraries' constructors,
// Embree's above all); from a `.preinit_array` entry, before those constructors, 5.7 ms
// (cli/main.cpp). The `grotto` command avoids even that: a small launcher sets the tunable and
// starts the CLI (cli/launcher.cpp).
void restart_with_huge_pages(char** argv, char** envp);
// The same with the process's `environ`, for a call from main().
void restart_with_huge_pages(char** argv);

// x86-64's transparent huge page, 2 MB.
constexpr std::size_t kHugePageBytes = std::size_t{2} << 20;

// Moves the program break up to the next 2 MB boundary, so that the main heap, which glibc
// grows from it, starts on a huge page. Call before the first malloc (a .preinit_array entry).
// The boundary is remembered as the heap's start, for prefault_heap.
void align_heap_to_huge_pages();

// Faults in bytes [offset, offset + length) of the main heap, counted from the start
// align_heap_to_huge_pages gave it, as writes would (MADV_POPULATE_WRITE): for memory an
// evaluation is about to write, from a thread that would otherwise wait. The contents do not
// change, so the heap's owner may be using it meanwhile. On this 2-core VM a huge page's first
// write costs ~0.15 ms, or 3.3-3.7 ms when the host has taken its memory back (after another
// large program's exit). Returns false, doing nothing, when align_heap_to_huge_pages has not run,
// the heap does not reach that far, or the kernel refuses (before Linux 5.14).
bool prefault_heap(std::size_t offset, std::size_t length);

// The path of the running program's file (/proc/self/exe, resolved), or empty when it cannot be
// read or the file is gone.
std::string own_program_path();

// The environment restart_with_huge_pages execs with: `envp` with glibc.malloc.hugetlb=1 and
// the pad of keep_freed_memory_for_reuse (glibc.malloc.top_pad, unless the user set one) added
// to GLIBC_TUNABLES (appended after the tunables already there, or a new entry at the end).
// Empty when no restart is wanted: GROTTO_HUGE_PAGES=0, or GLIBC_TUNABLES already names
// glibc.malloc.hugetlb (set by us or by the user, who then chooses).
std::vector<std::string> huge_page_environment(const char* const* envp);

}  // namespace grotto::graph
