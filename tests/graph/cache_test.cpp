#include "graph/cache.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <mutex>
#include <set>
#include <thread>

#include <tbb/info.h>
#include <tbb/parallel_for.h>

#include "graph/evaluator.hpp"
#include "tests/graph/test_nodes.hpp"

using namespace grotto;

namespace {

using tests::wire;

double value_of(const graph::EvalResult& r, const graph::Graph& g, const std::string& node) {
  const graph::Value v = r.output(node, "out", g);
  return v ? *static_cast<const double*>(v.data.get()) : -1e300;
}

// c1 --> s1 --> s2 ; c2 --> s1.b ; c3 --> s3 (an independent branch)
class EvaluatorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const char* id : {"c1", "c2", "c3"}) ASSERT_TRUE(g.add_node(id, "Const"));
    for (const char* id : {"s1", "s2", "s3"}) ASSERT_TRUE(g.add_node(id, "Add"));
    ASSERT_TRUE(g.connect(wire("c1.out", "s1.a")));
    ASSERT_TRUE(g.connect(wire("c2.out", "s1.b")));
    ASSERT_TRUE(g.connect(wire("s1.out", "s2.a")));
    ASSERT_TRUE(g.connect(wire("c3.out", "s3.a")));
    ASSERT_TRUE(g.set_param("c1", "value", 10.0));
    ASSERT_TRUE(g.set_param("c3", "value", 3.0));
  }
  tests::ExecCounter counter;
  graph::Registry registry = tests::make_test_registry(counter);
  graph::Graph g{registry};
  graph::Cache cache;
};

}  // namespace

TEST_F(EvaluatorTest, EvaluatesEveryNodeOnce) {
  auto r = graph::evaluate(g, cache);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(value_of(r, g, "s2"), 11.0);
  EXPECT_EQ(counter.runs["Const"], 3);
  EXPECT_EQ(counter.runs["Add"], 3);
}

TEST_F(EvaluatorTest, UnchangedGraphIsAllCacheHits) {
  graph::evaluate(g, cache);
  counter.runs.clear();
  auto r = graph::evaluate(g, cache);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(counter.runs["Const"] + counter.runs["Add"], 0);
  // The sinks come from the cache; what feeds them is not even loaded.
  EXPECT_EQ(r.report("s2")->status, graph::NodeStatus::kCached);
  EXPECT_EQ(r.report("s3")->status, graph::NodeStatus::kCached);
  for (const char* id : {"c1", "c2", "c3", "s1"})
    EXPECT_EQ(r.report(id)->status, graph::NodeStatus::kNotNeeded) << id;
  EXPECT_EQ(value_of(r, g, "s2"), 11.0);
}

TEST_F(EvaluatorTest, IdenticalNodesShareOneCacheEntry) {
  // Two Const(1) nodes: content-addressed keys make them one entry.
  ASSERT_TRUE(g.set_param("c3", "value", 1.0));
  const auto keys = graph::cache_keys(g);
  EXPECT_EQ(keys.at("c2"), keys.at("c3"));
  EXPECT_NE(keys.at("c1"), keys.at("c2"));
}

TEST_F(EvaluatorTest, ChangingOneParamRerunsOnlyThatNodeAndDependents) {
  graph::evaluate(g, cache);
  counter.runs.clear();
  ASSERT_TRUE(g.set_param("c2", "value", 5.0));
  auto r = graph::evaluate(g, cache);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(counter.runs["Const"], 1);  // c2 only
  EXPECT_EQ(counter.runs["Add"], 2);    // s1 and s2; s3 is independent
  EXPECT_EQ(r.report("c1")->status, graph::NodeStatus::kCached);  // s1 re-ran and needed it
  EXPECT_EQ(r.report("s3")->status, graph::NodeStatus::kCached);
  EXPECT_EQ(r.report("c3")->status, graph::NodeStatus::kNotNeeded);
  EXPECT_EQ(value_of(r, g, "s2"), 15.0);
}

TEST_F(EvaluatorTest, RevertingAParamHitsTheEarlierEntry) {
  graph::evaluate(g, cache);
  ASSERT_TRUE(g.set_param("c2", "value", 5.0));
  graph::evaluate(g, cache);
  counter.runs.clear();
  ASSERT_TRUE(g.set_param("c2", "value", 1.0));  // back to the default: like an undo
  auto r = graph::evaluate(g, cache);
  EXPECT_EQ(counter.runs["Const"] + counter.runs["Add"], 0);
  EXPECT_EQ(value_of(r, g, "s2"), 11.0);
}

