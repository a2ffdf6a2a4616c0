// The control point picked in the inspector's table or the viewport: view state shared by both
// panels (drawn highlighted, preferred when handles overlap). Never part of the graph.
#pragma once

#include <string>

namespace grotto::editor {

struct PickedPoint {
  std::string node;  // the node of the control table, "" = none
  int row = -1;
  bool is(const std::string& n, int r) const { return row == r && node == n; }
};

}  // namespace grotto::editor
