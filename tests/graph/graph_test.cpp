#include "graph/graph.hpp"

#include <gtest/gtest.h>

#include "tests/graph/test_nodes.hpp"

using namespace grotto;

namespace {

using tests::wire;

class GraphTest : public ::testing::Test {
 protected:
  tests::ExecCounter counter;
  graph::Registry registry = tests::make_test_registry(counter);
  graph::Graph g{registry};
};

}  // namespace

TEST_F(GraphTest, TestDeclarationsAreValid) {
  for (const auto* d : registry.nodes()) EXPECT_TRUE(graph::declaration_problems(*d, registry).empty()) << d->type_id;
}

TEST_F(GraphTest, DeclarationProblemsAreFound) {
  graph::NodeDecl bad = *registry.find_node("Const");
  bad.type_id = "bad_name";
  bad.params.push_back(graph::float_param("Value", 5, 0, 1, "", ""));
  const auto problems = graph::declaration_problems(bad, registry);
  EXPECT_GE(problems.size(), 3u);  // type id, param name, default out of range, missing doc
}

// Issue 12: a soft range (the editor's slider) lies inside the hard limits, on numbers only.
TEST_F(GraphTest, SoftRangesAreCheckedAgainstTheHardLimits) {
  graph::NodeDecl decl = *registry.find_node("Const");
  ASSERT_TRUE(graph::declaration_problems(decl, registry).empty());
  decl.params.push_back(
      graph::float_param("inside", 5, 0, 100, "cm", "doc").with_soft_range(0, 20));
  EXPECT_TRUE(graph::declaration_problems(decl, registry).empty());
  decl.params.push_back(
      graph::float_param("outside", 5, 0, 100, "cm", "doc").with_soft_range(-1, 20));
  decl.params.push_back(
      graph::float_param("empty", 5, 0, 100, "cm", "doc").with_soft_range(20, 20));
  decl.params.push_back(graph::bool_param("flag", true, "doc").with_soft_range(0, 1));
  const auto problems = graph::declaration_problems(decl, registry);
  ASSERT_EQ(problems.size(), 3u);
  EXPECT_NE(problems[0].find("param \"outside\": soft range is outside min..max"),
            std::string::npos)
      << problems[0];
  EXPECT_NE(problems[1].find("param \"empty\": soft range needs"), std::string::npos)
      << problems[1];
  EXPECT_NE(problems[2].find("param \"flag\": a soft range on a param that is not a number"),
            std::string::npos)
      << problems[2];
}

TEST_F(GraphTest, UnknownNodeTypeIsRejectedWithKnownTypes) {
  auto s = g.add_node("n", "Nope");
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().node, "n");
  EXPECT_NE(s.error().message.find("Const"), std::string::npos);
}

TEST_F(GraphTest, InvalidAndDuplicateIdsAreRejected) {
  EXPECT_FALSE(g.add_node("has.dot", "Const"));
  EXPECT_FALSE(g.add_node("", "Const"));
  EXPECT_FALSE(g.add_node(std::string(65, 'a'), "Const"));
  ASSERT_TRUE(g.add_node("a", "Const"));
  EXPECT_FALSE(g.add_node("a", "Const"));
}

TEST_F(GraphTest, DefaultsAreFilledIn) {
  ASSERT_TRUE(g.add_node("a", "Const"));
  EXPECT_EQ(std::get<double>(g.find_node("a")->params.at("value")), 1.0);
}

TEST_F(GraphTest, TypeMismatchIsRejectedWhenLinking) {
  ASSERT_TRUE(g.add_node("c", "Const"));
  ASSERT_TRUE(g.add_node("l", "Label"));
  auto s = g.connect(wire("c.out", "l.text"));
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().node, "l");
  EXPECT_EQ(s.error().port, "text");
  EXPECT_NE(s.error().message.find("expects Text"), std::string::npos);
}

