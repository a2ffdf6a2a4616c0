// Composition (format version 2): interfaces, bypass, Subgraph files and inline groups, on the
// scalar test nodes (tests/graph/test_nodes.hpp).
#include "graph/compose.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "graph/evaluator.hpp"
#include "graph/serialize.hpp"
#include "tests/graph/test_nodes.hpp"

using namespace grotto;
namespace fs = std::filesystem;

namespace {

double number_at(const graph::EvalResult& r, const graph::Graph& g, const std::string& node) {
  const graph::Value v = r.output(node, "out", g);
  return v ? *static_cast<const double*>(v.data.get()) : -12345;
}

class ComposeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() /
          ("grotto_compose_" + std::to_string(::getpid()) + "_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir / "lib");
  }
  void TearDown() override { fs::remove_all(dir); }
  void write(const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
  }
  graph::Expected<graph::Graph> load_file(const std::string& name,
                                          std::vector<std::string> roots = {}) {
    graph::LoadOptions options;
    options.asset_roots = std::move(roots);
    return graph::load_graph_file((dir / name).string(), registry, options);
  }
  std::string error_of(const graph::Expected<graph::Graph>& g) {
    return g ? std::string("loaded") : g.error().to_string();
  }

  tests::ExecCounter counter;
  graph::Registry registry = tests::make_test_registry(counter);
  fs::path dir;
};

// lib/offset.json: out = in + bias (+ 0), with `bias` exposed and driving add.bias.
const char* kOffsetLib = R"({
  "format": "grotto-graph", "version": 2,
  "nodes": {"add": {"type": "Add", "params": {"limit": 1000}}},
  "links": [],
  "interface": {
    "params": {"bias": {"type": "float", "default": 5, "min": -100, "max": 100,
                        "soft_min": 0, "soft_max": 10, "unit": "cm", "doc": "Added",
                        "drives": ["add.bias"]}},
    "inputs": {"x": {"type": "Number", "doc": "what to offset", "to": ["add.a"]}},
    "outputs": {"y": {"type": "Number", "doc": "offset value", "from": "add.out"}}
  }
})";

// Two instances of lib/offset.json with the same values, fed by one Const.
const char* kTwoInstances = R"({
  "format": "grotto-graph", "version": 2,
  "nodes": {
    "c": {"type": "Const", "params": {"value": 2}},
    "first": {"type": "Subgraph", "params": {"path": "lib/offset.json"}},
    "second": {"type": "Subgraph", "params": {"path": "lib/offset.json"}},
    "sum": {"type": "Add"}
  },
  "links": [{"from": "c.out", "to": "first.x"}, {"from": "c.out", "to": "second.x"},
            {"from": "first.y", "to": "sum.a"}, {"from": "second.y", "to": "sum.b"}],
  "interface": {"params": {"bias": {"type": "float", "default": 3, "doc": "both offsets",
                                    "drives": ["first.bias", "second.bias"]}}}
})";

}  // namespace

TEST_F(ComposeTest, VersionOneFileLoadsAndMeansTheSame) {
  const char* v1 = R"({"format": "grotto-graph", "version": 1,
    "nodes": {"one": {"type": "Const", "params": {"value": 2.5}}, "sum": {"type": "Add", "params": {"bias": 1}}},
    "links": [{"from": "one.out", "to": "sum.a"}]})";
  auto old = graph::load_graph(v1, registry);
  ASSERT_TRUE(old) << old.error().to_string();
  const std::string saved = graph::save_graph(old.value());
  EXPECT_NE(saved.find("\"version\": 2"), std::string::npos);
  EXPECT_EQ(saved.find("interface"), std::string::npos);  // none: nothing exposed
  auto now = graph::load_graph(saved, registry);
  ASSERT_TRUE(now) << now.error().to_string();
  EXPECT_EQ(graph::cache_keys(old.value()), graph::cache_keys(now.value()));
  graph::Cache cache;
  auto r = graph::evaluate(now.value(), cache);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(number_at(r, now.value(), "sum"), 3.5);
}

