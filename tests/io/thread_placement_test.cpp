// Where the CLI's threads run (cli/thread_placement.hpp), on real threads of this process.
#include "cli/thread_placement.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <condition_variable>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

using namespace grotto;

namespace {

// `count` threads that each report their id, then wait until destruction.
class ParkedThreads {
 public:
  explicit ParkedThreads(std::size_t count) {
    for (std::size_t i = 0; i < count; ++i)
      threads_.emplace_back([this] {
        std::unique_lock lock(mutex_);
        ids_.push_back(cli::current_thread_id());
        changed_.notify_all();
        changed_.wait(lock, [this] { return is_released_; });
      });
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return ids_.size() == count; });
  }
  ~ParkedThreads() {
    {
      std::lock_guard lock(mutex_);
      is_released_ = true;
    }
    changed_.notify_all();
    for (auto& t : threads_) t.join();
  }
  std::vector<pid_t> ids() {
    std::lock_guard lock(mutex_);
    return ids_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<pid_t> ids_;
  bool is_released_ = false;
  std::vector<std::thread> threads_;
};

// Puts the calling thread back on the CPUs it had.
class KeepCpus {
 public:
  KeepCpus() : cpus_(cli::allowed_cpus()) {}
  ~KeepCpus() { cli::set_thread_cpus(0, cpus_); }

 private:
  std::vector<int> cpus_;
};

}  // namespace

TEST(ThreadPlacement, TheAllowedCpusAreTheProcessMask) {
  const std::vector<int> cpus = cli::allowed_cpus();
  ASSERT_FALSE(cpus.empty());
  EXPECT_TRUE(std::is_sorted(cpus.begin(), cpus.end()));
  EXPECT_EQ(std::set<int>(cpus.begin(), cpus.end()).size(), cpus.size());
  const int now = cli::current_cpu();
  EXPECT_NE(std::find(cpus.begin(), cpus.end(), now), cpus.end()) << now;
  EXPECT_EQ(cli::thread_cpus(cli::current_thread_id()), cpus);
}

TEST(ThreadPlacement, AnotherCpuIsNeverTheOneGiven) {
  EXPECT_EQ(cli::other_cpu({0, 1}, 0), 1);
  EXPECT_EQ(cli::other_cpu({0, 1}, 1), 0);
  EXPECT_EQ(cli::other_cpu({3, 5, 7}, 5), 3);
  EXPECT_EQ(cli::other_cpu({2}, 2), -1);
  EXPECT_EQ(cli::other_cpu({}, 0), -1);
}

TEST(ThreadPlacement, ZeroTurnsItOffOneForcesItElseItIsAutomatic) {
  EXPECT_EQ(cli::placement_mode("0"), cli::PlacementMode::kOff);
  EXPECT_EQ(cli::placement_mode("1"), cli::PlacementMode::kOn);
  EXPECT_EQ(cli::placement_mode(nullptr), cli::PlacementMode::kAuto);
  EXPECT_EQ(cli::placement_mode(""), cli::PlacementMode::kAuto);
  EXPECT_EQ(cli::placement_mode("yes"), cli::PlacementMode::kAuto);
  EXPECT_FALSE(cli::is_placement_wanted(cli::PlacementMode::kOff));
  EXPECT_TRUE(cli::is_placement_wanted(cli::PlacementMode::kOn));
}

TEST(ThreadPlacement, TheRunningCountIsReadFromLoadavg) {
  EXPECT_EQ(cli::running_in_loadavg("0.52 0.58 0.59 2/467 12345\n"), 2);
  EXPECT_EQ(cli::running_in_loadavg("10.00 9.50 8.00 17/2048 99"), 17);
  EXPECT_EQ(cli::running_in_loadavg("0.52 0.58 0.59"), -1);
  EXPECT_EQ(cli::running_in_loadavg("0.52 0.58 0.59 x/467 1"), -1);
  EXPECT_EQ(cli::running_in_loadavg(""), -1);
  EXPECT_EQ(cli::running_in_loadavg(nullptr), -1);
}

// Another program's busy thread counts; this process's own running threads do not.
TEST(ThreadPlacement, AnotherProgramRunningIsSeen) {
  const pid_t spinner = ::fork();
  ASSERT_GE(spinner, 0);
  if (spinner == 0)
    for (;;) {
    }
  int most = -1;
  for (int i = 0; i < 200 && most < 1; ++i, ::usleep(5000))
    most = std::max(most, cli::other_running_threads());
  ::kill(spinner, SIGKILL);
  ::waitpid(spinner, nullptr, 0);
  EXPECT_GE(most, 1);
}

