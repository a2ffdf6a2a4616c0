// The editor's Export .glb and `grotto eval` give the same bytes for the same graph file: the
// editor evaluates the graph with the same provenance stamp the CLI writes.
#include <gtest/gtest.h>

#include <filesystem>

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

}  // namespace grotto::editor