TEST_F(GraphTest, DirectionAndUnknownPortsAreRejected) {
  ASSERT_TRUE(g.add_node("c", "Const"));
  ASSERT_TRUE(g.add_node("a", "Add"));
  EXPECT_FALSE(g.connect(wire("a.a", "c.out")));
  EXPECT_FALSE(g.connect(wire("c.nope", "a.a")));
  EXPECT_FALSE(g.connect(wire("c.out", "a.nope")));
  EXPECT_FALSE(g.connect(wire("ghost.out", "a.a")));
}

TEST_F(GraphTest, CycleIsRejectedNamingTheNodes) {
  for (const char* id : {"x", "y", "z"}) ASSERT_TRUE(g.add_node(id, "Add"));
  ASSERT_TRUE(g.connect(wire("x.out", "y.a")));
  ASSERT_TRUE(g.connect(wire("y.out", "z.a")));
  auto s = g.connect(wire("z.out", "x.a"));
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("cycle: x -> y -> z -> x"), std::string::npos) << s.error().message;
  EXPECT_FALSE(g.connect(wire("x.out", "x.b")));
}

TEST_F(GraphTest, SingleInputTakesOneLinkMultiTakesMany) {
  for (const char* id : {"c1", "c2"}) ASSERT_TRUE(g.add_node(id, "Const"));
  ASSERT_TRUE(g.add_node("a", "Add"));
  ASSERT_TRUE(g.connect(wire("c1.out", "a.a")));
  auto s = g.connect(wire("c2.out", "a.a"));
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("already connected to c1.out"), std::string::npos);
  EXPECT_TRUE(g.connect(wire("c1.out", "a.many")));
  EXPECT_TRUE(g.connect(wire("c2.out", "a.many")));
  EXPECT_FALSE(g.connect(wire("c2.out", "a.many")));  // duplicate
}

TEST_F(GraphTest, RemoveNodeRemovesItsLinks) {
  ASSERT_TRUE(g.add_node("c", "Const"));
  ASSERT_TRUE(g.add_node("a", "Add"));
  ASSERT_TRUE(g.connect(wire("c.out", "a.a")));
  ASSERT_TRUE(g.remove_node("c"));
  EXPECT_TRUE(g.links().empty());
}

TEST_F(GraphTest, TopologicalOrderPutsSourcesFirstAndIsStable) {
  for (const char* id : {"z_sum", "b_const", "a_const"}) ASSERT_TRUE(g.add_node(id, id[2] == 'c' ? "Const" : "Add"));
  ASSERT_TRUE(g.connect(wire("b_const.out", "z_sum.a")));
  ASSERT_TRUE(g.connect(wire("a_const.out", "z_sum.b")));
  EXPECT_EQ(g.topological_order(), (std::vector<std::string>{"a_const", "b_const", "z_sum"}));
  EXPECT_EQ(g.upstream_closure({"b_const"}), (std::vector<std::string>{"b_const"}));
}

TEST_F(GraphTest, ValidateReportsMissingRequiredInputAndCrossParamRule) {
  ASSERT_TRUE(g.add_node("a", "Add"));
  auto s = g.validate();
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().port, "a");
  ASSERT_TRUE(g.add_node("c", "Const"));
  ASSERT_TRUE(g.connect(wire("c.out", "a.a")));
  EXPECT_TRUE(g.validate());
  ASSERT_TRUE(g.set_param("a", "limit", 1.0));
  ASSERT_TRUE(g.set_param("a", "bias", 5.0));
  s = g.validate();
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().to_string(), "node \"a\", param \"bias\": must not exceed limit");
}

TEST_F(GraphTest, SetParamChecksRangeAndNamesParam) {
  ASSERT_TRUE(g.add_node("c", "Const"));
  auto s = g.set_param("c", "value", -5000.0);
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().to_string(), "node \"c\", param \"value\": -5000 is below min -1000");
  EXPECT_FALSE(g.set_param("c", "nope", 1.0));
  EXPECT_FALSE(g.set_param("c", "value", std::string("text")));
  EXPECT_TRUE(g.set_param("c", "value", std::int64_t{3}));  // ints are accepted for floats
  EXPECT_EQ(std::get<double>(g.find_node("c")->params.at("value")), 3.0);
}
