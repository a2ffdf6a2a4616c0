#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "graph/compose.hpp"
#include "nodes/kernels/boolean.hpp"
#include "tests/common/mesh_checks.hpp"
#include "tests/nodes/node_test_util.hpp"

using namespace grotto;

namespace {

// Flattened (graph/compose.hpp): branching's passages are Subgraphs, "passage_main/spline"...
graph::Graph load_shipped(const std::string& name) {
  auto g = graph::load_graph_file(tests::source_dir() + "/graphs/" + name, nodes::builtin_registry());
  if (!g) ADD_FAILURE() << g.error().to_string();
  auto flat = g ? graph::flatten(g.value()) : graph::Expected<graph::Graph>(g.error());
  return flat ? std::move(flat).value() : graph::Graph(nodes::builtin_registry());
}

void expect_carved_cave(const kernels::Mesh& m) {
  const auto d = kernels::diagnose_mesh(m);
  EXPECT_TRUE(d.is_closed);
  EXPECT_TRUE(d.is_valid);
  EXPECT_FALSE(d.has_self_intersections);
  EXPECT_TRUE(d.is_outward_oriented);
  EXPECT_EQ(d.degenerate_face_count, 0u);
  EXPECT_EQ(d.component_count, 1u);
  EXPECT_TRUE(tests::is_closed_manifold(m));
  EXPECT_EQ(m.uvs.size(), m.positions.size());
  EXPECT_EQ(m.normals.size(), m.positions.size());
}

// Walking the passage: every sample of the curve is in the passage (outside the carved solid)
// and the step to the next sample meets no wall.
void expect_walkable(const kernels::Mesh& cave, const kernels::Curve& curve, const std::string& name) {
  std::vector<glm::dvec3> points, segments;
  for (std::size_t i = 0; i < curve.positions.size(); ++i) {
    points.emplace_back(curve.positions[i]);
    if (i + 1 < curve.positions.size()) {
      segments.emplace_back(curve.positions[i]);
      segments.emplace_back(curve.positions[i + 1]);
    }
  }
  const auto sides = kernels::classify_points(cave, points);
  for (std::size_t i = 0; i < sides.size(); ++i) EXPECT_EQ(sides[i], -1) << name << " sample " << i;
  const auto hits = kernels::segments_hit_surface(cave, segments);
  for (std::size_t i = 0; i < hits.size(); ++i) EXPECT_FALSE(hits[i]) << name << " step " << i;
}

graph::EvalOptions targets(std::vector<std::string> ids) {
  graph::EvalOptions options;
  options.targets = std::move(ids);
  return options;
}

// A small Spline -> Sweep -> Noise -> Boolean -> ExportGltf pipeline (a few hundred triangles).
graph::Graph small_carved_graph(const char* cut_port = "tunnel") {
  auto g = tests::load_or_die(tests::pipeline_json(tests::kThreePoints, R"({"resolution": 8})"));
  EXPECT_TRUE(g.add_node("boolean", "Boolean"));
  EXPECT_TRUE(g.disconnect(graph::Link{{"noise", "mesh"}, {"export", "mesh"}}));
  EXPECT_TRUE(g.connect(graph::Link{{"noise", "mesh"}, {"boolean", "solid"}}));
  EXPECT_TRUE(g.connect(graph::Link{{"noise", cut_port}, {"boolean", "cut"}}));
  EXPECT_TRUE(g.connect(graph::Link{{"boolean", "mesh"}, {"export", "mesh"}}));
  return g;
}

}  // namespace

TEST(BooleanNode, DeclarationIsValidAndDefaultsToApplyingIntersections) {
  const auto& r = nodes::builtin_registry();
  const auto* d = r.find_node("Boolean");
  ASSERT_NE(d, nullptr);
  EXPECT_TRUE(graph::declaration_problems(*d, r).empty());
  EXPECT_EQ(std::get<bool>(d->find_param("enabled")->default_value), true);
  EXPECT_EQ(std::get<double>(d->find_param("min_fragment")->default_value), 1e4);
  ASSERT_NE(d->find_input("solid"), nullptr);
  ASSERT_NE(d->find_input("cut"), nullptr);
  // Round trip through the file format keeps every param.
  auto g = load_shipped("self-crossing.json");
  auto again = graph::load_graph(graph::save_graph(g), r);
  ASSERT_TRUE(again);
  EXPECT_EQ(graph::save_graph(again.value()), graph::save_graph(g));
}

