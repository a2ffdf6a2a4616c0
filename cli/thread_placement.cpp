#include "cli/thread_placement.hpp"

#if defined(__linux__)
#include <dirent.h>
#include <pthread.h>
#include <sched.h>
#include <unistd.h>
#endif

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <utility>

namespace grotto::cli {

namespace {

// What pthread_create hands a PlacedThread's start routine.
struct Start {
  void (*body)();
};

void* run_body(void* start) {
  const Start s = *static_cast<Start*>(start);
  delete static_cast<Start*>(start);
  s.body();
  return nullptr;
}

// pthread_create with `attributes` (null: the defaults); false when it fails.
bool create(pthread_t& thread, const pthread_attr_t* attributes, void (*body)()) {
  auto* start = new Start{body};
  if (::pthread_create(&thread, attributes, run_body, start) == 0) return true;
  delete start;
  return false;
}

}  // namespace

#if defined(__linux__)

std::vector<int> thread_cpus(pid_t tid) {
  cpu_set_t set;
  CPU_ZERO(&set);
  std::vector<int> cpus;
  if (::sched_getaffinity(tid, sizeof set, &set) != 0) return cpus;
  for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu)
    if (CPU_ISSET(cpu, &set)) cpus.push_back(cpu);
  return cpus;
}

std::vector<int> allowed_cpus() { return thread_cpus(0); }

int current_cpu() { return ::sched_getcpu(); }

namespace {

// `cpus` as a kernel CPU set; false when empty or out of its range.
bool to_set(const std::vector<int>& cpus, cpu_set_t& set) {
  CPU_ZERO(&set);
  for (const int cpu : cpus) {
    if (cpu < 0 || cpu >= CPU_SETSIZE) return false;
    CPU_SET(cpu, &set);
  }
  return !cpus.empty();
}

}  // namespace

bool set_thread_cpus(pid_t tid, const std::vector<int>& cpus) {
  cpu_set_t set;
  return to_set(cpus, set) && ::sched_setaffinity(tid, sizeof set, &set) == 0;
}

PlacedThread::PlacedThread(void (*body)(), const std::vector<int>& cpus) {
  pthread_attr_t attributes;
  if (::pthread_attr_init(&attributes) != 0) return;
  cpu_set_t set;
  if (to_set(cpus, set)) ::pthread_attr_setaffinity_np(&attributes, sizeof set, &set);
  is_running_ = create(thread_, &attributes, body);
  if (!is_running_ && !cpus.empty()) is_running_ = create(thread_, nullptr, body);  // anywhere
  ::pthread_attr_destroy(&attributes);
}

pid_t current_thread_id() { return ::gettid(); }

std::vector<pid_t> threads_except(const std::vector<pid_t>& except) {
  std::vector<pid_t> threads;
  DIR* tasks = ::opendir("/proc/self/task");
  if (!tasks) return threads;
  while (const dirent* entry = ::readdir(tasks)) {
    const pid_t tid = static_cast<pid_t>(std::atoi(entry->d_name));
    if (tid > 0 && std::find(except.begin(), except.end(), tid) == except.end())
      threads.push_back(tid);
  }
  ::closedir(tasks);
  std::sort(threads.begin(), threads.end());
  return threads;
}

namespace {

// The whole of a small /proc file, or "" when it cannot be read.
std::string read_proc(const char* path) {
  std::string text;
  if (FILE* f = std::fopen(path, "r")) {
    char buffer[512];
    const std::size_t n = std::fread(buffer, 1, sizeof buffer - 1, f);
    text.assign(buffer, n);
    std::fclose(f);
  }
  return text;
}

}  // namespace

int other_running_threads() {
  const int running = running_in_loadavg(read_proc("/proc/loadavg").c_str());
  if (running < 0) return -1;
  int mine = 0;
  for (const pid_t tid : threads_except({})) {
    const std::string stat =
        read_proc(("/proc/self/task/" + std::to_string(tid) + "/stat").c_str());
    const std::size_t name_end = stat.rfind(')');  // "TID (NAME) STATE ...", NAME may hold ')'
    mine += name_end != std::string::npos && stat.compare(name_end, 3, ") R") == 0;
  }
  return std::max(running - mine, 0);
}

#else

int other_running_threads() { return -1; }
std::vector<int> thread_cpus(pid_t) { return {}; }
std::vector<int> allowed_cpus() { return {}; }
int current_cpu() { return -1; }
bool set_thread_cpus(pid_t, const std::vector<int>&) { return false; }
PlacedThread::PlacedThread(void (*body)(), const std::vector<int>&) {
  is_running_ = create(thread_, nullptr, body);
}
pid_t current_thread_id() { return 0; }
std::vector<pid_t> threads_except(const std::vector<pid_t>&) { return {}; }

#endif

PlacedThread::PlacedThread(PlacedThread&& other) noexcept
    : thread_(other.thread_), is_running_(std::exchange(other.is_running_, false)) {}

PlacedThread& PlacedThread::operator=(PlacedThread&& other) noexcept {
  if (this != &other) {
    join();
    thread_ = other.thread_;
    is_running_ = std::exchange(other.is_running_, false);
  }
  return *this;
}

void PlacedThread::join() {
  if (is_running_) ::pthread_join(thread_, nullptr);
  is_running_ = false;
}

int other_cpu(const std::vector<int>& cpus, int cpu) {
  for (const int c : cpus)
    if (c != cpu) return c;
  return -1;
}

bool place_one_per_cpu(pid_t main_thread, int main_cpu, const std::vector<pid_t>& workers,
                       const std::vector<int>& cpus) {
  if (workers.size() + 1 != cpus.size() ||
      std::find(cpus.begin(), cpus.end(), main_cpu) == cpus.end())
    return false;
  std::vector<pid_t> threads{main_thread};
  threads.insert(threads.end(), workers.begin(), workers.end());
  std::vector<int> order{main_cpu};
  for (const int cpu : cpus)
    if (cpu != main_cpu) order.push_back(cpu);
  std::vector<std::vector<int>> before;
  for (const pid_t t : threads) before.push_back(thread_cpus(t));
  for (std::size_t i = 0; i < threads.size(); ++i) {
    if (set_thread_cpus(threads[i], {order[i]})) continue;
    for (std::size_t j = 0; j < i; ++j) set_thread_cpus(threads[j], before[j]);  // as they were
    return false;
  }
  return true;
}

PlacementMode placement_mode(const char* pin_threads_value) {
  if (pin_threads_value && std::strcmp(pin_threads_value, "0") == 0) return PlacementMode::kOff;
  if (pin_threads_value && std::strcmp(pin_threads_value, "1") == 0) return PlacementMode::kOn;
  return PlacementMode::kAuto;
}

int running_in_loadavg(const char* text) {
  if (!text) return -1;
  const char* at = text;
  for (int field = 0; field < 3; ++field) {  // past the three averages
    at = std::strchr(at, ' ');
    if (!at) return -1;
    ++at;
  }
  char* end = nullptr;
  const long running = std::strtol(at, &end, 10);
  return end != at && *end == '/' && running >= 0 ? static_cast<int>(running) : -1;
}

bool is_placement_wanted(PlacementMode mode) {
  return mode == PlacementMode::kOn ||
         (mode == PlacementMode::kAuto && other_running_threads() == 0);
}

}  // namespace grotto::cli
