// The Spreadsheet tab beside the inspector: what the viewport shows, as numbers (counts,
// bounds, per-attribute ranges, one row per instance). Draws into the current ImGui window.
#pragma once

#include "editor/viewport/output_stats.hpp"

namespace grotto::editor {

// Draws `stats`; the instance list scrolls and draws only its visible rows.
void draw_spreadsheet(const OutputStats& stats);

}  // namespace grotto::editor
