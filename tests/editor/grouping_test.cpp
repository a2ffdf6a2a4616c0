// Composition edits in the editor model (editor/model/grouping.hpp): group, ungroup, bypass,
// expose, edits inside a group, all undoable; live evaluation of a graph with groups.
#include "editor/model/grouping.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "editor/canvas/grouping.hpp"
#include "editor/model/commands.hpp"
#include "editor/model/live_eval.hpp"
#include "graph/compose.hpp"
#include "graph/evaluator.hpp"
#include "graph/serialize.hpp"
#include "nodes/register_all.hpp"

namespace grotto::editor {
namespace {

std::string shipped(const std::string& name) {
  const char* env = std::getenv("GROTTO_SOURCE_DIR");
  return std::string(env && *env ? env : GROTTO_SOURCE_DIR_DEFAULT) + "/graphs/" + name;
}

Document open_or_die(const std::string& path) {
  Document doc(nodes::builtin_registry());
  auto s = doc.open(path);
  EXPECT_TRUE(s) << (s ? "" : s.error().to_string());
  return doc;
}

// The bytes the export node writes for `g` (flattened first, as the editor and CLI do), no
// provenance stamp: the cave itself.
std::string export_bytes(const graph::Graph& g, const std::string& export_id) {
  auto flat = graph::flatten(g);
  EXPECT_TRUE(flat) << (flat ? "" : flat.error().to_string());
  if (!flat) return "";
  graph::Cache cache;
  graph::EvalOptions options;
  options.targets = {export_id};
  const auto result = graph::evaluate(flat.value(), cache, options);
  EXPECT_TRUE(result.ok());
  const graph::Value glb = result.output(export_id, "glb", flat.value());
  return glb ? std::string(glb.type->file_bytes(glb.data.get())) : "";
}

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST(Grouping, CtrlGCollapsesTheChainAndUndoRestoresIt) {
  Document doc = open_or_die(shipped("paper-table2.json"));
  const std::string before = graph::save_graph(doc.graph());
  auto id = group_selection(doc, {}, {"spline", "sweep", "noise"});
  ASSERT_TRUE(id) << id.error().to_string();
  EXPECT_EQ(id.value(), "group");
  EXPECT_EQ(doc.selection(), Selection{"group"});
  const graph::Graph& g = doc.graph();
  EXPECT_EQ(g.nodes().size(), 2u);  // the group and the export
  const graph::NodeDecl& d = g.decl(*g.find_node("group"));
  ASSERT_EQ(d.outputs.size(), 1u);  // noise.mesh fed the export
  EXPECT_EQ(d.outputs[0].name, "mesh");
  EXPECT_TRUE(d.find_param("seed"));  // the graph's exposed seed drove noise.seed
  ASSERT_TRUE(g.validate());
  EXPECT_EQ(doc.undo_label(), "Group 3 nodes");
  ASSERT_TRUE(doc.undo());
  EXPECT_EQ(graph::save_graph(doc.graph()), before);
  ASSERT_TRUE(doc.redo());
  ASSERT_TRUE(ungroup_node(doc, {}, "group"));
  EXPECT_EQ(graph::save_graph(doc.graph()), before);
  EXPECT_EQ(doc.selection(), (Selection{"noise", "spline", "sweep"}));
}

TEST(Grouping, EditsInsideAGroupReachTheGroupAndUndo) {
  Document doc = open_or_die(shipped("paper-table2.json"));
  ASSERT_TRUE(group_selection(doc, {}, {"spline", "sweep", "noise"}));
  const GroupPath inside = {"group"};
  ASSERT_NE(graph_at(doc.graph(), inside), nullptr);
  EXPECT_TRUE(graph_at(doc.graph(), inside)->find_node("sweep"));
  // Expose the sweep's outer radius from inside: the group node gets the param.
  auto name = expose_param(doc, inside, "sweep", "outer_radius");
  ASSERT_TRUE(name) << name.error().to_string();
  EXPECT_EQ(name.value(), "outer_radius");
  const graph::Node& group = *doc.graph().find_node("group");
  ASSERT_TRUE(doc.graph().decl(group).find_param("outer_radius"));
  EXPECT_EQ(std::get<double>(group.params.at("outer_radius")), 300);
  EXPECT_FALSE(expose_param(doc, inside, "sweep", "outer_radius"));  // already exposed
  ASSERT_TRUE(doc.apply("Set", [](graph::Graph& top) {
    return edit_at(top, {},
                   [](graph::Graph& g) { return g.set_param("group", "outer_radius", 320.0); });
  }));
  auto flat = graph::flatten(doc.graph());
  ASSERT_TRUE(flat) << flat.error().to_string();
  EXPECT_EQ(std::get<double>(flat.value().find_node("group/sweep")->params.at("outer_radius")),
            320);
  ASSERT_TRUE(doc.undo());
  ASSERT_TRUE(doc.undo());
  EXPECT_FALSE(doc.graph().decl(*doc.graph().find_node("group")).find_param("outer_radius"));
}

TEST(Grouping, BypassIsUndoableAndRefusedWithAMessage) {
  Document doc = open_or_die(shipped("self-crossing.json"));
  ASSERT_TRUE(set_bypassed(doc, {}, {"boolean"}, true));
  EXPECT_TRUE(doc.graph().find_node("boolean")->is_bypassed);
  auto refused = set_bypassed(doc, {}, {"noise", "spline"}, true);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().to_string().find("Spline cannot be bypassed"), std::string::npos);
  EXPECT_FALSE(doc.graph().find_node("noise")->is_bypassed);  // all or nothing
  ASSERT_TRUE(doc.undo());
  EXPECT_FALSE(doc.graph().find_node("boolean")->is_bypassed);
}

TEST(Grouping, LiveEvaluationRunsGroupsAsTheirInnerNodes) {
  Document doc = open_or_die(shipped("branching.json"));
  LiveEvaluator live;
  ASSERT_TRUE(live.submit(doc.snapshot(), doc.revision(), {"passage_main"}));
  ASSERT_TRUE(live.wait_idle(120));
  auto r = live.latest();
  ASSERT_NE(r, nullptr);
  ASSERT_TRUE(r->result.ok());
  EXPECT_NE(r->result.report("passage_main/noise"), nullptr);
  EXPECT_EQ(r->result.report("boolean"), nullptr);  // not a target, not upstream of one
}

TEST(Grouping, EnteredGroupIsWhatEditsChangeUndoableAndDirty) {
  Document doc = open_or_die(shipped("paper-table2.json"));
  ASSERT_TRUE(group_selection(doc, {}, {"spline", "sweep", "noise"}));
  ASSERT_TRUE(doc.save_as(testing::TempDir() + "/entered_group.json"));  // clean
  EXPECT_FALSE(doc.set_scope({"export"}));  // not a group: the scope stays
  EXPECT_TRUE(doc.scope().empty());
  ASSERT_TRUE(doc.set_scope({"group"}));
  EXPECT_TRUE(doc.selection().empty());
  EXPECT_TRUE(doc.shown().find_node("sweep"));
  EXPECT_FALSE(doc.shown().find_node("export"));
  // The same commands the canvas and inspector use, now on the group's inside.
  ASSERT_TRUE(set_param(doc, "sweep", "resolution", std::int64_t{20}));
  auto moved = move_nodes(doc, {"noise"}, 30, 0);
  ASSERT_TRUE(moved);
  EXPECT_TRUE(doc.is_dirty());
  EXPECT_EQ(doc.undo_label(), "Move nodes");
  auto flat = graph::flatten(doc.graph());
  ASSERT_TRUE(flat);
  EXPECT_EQ(std::get<std::int64_t>(flat.value().find_node("group/sweep")->params.at("resolution")),
            20);
  ASSERT_TRUE(doc.undo());
  ASSERT_TRUE(doc.undo());
  EXPECT_FALSE(doc.is_dirty());
  EXPECT_EQ(doc.scope(), GroupPath{"group"});  // still inside
  EXPECT_EQ(std::get<std::int64_t>(doc.shown().find_node("sweep")->params.at("resolution")), 32);
  ASSERT_TRUE(doc.undo());  // the grouping itself: the group goes, the canvas goes back up
  EXPECT_TRUE(doc.scope().empty());
  EXPECT_TRUE(doc.shown().find_node("sweep"));
}

TEST(Grouping, ExposeTakesTheDeclarationAndTheCurrentValueAndUnexposeUndoes) {
  Document doc = open_or_die(shipped("paper-table2.json"));
  ASSERT_TRUE(group_selection(doc, {}, {"spline", "sweep", "noise"}));
  ASSERT_TRUE(doc.set_scope({"group"}));
  ASSERT_TRUE(set_param(doc, "noise", "amplitude", 35.0));
  auto bad = expose_param(doc, doc.scope(), "noise", "amplitude", "Bad Name");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().to_string().find("snake_case"), std::string::npos);
  EXPECT_NE(bad.error().to_string().find("amplitude"), std::string::npos);  // names the param
  auto taken = expose_param(doc, doc.scope(), "noise", "amplitude", "seed");  // the group's own
  ASSERT_FALSE(taken);
  EXPECT_NE(taken.error().to_string().find("taken"), std::string::npos);
  auto name = expose_param(doc, doc.scope(), "noise", "amplitude", "bumps");
  ASSERT_TRUE(name) << name.error().to_string();
  const graph::ExposedParam* e = doc.shown().interface().find_param("bumps");
  ASSERT_NE(e, nullptr);
  const graph::ParamDecl& declared =
      *doc.shown().decl(*doc.shown().find_node("noise")).find_param("amplitude");
  EXPECT_EQ(std::get<double>(e->decl.default_value), 35.0);
  EXPECT_EQ(e->decl.min, declared.min);
  EXPECT_EQ(e->decl.max, declared.max);
  EXPECT_EQ(e->soft_min, declared.soft_min);
  EXPECT_EQ(e->soft_max, declared.soft_max);
  EXPECT_EQ(e->decl.unit, declared.unit);
  EXPECT_EQ(e->decl.doc, declared.doc);
  EXPECT_EQ(exposed_name(doc, doc.scope(), "noise", "amplitude"), "bumps");
  // The group node outside now has the param, at the value it had.
  const graph::Node& group = *doc.graph().find_node("group");
  EXPECT_EQ(std::get<double>(group.params.at("bumps")), 35.0);
  ASSERT_TRUE(unexpose_param(doc, doc.scope(), "noise", "amplitude"));
  EXPECT_FALSE(doc.graph().decl(*doc.graph().find_node("group")).find_param("bumps"));
  EXPECT_EQ(std::get<double>(doc.shown().find_node("noise")->params.at("amplitude")), 35.0);
  ASSERT_TRUE(doc.undo());
  EXPECT_EQ(exposed_name(doc, doc.scope(), "noise", "amplitude"), "bumps");
  ASSERT_TRUE(doc.undo());
  EXPECT_EQ(exposed_name(doc, doc.scope(), "noise", "amplitude"), "");
}