TEST_F(ComposeTest, OneExposedValueDrivesSeveralParams) {
  auto g = graph::load_graph(R"({"format": "grotto-graph", "version": 2,
    "nodes": {"a": {"type": "Const"}, "b": {"type": "Const"}}, "links": [],
    "interface": {"params": {"level": {"type": "float", "default": 7, "min": 0, "max": 50,
                                       "doc": "both", "drives": ["a.value", "b.value"]}}}})",
                             registry);
  ASSERT_TRUE(g) << g.error().to_string();
  auto& graph = g.value();
  EXPECT_EQ(std::get<double>(graph.find_node("a")->params.at("value")), 7);
  EXPECT_EQ(std::get<double>(graph.find_node("b")->params.at("value")), 7);
  // Setting a driven param sets the exposed one, so both move.
  ASSERT_TRUE(graph.set_param("a", "value", 9.0));
  EXPECT_EQ(std::get<double>(graph.find_node("b")->params.at("value")), 9);
  EXPECT_EQ(std::get<double>(graph.interface().find_param("level")->decl.default_value), 9);
  // The exposed range is the one checked.
  auto too_big = graph.set_exposed_value("level", 60.0);
  ASSERT_FALSE(too_big);
  EXPECT_NE(too_big.error().to_string().find("above max 50"), std::string::npos);
  // The file holds the value once: in the interface, not in the node params.
  const std::string saved = graph::save_graph(graph);
  auto again = graph::load_graph(saved, registry);
  ASSERT_TRUE(again) << again.error().to_string();
  EXPECT_EQ(graph::save_graph(again.value()), saved);
  EXPECT_EQ(std::get<double>(again.value().find_node("b")->params.at("value")), 9);
  EXPECT_EQ(saved.find("\"value\": 9"), std::string::npos);
}

TEST_F(ComposeTest, BrokenInterfacesAreRefusedWithWhere) {
  auto err = [&](const std::string& iface, const std::string& a_params = "{}") {
    auto g = graph::load_graph(R"({"format": "grotto-graph", "version": 2,
      "nodes": {"a": {"type": "Const", "params": )" +
                                   a_params + R"(}, "t": {"type": "Label"}},
      "links": [], "interface": )" +
                                   iface + "}",
                               registry);
    return g ? std::string("loaded") : g.error().to_string();
  };
  EXPECT_NE(
      err(R"({"params": {"v": {"type": "int", "drives": ["a.value"]}}})").find("must be \"float\""),
      std::string::npos);
  EXPECT_NE(err(R"({"params": {"v": {"type": "float", "min": -5000, "drives": ["a.value"]}}})")
                .find("must lie inside that of a.value"),
            std::string::npos);
  EXPECT_NE(err(R"({"params": {"v": {"type": "float", "drives": ["ghost.value"]}}})").find("ghost"),
            std::string::npos);
  EXPECT_NE(err(R"({"params": {"v": {"type": "float", "drives": ["a.value"]}}})", R"({"value": 3})")
                .find("node \"a\", param \"value\": is driven by the exposed parameter \"v\""),
            std::string::npos);
  EXPECT_NE(err(R"({"params": {"v": {"type": "float", "colour": 1, "drives": ["a.value"]}}})")
                .find("unknown key \"colour\""),
            std::string::npos);
  EXPECT_NE(err(R"({"inputs": {"i": {"type": "Number", "to": ["t.text"]}}})")
                .find("expects Text but interface input \"i\" is Number"),
            std::string::npos);
  EXPECT_NE(
      err(R"({"outputs": {"o": {"type": "Number", "from": "a.nope"}}})").find("no such output"),
      std::string::npos);
}