TEST(BooleanNode, SelfCrossingGraphGivesOneWalkableCave) {
  auto g = load_shipped("self-crossing.json");
  graph::Cache cache;
  graph::EvalOptions options;
  options.targets = {"boolean", "spline"};
  auto r = graph::evaluate(g, cache, options);
  ASSERT_TRUE(r.ok()) << (r.report("boolean") ? r.report("boolean")->error.to_string() : "");
  const auto* cave = tests::output_of<kernels::Mesh>(r, g, "boolean", "mesh");
  const auto* curve = tests::output_of<kernels::Curve>(r, g, "spline", "curve");
  ASSERT_TRUE(cave && curve);
  expect_carved_cave(*cave);
  expect_walkable(*cave, *curve, "spline");
  // Without the Boolean, the crossing walls block the passage.
  const auto* tube = tests::output_of<kernels::Mesh>(r, g, "noise", "mesh");
  ASSERT_NE(tube, nullptr);
  std::vector<glm::dvec3> steps;
  for (std::size_t i = 0; i + 1 < curve->positions.size(); ++i) {
    steps.emplace_back(curve->positions[i]);
    steps.emplace_back(curve->positions[i + 1]);
  }
  std::size_t blocked = 0;
  for (bool hit : kernels::segments_hit_surface(*tube, steps)) blocked += hit ? 1 : 0;
  EXPECT_GT(blocked, 0u);
}

TEST(BooleanNode, BranchingGraphIsOneConnectedCave) {
  auto g = load_shipped("branching.json");
  graph::Cache cache;
  auto r = graph::evaluate(
      g, cache, targets({"boolean", "passage_main/spline", "passage_north/spline", "passage_south/spline"}));
  ASSERT_TRUE(r.ok()) << (r.report("boolean") ? r.report("boolean")->error.to_string() : "");
  const auto* cave = tests::output_of<kernels::Mesh>(r, g, "boolean", "mesh");
  ASSERT_NE(cave, nullptr);
  expect_carved_cave(*cave);
  const auto* main = tests::output_of<kernels::Curve>(r, g, "passage_main/spline", "curve");
  for (const char* name : {"passage_main/spline", "passage_north/spline", "passage_south/spline"}) {
    const auto* curve = tests::output_of<kernels::Curve>(r, g, name, "curve");
    ASSERT_NE(curve, nullptr);
    expect_walkable(*cave, *curve, name);
    // The junction: from the branch's first sample to the nearest main-passage sample.
    std::size_t nearest = 0;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < main->positions.size(); ++i) {
      const double d = glm::length(glm::dvec3(main->positions[i] - curve->positions.front()));
      if (d < best) best = d, nearest = i;
    }
    const auto hits = kernels::segments_hit_surface(
        *cave, {glm::dvec3(curve->positions.front()), glm::dvec3(main->positions[nearest])});
    EXPECT_FALSE(hits.front()) << name << " is not joined to the main passage";
  }
}

TEST(BooleanNode, DisabledPassesTheSolidThroughAndScatterStyleChangesDoNotRerunIt) {
  auto g = small_carved_graph();
  graph::Cache cache;
  graph::EvalOptions options;
  options.targets = {"boolean"};
  auto first = graph::evaluate(g, cache, options);
  ASSERT_TRUE(first.ok()) << first.report("boolean")->error.to_string();
  expect_carved_cave(*tests::output_of<kernels::Mesh>(first, g, "boolean", "mesh"));
  // A change downstream of the Boolean (here the export's mesh name) re-uses its output.
  ASSERT_TRUE(g.set_param("export", "mesh_name", std::string("other")));
  auto again = graph::evaluate(g, cache);
  ASSERT_TRUE(again.ok());
  EXPECT_NE(again.report("boolean")->status, graph::NodeStatus::kComputed);
  ASSERT_TRUE(g.set_param("boolean", "enabled", false));
  auto off = graph::evaluate(g, cache, options);
  ASSERT_TRUE(off.ok());
  EXPECT_EQ(off.output("boolean", "mesh", g).data, off.output("noise", "mesh", g).data);
}

TEST(BooleanNode, EmptyResultNamesTheNode) {
  // The tube minus itself leaves nothing: a clear failure, not an empty mesh.
  auto g = small_carved_graph("mesh");
  graph::Cache cache;
  auto r = graph::evaluate(g, cache, targets({"boolean"}));
  ASSERT_FALSE(r.ok());
  const std::string message = r.report("boolean")->error.to_string();
  EXPECT_NE(message.find("boolean"), std::string::npos) << message;
  EXPECT_NE(message.find("empty"), std::string::npos) << message;
}

TEST(BooleanNode, TooManyTrianglesNamesTheParam) {
  auto g = load_shipped("self-crossing.json");
  ASSERT_TRUE(g.set_param("boolean", "max_triangles", std::int64_t{1000}));
  graph::Cache cache;
  auto r = graph::evaluate(g, cache, targets({"boolean"}));
  ASSERT_FALSE(r.ok());
  const std::string message = r.report("boolean")->error.to_string();
  EXPECT_NE(message.find("max_triangles"), std::string::npos) << message;
}
