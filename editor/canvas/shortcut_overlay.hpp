// The F1 overlay: every shortcut of the editor in one window over the others.
#pragma once

namespace grotto::editor {

// Draws the list while `is_shown` (its close button clears it). Dear ImGui only.
void draw_shortcut_overlay(bool& is_shown);

}  // namespace grotto::editor
