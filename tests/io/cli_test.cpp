// End to end: the `grotto` binary on the shipped graphs.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sched.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cli/thread_placement.hpp"
#include "nodes/kernels/gltf.hpp"
#include "nodes/register_all.hpp"
#include "tests/io/cli_runner.hpp"

using namespace grotto;
using nlohmann::json;

namespace {

std::vector<std::uint8_t> read_bytes(const std::filesystem::path& p) {
  const std::string s = tests::read_text(p);
  return std::vector<std::uint8_t>(s.begin(), s.end());
}

}  // namespace

TEST(Cli, EvalWritesAGlbThatMatchesItsStats) {
  const auto dir = tests::scratch_dir("stats");
  const auto out = dir / "sub" / "cave.glb";
  const auto r = tests::run_grotto("eval graphs/paper-default.json -o '" + out.string() + "' --stats");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json stats = json::parse(r.out);
  EXPECT_TRUE(stats["ok"].get<bool>());
  // Spline, Sweep, Noise, Boolean, Rock, Stalactite, Scatter, ExportGltf.
  EXPECT_EQ(stats["nodes"].size(), 8u);
  for (const auto& n : stats["nodes"]) {
    EXPECT_TRUE(n.contains("ms"));
    EXPECT_FALSE(n["cache_hit"].get<bool>());
  }
  auto scene = kernels::decode_glb(read_bytes(out));
  ASSERT_TRUE(scene.ok()) << scene.error().message;
  // The stats count the file's unique geometry: the cave and each asset once, however many
  // instance nodes place the assets.
  std::int64_t vertices = 0, triangles = 0;
  std::set<std::string> seen;  // decode_glb lists a mesh once per node that places it
  for (const auto& m : scene.value().meshes) {
    if (!seen.insert(m.name).second) continue;
    vertices += static_cast<std::int64_t>(m.mesh.vertex_count());
    triangles += static_cast<std::int64_t>(m.mesh.triangle_count());
  }
  const auto instance_nodes = std::count_if(scene.value().nodes.begin(), scene.value().nodes.end(),
                                            [](const auto& n) { return n.mesh_name != "cave"; });
  EXPECT_GT(instance_nodes, 20);
  // The default cave lies near the origin: written whole, one node, no spatial chunks.
  EXPECT_EQ(std::count_if(scene.value().nodes.begin(), scene.value().nodes.end(),
                          [](const auto& n) { return n.mesh_name == "cave"; }),
            1);
  EXPECT_EQ(scene.value().nodes.front().name, "cave");
  EXPECT_EQ(stats["instances"].get<std::int64_t>(), instance_nodes);
  EXPECT_EQ(stats["vertices"].get<std::int64_t>(), vertices);
  EXPECT_EQ(stats["triangles"].get<std::int64_t>(), triangles);
  EXPECT_EQ(stats["bytes"].get<std::size_t>(), std::filesystem::file_size(out));
  EXPECT_GT(triangles, 10000);
  std::filesystem::remove_all(dir);
}

