#include "graph/memory.hpp"

#include <cstdlib>
#include <cstring>
#include <string>

#if defined(__GLIBC__)
#include <malloc.h>
#include <unistd.h>
#endif

namespace grotto::graph {

void keep_freed_memory_for_reuse() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // serve buffers up to 32 MB (glibc's maximum) from the heap
  mallopt(M_TRIM_THRESHOLD, 1 << 30);    // and keep up to 1 GB of freed heap for reuse
#endif
}

void restart_with_huge_pages(char** argv) {
#if defined(__GLIBC__)
  const char* choice = std::getenv("GROTTO_HUGE_PAGES");
  if (choice && std::strcmp(choice, "0") == 0) return;
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  if (tunables && std::strstr(tunables, "glibc.malloc.hugetlb")) return;  // set: by us or the user
  std::string value = "glibc.malloc.hugetlb=1";
  if (tunables && *tunables) value = std::string(tunables) + ":" + value;
  if (::setenv("GLIBC_TUNABLES", value.c_str(), 1) != 0) return;
  ::execv("/proc/self/exe", argv);
  // Still here: the exec failed (no /proc, say). Go on without, and do not leave the tunable
  // for child processes that would then differ from this one.
  if (tunables) {
    ::setenv("GLIBC_TUNABLES", tunables, 1);
  } else {
    ::unsetenv("GLIBC_TUNABLES");
  }
#else
  (void)argv;
#endif
}

}  // namespace grotto::graph
