#include "editor/app/layout.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "graph/serialize.hpp"

namespace grotto::editor {
namespace {

// `fraction` of `extent`, floored to a pixel and kept `min_size` away from both ends (the middle
// when the extent is too small for that).
float clamped_share(float fraction, float extent, float min_size) {
  // The epsilon keeps a split made at pixel x (split_at_x) at x despite float rounding.
  const float share = std::floor(extent * fraction + 1e-3f);
  if (extent < 2 * min_size) return std::floor(extent / 2);
  return std::clamp(share, min_size, extent - min_size);
}

}  // namespace

PanelRects layout_panels(const PanelSplit& split, float width, float height, float top) {
  width = std::max(width, 0.0f);
  const float below = std::max(height - top, 0.0f);
  const float left_w = clamped_share(split.canvas_fraction, width, kMinPanelWidth);
  const float view_h = clamped_share(split.viewport_fraction, below, kMinPanelHeight);
  PanelRects r;
  r.canvas = {0, top, left_w, below};
  r.viewport = {left_w, top, width - left_w, view_h};
  r.inspector = {left_w, top + view_h, width - left_w, below - view_h};
  return r;
}

PanelSplit split_at_x(PanelSplit split, float x, float width) {
  if (width > 0) split.canvas_fraction = std::clamp(x / width, 0.0f, 1.0f);
  return split;
}

PanelSplit split_at_y(PanelSplit split, float y, float height, float top) {
  if (height > top) split.viewport_fraction = std::clamp((y - top) / (height - top), 0.0f, 1.0f);
  return split;
}

PanelSplit load_panel_split(const std::string& path) {
  std::ifstream in(path);
  double canvas = -1, viewport = -1;
  if (!(in >> canvas >> viewport)) return {};
  auto is_fraction = [](double f) { return std::isfinite(f) && f >= 0 && f <= 1; };
  if (!is_fraction(canvas) || !is_fraction(viewport)) return {};
  return {static_cast<float>(canvas), static_cast<float>(viewport)};
}

bool save_panel_split(const std::string& path, const PanelSplit& split) {
  std::error_code ec;
  const auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  char text[64];
  std::snprintf(text, sizeof text, "%.6f %.6f\n", split.canvas_fraction, split.viewport_fraction);
  return graph::write_file_atomic(path, text).ok();
}

}  // namespace grotto::editor