TEST(Cli, EvalPrintsAOneScreenSummary) {
  const auto dir = tests::scratch_dir("summary");
  const auto r = tests::run_grotto("eval graphs/paper-default.json -o '" + (dir / "c.glb").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* id : {"spline", "sweep", "noise", "export"}) EXPECT_NE(r.out.find(id), std::string::npos);
  EXPECT_NE(r.out.find("8 nodes evaluated"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("triangles"), std::string::npos);
  EXPECT_LT(std::count(r.out.begin(), r.out.end(), '\n'), 25);
  std::filesystem::remove_all(dir);
}

TEST(Cli, SameGraphGivesSameBytesWithOneOrTwoThreads) {
  const auto dir = tests::scratch_dir("determinism");
  const auto a = dir / "a.glb", b = dir / "b.glb", c = dir / "c.glb";
  ASSERT_EQ(tests::run_grotto("eval graphs/paper-default.json -o '" + a.string() + "'").exit_code, 0);
  ASSERT_EQ(tests::run_grotto("eval graphs/paper-default.json -o '" + b.string() + "'").exit_code, 0);
  ASSERT_EQ(tests::run_grotto("--threads 1 eval graphs/paper-default.json -o '" + c.string() + "'").exit_code, 0);
  EXPECT_EQ(tests::read_text(a), tests::read_text(b));
  EXPECT_EQ(tests::read_text(a), tests::read_text(c));
  std::filesystem::remove_all(dir);
}

namespace {

// A `grotto` command on a graph that is a FIFO, held: the CLI blocks opening the FIFO (after its
// huge-page restart and its libraries' loading), so its /proc entries can be read; released and
// reaped on destruction. `args` are the command's, "{graph}" standing for the FIFO.
class HeldCli {
 public:
  // `cpus`, when given, are the only CPUs the command may use (its affinity mask from the start).
  explicit HeldCli(const std::filesystem::path& dir,
                   std::vector<std::string> args = {"validate", "{graph}"},
                   const std::vector<int>& cpus = {})
      : fifo_(dir / "graph.json") {
    if (::mkfifo(fifo_.c_str(), 0600) != 0) return;
    ::unsetenv("GROTTO_HUGE_PAGES");
    ::unsetenv("GLIBC_TUNABLES");
    args.insert(args.begin(), "grotto");
    std::vector<char*> argv;
    for (std::string& a : args) {
      if (a == "{graph}") a = fifo_.string();
      argv.push_back(a.data());
    }
    argv.push_back(nullptr);
    pid_ = ::fork();
    if (pid_ == 0) {
      if (!cpus.empty()) {
        cpu_set_t set;
        CPU_ZERO(&set);
        for (const int cpu : cpus) CPU_SET(cpu, &set);
        if (::sched_setaffinity(0, sizeof set, &set) != 0) ::_exit(126);
      }
      const int null = ::open("/dev/null", O_WRONLY);
      ::dup2(null, 1);
      ::dup2(null, 2);
      ::execv(GROTTO_CLI_PATH, argv.data());
      ::_exit(127);
    }
    for (int i = 0; i < 200 && pid_ > 0 && !is_restarted_; ++i) {  // up to 10 s
      is_restarted_ = read("environ").find("glibc.malloc.hugetlb=1") != std::string::npos;
      if (!is_restarted_) ::usleep(50000);
    }
  }
  ~HeldCli() {
    if (pid_ <= 0) return;
    // Let it go: open the FIFO for writing and close it (the CLI then reads an empty file and
    // refuses it). Nothing is written: a write after the reader gave up would raise SIGPIPE.
    const auto previous = ::signal(SIGPIPE, SIG_IGN);
    if (const int w = ::open(fifo_.c_str(), O_WRONLY | O_NONBLOCK); w >= 0) ::close(w);
    ::signal(SIGPIPE, previous);
    int status = 0;
    for (int i = 0; i < 200 && ::waitpid(pid_, &status, WNOHANG) == 0; ++i) ::usleep(50000);
    if (::waitpid(pid_, &status, WNOHANG) == 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, &status, 0);
    }
    std::error_code error;
    std::filesystem::remove(fifo_, error);
  }
  HeldCli(const HeldCli&) = delete;
  HeldCli& operator=(const HeldCli&) = delete;

  // Whether the process runs with huge pages on: the CLI after its restart.
  bool is_restarted() const { return is_restarted_; }
  std::string read(const std::string& entry) const {
    return tests::read_text("/proc/" + std::to_string(pid_) + "/" + entry);
  }
  // Its threads now (the "Threads:" line of /proc/PID/status), 0 when it cannot be read.
  int thread_count() const {
    const std::string status = read("status");
    const std::size_t at = status.find("\nThreads:");
    return at == std::string::npos ? 0 : std::atoi(status.c_str() + at + 9);
  }
  // Whether it reaches `count` threads within 10 s.
  bool has_threads_within(int count) const {
    for (int i = 0; i < 200; ++i, ::usleep(50000))
      if (thread_count() >= count) return true;
    return false;
  }
  // Each of its threads' CPUs ("Cpus_allowed_list" of /proc/PID/task/TID/status, such as
  // "0-3,6"), by thread id.
  std::map<int, std::set<int>> thread_cpus() const {
    std::map<int, std::set<int>> cpus;
    std::error_code error;
    const std::filesystem::path tasks = "/proc/" + std::to_string(pid_) + "/task";
    for (const auto& task : std::filesystem::directory_iterator(tasks, error)) {
      const std::string status = tests::read_text(task.path() / "status");
      const std::size_t at = status.find("Cpus_allowed_list:");
      if (at == std::string::npos) continue;
      std::set<int>& list = cpus[std::atoi(task.path().filename().c_str())];
      std::istringstream ranges(status.substr(at + 18, status.find('\n', at) - at - 18));
      for (std::string range; std::getline(ranges, range, ',');) {
        const std::size_t dash = range.find('-');
        const int first = std::atoi(range.c_str());
        const int last = dash == std::string::npos ? first : std::atoi(range.c_str() + dash + 1);
        for (int cpu = first; cpu <= last; ++cpu) list.insert(cpu);
      }
    }
    return cpus;
  }
  int pid() const { return pid_; }
  std::filesystem::path program() const {
    std::error_code error;
    return std::filesystem::read_symlink("/proc/" + std::to_string(pid_) + "/exe", error);
  }

 private:
  std::filesystem::path fifo_;
  pid_t pid_ = -1;
  bool is_restarted_ = false;
};

}  // namespace

