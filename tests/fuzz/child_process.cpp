#include "tests/fuzz/child_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <thread>

namespace grotto::fuzz {

namespace {

// User + system seconds of a running process, from /proc/PID/stat (fields 14 and 15, in clock
// ticks; the command name in field 2 may hold spaces, so parsing starts after its ')'). 0 when
// it cannot be read.
double cpu_seconds_of(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t close = text.rfind(')');
  if (close == std::string::npos) return 0;
  std::istringstream fields(text.substr(close + 1));
  std::string field;
  unsigned long long ticks = 0;
  for (int k = 3; k <= 15 && fields >> field; ++k)
    if (k >= 14) ticks += std::strtoull(field.c_str(), nullptr, 10);
  return static_cast<double>(ticks) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

int open_for_child(const std::string& path) {
  const char* p = path.empty() ? "/dev/null" : path.c_str();
  return ::open(p, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
}

}  // namespace

ChildOutcome run_child(const std::vector<std::string>& argv, const std::string& stdout_path,
                       const std::string& stderr_path, const ChildLimits& limits) {
  ChildOutcome outcome;
  // Everything the child needs is prepared before fork: between fork and exec a child of a
  // threaded process may only make async-signal-safe calls.
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const int out_fd = open_for_child(stdout_path);
  const int err_fd = open_for_child(stderr_path);
  const int null_fd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = (out_fd >= 0 && err_fd >= 0 && null_fd >= 0) ? ::fork() : -1;
  if (pid == 0) {
    ::setpgid(0, 0);
    const rlimit no_core{0, 0};
    ::setrlimit(RLIMIT_CORE, &no_core);
    if (limits.memory_bytes > 0) {
      const rlimit as{limits.memory_bytes, limits.memory_bytes};
      ::setrlimit(RLIMIT_AS, &as);
    }
    ::dup2(null_fd, 0);
    ::dup2(out_fd, 1);
    ::dup2(err_fd, 2);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  for (const int fd : {out_fd, err_fd, null_fd}) {
    if (fd >= 0) ::close(fd);
  }
  if (pid < 0) {
    outcome.exit_code = 127;
    return outcome;
  }
  ::setpgid(pid, pid);  // also from here, so the group exists before any kill below
  outcome.is_started = true;
  const auto deadline =
      start + std::chrono::duration<double>(limits.wall_factor * limits.time_bound_s);
  int status = 0;
  rusage usage{};
  for (int polls = 0;; ++polls) {
    const pid_t r = ::wait4(pid, &status, WNOHANG, &usage);
    if (r == pid) break;
    if (r < 0) {
      status = 0;
      break;
    }
    // The running child's CPU time, read every ~50 ms from /proc (a live child has no rusage).
    const bool is_over_cpu = polls % 10 == 9 && cpu_seconds_of(pid) > limits.time_bound_s;
    if (is_over_cpu || std::chrono::steady_clock::now() >= deadline) {
      outcome.is_timed_out = true;
      ::kill(-pid, SIGKILL);
      ::kill(pid, SIGKILL);
      ::wait4(pid, &status, 0, &usage);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  outcome.cpu_seconds = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
                        1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
  if (outcome.cpu_seconds > limits.time_bound_s) outcome.is_timed_out = true;
  if (WIFEXITED(status)) outcome.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) outcome.signal = WTERMSIG(status);
  // exec failing is the child's exit 127 before anything ran.
  if (outcome.exit_code == 127) outcome.is_started = false;
  return outcome;
}

}  // namespace grotto::fuzz