TEST(Grouping, ExposeAtTheTopLevelAddsToTheGraphsInterface) {
  Document doc = open_or_die(shipped("paper-table2.json"));
  auto name = expose_param(doc, doc.scope(), "sweep", "outer_radius");
  ASSERT_TRUE(name) << name.error().to_string();
  EXPECT_NE(doc.graph().interface().find_param("outer_radius"), nullptr);
  // Setting the driven param sets the exposed one, as --set sweep.outer_radius= does.
  ASSERT_TRUE(set_param(doc, "sweep", "outer_radius", 350.0));
  EXPECT_EQ(
      std::get<double>(doc.graph().interface().find_param("outer_radius")->decl.default_value),
      350.0);
}

TEST(Grouping, SettingAGroupsExposedParamSetsWhatItDrives) {
  Document doc = open_or_die(shipped("paper-table2.json"));
  ASSERT_TRUE(group_selection(doc, {}, {"spline", "sweep", "noise"}));
  ASSERT_TRUE(doc.graph().decl(*doc.graph().find_node("group")).find_param("seed"));
  ASSERT_TRUE(set_param(doc, "group", "seed", std::int64_t{7}));  // the inspector's edit
  auto flat = graph::flatten(doc.graph());
  ASSERT_TRUE(flat);
  EXPECT_EQ(std::get<std::int64_t>(flat.value().find_node("group/noise")->params.at("seed")), 7);
  auto refused = set_param(doc, "group", "seed", std::int64_t{-1});
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().to_string().find("seed"), std::string::npos);
}