// The `grotto` command starts the CLI proper (libexec/grotto beside it) with the huge-page
// tunable set, and the process is still named `grotto` (the CLI's own restart ran
// /proc/self/exe before, so top and ps showed "exe").
TEST(Cli, TheHugePageRestartKeepsTheProcessName) {
  const auto dir = tests::scratch_dir("process_name");
  {
    const HeldCli cli(dir);
    EXPECT_TRUE(cli.is_restarted()) << "the CLI did not start with huge pages";
    EXPECT_EQ(cli.read("comm"), "grotto\n");
    EXPECT_EQ(cli.program().parent_path().filename(), "libexec") << cli.program();
    EXPECT_EQ(cli.program().filename(), "grotto") << cli.program();
  }
  std::filesystem::remove_all(dir);
}

// Embree is loaded when a kernel first casts a ray (nodes/kernels/embree_library.cpp), not when
// the CLI starts: a command that casts none (validate, held while it loads the graph) never maps
// it, while the libraries it links are mapped; a graph that scatters still evaluates.
TEST(Cli, EmbreeIsLoadedOnlyWhenAKernelCastsRays) {
  const auto dir = tests::scratch_dir("lazy_embree");
  {
    const HeldCli cli(dir);
    ASSERT_TRUE(cli.is_restarted());
    const std::string maps = cli.read("maps");
    EXPECT_NE(maps.find("libtbb"), std::string::npos) << maps;
    EXPECT_EQ(maps.find("libembree"), std::string::npos) << maps;
  }
  const auto r = tests::run_grotto("eval graphs/paper-default.json -o '" +
                                   (dir / "cave.glb").string() + "' --stats");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json stats = json::parse(r.out);
  bool has_scattered = false;
  for (const auto& n : stats["nodes"])
    if (n["type"] == "Scatter") has_scattered = n["status"] == "computed";
  EXPECT_TRUE(has_scattered) << r.out;
  std::filesystem::remove_all(dir);
}

// TBB's first arena and its worker start on a helper thread from the CLI's .preinit_array,
// before main() (cli/main.cpp, start_early), for the commands that evaluate graphs: an
// eval held while it opens its graph already has TBB's worker beside the main thread. A command
// that evaluates nothing starts no thread, nor does an eval told to use one thread.
TEST(Cli, TbbStartsBeforeTheGraphIsReadOnlyForCommandsThatEvaluate) {
  const auto dir = tests::scratch_dir("early_workers");
  const std::string out = (dir / "cave.glb").string();
  {
    const HeldCli cli(dir, {"eval", "{graph}", "-o", out});
    ASSERT_TRUE(cli.is_restarted());
    EXPECT_TRUE(cli.has_threads_within(2)) << cli.read("status");
  }
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"--threads", "1", "eval", "{graph}", "-o", out},
        std::vector<std::string>{"eval", "{graph}", "-o", out, "--threads=1"},
        std::vector<std::string>{"validate", "{graph}"}}) {
    const HeldCli cli(dir, args);
    ASSERT_TRUE(cli.is_restarted()) << args[0];
    ::usleep(300000);  // a helper would have started by now (it does within ~2 ms)
    EXPECT_EQ(cli.thread_count(), 1) << args[0] << " " << args[2] << "\n" << cli.read("status");
  }
  EXPECT_FALSE(std::filesystem::exists(out));
  std::filesystem::remove_all(dir);
}

