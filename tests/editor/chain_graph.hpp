// The small graph several editor tests start from, built here so they do not follow example
// files: spline -> sweep -> noise -> export_gltf, in a row 260 canvas units apart.
#pragma once

#include <gtest/gtest.h>

#include "editor/model/commands.hpp"
#include "editor/model/document.hpp"
#include "nodes/register_all.hpp"

namespace grotto::editor::tests {

inline Document chain_document() {
  Document doc(nodes::builtin_registry());
  const char* types[] = {"Spline", "Sweep", "Noise", "ExportGltf"};
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(add_node(doc, types[i], 260.0 * i, 0).ok());
  EXPECT_TRUE(connect(doc, {{"spline", "curve"}, {"sweep", "curve"}}).ok());
  EXPECT_TRUE(connect(doc, {{"sweep", "tube"}, {"noise", "mesh"}}).ok());
  EXPECT_TRUE(connect(doc, {{"noise", "mesh"}, {"export_gltf", "mesh"}}).ok());
  return doc;
}

}  // namespace grotto::editor::tests
