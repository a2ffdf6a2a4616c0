// Runs one program in a child process under a CPU-time bound, a wall-clock bound and an
// address-space bound, for the geometry fuzz harness. POSIX only (fork, execv, setrlimit, wait4).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace grotto::fuzz {

struct ChildLimits {
  // CPU time (user + system, all threads) the child may use; SIGKILL to the group after it. CPU
  // time, not wall time, so that a loaded machine does not turn slow cases into hangs.
  double time_bound_s = 10;
  // Wall-clock bound = wall_factor * time_bound_s: catches a child that waits instead of working,
  // with room for a machine that other jobs keep busy.
  double wall_factor = 6;
  std::uint64_t memory_bytes = std::uint64_t{4} << 30;  // RLIMIT_AS of the child; 0 for none
};

struct ChildOutcome {
  bool is_started = false;  // false: fork or exec failed (then exit_code is 127)
  bool is_timed_out = false;  // killed at the CPU or the wall-clock bound
  int exit_code = -1;  // the exit status when it exited normally, else -1
  int signal = 0;  // the signal that ended it (SIGKILL after a timeout), else 0
  double seconds = 0;  // wall clock from start to reaped
  double cpu_seconds = 0;  // user + system time of the child (its threads included)
};

// Runs argv[0] (a path, not searched in PATH) with argv, stdout and stderr sent to the given
// files (truncated; "" for /dev/null), in its own process group, no core dump. Blocks until the
// child has been reaped. Safe to call from several threads at once.
ChildOutcome run_child(const std::vector<std::string>& argv, const std::string& stdout_path,
                       const std::string& stderr_path, const ChildLimits& limits);

}  // namespace grotto::fuzz