// With as many threads as CPUs (two here: the main thread and TBB's worker), the CLI gives each
// thread a CPU of its own once TBB has started (cli/thread_placement.hpp). GROTTO_PIN_THREADS=1
// places them even with other programs running (CTest runs tests side by side);
// GROTTO_PIN_THREADS=0 leaves them on every CPU the process may use, as does a single CPU, and so
// does the default while another program is busy.
TEST(Cli, TheMainThreadAndTbbsWorkerGetACpuEach) {
  const std::vector<int> cpus = cli::allowed_cpus();
  if (cpus.size() < 2) GTEST_SKIP() << "needs two CPUs; this machine lets the test use one";
  const std::vector<int> two{cpus[0], cpus[1]};
  const std::set<int> both(two.begin(), two.end());
  const auto dir = tests::scratch_dir("placement");
  const std::string out = (dir / "cave.glb").string();
  // The helper exits once it has placed them: two threads, each on one CPU.
  auto is_placed = [&](const HeldCli& cli) {
    for (int i = 0; i < 200; ++i, ::usleep(50000)) {
      const auto threads = cli.thread_cpus();
      if (threads.size() != 2) continue;
      std::set<std::set<int>> lists;
      for (const auto& [tid, list] : threads) lists.insert(list);
      if (lists == std::set<std::set<int>>{{two[0]}, {two[1]}})
        return threads.count(cli.pid()) == 1;
    }
    return false;
  };
  auto is_left = [&](const HeldCli& cli) {
    if (!cli.has_threads_within(2)) return false;
    ::usleep(300000);  // placed threads would be by now (within ~5 ms of the start)
    for (const auto& [tid, list] : cli.thread_cpus())
      if (list != both) return false;
    return true;
  };
  ::setenv("GROTTO_PIN_THREADS", "1", 1);
  {
    const HeldCli cli(dir, {"eval", "{graph}", "-o", out}, two);
    ASSERT_TRUE(cli.is_restarted());
    EXPECT_TRUE(is_placed(cli)) << cli.read("status");
  }
  ::setenv("GROTTO_PIN_THREADS", "0", 1);
  {
    const HeldCli cli(dir, {"eval", "{graph}", "-o", out}, two);
    ASSERT_TRUE(cli.is_restarted());
    EXPECT_TRUE(is_left(cli)) << cli.read("status");
  }
  ::unsetenv("GROTTO_PIN_THREADS");
  {
    // A busy program on each of the two CPUs: the default leaves the threads to the kernel.
    std::vector<pid_t> spinners;
    for (const int cpu : two) {
      const pid_t spinner = ::fork();
      if (spinner == 0) {
        cpu_set_t set;
        CPU_ZERO(&set);
        CPU_SET(cpu, &set);
        ::sched_setaffinity(0, sizeof set, &set);
        for (;;) {
        }
      }
      spinners.push_back(spinner);
    }
    {
      const HeldCli cli(dir, {"eval", "{graph}", "-o", out}, two);
      ASSERT_TRUE(cli.is_restarted());
      EXPECT_TRUE(is_left(cli)) << cli.read("status");
    }
    for (const pid_t spinner : spinners) {
      ::kill(spinner, SIGKILL);
      ::waitpid(spinner, nullptr, 0);
    }
  }
  {
    const HeldCli cli(dir, {"eval", "{graph}", "-o", out}, {two[1]});
    ASSERT_TRUE(cli.is_restarted());
    ::usleep(300000);
    for (const auto& [tid, list] : cli.thread_cpus()) EXPECT_EQ(list, std::set<int>{two[1]}) << tid;
  }
  // And the cave is the same placed or not.
  const std::string placed = (dir / "placed.glb").string(), free = (dir / "free.glb").string();
  ::setenv("GROTTO_PIN_THREADS", "1", 1);
  const int placed_exit =
      tests::run_grotto("eval graphs/paper-default.json -o '" + placed + "' --quiet").exit_code;
  ::setenv("GROTTO_PIN_THREADS", "0", 1);
  const int free_exit =
      tests::run_grotto("eval graphs/paper-default.json -o '" + free + "' --quiet").exit_code;
  ::unsetenv("GROTTO_PIN_THREADS");
  ASSERT_EQ(placed_exit, 0);
  ASSERT_EQ(free_exit, 0);
  const auto a = read_bytes(placed);
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(a, read_bytes(free));
  std::filesystem::remove_all(dir);
}

