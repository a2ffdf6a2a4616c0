#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "tests/nodes/node_test_util.hpp"

using namespace grotto;

namespace {

std::string snake_of(const std::string& upper_camel) {
  std::string out;
  for (char c : upper_camel) {
    if (c >= 'A' && c <= 'Z') {
      if (!out.empty()) out += '_';
      out += static_cast<char>(c - 'A' + 'a');
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace

TEST(Registry, EveryBuiltinDeclarationIsValid) {
  const auto& r = nodes::builtin_registry();
  ASSERT_GE(r.nodes().size(), 4u);
  for (const auto* d : r.nodes()) {
    const auto problems = graph::declaration_problems(*d, r);
    EXPECT_TRUE(problems.empty()) << d->type_id << ": "
                                  << (problems.empty() ? "" : problems.front());
  }
}

TEST(Registry, EveryNodeFileIsRegisteredAndEveryTypeHasAFile) {
  // STYLE.md §4: one node type per nodes/<snake_name>.cpp, each registered.
  const std::set<std::string> not_nodes = {"port_types", "register_all", "value_codec"};
  std::set<std::string> files, types;
  for (const auto& e : std::filesystem::directory_iterator(tests::source_dir() + "/nodes"))
    if (e.path().extension() == ".cpp" && !not_nodes.count(e.path().stem().string()))
      files.insert(e.path().stem().string());
  for (const auto* d : nodes::builtin_registry().nodes())
    if (!d->is_composite) types.insert(snake_of(d->type_id));  // Subgraph, Group: graph/compose
  EXPECT_EQ(files, types);
}

TEST(Registry, JsonListingHasEveryPortAndParam) {
  const auto listing = nlohmann::json::parse(graph::registry_json(nodes::builtin_registry()));
  std::set<std::string> seen;
  for (const auto& n : listing["nodes"]) {
    seen.insert(n["type"].get<std::string>());
    const auto* d = nodes::builtin_registry().find_node(n["type"].get<std::string>());
    ASSERT_NE(d, nullptr);
    EXPECT_EQ(n["params"].size(), d->params.size());
    EXPECT_EQ(n["inputs"].size(), d->inputs.size());
    EXPECT_EQ(n["outputs"].size(), d->outputs.size());
    for (std::size_t i = 0; i < d->params.size(); ++i) {
      const auto& p = n["params"][i];
      // The listed default parses back to the declared default.
      auto back = graph::param_from_json(d->params[i], p["default"]);
      ASSERT_TRUE(back.ok()) << d->type_id << "." << d->params[i].name;
      EXPECT_EQ(back.value(), d->params[i].default_value);
      EXPECT_FALSE(p["doc"].get<std::string>().empty());
    }
  }
  EXPECT_TRUE(seen.count("Spline") && seen.count("Sweep") && seen.count("Noise") &&
              seen.count("ExportGltf"));
}

// Issue 12: the listing gives each param's soft range (the editor's slider) when it declares one.
TEST(Registry, JsonListingHasSoftRanges) {
  const auto listing = nlohmann::json::parse(graph::registry_json(nodes::builtin_registry()));
  const nlohmann::json* amplitude = nullptr;
  const nlohmann::json* octaves = nullptr;
  for (const auto& n : listing["nodes"])
    if (n["type"] == "Noise")
      for (const auto& p : n["params"]) {
        if (p["name"] == "amplitude") amplitude = &p;
        if (p["name"] == "octaves") octaves = &p;
      }
  ASSERT_NE(amplitude, nullptr);
  ASSERT_NE(octaves, nullptr);
  EXPECT_EQ((*amplitude)["min"], 0.0);
  EXPECT_EQ((*amplitude)["max"], 1e5);
  EXPECT_EQ((*amplitude)["soft_min"], 0.0);
  EXPECT_EQ((*amplitude)["soft_max"], 200.0);
  EXPECT_FALSE(octaves->contains("soft_min")) << "no soft range declared: none listed";
}

TEST(Registry, ShippedGraphsLoadValidateAndAreCanonical) {
  for (const auto& e :
       std::filesystem::recursive_directory_iterator(tests::source_dir() + "/graphs")) {
    if (e.path().extension() != ".json") continue;
    auto g = graph::load_graph_file(e.path().string(), nodes::builtin_registry());
    ASSERT_TRUE(g) << e.path() << ": " << g.error().to_string();
    EXPECT_TRUE(g.value().validate()) << e.path();
    std::ifstream in(e.path());
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(graph::save_graph(g.value()), text) << e.path() << " is not in canonical form";
  }
}
