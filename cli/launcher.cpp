// The `grotto` command. It starts the CLI proper (libexec/grotto, beside this file) with
// glibc's huge pages on (graph/memory.hpp), so that the CLI does not have to exec itself once
// for them after loading its shared libraries: those take ~4 ms to map and relocate (Embree's,
// TBB's, libstdc++'s; docs/scaling.md), which this small program does not load. The CLI is
// started with the same arguments; only GLIBC_TUNABLES is added to, as the CLI's own restart
// would (nothing when GROTTO_HUGE_PAGES=0 or the user set glibc.malloc.hugetlb).
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "graph/memory.hpp"

namespace {

// The folder of this program: /proc/self/exe's, or argv[0]'s when /proc cannot say.
std::string own_folder(const char* argv0) {
  std::string path = grotto::graph::own_program_path();
  if (path.empty() && argv0) path = argv0;
  const std::size_t slash = path.rfind('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

}  // namespace

int main(int, char** argv, char** envp) {
  const std::string cli = own_folder(argv[0]) + "/libexec/grotto";
  std::vector<std::string> env = grotto::graph::huge_page_environment(envp);
  std::vector<char*> pointers;
  if (!env.empty()) {
    pointers.reserve(env.size() + 1);
    for (std::string& e : env) pointers.push_back(e.data());
    pointers.push_back(nullptr);
  }
  ::execve(cli.c_str(), argv, env.empty() ? envp : pointers.data());
  std::fprintf(stderr, "grotto: cannot start the Grotto CLI %s: %s (build or install it beside this program)\n",
               cli.c_str(), std::strerror(errno));
  return 127;
}