// A `grotto` command copied away from its CLI says which file it could not start, and exits
// 127 like a shell's "not found".
TEST(Cli, TheGrottoCommandNamesTheCliItCannotFind) {
  const auto dir = tests::scratch_dir("lone_command");
  std::filesystem::copy_file(GROTTO_CLI_PATH, dir / "grotto");
  const auto r = tests::run_program((dir / "grotto").string(), "--version");
  EXPECT_EQ(r.exit_code, 127) << r.err;
  EXPECT_NE(r.err.find("cannot start the Grotto CLI " + (dir / "libexec" / "grotto").string()),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  // Beside the build's CLI it starts it.
  const auto ok = tests::run_grotto("--version");
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_NE(ok.out.find('.'), std::string::npos) << ok.out;
  std::filesystem::remove_all(dir);
}

// The CLI execs itself once for huge pages (graph/memory.hpp) from its .preinit_array, before
// main(): with it, without it, and under tunables the user set, the same arguments give the same
// file and exit code.
TEST(Cli, SameBytesWithAndWithoutTheHugePageRestart) {
  const auto dir = tests::scratch_dir("huge_pages");
  const char* saved = std::getenv("GLIBC_TUNABLES");
  const std::string saved_value = saved ? saved : "";
  auto eval = [&](const char* name, const char* huge, const char* tunables) {
    ::setenv("GROTTO_HUGE_PAGES", huge, 1);
    if (tunables) {
      ::setenv("GLIBC_TUNABLES", tunables, 1);
    } else {
      ::unsetenv("GLIBC_TUNABLES");
    }
    const auto r =
        tests::run_grotto("eval graphs/paper-default.json -o '" + (dir / name).string() + "'");
    EXPECT_EQ(r.exit_code, 0) << name << ": " << r.err;
    return tests::read_text(dir / name);
  };
  const std::string restarted = eval("restarted.glb", "1", nullptr);
  const std::string plain = eval("plain.glb", "0", nullptr);
  const std::string user = eval("user.glb", "1", "glibc.malloc.arena_max=2");
  ::unsetenv("GROTTO_HUGE_PAGES");
  if (saved) {
    ::setenv("GLIBC_TUNABLES", saved_value.c_str(), 1);
  } else {
    ::unsetenv("GLIBC_TUNABLES");
  }
  EXPECT_GT(restarted.size(), 100000u);
  EXPECT_EQ(restarted, plain);
  EXPECT_EQ(restarted, user);
  std::filesystem::remove_all(dir);
}

TEST(Cli, SetOverridesAParameter) {
  const auto dir = tests::scratch_dir("set");
  // paper-table2: the uncarved tube, whose triangles can be counted from the params.
  const auto r = tests::run_grotto("eval graphs/paper-table2.json -o '" + (dir / "c.glb").string() +
                                   "' --set sweep.resolution=8 --set noise.amplitude=0 --stats");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto scene = kernels::decode_glb(read_bytes(dir / "c.glb"));
  ASSERT_TRUE(scene.ok()) << scene.error().message;
  std::size_t cave_triangles = 0;
  for (const auto& m : scene.value().meshes)
    if (m.name == "cave") cave_triangles += m.mesh.triangle_count();
  // 10 points x 16 subdivisions = 145 samples; 8 around: two walls and two annular caps.
  EXPECT_EQ(cave_triangles, std::size_t{2 * 144 * 8 * 2 + 2 * 8 * 2});
  std::filesystem::remove_all(dir);
}

TEST(Cli, BadSetIsExit2WithTheParamNamedAndNoFile) {
  const auto dir = tests::scratch_dir("badset");
  const auto out = dir / "c.glb";
  for (const char* set : {"sweep.inner_radius=400", "sweep.resolution=nan", "sweep.radius=3", "ghost.x=1",
                          "noequals", "noise.seed=-1"}) {
    const auto r = tests::run_grotto("eval graphs/paper-default.json -o '" + out.string() + "' --set " + set);
    EXPECT_EQ(r.exit_code, 2) << set;
    EXPECT_NE(r.err.find("error:"), std::string::npos) << set;
    EXPECT_FALSE(std::filesystem::exists(out)) << set;
  }
  const auto r = tests::run_grotto("eval graphs/paper-default.json -o '" + out.string() + "' --set sweep.inner_radius=400");
  EXPECT_NE(r.err.find("node \"sweep\", param \"inner_radius\""), std::string::npos) << r.err;
  std::filesystem::remove_all(dir);
}

TEST(Cli, ResourceBudgetIsRefusedWithExit2) {
  const auto dir = tests::scratch_dir("budget");
  const auto out = dir / "c.glb";
  const auto r = tests::run_grotto("eval graphs/long-cave-128.json -o '" + out.string() +
                                   "' --set spline.subdivisions=1024 --set sweep.resolution=1024");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("node \"sweep\", param \"resolution\""), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  std::filesystem::remove_all(dir);
}

TEST(Cli, UnwritableOutputIsExit1AndLeavesNothing) {
  const auto r = tests::run_grotto("eval graphs/paper-default.json -o /proc/grotto-cannot/c.glb");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("cannot write"), std::string::npos) << r.err;
}

