#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "nodes/kernels/gltf.hpp"
#include "tests/nodes/node_test_util.hpp"

using namespace grotto;

namespace {

// Spline -> Sweep -> Noise -> Navigation, whose navmesh ExportGltf writes beside the cave.
std::string navigation_json(const std::string& navigation_params = "{}") {
  return R"({"format": "grotto-graph", "version": 1, "nodes": {
    "spline": {"type": "Spline", "params": {"points": [{"position": [0, 0, 0]}, {"position": [1500, 0, 300]},
                                                       {"position": [3000, 100, 0]}], "subdivisions": 8}},
    "sweep": {"type": "Sweep", "params": {"resolution": 24}},
    "noise": {"type": "Noise", "params": {"amplitude": 20, "scale": 0.004}},
    "navigation": {"type": "Navigation", "params": )" +
         navigation_params + R"(},
    "export": {"type": "ExportGltf"}},
    "links": [{"from": "spline.curve", "to": "sweep.curve"}, {"from": "sweep.tube", "to": "noise.mesh"},
              {"from": "noise.mesh", "to": "export.mesh"}, {"from": "noise.mesh", "to": "navigation.cave"},
              {"from": "spline.curve", "to": "navigation.curves"},
              {"from": "navigation.navmesh", "to": "export.navmesh"},
              {"from": "navigation.path", "to": "export.debug_rays"}]})";
}

}  // namespace

TEST(NavigationNode, DeclarationHasTheAgentDefaultsAndRoundTrips) {
  const auto& reg = nodes::builtin_registry();
  const auto* d = reg.find_node("Navigation");
  ASSERT_NE(d, nullptr);
  EXPECT_TRUE(graph::declaration_problems(*d, reg).empty());
  EXPECT_EQ(d->category, "Analysis");
  EXPECT_EQ(std::get<double>(d->find_param("agent_radius")->default_value), 40.0);
  EXPECT_EQ(std::get<double>(d->find_param("agent_height")->default_value), 180.0);
  EXPECT_EQ(std::get<double>(d->find_param("max_climb")->default_value), 40.0);
  EXPECT_EQ(std::get<double>(d->find_param("max_slope_deg")->default_value), 45.0);
  EXPECT_TRUE(d->find_input("curves")->is_multi);
  EXPECT_EQ(d->find_output("navmesh")->type, nodes::kMeshType);
  EXPECT_EQ(d->find_output("path")->type, nodes::kLinesType);
  EXPECT_EQ(d->find_output("report")->type, nodes::kNavReportType);
  auto g = tests::load_or_die(navigation_json(R"({"agent_radius": 30, "cell_size": 10})"));
  auto again = graph::load_graph(graph::save_graph(g), reg);
  ASSERT_TRUE(again);
  EXPECT_EQ(graph::save_graph(again.value()), graph::save_graph(g));
}

TEST(NavigationNode, CaveIsPassableAndExportHoldsTheMarkedNavmesh) {
  auto g = tests::load_or_die(navigation_json());
  graph::Cache cache;
  auto r = graph::evaluate(g, cache);
  ASSERT_TRUE(r.ok()) << r.report("navigation")->error.to_string();
  const auto* report = tests::output_of<kernels::NavigationReport>(r, g, "navigation", "report");
  const auto* navmesh = tests::output_of<kernels::Mesh>(r, g, "navigation", "navmesh");
  const auto* path = tests::output_of<kernels::Lines>(r, g, "navigation", "path");
  ASSERT_TRUE(report && navmesh && path);
  EXPECT_TRUE(report->is_passable);
  EXPECT_GT(report->length_ratio, 0.8);
  EXPECT_GT(report->clearance_min_cm, 40.0);
  EXPECT_GT(navmesh->triangle_count(), 0u);
  EXPECT_GT(path->positions.size(), 2u);

  // The report's JSON codec (what the disk cache and `grotto check` read) round-trips.
  const auto* type = nodes::builtin_registry().find_port_type(nodes::kNavReportType);
  ASSERT_TRUE(type && type->serialize && type->deserialize);
  const std::string bytes = type->serialize(report);
  auto back = std::static_pointer_cast<const kernels::NavigationReport>(type->deserialize(bytes));
  ASSERT_TRUE(back);
  EXPECT_EQ(type->serialize(back.get()), bytes);
  EXPECT_FALSE(type->deserialize(std::string_view(bytes).substr(0, bytes.size() / 2)));

  // ExportGltf writes the navmesh as its own mesh, marked in extras.
  const auto* glb = tests::output_of<kernels::GlbDocument>(r, g, "export", "glb");
  ASSERT_TRUE(glb);
  std::uint32_t json_size = 0;
  std::memcpy(&json_size, glb->bytes.data() + 12, 4);
  const auto doc =
      nlohmann::json::parse(glb->bytes.begin() + 20, glb->bytes.begin() + 20 + json_size);
  ASSERT_GE(doc["meshes"].size(), 2u);
  EXPECT_EQ(doc["meshes"][1]["name"], "cave_navmesh");
  EXPECT_EQ(doc["meshes"][1]["extras"]["grotto"]["role"], "navmesh");
  auto decoded = kernels::decode_glb(glb->bytes);
  ASSERT_TRUE(decoded.ok());
  ASSERT_GE(decoded.value().meshes.size(), 2u);
  EXPECT_EQ(decoded.value().meshes[1].mesh.triangle_count(), navmesh->triangle_count());
}

TEST(NavigationNode, SameGraphGivesTheSameBytes) {
  tests::expect_same_glb_twice(navigation_json());
}

TEST(NavigationNode, BadInputNamesTheNodeAndParam) {
  // A voxel wider than the agent is refused when the graph is validated, before evaluation.
  auto wide = tests::load_or_die(navigation_json(R"({"cell_size": 60})"));
  const graph::Status checked = wide.validate();
  ASSERT_FALSE(checked);
  EXPECT_EQ(checked.error().node, "navigation");
  EXPECT_EQ(checked.error().param, "cell_size");
  EXPECT_NE(checked.error().to_string().find("agent_radius"), std::string::npos)
      << checked.error().to_string();

  // Out of range.
  auto steep =
      graph::load_graph(navigation_json(R"({"max_slope_deg": 95})"), nodes::builtin_registry());
  ASSERT_FALSE(steep);
  EXPECT_EQ(steep.error().node, "navigation");
  EXPECT_EQ(steep.error().param, "max_slope_deg");

  // No curve: the message names the node and the port.
  auto g = tests::load_or_die(navigation_json());
  ASSERT_TRUE(g.disconnect(graph::Link{{"spline", "curve"}, {"navigation", "curves"}}));
  graph::Cache cache;
  auto r = graph::evaluate(g, cache);
  ASSERT_FALSE(r.ok());
  const std::string message = r.report("navigation")->error.to_string();
  EXPECT_NE(message.find("navigation"), std::string::npos) << message;
  EXPECT_NE(message.find("curves"), std::string::npos) << message;
}
