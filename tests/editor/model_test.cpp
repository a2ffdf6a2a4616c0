// The editing model without a window: undo/redo and coalescing, dirty flag, refused edits,
// clipboard, open/save, recovery files and the live evaluation worker.
#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <thread>

#include <tbb/parallel_for.h>

#include "editor/model/commands.hpp"
#include "editor/model/document.hpp"
#include "editor/model/live_eval.hpp"
#include "editor/model/recovery.hpp"
#include "graph/evaluator.hpp"
#include "graph/serialize.hpp"
#include "nodes/register_all.hpp"

namespace grotto::editor {
namespace {

namespace fs = std::filesystem;

std::string source_dir() {
  const char* env = std::getenv("GROTTO_SOURCE_DIR");
  return env && *env ? env : GROTTO_SOURCE_DIR_DEFAULT;
}

std::string paper_default() { return source_dir() + "/graphs/paper-default.json"; }

fs::path temp_dir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("grotto_editor_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

double param_float(const Document& doc, const std::string& node, const std::string& param) {
  return std::get<double>(doc.graph().find_node(node)->params.at(param));
}

TEST(EditorDocument, UndoRedoRestoresEachStepAndDirtyFollowsTheSavedState) {
  Document doc(nodes::builtin_registry());
  ASSERT_TRUE(doc.open(paper_default()).ok());
  EXPECT_FALSE(doc.is_dirty());
  ASSERT_TRUE(set_param(doc, "noise", "amplitude", 10.0).ok());
  ASSERT_TRUE(set_param(doc, "noise", "amplitude", 20.0).ok());
  EXPECT_TRUE(doc.is_dirty());
  EXPECT_EQ(doc.undo_count(), 2u);
  EXPECT_EQ(doc.undo_label(), "Set noise.amplitude");
  ASSERT_TRUE(doc.undo());
  EXPECT_DOUBLE_EQ(param_float(doc, "noise", "amplitude"), 10.0);
  ASSERT_TRUE(doc.undo());
  EXPECT_DOUBLE_EQ(param_float(doc, "noise", "amplitude"), 40.0);
  EXPECT_FALSE(doc.is_dirty()) << "undoing back to the opened file is clean";
  EXPECT_FALSE(doc.undo());
  ASSERT_TRUE(doc.redo());
  ASSERT_TRUE(doc.redo());
  EXPECT_DOUBLE_EQ(param_float(doc, "noise", "amplitude"), 20.0);
  EXPECT_TRUE(doc.is_dirty());
  // A new edit after an undo drops the redo branch.
  ASSERT_TRUE(doc.undo());
  ASSERT_TRUE(set_param(doc, "noise", "amplitude", 5.0).ok());
  EXPECT_FALSE(doc.can_redo());
}

TEST(EditorDocument, ContinuousDragCoalescesIntoOneUndoStep) {
  Document doc(nodes::builtin_registry());
  ASSERT_TRUE(doc.open(paper_default()).ok());
  const auto key = coalesce_key_for("noise", "amplitude");
  for (int i = 1; i <= 30; ++i)
    ASSERT_TRUE(set_param(doc, "noise", "amplitude", i * 1.0, key).ok());
  doc.end_coalescing();
  EXPECT_EQ(doc.undo_count(), 1u);
  // The next drag of the same slider is a separate step.
  ASSERT_TRUE(set_param(doc, "noise", "amplitude", 77.0, key).ok());
  EXPECT_EQ(doc.undo_count(), 2u);
  ASSERT_TRUE(doc.undo());
  EXPECT_DOUBLE_EQ(param_float(doc, "noise", "amplitude"), 30.0);
  ASSERT_TRUE(doc.undo());
  EXPECT_DOUBLE_EQ(param_float(doc, "noise", "amplitude"), 40.0);
}

TEST(EditorDocument, RefusedEditChangesNothingAndNamesTheProblem) {
  Document doc(nodes::builtin_registry());
  ASSERT_TRUE(doc.open(paper_default()).ok());
  const std::string before = graph::save_graph(doc.graph());
  const auto rev = doc.revision();
  auto s = set_param(doc, "noise", "octaves", std::int64_t{-4});
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().node, "noise");
  EXPECT_EQ(s.error().param, "octaves");
  // Curve into a Mesh input: refused by the graph's type check.
  auto c = connect(doc, {{"spline", "curve"}, {"noise", "mesh"}});
  ASSERT_FALSE(c.ok());
  // A multi-step edit failing half-way leaves no trace either.
  auto m = doc.apply("half", [](graph::Graph& g) -> graph::Status {
    if (auto st = g.remove_node("noise"); !st) return st;
    return g.add_node("x", "NoSuchType");
  });
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(graph::save_graph(doc.graph()), before);
  EXPECT_EQ(doc.revision(), rev);
  EXPECT_EQ(doc.undo_count(), 0u);
}

TEST(EditorDocument, BadFileKeepsCurrentWorkAndReportsTheLoaderMessage) {
  const auto dir = temp_dir("badfile");
  const auto bad = dir / "bad.json";
  std::ofstream(bad)
      << R"({"format": "grotto-graph", "version": 1, "nodes": {"a": {"type": "Nope"}}, "links": []})";
  Document doc(nodes::builtin_registry());
  ASSERT_TRUE(doc.open(paper_default()).ok());
  ASSERT_TRUE(set_param(doc, "noise", "amplitude", 12.0).ok());
  doc.selection() = {"noise"};
  auto s = doc.open(bad.string());
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().to_string().find("Nope"), std::string::npos) << s.error().to_string();
  EXPECT_EQ(doc.path(), paper_default());
  EXPECT_DOUBLE_EQ(param_float(doc, "noise", "amplitude"), 12.0);
  EXPECT_TRUE(doc.is_dirty());
  EXPECT_TRUE(doc.can_undo());
  EXPECT_EQ(doc.selection().count("noise"), 1u);
  fs::remove_all(dir);
}

TEST(EditorDocument, SaveWritesACanonicalFileThatLoadsIdentically) {
  const auto dir = temp_dir("save");
  Document doc(nodes::builtin_registry());
  ASSERT_TRUE(doc.open(paper_default()).ok());
  ASSERT_TRUE(set_param(doc, "noise", "seed", std::int64_t{7}).ok());
  ASSERT_TRUE(move_nodes(doc, {"noise"}, 10, 20).ok());
  const auto out = dir / "edited.json";
  ASSERT_TRUE(doc.save_as(out.string()).ok());
  EXPECT_FALSE(doc.is_dirty());
  EXPECT_EQ(doc.path(), out.string());
  auto reloaded = graph::load_graph_file(out.string(), nodes::builtin_registry());
  ASSERT_TRUE(reloaded.ok());
  EXPECT_EQ(graph::save_graph(reloaded.value()), graph::save_graph(doc.graph()));
  EXPECT_EQ(read_text(out), graph::save_graph(doc.graph()));
  fs::remove_all(dir);
}

TEST(EditorCommands, MovingNodesChangesNoCacheKey) {
  Document doc(nodes::builtin_registry());
  ASSERT_TRUE(doc.open(paper_default()).ok());
  const auto keys = graph::cache_keys(doc.graph());
  ASSERT_TRUE(move_nodes(doc, {"noise", "sweep"}, 100, -50, "move").ok());
  EXPECT_EQ(doc.graph().find_node("noise")->ui.x, 620.0);
  EXPECT_EQ(graph::cache_keys(doc.graph()), keys);
  EXPECT_TRUE(doc.is_dirty()) << "positions are saved in the file";
}

TEST(EditorCommands, AddNodeGetsAUniqueSnakeCaseId) {
  Document doc(nodes::builtin_registry());
  auto a = add_node(doc, "ExportGltf", 1, 2);
  auto b = add_node(doc, "ExportGltf", 3, 4);
  ASSERT_TRUE(a.ok());
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(a.value(), "export_gltf");
  EXPECT_EQ(b.value(), "export_gltf_2");
  EXPECT_EQ(doc.graph().find_node("export_gltf_2")->ui.y, 4.0);
  EXPECT_FALSE(add_node(doc, "NoSuchType", 0, 0).ok());
  EXPECT_EQ(doc.graph().nodes().size(), 2u);
}

TEST(EditorCommands, RemoveNodesTakesTheirLinksAndUndoBringsThemBack) {
  Document doc(nodes::builtin_registry());
  ASSERT_TRUE(doc.open(paper_default()).ok());
  doc.selection() = {"sweep"};
  const auto links = doc.graph().links();
  ASSERT_TRUE(remove_nodes(doc, {"sweep"}).ok());
  EXPECT_EQ(doc.graph().find_node("sweep"), nullptr);
  // spline.curve -> sweep.curve, sweep.tube -> noise.mesh, sweep.tunnel -> noise.tunnel.
  EXPECT_EQ(doc.graph().links().size(), links.size() - 3);
  EXPECT_TRUE(doc.selection().empty()) << "selection drops removed nodes";
  ASSERT_TRUE(doc.undo());
  EXPECT_EQ(doc.graph().links(), links);
}

// Issue 16: `+` inserted an exact copy of the row, at once an error ("points[2] and points[3]
// coincide").
TEST(EditorCommands, InsertingAControlPointNeverCoincidesWithANeighbour) {
  graph::Table t;
  t.rows = {{graph::Vec3{0, 0, 0}, graph::Vec3{10, 0, 0}, 1.0},
            {graph::Vec3{1000, 200, 0}, std::monostate{}, 1.5}};
  const graph::Table mid = insert_row_after(t, 0, 0, 1);
  ASSERT_EQ(mid.rows.size(), 3u);
  EXPECT_EQ(std::get<graph::Vec3>(mid.rows[1][0]), (graph::Vec3{500, 100, 0}));
  EXPECT_TRUE(std::holds_alternative<std::monostate>(mid.rows[1][1])) << "tangent left derived";
  EXPECT_EQ(std::get<double>(mid.rows[1][2]), 1.0) << "other cells copied";
  EXPECT_EQ(mid.rows[2], t.rows[1]);
  const graph::Table end = insert_row_after(t, 1, 0, 1);
  ASSERT_EQ(end.rows.size(), 3u);
  EXPECT_EQ(std::get<graph::Vec3>(end.rows[2][0]), (graph::Vec3{2000, 400, 0}));
  // The real Spline accepts the result.
  Document doc(nodes::builtin_registry());
  ASSERT_TRUE(add_node(doc, "Spline", 0, 0).ok());
  const auto points = std::get<graph::Table>(doc.graph().find_node("spline")->params.at("points"));
  for (std::size_t r = 0; r < points.rows.size(); ++r) {
    ASSERT_TRUE(set_param(doc, "spline", "points", insert_row_after(points, r, 0, 1)).ok()) << r;
    graph::Cache cache;
    const auto result = graph::evaluate(doc.graph(), cache);
    EXPECT_TRUE(result.ok()) << "row " << r << ": " << result.report("spline")->error.to_string();
  }
}

TEST(EditorClipboard, CopyPasteRenamesAndKeepsInternalLinks) {
  Document doc(nodes::builtin_registry());
  ASSERT_TRUE(doc.open(paper_default()).ok());
  ASSERT_TRUE(set_param(doc, "noise", "seed", std::int64_t{3}).ok());
  const std::string text = copy_nodes(doc.graph(), {"sweep", "noise"});
  // The clipboard is a graph file: it loads on its own.
  auto as_file = graph::load_graph(text, nodes::builtin_registry());
  ASSERT_TRUE(as_file.ok()) << as_file.error().to_string();
  EXPECT_EQ(as_file.value().nodes().size(), 2u);
  // sweep.tube -> noise.mesh and sweep.tunnel -> noise.tunnel, not the links to outside.
  EXPECT_EQ(as_file.value().links().size(), 2u) << "only the links between copied nodes";
  auto pasted = paste_nodes(doc, text, 0, 200);
  ASSERT_TRUE(pasted.ok()) << pasted.error().to_string();
  ASSERT_EQ(pasted.value().size(), 2u);
  EXPECT_EQ(pasted.value()[0], "noise_2");
  EXPECT_EQ(pasted.value()[1], "sweep_2");
  EXPECT_EQ(std::get<std::int64_t>(doc.graph().find_node("noise_2")->params.at("seed")), 3);
  EXPECT_EQ(doc.graph().find_node("sweep_2")->ui.y, doc.graph().find_node("sweep")->ui.y + 200);
  EXPECT_EQ(doc.graph().links_into("noise_2", "mesh").size(), 1u);
  EXPECT_EQ(doc.graph().links_into("noise_2", "mesh")[0].from.node, "sweep_2");
  ASSERT_TRUE(doc.undo());
  EXPECT_EQ(doc.graph().find_node("noise_2"), nullptr) << "paste is one undo step";
}

TEST(EditorClipboard, PastingGarbageChangesNothing) {
  Document doc(nodes::builtin_registry());
  ASSERT_TRUE(doc.open(paper_default()).ok());
  auto pasted = paste_nodes(doc, "this is not json", 0, 0);
  ASSERT_FALSE(pasted.ok());
  EXPECT_FALSE(pasted.error().message.empty());
  EXPECT_EQ(doc.undo_count(), 0u);
}

TEST(EditorClipboard, DuplicateSelectsTheCopies) {
  Document doc(nodes::builtin_registry());
  ASSERT_TRUE(doc.open(paper_default()).ok());
  doc.selection() = {"spline"};
  ASSERT_TRUE(duplicate_selection(doc, 30, 30).ok());
  EXPECT_EQ(doc.selection(), Selection{"spline_2"});
  EXPECT_EQ(doc.graph().find_node("spline_2")->params, doc.graph().find_node("spline")->params);
}

TEST(EditorRecovery, AutosaveWritesWhileDirtyAndRestoresAsUnsavedWork) {
  const auto dir = temp_dir("recovery");
  const auto file = dir / "cave.json";
  fs::copy_file(paper_default(), file);
  Document doc(nodes::builtin_registry());
  ASSERT_TRUE(doc.open(file.string()).ok());
  Autosaver autosaver(5.0);
  ASSERT_TRUE(autosaver.tick(doc, 0.0).ok());
  EXPECT_FALSE(fs::exists(recovery_path(file.string()))) << "a clean document leaves no file";
  ASSERT_TRUE(set_param(doc, "noise", "amplitude", 9.0).ok());
  ASSERT_TRUE(autosaver.tick(doc, 1.0).ok());
  EXPECT_FALSE(fs::exists(recovery_path(file.string()))) << "at most once per interval";
  ASSERT_TRUE(autosaver.tick(doc, 6.0).ok());
  ASSERT_TRUE(fs::exists(recovery_path(file.string())));

  // "Crash": a new editor finds the recovery file for the same graph.
  auto text = find_recovery(file.string());
  ASSERT_TRUE(text.has_value());
  Document again(nodes::builtin_registry());
  ASSERT_TRUE(again.restore(*text, file.string()).ok());
  EXPECT_DOUBLE_EQ(param_float(again, "noise", "amplitude"), 9.0);
  EXPECT_TRUE(again.is_dirty());
  EXPECT_EQ(again.path(), file.string());

  // Saving cleans up.
  ASSERT_TRUE(doc.save().ok());
  ASSERT_TRUE(autosaver.flush(doc).ok());
  EXPECT_FALSE(fs::exists(recovery_path(file.string())));
  EXPECT_FALSE(find_recovery(file.string()).has_value());
  fs::remove_all(dir);
}

// Opens `file`, makes one edit and autosaves it: its recovery file is there.
Document edit_and_autosave(const fs::path& file, Autosaver& autosaver) {
  Document doc(nodes::builtin_registry());
  EXPECT_TRUE(doc.open(file.string()).ok());
  EXPECT_TRUE(set_param(doc, "noise", "amplitude", 9.0).ok());
  EXPECT_TRUE(autosaver.flush(doc).ok());
  EXPECT_TRUE(fs::exists(recovery_path(file.string())));
  return doc;
}

// Issue 16: the recovery file goes only after a save or the user discarding. Opening the graph
// (clean) and autosaving must not delete a file a crashed session left.
TEST(EditorRecovery, ACrashedSessionsFileStaysUntilTheUserDecides) {
  const auto dir = temp_dir("recovery_kept");
  const auto file = dir / "cave.json";
  fs::copy_file(paper_default(), file);
  {
    Autosaver crashed;
    (void)edit_and_autosave(file, crashed);
  }
  Document doc(nodes::builtin_registry());
  ASSERT_TRUE(doc.open(file.string()).ok());
  Autosaver autosaver;
  ASSERT_TRUE(autosaver.tick(doc, 0.0).ok());
  ASSERT_TRUE(autosaver.flush(doc).ok());
  EXPECT_TRUE(fs::exists(recovery_path(file.string()))) << "deleted before the user chose";
  // A new document replacing this one (File > New) keeps it as well.
  autosaver.forget();
  doc.reset();
  ASSERT_TRUE(autosaver.flush(doc).ok());
  EXPECT_TRUE(fs::exists(recovery_path(file.string())));
  fs::remove_all(dir);
}

// Issue 12: re-opening a file saved under another name offered to "recover unsaved work".
TEST(EditorRecovery, SaveAsRemovesTheRecoveryFileOfTheOldName) {
  const auto dir = temp_dir("recovery_save_as");
  const auto a = dir / "a.json", b = dir / "b.json";
  fs::copy_file(paper_default(), a);
  Autosaver autosaver;
  Document doc = edit_and_autosave(a, autosaver);
  ASSERT_TRUE(doc.save_as(b.string()).ok());
  autosaver.discard(doc);
  EXPECT_FALSE(find_recovery(a.string()).has_value());
  EXPECT_FALSE(find_recovery(b.string()).has_value());
  fs::remove_all(dir);
}

TEST(EditorLiveEval, EvaluatesInTheBackgroundAndSkipsViewOnlyChanges) {
  Document doc(nodes::builtin_registry());
  ASSERT_TRUE(doc.open(paper_default()).ok());
  LiveEvaluator live;
  EXPECT_EQ(live.latest(), nullptr);
  EXPECT_TRUE(live.submit(doc.snapshot(), doc.revision(), {"noise"}));
  ASSERT_TRUE(live.wait_idle(60));
  auto first = live.latest();
  ASSERT_NE(first, nullptr);
  EXPECT_TRUE(first->result.ok());
  EXPECT_EQ(first->revision, doc.revision());
  EXPECT_TRUE(first->result.output("noise", "mesh", *first->graph));

  ASSERT_TRUE(move_nodes(doc, {"noise"}, 5, 5).ok());
  EXPECT_FALSE(live.submit(doc.snapshot(), doc.revision(), {"noise"}))
      << "moving a node must not re-evaluate";

  ASSERT_TRUE(set_param(doc, "noise", "seed", std::int64_t{5}).ok());
  EXPECT_TRUE(live.submit(doc.snapshot(), doc.revision(), {"noise"}));
  ASSERT_TRUE(live.wait_idle(60));
  auto second = live.latest();
  ASSERT_NE(second, first);
  EXPECT_EQ(second->revision, doc.revision());
  const auto* spline = second->result.report("spline");
  ASSERT_NE(spline, nullptr);
  EXPECT_NE(spline->status, graph::NodeStatus::kComputed) << "only the edited node and below rerun";
  EXPECT_EQ(second->result.report("noise")->status, graph::NodeStatus::kComputed);
}

TEST(EditorLiveEval, BurstOfEditsEndsWithTheNewestGraph) {
  Document doc(nodes::builtin_registry());
  ASSERT_TRUE(doc.open(paper_default()).ok());
  LiveEvaluator live;
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(set_param(doc, "noise", "seed", std::int64_t{i}).ok());
    live.submit(doc.snapshot(), doc.revision(), {"noise"});
  }
  ASSERT_TRUE(live.wait_idle(60));
  auto last = live.latest();
  ASSERT_NE(last, nullptr);
  EXPECT_EQ(last->revision, doc.revision()) << "the newest submission is always evaluated";
  const auto st = live.status();
  EXPECT_FALSE(st.is_busy);
  EXPECT_EQ(st.evaluations + st.cancelled, 20u) << "each submission finished or was superseded";
}