TEST(Cli, ValidateAcceptsEveryShippedGraph) {
  for (const char* g : {"graphs/paper-default.json", "graphs/paper-table2.json", "graphs/long-cave-128.json"}) {
    const auto r = tests::run_grotto(std::string("validate ") + g);
    EXPECT_EQ(r.exit_code, 0) << g << ": " << r.err;
    EXPECT_NE(r.out.find("ok:"), std::string::npos);
  }
}

TEST(Cli, NodesListsEveryTypeWithPortsAndParams) {
  const auto text = tests::run_grotto("nodes");
  ASSERT_EQ(text.exit_code, 0);
  EXPECT_NE(text.out.find("Sweep"), std::string::npos);
  EXPECT_NE(text.out.find("inner_radius"), std::string::npos);
  const auto j = tests::run_grotto("nodes --json");
  ASSERT_EQ(j.exit_code, 0);
  const json listing = json::parse(j.out);
  EXPECT_EQ(listing["nodes"].size(), nodes::builtin_registry().nodes().size());
  EXPECT_GE(listing["nodes"].size(), 8u);  // the pipeline, the assets, Scatter, LoadMesh
}

TEST(Cli, UsageErrorsAreExit2) {
  EXPECT_EQ(tests::run_grotto("").exit_code, 2);
  EXPECT_EQ(tests::run_grotto("frobnicate").exit_code, 2);
  EXPECT_EQ(tests::run_grotto("eval graphs/paper-default.json").exit_code, 2);  // no -o
  EXPECT_EQ(tests::run_grotto("eval missing.json -o x.glb").exit_code, 2);
  EXPECT_EQ(tests::run_grotto("--version").exit_code, 0);
}

TEST(Cli, TightBendWarningShowsInStatsAndSurvivesTheDiskCache) {
  // Issue 11's hairpin: self-crossing.json with point 3 moved to z = 0. Sweep eases the inside
  // of the bend and says so; a second run with another noise seed loads Sweep from the disk
  // cache and says it again.
  const auto dir = tests::scratch_dir("bend_warning");
  json g = json::parse(tests::read_text(tests::source_dir() + "/graphs/self-crossing.json"));
  g["nodes"]["spline"]["params"]["points"][3]["position"] = {3300.0, 200.0, 0.0};
  const auto graph = dir / "hairpin.json";
  {
    std::ofstream f(graph);
    f << g.dump(2);
  }
  const std::string args = "eval '" + graph.string() + "' -o '" + (dir / "c.glb").string() +
                           "' --stats --cache '" + (dir / "cache").string() + "'";
  for (int run = 0; run < 2; ++run) {
    const auto r = tests::run_grotto(args + (run == 1 ? " --set noise.seed=1" : ""));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const json stats = json::parse(r.out);
    const json* sweep = nullptr;
    for (const auto& n : stats["nodes"])
      if (n["id"] == "sweep") sweep = &n;
    ASSERT_NE(sweep, nullptr);
    EXPECT_EQ((*sweep)["cache_hit"].get<bool>(), run == 1);
    ASSERT_TRUE(sweep->contains("warnings")) << sweep->dump();
    EXPECT_NE((*sweep)["warnings"][0].get<std::string>().find("tighter than the tube"),
              std::string::npos);
  }
  std::filesystem::remove_all(dir);
}