TEST(Grouping, SaveGroupAsFileGivesASubgraphAndTheSameCave) {
  const auto dir = std::filesystem::path(testing::TempDir()) / "save_group_as_file";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "lib");
  std::filesystem::copy_file(shipped("paper-table2.json"), dir / "cave.json");
  Document doc = open_or_die((dir / "cave.json").string());
  ASSERT_TRUE(group_selection(doc, {}, {"spline", "sweep", "noise"}));
  ASSERT_TRUE(set_param(doc, "group", "seed", std::int64_t{5}));
  const std::string before = export_bytes(doc.graph(), "export");
  ASSERT_FALSE(before.empty());
  const auto links_before = doc.graph().links();

  auto own = save_group_as_file(doc, {}, "group", (dir / "cave.json").string());
  ASSERT_FALSE(own);  // never over the graph's own file
  ASSERT_TRUE(save_group_as_file(doc, {}, "group", (dir / "lib" / "tunnel.json").string()));
  const graph::Node& sub = *doc.graph().find_node("group");
  EXPECT_EQ(sub.type, graph::kSubgraphType);
  EXPECT_EQ(std::get<std::string>(sub.params.at("path")), "lib/tunnel.json");
  EXPECT_EQ(std::get<std::int64_t>(sub.params.at("seed")), 5);
  EXPECT_EQ(doc.graph().links(), links_before);
  EXPECT_NE(doc.graph().interface().find_param("seed"), nullptr);  // still drives group.seed
  EXPECT_EQ(export_bytes(doc.graph(), "export"), before);
  // The file is a graph of its own, and the saved document reopens the same.
  EXPECT_NE(read_text(dir / "lib" / "tunnel.json").find("\"sweep\""), std::string::npos);
  ASSERT_TRUE(doc.save());
  Document reopened = open_or_die((dir / "cave.json").string());
  EXPECT_EQ(export_bytes(reopened.graph(), "export"), before);
  ASSERT_TRUE(doc.undo());
  EXPECT_EQ(doc.graph().find_node("group")->type, graph::kGroupType);
  // Outside the graph's folder: refused, nothing written.
  auto outside =
      save_group_as_file(doc, {}, "group", (dir.parent_path() / "x_tunnel.json").string());
  ASSERT_FALSE(outside);
  EXPECT_NE(outside.error().to_string().find("group"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir.parent_path() / "x_tunnel.json"));
  std::filesystem::remove_all(dir);
}