TEST_F(EvaluatorTest, MovingANodeDoesNotInvalidateItsCache) {
  const auto before = graph::cache_keys(g);
  ASSERT_TRUE(g.set_ui("s1", graph::NodeUi{300, 200}));
  EXPECT_EQ(graph::cache_keys(g), before);
}

TEST_F(EvaluatorTest, RelinkingChangesTheKey) {
  ASSERT_TRUE(g.set_param("c3", "value", 7.0));
  const auto before = graph::cache_keys(g);
  ASSERT_TRUE(g.disconnect(wire("c2.out", "s1.b")));
  ASSERT_TRUE(g.connect(wire("c3.out", "s1.b")));
  const auto after = graph::cache_keys(g);
  EXPECT_NE(after.at("s1"), before.at("s1"));
  EXPECT_NE(after.at("s2"), before.at("s2"));
  EXPECT_EQ(after.at("c1"), before.at("c1"));
}

TEST_F(EvaluatorTest, FailureIsRecordedOnItsNodeAndIndependentBranchesFinish) {
  ASSERT_TRUE(g.set_param("c2", "fail", true));
  auto r = graph::evaluate(g, cache);
  EXPECT_FALSE(r.ok());
  EXPECT_FALSE(r.has_bad_input());
  EXPECT_EQ(r.report("c2")->status, graph::NodeStatus::kFailed);
  EXPECT_EQ(r.report("c2")->error.to_string(), "node \"c2\": asked to fail");
  EXPECT_EQ(r.report("s1")->status, graph::NodeStatus::kUpstreamFailed);
  EXPECT_EQ(r.report("s2")->status, graph::NodeStatus::kUpstreamFailed);
  EXPECT_EQ(r.report("s3")->status, graph::NodeStatus::kComputed);
  EXPECT_EQ(value_of(r, g, "s3"), 3.0);
}

TEST_F(EvaluatorTest, FailuresAreNotCached) {
  ASSERT_TRUE(g.set_param("c2", "fail", true));
  graph::evaluate(g, cache);
  counter.runs.clear();
  graph::evaluate(g, cache);
  EXPECT_EQ(counter.runs["Const"], 1);
}

TEST_F(EvaluatorTest, ExceptionInANodeBecomesAnErrorOnThatNode) {
  ASSERT_TRUE(g.set_param("c3", "throws", true));
  auto r = graph::evaluate(g, cache);
  EXPECT_EQ(r.report("c3")->status, graph::NodeStatus::kFailed);
  EXPECT_NE(r.report("c3")->error.message.find("boom"), std::string::npos);
  EXPECT_EQ(r.report("s2")->status, graph::NodeStatus::kComputed);
}

TEST_F(EvaluatorTest, CrossParamRuleFailsAsBadInputBeforeExecuting) {
  ASSERT_TRUE(g.set_param("s3", "limit", 1.0));
  ASSERT_TRUE(g.set_param("s3", "bias", 2.0));
  auto r = graph::evaluate(g, cache);
  EXPECT_TRUE(r.has_bad_input());
  EXPECT_EQ(r.report("s3")->error.param, "bias");
  EXPECT_EQ(counter.runs["Add"], 2);
}

TEST_F(EvaluatorTest, TargetsEvaluateOnlyWhatFeedsThem) {
  graph::EvalOptions options;
  options.targets = {"s3"};
  auto r = graph::evaluate(g, cache, options);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.nodes.size(), 2u);
  EXPECT_EQ(counter.runs["Const"], 1);
}

// The editor's case (paper-default: the viewport shows Noise's mesh, which also feeds Scatter):
// a target that feeds another target must have its output in the result even when the one it
// feeds is a cache hit. Returning to a state evaluated before used to leave s1 "not needed".
TEST_F(EvaluatorTest, EveryTargetHasItsOutputWhenWhatItFeedsIsCached) {
  graph::EvalOptions options;
  options.targets = {"s1", "s2"};
  ASSERT_TRUE(graph::evaluate(g, cache, options).ok());
  ASSERT_TRUE(g.set_param("c1", "value", 20.0));
  ASSERT_TRUE(graph::evaluate(g, cache, options).ok());
  ASSERT_TRUE(g.set_param("c1", "value", 10.0));
  counter.runs.clear();
  auto r = graph::evaluate(g, cache, options);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(counter.runs["Const"] + counter.runs["Add"], 0);
  EXPECT_EQ(r.report("s2")->status, graph::NodeStatus::kCached);
  EXPECT_EQ(r.report("s1")->status, graph::NodeStatus::kCached);
  EXPECT_EQ(value_of(r, g, "s1"), 11.0);
  EXPECT_EQ(value_of(r, g, "s2"), 11.0);
}

