#include <gtest/gtest.h>

#include <cmath>

#include "nodes/kernels/types.hpp"
#include "tests/nodes/node_test_util.hpp"

using namespace grotto;

namespace {

std::string spline_graph(const std::string& params) {
  return R"({"format": "grotto-graph", "version": 1, "nodes": {"s": {"type": "Spline", "params": )" +
         params + "}}}";
}

graph::Error eval_error(const std::string& params) {
  auto loaded = graph::load_graph(spline_graph(params), nodes::builtin_registry());
  if (!loaded) return loaded.error();
  if (auto s = loaded.value().validate(); !s) return s.error();
  graph::Cache cache;
  auto r = graph::evaluate(loaded.value(), cache);
  return r.ok() ? graph::Error{} : r.nodes.front().error;
}

}  // namespace

TEST(SplineNode, DeclarationDefaultsEvaluate) {
  auto g = tests::load_or_die(spline_graph("{}"));
  graph::Cache cache;
  auto r = graph::evaluate(g, cache);
  ASSERT_TRUE(r.ok()) << r.nodes.front().error.to_string();
  const auto* c = tests::output_of<kernels::Curve>(r, g, "s", "curve");
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->positions.size(), 3u * 16u + 1u);  // 4 default points, 16 subdivisions
}

TEST(SplineNode, SamplesInterpolateTheControlPoints) {
  auto g = tests::load_or_die(spline_graph(tests::kThreePoints));
  graph::Cache cache;
  auto r = graph::evaluate(g, cache);
  ASSERT_TRUE(r.ok());
  const auto* c = tests::output_of<kernels::Curve>(r, g, "s", "curve");
  ASSERT_EQ(c->positions.size(), 17u);
  EXPECT_NEAR(glm::length(c->positions[8] - glm::vec3(1000, 0, 0)), 0.0f, 1e-3f);
  EXPECT_NEAR(glm::length(c->positions[16] - glm::vec3(2000, 500, 800)), 0.0f, 1e-3f);
  for (std::size_t i = 1; i < c->arc_lengths.size(); ++i) EXPECT_GT(c->arc_lengths[i], c->arc_lengths[i - 1]);
}

TEST(SplineNode, ConsecutiveDuplicatePointsNameTheParam) {
  const auto e = eval_error(R"({"points": [{"position": [0,0,0]}, {"position": [0,0,0]}, {"position": [9,0,0]}]})");
  EXPECT_EQ(e.node, "s");
  EXPECT_EQ(e.param, "points");
  EXPECT_TRUE(e.is_bad_input);
}

TEST(SplineNode, ZeroLengthTangentNamesTheParam) {
  const auto e = eval_error(R"({"points": [{"position": [0,0,0], "tangent": [0,0,0]}, {"position": [500,0,0]}]})");
  EXPECT_EQ(e.param, "points");
  EXPECT_NE(e.message.find("tangent"), std::string::npos) << e.message;
}

TEST(SplineNode, FewerThanTwoPointsIsRejectedAtLoad) {
  const auto e = eval_error(R"({"points": [{"position": [0,0,0]}]})");
  EXPECT_EQ(e.param, "points");
  EXPECT_NE(e.message.find("at least 2"), std::string::npos) << e.message;
}

TEST(SplineNode, TooManySubdivisionsAreRefused) {
  const auto e = eval_error(R"({"subdivisions": 100000})");
  EXPECT_EQ(e.param, "subdivisions");
}