TEST_F(ComposeTest, BypassPassesTheDeclaredInputAndIsPartOfTheKey) {
  auto g = graph::load_graph(R"({"format": "grotto-graph", "version": 2,
    "nodes": {"c": {"type": "Const", "params": {"value": 4}}, "d": {"type": "Const", "params": {"value": 100}},
              "sum": {"type": "Add", "params": {"bias": 1}, "bypass": true}},
    "links": [{"from": "c.out", "to": "sum.a"}, {"from": "d.out", "to": "sum.b"}]})",
                             registry);
  ASSERT_TRUE(g) << g.error().to_string();
  auto& graph = g.value();
  graph::Cache cache;
  auto r = graph::evaluate(graph, cache);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(number_at(r, graph, "sum"), 4);  // input a, unchanged
  EXPECT_TRUE(r.report("sum")->is_bypassed);
  EXPECT_EQ(counter.runs["Add"], 0);
  EXPECT_EQ(r.report("d")->status, graph::NodeStatus::kNotNeeded);  // b is not passed on
  EXPECT_NE(graph::save_graph(graph).find("\"bypass\": true"), std::string::npos);
  const auto bypassed_key = graph::cache_keys(graph).at("sum");
  ASSERT_TRUE(graph.set_param("sum", "bias", 2.0));  // params do not matter while bypassed
  EXPECT_EQ(graph::cache_keys(graph).at("sum"), bypassed_key);
  ASSERT_TRUE(graph.set_bypassed("sum", false));
  EXPECT_NE(graph::cache_keys(graph).at("sum"), bypassed_key);
  auto refused = graph.set_bypassed("c", true);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().to_string(),
            "node \"c\": Const cannot be bypassed: it has no input of the same type as an output "
            "to pass through");
  EXPECT_FALSE(graph::load_graph(R"({"format": "grotto-graph", "version": 2,
    "nodes": {"c": {"type": "Const", "bypass": true}}, "links": []})",
                                 registry));
}

TEST_F(ComposeTest, TwoInstancesOfOneFileShareTheirWork) {
  write("lib/offset.json", kOffsetLib);
  write("top.json", kTwoInstances);
  auto g = load_file("top.json");
  ASSERT_TRUE(g) << g.error().to_string();
  const graph::NodeDecl& d = g.value().decl(*g.value().find_node("first"));
  ASSERT_EQ(d.inputs.size(), 1u);
  EXPECT_EQ(d.inputs[0].name, "x");
  EXPECT_TRUE(d.inputs[0].is_required);  // it feeds Add.a, which is
  EXPECT_EQ(d.outputs[0].name, "y");
  EXPECT_EQ(d.params[0].name, "path");
  EXPECT_EQ(d.params[1].name, "bias");
  EXPECT_EQ(d.params[1].unit, "cm");
  ASSERT_TRUE(g.value().validate());
  auto flat = graph::flatten(g.value());
  ASSERT_TRUE(flat) << flat.error().to_string();
  ASSERT_TRUE(flat.value().find_node("first/add"));
  ASSERT_TRUE(flat.value().find_node("second/add"));
  EXPECT_EQ(std::get<double>(flat.value().find_node("second/add")->params.at("bias")), 3);
  graph::Cache cache;
  auto r = graph::evaluate(flat.value(), cache);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(number_at(r, flat.value(), "sum"), 10);  // (2 + 3) + (2 + 3)
  EXPECT_EQ(counter.runs["Add"], 2);  // one instance's add and the outer sum: shared work
  EXPECT_EQ(r.report("second/add")->status, graph::NodeStatus::kCached);
  // The top-level exposed value reaches the inner nodes through both instances.
  ASSERT_TRUE(g.value().set_exposed_value("bias", 4.0));
  auto flat4 = graph::flatten(g.value());
  ASSERT_TRUE(flat4);
  auto r4 = graph::evaluate(flat4.value(), cache);
  EXPECT_EQ(number_at(r4, flat4.value(), "sum"), 12);
  // Saved as written: the path, the instances' values.
  auto again = graph::load_graph(graph::save_graph(g.value()), registry,
                                 graph::LoadOptions{dir.string(), {}});
  ASSERT_TRUE(again) << again.error().to_string();
  EXPECT_EQ(graph::save_graph(again.value()), graph::save_graph(g.value()));
}

TEST_F(ComposeTest, ACycleOfFilesIsRefusedWithTheChain) {
  write("a.json", R"({"format": "grotto-graph", "version": 2, "links": [],
    "nodes": {"inner": {"type": "Subgraph", "params": {"path": "lib/b.json"}}}})");
  write("lib/b.json", R"({"format": "grotto-graph", "version": 2, "links": [],
    "nodes": {"back": {"type": "Subgraph", "params": {"path": "../a.json"}}}})");
  const std::string e = error_of(load_file("a.json"));
  EXPECT_NE(e.find("graph files include each other in a cycle: a.json -> lib/b.json -> a.json"),
            std::string::npos)
      << e;
  EXPECT_EQ(e.find("node \"inner\", param \"path\""), 0u) << e;
  write("self.json", R"({"format": "grotto-graph", "version": 2, "links": [],
    "nodes": {"me": {"type": "Subgraph", "params": {"path": "self.json"}}}})");
  EXPECT_NE(error_of(load_file("self.json")).find("cycle: self.json -> self.json"),
            std::string::npos);
}