TEST_F(EvaluatorTest, MissingRequiredInputIsAnErrorNamingThePort) {
  ASSERT_TRUE(g.add_node("lonely", "Add"));
  auto r = graph::evaluate(g, cache);
  EXPECT_EQ(r.report("lonely")->status, graph::NodeStatus::kFailed);
  EXPECT_EQ(r.report("lonely")->error.port, "a");
  EXPECT_TRUE(r.has_bad_input());
}

TEST_F(EvaluatorTest, MultiInputSumsInLinkOrder) {
  ASSERT_TRUE(g.connect(wire("c1.out", "s3.many")));
  ASSERT_TRUE(g.connect(wire("c2.out", "s3.many")));
  auto r = graph::evaluate(g, cache);
  EXPECT_EQ(value_of(r, g, "s3"), 3.0 + 10.0 + 1.0);
}

TEST_F(EvaluatorTest, DiamondRunsTheSharedNodeOnce) {
  // s1 feeds d over two paths: d = s1 + (s1 + 1); with parallel inputs s1 must still run once.
  ASSERT_TRUE(g.add_node("t", "Add"));
  ASSERT_TRUE(g.set_param("t", "bias", 1.0));  // else t and s2 are the same content: one entry
  ASSERT_TRUE(g.add_node("d", "Add"));
  ASSERT_TRUE(g.connect(wire("s1.out", "t.a")));
  ASSERT_TRUE(g.connect(wire("s1.out", "d.a")));
  ASSERT_TRUE(g.connect(wire("t.out", "d.b")));
  auto r = graph::evaluate(g, cache);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(value_of(r, g, "d"), 23.0);
  EXPECT_EQ(counter.runs["Add"], 5);  // s1, s2, s3, t, d
}

TEST_F(EvaluatorTest, ReleasingReadOutputsKeepsOnlyTheTargetsAndWaitsForEveryReader) {
  // The diamond again, d the target: s1 is read by t and by d, so it must outlive t.
  ASSERT_TRUE(g.add_node("t", "Add"));
  ASSERT_TRUE(g.set_param("t", "bias", 1.0));
  ASSERT_TRUE(g.add_node("d", "Add"));
  ASSERT_TRUE(g.connect(wire("s1.out", "t.a")));
  ASSERT_TRUE(g.connect(wire("s1.out", "d.a")));
  ASSERT_TRUE(g.connect(wire("t.out", "d.b")));
  for (const bool is_parallel : {true, false}) {
    graph::Cache fresh;
    graph::EvalOptions options;
    options.targets = {"d"};
    options.is_parallel = is_parallel;
    options.is_releasing_read_outputs = true;
    auto r = graph::evaluate(g, fresh, options);
    ASSERT_TRUE(r.ok()) << "parallel " << is_parallel;
    EXPECT_EQ(value_of(r, g, "d"), 23.0);
    EXPECT_EQ(r.outputs.size(), 1u);  // c1, c2, s1 and t were dropped once read
    EXPECT_EQ(r.outputs.count("d"), 1u);
    EXPECT_EQ(fresh.stats().entries, 1u);
  }
  // Without it, every node's outputs stay (the editor's case).
  graph::EvalOptions keep;
  keep.targets = {"d"};
  auto r = graph::evaluate(g, cache, keep);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.outputs.size(), 5u);  // c1 c2 s1 t d
  EXPECT_EQ(cache.stats().entries, 5u);
}

