#include "editor/canvas/shortcut_overlay.hpp"

#include <imgui.h>

namespace grotto::editor {

void draw_shortcut_overlay(bool& is_shown) {
  if (!is_shown) return;
  static constexpr const char* kShortcuts[][2] = {
      {"Ctrl+Z / Ctrl+Shift+Z, Ctrl+Y", "undo / redo (any panel)"},
      {"Ctrl+S", "save"},
      {"Tab, right-click on empty canvas", "add a node (type to search, Enter, Escape)"},
      {"drag from an output to empty canvas", "add a node that takes it, connected"},
      {"right-click on a node", "rename, duplicate, delete, bypass, show output, help"},
      {"double-click or Alt+click a link", "add a reroute dot (drag it; click + Delete)"},
      {"Ctrl+J; drag a frame's title / corner",
       "frame the selection; move it with its nodes / resize"},
      {"double- or right-click a frame's title", "its title, colour, delete"},
      {"Ctrl+G / Ctrl+Shift+G", "group the selection / ungroup"},
      {"double-click a group; Escape", "enter it; go back up (or click a breadcrumb)"},
      {"right-click a group", "enter, ungroup, save group as file"},
      {"right-click a param (inspector)", "expose it on the graph's interface / unexpose"},
      {"Ctrl+C / Ctrl+X / Ctrl+V", "copy / cut / paste at the cursor"},
      {"Ctrl+D, Delete", "duplicate, delete the selection"},
      {"Ctrl+A, Shift/Ctrl+click, drag on canvas", "select all, toggle, box select"},
      {"F / Home", "frame selected / all"},
      {"wheel, middle- or right-drag", "zoom, pan (canvas); zoom, orbit (viewport)"},
      {"drag a yellow point; X / Y / Z", "move a control point; constrain to an axis"},
      {"W A S D Q E (fly mode), Shift", "fly; faster"},
      {"click a number / drag it", "type a value / scrub its soft range"},
      {"F1", "this list"},
  };
  ImGui::SetNextWindowPos(ImVec2(ImGui::GetIO().DisplaySize.x * 0.5f, 80), ImGuiCond_Appearing,
                          ImVec2(0.5f, 0));
  if (ImGui::Begin("Shortcuts (F1)", &is_shown,
                   ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoCollapse)) {
    if (ImGui::BeginTable("shortcuts", 2, ImGuiTableFlags_RowBg)) {
      for (const auto& row : kShortcuts) {
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(row[0]);
        ImGui::TableNextColumn();
        ImGui::TextDisabled("%s", row[1]);
      }
      ImGui::EndTable();
    }
  }
  ImGui::End();
}

}  // namespace grotto::editor
