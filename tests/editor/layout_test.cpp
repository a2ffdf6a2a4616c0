// The canvas layout model without a window: link-drop wiring (editor/model/wiring.hpp), reroute
// dots and comment frames (editor/model/layout.hpp) as view state in the graph file that never
// reaches a cache key, the content hash or the evaluated bytes.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "editor/model/commands.hpp"
#include "editor/model/document.hpp"
#include "editor/model/layout.hpp"
#include "editor/model/wiring.hpp"
#include "graph/provenance.hpp"
#include "graph/serialize.hpp"
#include "nodes/register_all.hpp"
#include "tests/editor/chain_graph.hpp"
#include "tests/io/cli_runner.hpp"

namespace grotto::editor {
namespace {

namespace fs = std::filesystem;

const graph::NodeDecl& decl_of(const std::string& type) {
  return *nodes::builtin_registry().find_node(type);
}

// The chain with Sweep's tunnel into Noise's: what the drops below start from.
Document chain() {
  Document doc = tests::chain_document();
  EXPECT_TRUE(connect(doc, {{"sweep", "tunnel"}, {"noise", "tunnel"}}).ok());
  return doc;
}

TEST(Wiring, DropSearchListsOnlyTypesWithACompatibleInput) {
  const auto curve = types_taking(nodes::builtin_registry(), "Curve");
  EXPECT_NE(std::find(curve.begin(), curve.end(), "Sweep"), curve.end());
  EXPECT_EQ(std::find(curve.begin(), curve.end(), "Noise"), curve.end());
  EXPECT_EQ(std::find(curve.begin(), curve.end(), "Spline"), curve.end());
  const auto mesh = types_taking(nodes::builtin_registry(), "Mesh");
  EXPECT_NE(std::find(mesh.begin(), mesh.end(), "Boolean"), mesh.end());
  EXPECT_EQ(std::find(mesh.begin(), mesh.end(), "Group"), mesh.end())
      << "composites are made, not added";
}

// The tunnel recipe: a Boolean after Noise takes mesh as solid and tunnel as cut, whichever of
// the two was dragged.
TEST(Wiring, BooleanAfterNoiseTakesBothSolidAndCut) {
  const Document doc = chain();
  const std::vector<graph::Link> both{{{"noise", "mesh"}, {"boolean", "solid"}},
                                      {{"noise", "tunnel"}, {"boolean", "cut"}}};
  EXPECT_EQ(links_for_drop(doc.graph(), {"noise", "mesh"}, decl_of("Boolean"), "boolean"), both);
  EXPECT_EQ(links_for_drop(doc.graph(), {"noise", "tunnel"}, decl_of("Boolean"), "boolean"), both);
}

TEST(Wiring, SameNamesPairFirstAndOptionalInputsOnlyByName) {
  const Document doc = chain();
  // Sweep's tube and tunnel into a new Noise: tunnel by name, tube into the required mesh.
  EXPECT_EQ(links_for_drop(doc.graph(), {"sweep", "tube"}, decl_of("Noise"), "n"),
            (std::vector<graph::Link>{{{"sweep", "tunnel"}, {"n", "tunnel"}},
                                      {{"sweep", "tube"}, {"n", "mesh"}}}));
  // ExportGltf's navmesh is optional: Noise's tunnel does not go there unasked.
  EXPECT_EQ(links_for_drop(doc.graph(), {"noise", "mesh"}, decl_of("ExportGltf"), "e"),
            (std::vector<graph::Link>{{{"noise", "mesh"}, {"e", "mesh"}}}));
  // Dragged on its own, the tunnel feeds the first Mesh input.
  EXPECT_EQ(links_for_drop(doc.graph(), {"noise", "tunnel"}, decl_of("ExportGltf"), "e"),
            (std::vector<graph::Link>{{{"noise", "tunnel"}, {"e", "mesh"}}}));
  // A single Curve output into Sweep's one Curve input.
  EXPECT_EQ(links_for_drop(doc.graph(), {"spline", "curve"}, decl_of("Sweep"), "s"),
            (std::vector<graph::Link>{{{"spline", "curve"}, {"s", "curve"}}}));
  EXPECT_TRUE(links_for_drop(doc.graph(), {"spline", "curve"}, decl_of("Noise"), "x").empty());
}

TEST(Wiring, AddNodeConnectedIsOneUndoStep) {
  Document doc = chain();
  const std::size_t steps = doc.undo_count();
  auto id = add_node_connected(doc, "Boolean", 800, 40, {"noise", "mesh"});
  ASSERT_TRUE(id.ok()) << id.error().to_string();
  EXPECT_EQ(id.value(), "boolean");
  EXPECT_EQ(doc.graph().links_into("boolean", "solid").size(), 1u);
  EXPECT_EQ(doc.graph().links_into("boolean", "cut").size(), 1u);
  EXPECT_EQ(doc.graph().find_node("boolean")->ui, (graph::NodeUi{800, 40}));
  EXPECT_EQ(doc.undo_count(), steps + 1);
  ASSERT_TRUE(doc.undo());
  EXPECT_EQ(doc.graph().find_node("boolean"), nullptr);
  EXPECT_EQ(doc.graph().links().size(), 4u);
}

Layout sample_layout() {
  Layout l;
  l.frames.push_back({"Tunnel stages", 0x805030, -20, -60, 560, 200});
  add_reroute(l, {{"noise", "mesh"}, {"export_gltf", "mesh"}}, {700, 160}, 0);
  add_reroute(l, {{"noise", "mesh"}, {"export_gltf", "mesh"}}, {740, 120}, 1);
  return l;
}

TEST(Layout, RoundTripsThroughTheGraphFile) {
  Document doc = chain();
  const Layout layout = sample_layout();
  ASSERT_TRUE(doc.apply_layout("layout", [&](Layout& l) {
    l = layout;
    return graph::ok_status();
  }));
  const auto dir = grotto::tests::scratch_dir("layout_round_trip");
  ASSERT_TRUE(doc.save_as((dir / "g.json").string()));
  const std::string text = grotto::tests::read_text(dir / "g.json");
  EXPECT_NE(text.find("\"view\""), std::string::npos);
  EXPECT_NE(text.find("\"#805030\""), std::string::npos);
  Document again(nodes::builtin_registry());
  ASSERT_TRUE(again.open((dir / "g.json").string()));
  EXPECT_EQ(again.layout(), layout);
  EXPECT_FALSE(again.is_dirty());
  ASSERT_TRUE(again.save());
  EXPECT_EQ(grotto::tests::read_text(dir / "g.json"), text) << "saving again changed the file";
  fs::remove_all(dir);
}

// Issue 12: reroutes and frames are view state. Adding them changes neither the content hash
// nor a byte of what `grotto eval` writes (its provenance stamp holds that hash).
TEST(Layout, NeverReachesTheContentHashOrTheEvaluatedBytes) {
  Document doc = chain();
  const auto dir = grotto::tests::scratch_dir("layout_bytes");
  ASSERT_TRUE(doc.save_as((dir / "plain.json").string()));
  ASSERT_TRUE(doc.apply_layout("layout", [&](Layout& l) {
    l = sample_layout();
    return graph::ok_status();
  }));
  ASSERT_TRUE(doc.save_as((dir / "laid-out.json").string()));
  const auto plain = graph::load_graph_file((dir / "plain.json").string(), doc.registry());
  const auto laid = graph::load_graph_file((dir / "laid-out.json").string(), doc.registry());
  ASSERT_TRUE(plain.ok());
  ASSERT_TRUE(laid.ok()) << laid.error().to_string();
  EXPECT_NE(grotto::tests::read_text(dir / "plain.json"),
            grotto::tests::read_text(dir / "laid-out.json"));
  EXPECT_EQ(graph::graph_content_hash(plain.value()), graph::graph_content_hash(laid.value()));
  for (const char* name : {"plain", "laid-out"})
    ASSERT_EQ(
        grotto::tests::run_grotto("eval '" + (dir / (std::string(name) + ".json")).string() +
                                  "' -o '" + (dir / (std::string(name) + ".glb")).string() + "'")
            .exit_code,
        0)
        << name;
  const std::string a = grotto::tests::read_text(dir / "plain.glb"),
                    b = grotto::tests::read_text(dir / "laid-out.glb");
  EXPECT_GT(a.size(), 1000u);
  EXPECT_EQ(a, b) << "a reroute or a frame changed the evaluated bytes";
  fs::remove_all(dir);
}

TEST(Layout, RemovingALinkTakesItsDotsAndUndoBringsThemBack) {
  Document doc = chain();
  const graph::Link link{{"noise", "mesh"}, {"export_gltf", "mesh"}};
  ASSERT_TRUE(doc.apply_layout("dot", [&](Layout& l) {
    add_reroute(l, link, {700, 160}, 0);
    return graph::ok_status();
  }));
  ASSERT_NE(doc.layout().find(link), nullptr);
  ASSERT_TRUE(remove_nodes(doc, {"export_gltf"}));
  EXPECT_EQ(doc.layout().find(link), nullptr) << "the dot outlived its link";
  ASSERT_TRUE(doc.undo());
  ASSERT_NE(doc.layout().find(link), nullptr);
  ASSERT_TRUE(doc.undo());  // the dot itself
  EXPECT_EQ(doc.layout().find(link), nullptr);
  EXPECT_TRUE(doc.layout().empty());
}

TEST(Layout, DotsInsertMoveAndRemoveInPathOrder) {
  Layout l;
  const graph::Link link{{"a", "out"}, {"b", "in"}};
  EXPECT_EQ(add_reroute(l, link, {1, 1}, 0), 0u);
  EXPECT_EQ(add_reroute(l, link, {3, 3}, 9), 1u);  // clamped to the end
  EXPECT_EQ(add_reroute(l, link, {2, 2}, 1), 1u);
  ASSERT_NE(l.find(link), nullptr);
  EXPECT_EQ(l.find(link)->points, (std::vector<CanvasPoint>{{1, 1}, {2, 2}, {3, 3}}));
  EXPECT_TRUE(move_reroute(l, link, 2, {4, 5}));
  EXPECT_FALSE(move_reroute(l, link, 3, {0, 0}));
  EXPECT_TRUE(remove_reroute(l, link, 0));
  EXPECT_TRUE(remove_reroute(l, link, 0));
  EXPECT_TRUE(remove_reroute(l, link, 0));
  EXPECT_TRUE(l.empty()) << "a link without dots has no entry";
}

// Untrusted input: each malformed view is refused with the field named, the document untouched.
TEST(Layout, MalformedViewIsRefusedNamingTheField) {
  const auto dir = grotto::tests::scratch_dir("layout_malformed");
  Document good = chain();
  ASSERT_TRUE(good.save_as((dir / "good.json").string()));
  const std::string text = grotto::tests::read_text(dir / "good.json");
  const auto with_view = [&](const std::string& view) {
    std::string t = text;
    t.insert(t.find('{') + 1, "\"view\": " + view + ",");
    return t;
  };
  const std::pair<std::string, std::string> cases[] = {
      {"[]", "\"view\" must be an object"},
      {"{\"frames\": 3}", "view.frames: must be an array"},
      {"{\"zoom\": 1}", "view: unknown key \"zoom\""},
      {"{\"frames\": [{\"x\": 0, \"y\": 0, \"w\": 100}]}", "view.frames[0]: has no \"h\""},
      {"{\"frames\": [{\"x\": 0, \"y\": 0, \"w\": 100, \"h\": 1e300}]}", "view.frames[0].h"},
      {"{\"frames\": [{\"x\": 0, \"y\": 0, \"w\": 100, \"h\": 100, \"color\": \"red\"}]}",
       "view.frames[0].color: must be a colour"},
      {"{\"frames\": [{\"x\": 0, \"y\": 0, \"w\": 1, \"h\": 100}]}", "smaller than 60"},
      {"{\"reroutes\": [{\"from\": \"noise\", \"to\": \"export_gltf.mesh\", \"points\": [[0, "
       "0]]}]}",
       "view.reroutes[0].from"},
      {"{\"reroutes\": [{\"from\": \"noise.mesh\", \"to\": \"export_gltf.mesh\", \"points\": []}]}",
       "view.reroutes[0].points"},
      {"{\"reroutes\": [{\"from\": \"noise.mesh\", \"to\": \"export_gltf.mesh\", \"points\": [[0, "
       "\"a\"]]}]}",
       "view.reroutes[0].points[0][1]"},
  };
  for (const auto& [view, expected] : cases) {
    const fs::path bad = dir / "bad.json";
    std::ofstream(bad, std::ios::binary) << with_view(view);
    Document doc = chain();
    const std::size_t steps = doc.undo_count();
    const auto st = doc.open(bad.string());
    ASSERT_FALSE(st.ok()) << view;
    EXPECT_NE(st.error().to_string().find(expected), std::string::npos) << view << "\n"
                                                                        << st.error().to_string();
    EXPECT_EQ(doc.undo_count(), steps) << "a refused file changed the document";
    EXPECT_EQ(doc.path(), "");
  }
  // The CLI reads such a file's graph and ignores its layout, unless "view" is not an object.
  std::ofstream(dir / "cli.json", std::ios::binary) << with_view("{\"frames\": 3}");
  EXPECT_TRUE(graph::load_graph_file((dir / "cli.json").string(), nodes::builtin_registry()).ok());
  std::ofstream(dir / "cli.json", std::ios::binary) << with_view("7");
  EXPECT_FALSE(graph::load_graph_file((dir / "cli.json").string(), nodes::builtin_registry()).ok());
  fs::remove_all(dir);
}

TEST(Layout, ALinkGivenTwiceOrADanglingOneIsHandled) {
  EXPECT_FALSE(
      parse_layout("{\"reroutes\": [{\"from\": \"a.o\", \"to\": \"b.i\", \"points\": "
                   "[[0, 0]]}, {\"from\": \"a.o\", \"to\": \"b.i\", \"points\": [[1, 1]]}]}")
          .ok());
  // Dots of a link the graph does not have (a hand merge removed it) are dropped on open.
  Layout l;
  add_reroute(l, {{"ghost", "mesh"}, {"export_gltf", "mesh"}}, {0, 0}, 0);
  const Document doc = chain();
  prune_layout(l, doc.graph());
  EXPECT_TRUE(l.empty());
}

TEST(Frames, MovingAFrameMovesItsNodesInOneUndoStep) {
  Document doc = chain();
  auto index = add_frame(doc, {"Stages", 0x4f8a4f, -30, -60, 520, 200});
  ASSERT_TRUE(index.ok());
  const std::size_t steps = doc.undo_count();
  for (int i = 0; i < 3; ++i)
    ASSERT_TRUE(move_frame(doc, index.value(), {"spline", "sweep"}, 10, 5, "frame"));
  doc.end_coalescing();
  EXPECT_EQ(doc.undo_count(), steps + 1);
  EXPECT_EQ(doc.layout().frames[0].x, 0);
  EXPECT_EQ(doc.graph().find_node("sweep")->ui, (graph::NodeUi{290, 15}));
  EXPECT_EQ(doc.graph().find_node("noise")->ui, (graph::NodeUi{520, 0}));
  ASSERT_TRUE(doc.undo());
  EXPECT_EQ(doc.layout().frames[0].x, -30);
  EXPECT_EQ(doc.graph().find_node("sweep")->ui, (graph::NodeUi{260, 0}));
}

TEST(Frames, EditsAreCheckedAndUndoable) {
  Document doc = chain();
  ASSERT_TRUE(add_frame(doc, {"a", 0x123456, 0, 0, 10, 10}).ok());
  EXPECT_EQ(doc.layout().frames[0].w, kMinFrameSize) << "a frame is at least 60 x 60";
  EXPECT_FALSE(edit_frame(doc, 0, std::string(201, 'x'), 0).ok());
  EXPECT_FALSE(edit_frame(doc, 1, "b", 0).ok()) << "no frame 1";
  ASSERT_TRUE(edit_frame(doc, 0, "Tunnels", 0x8a3b3b));
  EXPECT_EQ(doc.layout().frames[0].title, "Tunnels");
  ASSERT_TRUE(resize_frame(doc, 0, 300, 20));
  EXPECT_EQ(doc.layout().frames[0].h, kMinFrameSize);
  EXPECT_FALSE(remove_frame(doc, 3).ok());
  ASSERT_TRUE(remove_frame(doc, 0));
  EXPECT_TRUE(doc.layout().empty());
  EXPECT_TRUE(doc.is_dirty());
  ASSERT_TRUE(doc.undo());
  EXPECT_EQ(doc.layout().frames.size(), 1u);
}

}  // namespace
}  // namespace grotto::editor