TEST(ThreadPlacement, TheThreadListHasEveryThreadButTheExcluded) {
  ParkedThreads parked(2);
  const pid_t self = cli::current_thread_id();
  const std::vector<pid_t> others = cli::threads_except({self});
  for (const pid_t id : parked.ids())
    EXPECT_NE(std::find(others.begin(), others.end(), id), others.end()) << id;
  EXPECT_EQ(std::find(others.begin(), others.end(), self), others.end());
  const std::vector<pid_t> fewer = cli::threads_except({self, parked.ids()[0]});
  EXPECT_EQ(fewer.size() + 1, others.size());
}

// As many threads as CPUs: the main thread gets `main_cpu`, each worker one of the others.
TEST(ThreadPlacement, OneThreadPerCpuGetsACpuEach) {
  const KeepCpus keep;
  const std::vector<int> cpus = cli::allowed_cpus();
  ASSERT_FALSE(cpus.empty());
  ParkedThreads workers(cpus.size() - 1);
  const pid_t self = cli::current_thread_id();
  const int main_cpu = cpus.back();
  ASSERT_TRUE(cli::place_one_per_cpu(self, main_cpu, workers.ids(), cpus));
  EXPECT_EQ(cli::thread_cpus(self), std::vector<int>{main_cpu});
  std::set<int> given{main_cpu};
  for (const pid_t id : workers.ids()) {
    const std::vector<int> mine = cli::thread_cpus(id);
    ASSERT_EQ(mine.size(), 1u) << id;
    EXPECT_TRUE(given.insert(mine[0]).second) << "CPU " << mine[0] << " given twice";
  }
  EXPECT_EQ(given, std::set<int>(cpus.begin(), cpus.end()));
}

// More threads than CPUs, or a main CPU the process may not use: nothing is pinned.
TEST(ThreadPlacement, ThreadsThatShareCpusAreLeftToTheKernel) {
  const KeepCpus keep;
  const std::vector<int> cpus = cli::allowed_cpus();
  ASSERT_FALSE(cpus.empty());
  ParkedThreads workers(cpus.size());  // one too many
  const pid_t self = cli::current_thread_id();
  EXPECT_FALSE(cli::place_one_per_cpu(self, cpus[0], workers.ids(), cpus));
  EXPECT_EQ(cli::thread_cpus(self), cpus);
  for (const pid_t id : workers.ids()) EXPECT_EQ(cli::thread_cpus(id), cpus) << id;
  const std::vector<pid_t> ids = workers.ids();
  const std::vector<pid_t> fewer(ids.begin(), ids.end() - 1);
  EXPECT_FALSE(cli::place_one_per_cpu(self, cpus.back() + 1, fewer, cpus));
  EXPECT_EQ(cli::thread_cpus(self), cpus);
}

// The helper is started on one CPU and widens itself back before TBB counts its CPUs.
TEST(ThreadPlacement, AThreadNarrowedToOneCpuCanBeWidenedBack) {
  const KeepCpus keep;
  const std::vector<int> cpus = cli::allowed_cpus();
  ASSERT_TRUE(cli::set_thread_cpus(0, {cpus[0]}));
  EXPECT_EQ(cli::allowed_cpus(), std::vector<int>{cpus[0]});
  EXPECT_EQ(cli::current_cpu(), cpus[0]);
  ASSERT_TRUE(cli::set_thread_cpus(0, cpus));
  EXPECT_EQ(cli::allowed_cpus(), cpus);
  EXPECT_FALSE(cli::set_thread_cpus(0, {}));
  EXPECT_FALSE(cli::set_thread_cpus(0, {-1}));
  EXPECT_EQ(cli::allowed_cpus(), cpus);
}

namespace {

std::vector<int> seen_cpus;  // the CPUs a PlacedThread's body found it could use
int seen_cpu = -1;  // and the one it ran on
void record_cpus() {
  seen_cpus = cli::allowed_cpus();
  seen_cpu = cli::current_cpu();
}

}  // namespace

// The helper must not start TBB on the CPUs its creator meant to narrow later: a PlacedThread
// has its CPUs from its first instruction, and every CPU when given none.
TEST(ThreadPlacement, APlacedThreadRunsOnItsCpusFromItsStart) {
  const std::vector<int> cpus = cli::allowed_cpus();
  ASSERT_FALSE(cpus.empty());
  {
    cli::PlacedThread thread(record_cpus, {cpus.back()});
    EXPECT_TRUE(thread.joinable());
    thread.join();
    EXPECT_FALSE(thread.joinable());
  }
  EXPECT_EQ(seen_cpus, std::vector<int>{cpus.back()});
  EXPECT_EQ(seen_cpu, cpus.back());
  seen_cpus.clear();
  {
    cli::PlacedThread thread(record_cpus, {});
    cli::PlacedThread moved = std::move(thread);
    EXPECT_FALSE(thread.joinable());  // NOLINT(bugprone-use-after-move): moved from is empty
    EXPECT_TRUE(moved.joinable());
  }  // joined here
  EXPECT_EQ(seen_cpus, cpus);
  EXPECT_FALSE(cli::PlacedThread().joinable());
}
