// The editor's Export .glb and `grotto eval` give the same bytes for the same graph file: the
// editor evaluates the graph with the same provenance stamp the CLI writes.
#include <gtest/gtest.h>

#include <filesystem>

#include "editor/model/commands.hpp"
#include "editor/model/document.hpp"
#include "editor/model/live_eval.hpp"
#include "graph/evaluator.hpp"
#include "nodes/register_all.hpp"
#include "tests/io/cli_runner.hpp"

namespace grotto::editor {

TEST(EditorExport, SameBytesAsTheCliForTheSameFile) {
  Document doc(nodes::builtin_registry());
  ASSERT_TRUE(doc.open(tests::source_dir() + "/graphs/paper-default.json"));
  const auto graph = with_provenance(doc.snapshot());
  graph::Cache cache;
  graph::EvalOptions options;
  options.targets = {"export"};
  const auto result = graph::evaluate(*graph, cache, options);
  ASSERT_TRUE(result.ok());
  const graph::Value glb = result.output("export", "glb", *graph);
  ASSERT_TRUE(glb);
  const std::string editor_bytes(glb.type->file_bytes(glb.data.get()));

  const auto dir = tests::scratch_dir("editor_export");
  const auto out = dir / "cli.glb";
  ASSERT_EQ(tests::run_grotto("eval graphs/paper-default.json -o '" + out.string() + "'").exit_code, 0);
  EXPECT_EQ(tests::read_text(out), editor_bytes);
  EXPECT_NE(editor_bytes.find("graph_hash"), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(EditorExport, PaperCaveFromAnEmptyCanvasSavesAndEvaluatesIdenticallyWithTheCli) {
  // The walk-through through the same commands the canvas and inspector issue: add the
  // four stages to an empty document, wire them, edit params (a slider drag coalesced into one
  // undo step), save, and compare the editor's export with `grotto eval` of the saved file.
  Document doc(nodes::builtin_registry());
  const char* types[] = {"Spline", "Sweep", "Noise", "ExportGltf"};
  std::vector<std::string> ids;
  for (int i = 0; i < 4; ++i) {
    auto id = add_node(doc, types[i], 260.0 * i, 0);
    ASSERT_TRUE(id.ok());
    ids.push_back(id.value());
  }
  ASSERT_TRUE(connect(doc, {{ids[0], "curve"}, {ids[1], "curve"}}));
  ASSERT_TRUE(connect(doc, {{ids[1], "tube"}, {ids[2], "mesh"}}));
  ASSERT_TRUE(connect(doc, {{ids[2], "mesh"}, {ids[3], "mesh"}}));
  EXPECT_FALSE(connect(doc, {{ids[0], "curve"}, {ids[3], "mesh"}}));  // Curve into Mesh: refused
  for (double a : {10.0, 20.0, 35.0})
    ASSERT_TRUE(set_param(doc, ids[2], "amplitude", a, coalesce_key_for(ids[2], "amplitude")));
  ASSERT_TRUE(set_param(doc, ids[2], "scale", 0.004));
  ASSERT_TRUE(set_param(doc, ids[1], "resolution", std::int64_t{24}));

  const auto dir = tests::scratch_dir("editor_flow");
  const auto saved = dir / "my-cave.json";
  ASSERT_TRUE(doc.save_as(saved.string()));
  const auto graph = with_provenance(doc.snapshot());
  graph::Cache cache;
  graph::EvalOptions options;
  options.targets = {ids[3]};
  const auto result = graph::evaluate(*graph, cache, options);
  ASSERT_TRUE(result.ok());
  const graph::Value glb = result.output(ids[3], "glb", *graph);
  ASSERT_TRUE(glb);

  const auto out = dir / "cli.glb";
  const auto r = tests::run_grotto("eval '" + saved.string() + "' -o '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(tests::read_text(out), std::string(glb.type->file_bytes(glb.data.get())));
  std::filesystem::remove_all(dir);
}

}  // namespace grotto::editor
