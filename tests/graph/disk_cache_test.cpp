#include "graph/disk_cache.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "graph/evaluator.hpp"
#include "tests/graph/test_nodes.hpp"

using namespace grotto;
namespace fs = std::filesystem;

namespace {

using tests::wire;

// c --> s (Add, bias 5): two nodes, two entries on disk.
class DiskCacheTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() / ("grotto_disk_cache_" + std::to_string(::getpid()) + "_" +
                                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    ASSERT_TRUE(g.add_node("c", "Const"));
    ASSERT_TRUE(g.add_node("s", "Add"));
    ASSERT_TRUE(g.connect(wire("c.out", "s.a")));
    ASSERT_TRUE(g.set_param("s", "bias", 5.0));
  }
  void TearDown() override { fs::remove_all(dir); }

  // A fresh process: a new memory cache over the same folder.
  graph::EvalResult run(std::shared_ptr<graph::DiskCache>* disk_out = nullptr,
                        std::uint64_t max_bytes = 1 << 20) {
    auto disk = graph::DiskCache::open(dir.string(), registry, max_bytes);
    EXPECT_TRUE(disk);
    graph::Cache cache;
    cache.attach_disk(disk.value());
    if (disk_out) *disk_out = disk.value();
    return graph::evaluate(g, cache);
  }
  double value(const graph::EvalResult& r) {
    return *static_cast<const double*>(r.output("s", "out", g).data.get());
  }
  std::vector<fs::path> entries() {
    std::vector<fs::path> out;
    for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return out;
  }

  fs::path dir;
  tests::ExecCounter counter;
  graph::Registry registry = tests::make_test_registry(counter);
  graph::Graph g{registry};
};

}  // namespace

TEST_F(DiskCacheTest, SecondRunOfAnUnchangedGraphRunsNothing) {
  EXPECT_EQ(value(run()), 6.0);
  EXPECT_EQ(counter.runs["Const"] + counter.runs["Add"], 2);
  EXPECT_EQ(entries().size(), 2u);
  counter.runs.clear();
  std::shared_ptr<graph::DiskCache> disk;
  auto r = run(&disk);
  EXPECT_EQ(value(r), 6.0);
  EXPECT_EQ(counter.runs["Const"] + counter.runs["Add"], 0);
  EXPECT_EQ(r.report("s")->status, graph::NodeStatus::kCached);
  EXPECT_EQ(r.report("c")->status, graph::NodeStatus::kNotNeeded);
  EXPECT_EQ(disk->stats().hits, 1u);
}

TEST_F(DiskCacheTest, CorruptedEntryIsDetectedAndRecomputed) {
  run();
  for (const auto& path : entries()) {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(-1, std::ios::end);  // flip the last payload byte
    char c;
    f.seekg(-1, std::ios::end);
    f.get(c);
    f.seekp(-1, std::ios::end);
    f.put(static_cast<char>(c ^ 0x5a));
  }
  counter.runs.clear();
  std::shared_ptr<graph::DiskCache> disk;
  auto r = run(&disk);
  EXPECT_EQ(value(r), 6.0);
  EXPECT_EQ(counter.runs["Add"], 1);
  EXPECT_EQ(counter.runs["Const"], 1);
  EXPECT_EQ(disk->stats().corrupt, 2u);
}

TEST_F(DiskCacheTest, TruncatedOrForeignEntryIsNeverTrusted) {
  run();
  const auto files = entries();
  fs::resize_file(files[0], fs::file_size(files[0]) / 2);
  std::ofstream(files[1], std::ios::binary | std::ios::trunc) << "not a cache entry";
  counter.runs.clear();
  std::shared_ptr<graph::DiskCache> disk;
  EXPECT_EQ(value(run(&disk)), 6.0);
  EXPECT_GE(disk->stats().corrupt, 1u);
  EXPECT_EQ(counter.runs["Add"], 1);
}

TEST_F(DiskCacheTest, FolderStaysWithinItsBoundByEvictingTheOldest) {
  const std::uint64_t entry = [&] {
    run();
    const auto size = fs::file_size(entries()[0]);
    fs::remove_all(dir);
    return size;
  }();
  for (int i = 0; i < 6; ++i) {
    ASSERT_TRUE(g.set_param("c", "value", static_cast<double>(i + 10)));
    run(nullptr, 3 * entry);
  }
  EXPECT_LE(entries().size(), 3u);
  // The newest result survived eviction.
  counter.runs.clear();
  EXPECT_EQ(value(run(nullptr, 3 * entry)), 15.0 + 5.0);
  EXPECT_EQ(counter.runs["Add"], 0);
}

TEST_F(DiskCacheTest, UnusableFolderIsAClearError) {
  auto disk = graph::DiskCache::open("/proc/grotto-no-cache-here", registry);
  ASSERT_FALSE(disk);
  EXPECT_NE(disk.error().message.find("cannot use cache folder"), std::string::npos);
}