TEST_F(ComposeTest, MissingOrBrokenFileNamesTheNodeAndPath) {
  write("top.json", R"({"format": "grotto-graph", "version": 2, "links": [],
    "nodes": {"p": {"type": "Subgraph", "params": {"path": "lib/none.json"}}}})");
  std::string e = error_of(load_file("top.json"));
  EXPECT_EQ(e.find("node \"p\", param \"path\": \"lib/none.json\": cannot open"), 0u) << e;
  write("lib/broken.json",
        R"({"format": "grotto-graph", "version": 2, "nodes": {"x": {"type": "Nope"}}})");
  write("top2.json", R"({"format": "grotto-graph", "version": 2, "links": [],
    "nodes": {"p": {"type": "Subgraph", "params": {"path": "lib/broken.json"}}}})");
  e = error_of(load_file("top2.json"));
  EXPECT_EQ(
      e.find("node \"p\", param \"path\": \"lib/broken.json\": node \"x\": unknown node type"), 0u)
      << e;
}

TEST_F(ComposeTest, PathsOutsideTheGraphsFolderNeedAnAssetRoot) {
  const fs::path outside = dir.parent_path() / (dir.filename().string() + "_outside");
  fs::create_directories(outside);
  std::ofstream(outside / "offset.json") << kOffsetLib;
  for (const std::string& path :
       {(outside / "offset.json").string(), "../" + outside.filename().string() + "/offset.json"}) {
    write("top.json", R"({"format": "grotto-graph", "version": 2, "links": [],
      "nodes": {"p": {"type": "Subgraph", "params": {"path": ")" +
                          path + R"("}}}})");
    const std::string e = error_of(load_file("top.json"));
    EXPECT_EQ(e.find("node \"p\", param \"path\": \"" + path + "\" "), 0u) << e;
    EXPECT_NE(e.find("--asset-root"), std::string::npos) << e;
    EXPECT_TRUE(load_file("top.json", {outside.string()})) << path;
  }
  fs::remove_all(outside);
}

TEST_F(ComposeTest, GroupsAreStoredInlineAndFlattenLikeFiles) {
  write("top.json", R"({"format": "grotto-graph", "version": 2,
    "nodes": {
      "c": {"type": "Const", "params": {"value": 1}},
      "g": {"type": "Group", "params": {"bias": 10}, "graph": {
        "nodes": {"add": {"type": "Add"}, "inner": {"type": "Group", "graph": {
          "nodes": {"k": {"type": "Const", "params": {"value": 5}}}, "links": [],
          "interface": {"outputs": {"v": {"type": "Number", "from": "k.out"}}}}}},
        "links": [{"from": "inner.v", "to": "add.b"}],
        "interface": {"params": {"bias": {"type": "float", "drives": ["add.bias"]}},
                      "inputs": {"x": {"type": "Number", "to": ["add.a"]}},
                      "outputs": {"y": {"type": "Number", "from": "add.out"}}}}}},
    "links": [{"from": "c.out", "to": "g.x"}]})");
  auto g = load_file("top.json");
  ASSERT_TRUE(g) << g.error().to_string();
  const std::string saved = graph::save_graph(g.value());
  auto again = graph::load_graph(saved, registry);
  ASSERT_TRUE(again) << again.error().to_string();
  EXPECT_EQ(graph::save_graph(again.value()), saved);
  auto flat = graph::flatten(g.value());
  ASSERT_TRUE(flat) << flat.error().to_string();
  EXPECT_TRUE(flat.value().find_node("g/inner/k"));
  graph::Cache cache;
  auto r = graph::evaluate(flat.value(), cache);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(number_at(r, flat.value(), "g/add"), 16);  // 1 + 5 + bias 10
  // A '/' in a file's node id is refused: it is reserved for flattened ids.
  EXPECT_NE(error_of(graph::load_graph(R"({"format": "grotto-graph", "version": 2,
    "nodes": {"a/b": {"type": "Const"}}, "links": []})",
                                       registry))
                .find("cannot contain '/'"),
            std::string::npos);
}