TEST(EvaluatorThreads, ANodeWaitedForByTwoOthersGetsEveryCoreForItsLoops) {
  // spread feeds s1 and s2, which feed join: join's two inputs start at once, both need spread,
  // and the one that waits must help with spread's parallel loop rather than block (with
  // std::call_once it blocked, and the Boolean ran on one core while Scatter waited for it).
  if (tbb::info::default_concurrency() < 2) GTEST_SKIP() << "needs two cores; CI has two";
  tests::ExecCounter counter;
  graph::Registry registry = tests::make_test_registry(counter);
  std::mutex lock;
  std::set<std::thread::id> threads;
  graph::NodeDecl spread;
  spread.type_id = "Spread";
  spread.category = "Test";
  spread.doc = "passes a through after a parallel loop of short sleeps";
  spread.inputs = {{"a", "Number", true, false, "the value"}};
  spread.outputs = {{"out", "Number", true, false, "the value"}};
  spread.execute = [&](graph::ExecContext& ctx) {
    tbb::parallel_for(0, 64, [&](int) {
      std::this_thread::sleep_for(std::chrono::milliseconds(3));
      std::lock_guard<std::mutex> guard(lock);
      threads.insert(std::this_thread::get_id());
    });
    ctx.set_output("out", ctx.input("a").data);
  };
  registry.add_node(spread);
  graph::Graph g{registry};
  ASSERT_TRUE(g.add_node("c", "Const"));
  ASSERT_TRUE(g.add_node("spread", "Spread"));
  for (const char* id : {"s1", "s2", "join"}) ASSERT_TRUE(g.add_node(id, "Add"));
  ASSERT_TRUE(g.set_param("s2", "bias", 1.0));  // else s1 and s2 are one cache entry
  ASSERT_TRUE(g.connect(wire("c.out", "spread.a")));
  ASSERT_TRUE(g.connect(wire("spread.out", "s1.a")));
  ASSERT_TRUE(g.connect(wire("spread.out", "s2.a")));
  ASSERT_TRUE(g.connect(wire("s1.out", "join.a")));
  ASSERT_TRUE(g.connect(wire("s2.out", "join.b")));
  graph::Cache cache;
  auto r = graph::evaluate(g, cache);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(value_of(r, g, "join"), 3.0);  // 1 + (1 + 1)
  EXPECT_GE(threads.size(), 2u);
}

TEST_F(EvaluatorTest, SerialAndParallelGiveTheSameResults) {
  graph::EvalOptions serial;
  serial.is_parallel = false;
  graph::Cache other;
  auto a = graph::evaluate(g, cache);
  auto b = graph::evaluate(g, other, serial);
  ASSERT_TRUE(a.ok());
  ASSERT_TRUE(b.ok());
  // value_of reads a missing output as -1e300 on both sides; each output must exist first.
  for (const char* id : {"s1", "s2", "s3"}) {
    ASSERT_TRUE(a.output(id, "out", g)) << id << ": no output from the parallel evaluation";
    ASSERT_TRUE(b.output(id, "out", g)) << id << ": no output from the serial evaluation";
    EXPECT_EQ(value_of(a, g, id), value_of(b, g, id)) << id;
  }
  EXPECT_EQ(value_of(b, g, "s1"), 11.0);
  EXPECT_EQ(value_of(b, g, "s2"), 11.0);
  EXPECT_EQ(value_of(b, g, "s3"), 3.0);
}

TEST_F(EvaluatorTest, CancelledEvaluationRunsNothing) {
  std::atomic<bool> cancel{true};
  graph::EvalOptions options;
  options.cancel = &cancel;
  auto r = graph::evaluate(g, cache, options);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(counter.runs["Const"] + counter.runs["Add"], 0);
  EXPECT_EQ(r.report("s2")->status, graph::NodeStatus::kCancelled);
  EXPECT_EQ(r.report("s3")->status, graph::NodeStatus::kCancelled);
}

TEST(Cache, EvictsLeastRecentlyUsedBeyondItsBudget) {
  graph::Cache cache(100);
  auto entry = [](std::size_t bytes) {
    auto e = std::make_shared<graph::CachedOutputs>();
    e->byte_size = bytes;
    return e;
  };
  cache.insert({0, 1}, entry(40));
  cache.insert({0, 2}, entry(40));
  ASSERT_TRUE(cache.find({0, 1}));  // 1 is now more recent than 2
  cache.insert({0, 3}, entry(40));  // over budget: 2 goes
  EXPECT_TRUE(cache.find({0, 1}));
  EXPECT_FALSE(cache.find({0, 2}));
  EXPECT_TRUE(cache.find({0, 3}));
  EXPECT_EQ(cache.stats().entries, 2u);
  EXPECT_EQ(cache.stats().bytes, 80u);
  EXPECT_EQ(cache.stats().misses, 1u);
}

TEST(Hash, DiffersForSplitStringsAndIsStable) {
  graph::Hasher a, b;
  a.add("ab").add("c");
  b.add("a").add("bc");
  EXPECT_NE(a.digest(), b.digest());
  graph::Hasher c;
  c.add("grotto").add(std::uint64_t{42});
  // A fixed value: keys of a future on-disk cache must not change between runs or builds.
  EXPECT_EQ(c.digest().hex(), "748e45f6a445250bff41bbdf8d0bbe5b");
}
