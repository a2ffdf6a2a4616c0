// Composition edits in the editor model (editor/model/grouping.hpp): group, ungroup, bypass,
// expose, edits inside a group, all undoable; live evaluation of a graph with groups.
#include "editor/model/grouping.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

#include "editor/model/live_eval.hpp"
#include "graph/compose.hpp"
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

}  // namespace grotto::editor