TEST_F(ComposeTest, SubgraphPathIsChangedByReloading) {
  write("lib/offset.json", kOffsetLib);
  write("lib/plain.json", R"({"format": "grotto-graph", "version": 2, "links": [],
    "nodes": {"k": {"type": "Const", "params": {"value": 8}}},
    "interface": {"outputs": {"y": {"type": "Number", "from": "k.out"}}}})");
  write("top.json", kTwoInstances);
  auto g = load_file("top.json");
  ASSERT_TRUE(g) << g.error().to_string();
  EXPECT_FALSE(g.value().set_param("first", "path", std::string("lib/plain.json")));
  ASSERT_TRUE(graph::set_subgraph_path(g.value(), "first", "lib/plain.json"));
  const graph::Node& first = *g.value().find_node("first");
  EXPECT_EQ(std::get<std::string>(first.params.at("path")), "lib/plain.json");
  EXPECT_FALSE(first.params.count("bias"));
  // first.y still exists (a Number), first.x is gone with its link; the top's "bias" lost a target.
  EXPECT_EQ(g.value().links_into("first", "x").size(), 0u);
  EXPECT_EQ(g.value().links_into("sum", "a").size(), 1u);
}

TEST_F(ComposeTest, GroupingInfersTheInterfaceFromCutLinksAndUngroupUndoesIt) {
  auto g = graph::load_graph(R"({"format": "grotto-graph", "version": 2,
    "nodes": {"c": {"type": "Const", "params": {"value": 2}, "ui": {"x": 0, "y": 0}},
              "a1": {"type": "Add", "ui": {"x": 200, "y": 50}},
              "a2": {"type": "Add", "ui": {"x": 400, "y": 30}},
              "end": {"type": "Add", "ui": {"x": 600, "y": 0}}},
    "links": [{"from": "c.out", "to": "a1.a"}, {"from": "c.out", "to": "a2.b"},
              {"from": "a1.out", "to": "a2.a"}, {"from": "a2.out", "to": "end.a"}],
    "interface": {"params": {"bias": {"type": "float", "default": 1, "drives": ["a1.bias", "end.bias"]}}}})",
                             registry);
  ASSERT_TRUE(g) << g.error().to_string();
  graph::Graph before = g.value();
  graph::Cache cache;
  auto flat_before = graph::flatten(before);
  ASSERT_TRUE(flat_before);
  const double expected =
      number_at(graph::evaluate(flat_before.value(), cache), flat_before.value(), "end");
  ASSERT_EQ(expected, 2 + 1 + 2 + 1);  // a1 = 3, a2 = 3 + 2, end = 5 + bias 1

  auto& graph = g.value();
  ASSERT_TRUE(graph::group_nodes(graph, {"a1", "a2"}, "grp"));
  const graph::Node& grp = *graph.find_node("grp");
  EXPECT_EQ(grp.ui, (graph::NodeUi{200, 30}));
  const graph::Interface& iface = grp.composite->body->interface();
  ASSERT_EQ(iface.inputs.size(), 1u);  // c.out fed two inner inputs: one interface input
  EXPECT_EQ(iface.inputs[0].bound.size(), 2u);
  ASSERT_EQ(iface.outputs.size(), 1u);
  EXPECT_EQ(iface.outputs[0].name, "out");
  ASSERT_TRUE(iface.find_param("bias"));  // the outer exposed param drives the group's
  EXPECT_EQ(graph.interface().find_param("bias")->targets,
            (std::vector<graph::ParamTarget>{{"end", "bias"}, {"grp", "bias"}}));
  ASSERT_TRUE(graph.validate());
  auto flat = graph::flatten(graph);
  ASSERT_TRUE(flat) << flat.error().to_string();
  EXPECT_EQ(number_at(graph::evaluate(flat.value(), cache), flat.value(), "end"), expected);
  // Saved and loaded back, still the same.
  auto again = graph::load_graph(graph::save_graph(graph), registry);
  ASSERT_TRUE(again) << again.error().to_string();
  EXPECT_EQ(graph::save_graph(again.value()), graph::save_graph(graph));

  auto ids = graph::ungroup(graph, "grp");
  ASSERT_TRUE(ids) << ids.error().to_string();
  EXPECT_EQ(ids.value(), (std::vector<std::string>{"a1", "a2"}));
  EXPECT_EQ(graph::save_graph(graph), graph::save_graph(before));
}