// The nice value of each thread of this process, by thread id (Linux: /proc/self/task).
std::map<long, int> thread_nice_values() {
  std::map<long, int> nice;
  for (const auto& task : fs::directory_iterator("/proc/self/task")) {
    std::ifstream in(task.path() / "stat");
    std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    // Fields after the command, which is in parentheses: state is field 3, nice field 19.
    std::istringstream rest(stat.substr(stat.rfind(')') + 2));
    std::string field;
    for (int i = 3; i < 19 && rest >> field; ++i) {
    }
    int value = 0;
    if (rest >> value) nice[std::stol(task.path().filename().string())] = value;
  }
  return nice;
}

TEST(EditorLiveEval, EvaluationThreadsRunBelowTheUiThreadsPriority) {
  // TBB's workers start here, from the UI thread, with its priority (as when the UI uses TBB
  // before the first evaluation): the evaluation must lower them when they help it.
  std::atomic<int> sum{0};
  tbb::parallel_for(0, 1 << 16, [&](int i) { sum += i & 1; });
  ASSERT_EQ(sum.load(), 1 << 15);
  Document doc(nodes::builtin_registry());
  ASSERT_TRUE(doc.open(paper_default()).ok());
  LiveEvaluator live;
  EXPECT_TRUE(live.submit(doc.snapshot(), doc.revision()));  // all of it: Boolean's loops too
  ASSERT_TRUE(live.wait_idle(60));
  ASSERT_NE(live.latest(), nullptr);
  ASSERT_TRUE(live.latest()->result.ok());
  const auto nice = thread_nice_values();
  const long self = static_cast<long>(getpid());  // this test runs on the main thread
  ASSERT_TRUE(nice.count(self));
  EXPECT_EQ(nice.at(self), 0) << "the UI thread keeps its priority";
  std::size_t lowered = 0;
  for (const auto& [tid, value] : nice) lowered += value == kBackgroundNice;
  // The evaluator's worker, and TBB's workers when the machine has more than one core.
  EXPECT_GE(lowered, std::thread::hardware_concurrency() > 1 ? 2u : 1u);
}

}  // namespace
}  // namespace grotto::editor