TEST(Grouping, GroupBadgeFollowsItsInnerNodes) {
  Document doc = open_or_die(shipped("paper-table2.json"));
  ASSERT_TRUE(group_selection(doc, {}, {"spline", "sweep", "noise"}));
  graph::EvalResult result;
  auto add = [&](const std::string& id, graph::NodeStatus status, double ms) {
    graph::NodeReport r;
    r.id = id;
    r.status = status;
    r.ms = ms;
    result.nodes.push_back(r);
  };
  add("group/spline", graph::NodeStatus::kCached, 0);
  add("group/sweep", graph::NodeStatus::kComputed, 2.5);
  add("group/noise", graph::NodeStatus::kComputed, 1.5);
  CanvasEval eval;
  eval.result = &result;
  EXPECT_EQ(node_badge(doc.graph(), eval, "group"), "4.0 ms");
  result.nodes[1].status = graph::NodeStatus::kCached;
  result.nodes[2].status = graph::NodeStatus::kCached;
  EXPECT_EQ(node_badge(doc.graph(), eval, "group"), "cached");
  result.nodes[1].status = graph::NodeStatus::kFailed;
  result.nodes[1].error = graph::param_error("group/sweep", "inner_radius", "is too big");
  EXPECT_EQ(node_badge(doc.graph(), eval, "group"), "error (hover)");
  EXPECT_EQ(report_for(result, "group")->error.to_string(), result.nodes[1].error.to_string());
  EXPECT_EQ(node_badge(doc.graph(), eval, "export"), "upstream failed");
  // Inside the group, its nodes' badges are those of "group/...".
  EXPECT_EQ(node_badge(*graph_at(doc.graph(), {"group"}), eval, "sweep", "group/"),
            "error (hover)");
  eval.running_node = "group/noise";
  EXPECT_EQ(node_badge(doc.graph(), eval, "group").rfind("running", 0), 0u);
  result.nodes.clear();
  eval.running_node.clear();
  EXPECT_EQ(node_badge(doc.graph(), eval, "group"), "not evaluated");
}

}  // namespace grotto::editor
