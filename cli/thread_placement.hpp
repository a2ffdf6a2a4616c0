// Where the CLI's threads run (Linux; elsewhere every function changes nothing).
//
// The CLI evaluates with its main thread and TBB's workers, one thread per CPU. Left to the
// kernel, a thread that starts or wakes can wait behind a busy one on the same CPU while another
// CPU idles: on the 2-core development VM (its guest kernel packs runnable threads onto few
// vCPUs) a new thread started 1.7-3.8 ms after its creation, against 0.2-0.4 ms when it was given
// the idle CPU, and a woken one now and then 1.8-3.0 ms late (docs/benchmarks.md, "Threads
// placed one per CPU"). So the CLI starts its TBB helper on a CPU other than the main thread's,
// and once TBB's workers are up gives the main thread and each worker a CPU of its own, when
// they are exactly one per CPU the process may use and no other program is running
// (PlacementMode below).
#pragma once

#include <pthread.h>
#include <sys/types.h>

#include <vector>

namespace grotto::cli {

// The CPUs the calling thread may run on, ascending (empty when the kernel does not say).
std::vector<int> allowed_cpus();

// The CPU the calling thread runs on now, or -1.
int current_cpu();

// The first of `cpus` that is not `cpu`, or -1.
int other_cpu(const std::vector<int>& cpus, int cpu);

// Lets thread `tid` (0: the calling thread) run on `cpus` only; false when the kernel refuses.
bool set_thread_cpus(pid_t tid, const std::vector<int>& cpus);

// The CPUs thread `tid` (0: the calling thread) may run on, ascending.
std::vector<int> thread_cpus(pid_t tid);

// The calling thread's id (gettid).
pid_t current_thread_id();

// The threads of this process, but those in `except`, by id (from /proc/self/task).
std::vector<pid_t> threads_except(const std::vector<pid_t>& except);

// Gives `main_thread` the CPU `main_cpu` and each of `workers` another of `cpus`, one each, in
// order, when they are exactly one thread per CPU (`workers.size() + 1 == cpus.size()`, with
// `main_cpu` among `cpus`). Otherwise, or when the kernel refuses one, changes nothing and
// returns false: threads that share CPUs are better left to the kernel, which can move them.
bool place_one_per_cpu(pid_t main_thread, int main_cpu, const std::vector<pid_t>& workers,
                       const std::vector<int>& cpus);

// What GROTTO_PIN_THREADS asks for: "0" never place threads, "1" place them whenever they are
// one per CPU, anything else (or unset) place them when, besides, nothing else on the machine
// was running at one of the CLI's two looks (is_placement_wanted, at the helper's start and once
// TBB is up) (a thread pinned beside another program's cannot move away from it; several grotto
// processes side by side, from GNU parallel or the fuzz harness, are left to the kernel).
enum class PlacementMode { kOff, kAuto, kOn };
PlacementMode placement_mode(const char* pin_threads_value);

// The running count of /proc/loadavg's text ("0.52 0.58 0.59 2/467 12345" -> 2), or -1.
int running_in_loadavg(const char* text);

// How many threads of other processes are running or runnable now (the machine's running count
// less this process's threads in state R), or -1 when /proc cannot say.
int other_running_threads();

// Whether threads should be placed now, in `mode`.
bool is_placement_wanted(PlacementMode mode);

// A thread that runs `body`, from its first instruction on `cpus` only (every CPU when empty or
// when the kernel refuses them), unlike a std::thread narrowed after its start. Joined on
// destruction or assignment; empty when default-constructed or moved from.
class PlacedThread {
 public:
  PlacedThread() = default;
  PlacedThread(void (*body)(), const std::vector<int>& cpus);
  PlacedThread(PlacedThread&& other) noexcept;
  PlacedThread& operator=(PlacedThread&& other) noexcept;
  PlacedThread(const PlacedThread&) = delete;
  PlacedThread& operator=(const PlacedThread&) = delete;
  ~PlacedThread() { join(); }

  bool joinable() const { return is_running_; }
  void join();

 private:
  pthread_t thread_{};
  bool is_running_ = false;
};

}  // namespace grotto::cli
