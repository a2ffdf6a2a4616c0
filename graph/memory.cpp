#include "graph/memory.hpp"

#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string_view>

#include <sys/mman.h>
#include <unistd.h>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace grotto::graph {
namespace {

constexpr std::string_view kTunables = "GLIBC_TUNABLES=";
// Each heap grows by at least this much at a time. With huge pages, glibc madvises each growth
// of the heap as a whole, and only the 2 MB-aligned pages inside one growth can be huge: grown a
// few hundred KB at a time (the default pad is 128 KB), most of the first megabytes of the heap
// and of each worker thread's arena stay 4 KB pages, whose first touch costs ~10 us on the
// development VM (1650 page faults in an N = 8 looping cave; 540-950 with this pad). The pad is
// address space, not memory: only the pages touched are backed.
constexpr int kTopPad = 32 << 20;
constexpr std::uintptr_t kHugePage = kHugePageBytes;

// The main heap's start, once align_heap_to_huge_pages has run.
std::atomic<char*> heap_start{nullptr};

// What restart_with_huge_pages adds to GLIBC_TUNABLES (whose value is `set`): huge pages, and
// the same pad as keep_freed_memory_for_reuse from the first allocation on (before main(); a
// pad the user set is kept).
std::string huge_page_tunables(std::string_view set) {
  std::string added = "glibc.malloc.hugetlb=1";
  if (set.find("glibc.malloc.top_pad") == std::string_view::npos)
    added += ":glibc.malloc.top_pad=" + std::to_string(kTopPad);
  return added;
}

}  // namespace

void keep_freed_memory_for_reuse() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // serve buffers up to 32 MB (glibc's maximum) from the heap
  mallopt(M_TRIM_THRESHOLD, 1 << 30);  // and keep up to 1 GB of freed heap for reuse
  mallopt(M_TOP_PAD, kTopPad);  // and grow each heap by 32 MB at a time (below)
#endif
}

std::string own_program_path() {
  char path[4096];
  const ssize_t n = ::readlink("/proc/self/exe", path, sizeof path - 1);
  if (n <= 0 || static_cast<std::size_t>(n) >= sizeof path - 1) return {};
  const std::string_view found(path, static_cast<std::size_t>(n));
  if (found.find(" (deleted)") != std::string_view::npos) return {};
  return std::string(found);
}

std::vector<std::string> huge_page_environment(const char* const* envp) {
  std::vector<std::string> env;
  bool has_tunables = false;
  for (const char* const* e = envp; e && *e; ++e) {
    const std::string_view entry(*e);
    if (entry == "GROTTO_HUGE_PAGES=0") return {};
    if (entry.substr(0, kTunables.size()) == kTunables) {
      const std::string_view value = entry.substr(kTunables.size());
      if (value.find("glibc.malloc.hugetlb") != std::string_view::npos) return {};
      has_tunables = true;
      env.push_back(std::string(entry) + (value.empty() ? "" : ":") + huge_page_tunables(value));
      continue;
    }
    env.emplace_back(entry);
  }
  if (!has_tunables) env.push_back(std::string(kTunables) + huge_page_tunables(""));
  return env;
}

void align_heap_to_huge_pages() {
#if defined(__GLIBC__)
  void* const current = ::sbrk(0);
  if (current == reinterpret_cast<void*>(-1)) return;
  const auto at = reinterpret_cast<std::uintptr_t>(current);
  const std::uintptr_t aligned = (at + kHugePage - 1) & ~(kHugePage - 1);
  if (aligned != at &&
      ::sbrk(static_cast<std::intptr_t>(aligned - at)) == reinterpret_cast<void*>(-1))
    return;
  heap_start.store(reinterpret_cast<char*>(aligned), std::memory_order_release);
#endif
}

bool prefault_heap(std::size_t offset, std::size_t length) {
#if defined(__GLIBC__) && defined(MADV_POPULATE_WRITE)
  char* const start = heap_start.load(std::memory_order_acquire);
  if (!start || length == 0) return false;
  // The break only grows here (M_TRIM_THRESHOLD, keep_freed_memory_for_reuse); were the heap
  // trimmed meanwhile, madvise would refuse the unmapped part (ENOMEM).
  const auto end = reinterpret_cast<std::uintptr_t>(::sbrk(0));
  const auto first = reinterpret_cast<std::uintptr_t>(start) + offset;
  if (end < first || end - first < length) return false;
  return ::madvise(start + offset, length, MADV_POPULATE_WRITE) == 0;
#else
  (void)offset;
  (void)length;
  return false;
#endif
}

void restart_with_huge_pages(char** argv, char** envp) {
#if defined(__GLIBC__)
  // Environment variables are read from `envp`, not getenv: before the C library's own
  // constructors have run (a .preinit_array entry), `environ` is not set yet.
  const std::vector<std::string> env = huge_page_environment(envp);
  if (env.empty()) return;
  std::vector<char*> pointers;
  pointers.reserve(env.size() + 1);
  for (const auto& e : env) pointers.push_back(const_cast<char*>(e.c_str()));
  pointers.push_back(nullptr);
  // The binary's own path, not /proc/self/exe: the process is named after the file it runs, and
  // "exe" in top or ps would say nothing of what it is.
  const std::string path = own_program_path();
  ::execve(path.empty() ? "/proc/self/exe" : path.c_str(), argv, pointers.data());
  // Still here: the exec failed (no /proc, say). Go on without; nothing was changed.
#else
  (void)argv;
  (void)envp;
#endif
}

void restart_with_huge_pages(char** argv) { restart_with_huge_pages(argv, environ); }

}  // namespace grotto::graph
