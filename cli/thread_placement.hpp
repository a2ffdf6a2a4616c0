// Where the CLI's threads run (Linux; elsewhere every function changes nothing).
//
// The CLI evaluates with its main thread and TBB's workers, one thread per CPU. Left to the
// kernel, a thread that starts or wakes can wait behind a busy one on the same CPU while another
// CPU idles: on the 2-core development VM (its guest kernel packs runnable threads onto few
// vCPUs) a new thread started 1.7-3.8 ms after its creation, against 0.2-0.4 ms when it was given
// the idle CPU, and a woken one now and then 1.8-3.0 ms late (docs/benchmarks.md, "Threads
// placed one per CPU"). So the CLI starts its TBB helper on a CPU other than the main thread's,
// and once TBB's workers are up gives the main thread and each worker a CPU of its own, when
// they are exactly one per CPU the process may use. GROTTO_PIN_THREADS=0 leaves it all to the
// kernel.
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

// Whether the environment lets the CLI place its threads (GROTTO_PIN_THREADS is not "0").
bool is_placement_wanted(const char* pin_threads_value);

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
