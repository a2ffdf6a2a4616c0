// The menu bar: File and Edit menus, the document's title, the evaluation's progress and the
// message of the last action.
#include <imgui.h>

#include "editor/app/app.hpp"

namespace grotto::editor {

void App::menu_bar() {
  if (!ImGui::BeginMainMenuBar()) return;
  const bool is_file_menu = ImGui::BeginMenu("File");
  note("menu/File");
  if (is_file_menu) {
    if (ImGui::MenuItem("New")) new_document();
    note("menu/New");
    if (ImGui::MenuItem("Open...")) browse(Modal::kOpen, doc_.path(), ".json", true);
    note("menu/Open");
    if (ImGui::BeginMenu("Open Recent", !recent_files_.empty())) {
      for (const auto& f : recent_files_)
        if (ImGui::MenuItem(f.c_str())) open(f);
      ImGui::EndMenu();
    }
    if (ImGui::MenuItem("Save", "Ctrl+S")) save_shortcut();
    note("menu/Save");
    if (ImGui::MenuItem("Save As...")) browse(Modal::kSaveAs, doc_.path(), ".json", false);
    note("menu/Save As");
    if (ImGui::MenuItem("Export .glb...")) browse(Modal::kExport, "out/cave.glb", ".glb", false);
    note("menu/Export");
    ImGui::Separator();
    if (ImGui::MenuItem("Quit")) wants_quit_ = true;
    note("menu/Quit");
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Edit")) {
    const std::string u = "Undo " + doc_.undo_label(), r = "Redo " + doc_.redo_label();
    if (ImGui::MenuItem(u.c_str(), "Ctrl+Z", false, doc_.can_undo())) doc_.undo();
    if (ImGui::MenuItem(r.c_str(), "Ctrl+Shift+Z", false, doc_.can_redo())) doc_.redo();
    ImGui::Separator();
    const bool has_selection = !doc_.selection().empty();
    const struct {
      const char* label;
      const char* keys;
      bool is_enabled;
      CanvasCommand command;
    } items[] = {
        {"Cut", "Ctrl+X", has_selection, CanvasCommand::kCut},
        {"Copy", "Ctrl+C", has_selection, CanvasCommand::kCopy},
        {"Paste", "Ctrl+V", true, CanvasCommand::kPaste},
        {"Duplicate", "Ctrl+D", has_selection, CanvasCommand::kDuplicate},
        {"Delete", "Del", has_selection, CanvasCommand::kDelete},
        {"Select all", "Ctrl+A", true, CanvasCommand::kSelectAll},
        {"Frame selected", "F", has_selection, CanvasCommand::kFrameSelected},
    };
    for (const auto& item : items)
      if (ImGui::MenuItem(item.label, item.keys, false, item.is_enabled))
        run_canvas_command(doc_, canvas_, item.command);
    if (ImGui::MenuItem("Frame all", "Home"))
      run_canvas_command(doc_, canvas_, CanvasCommand::kFrameAll);
    ImGui::EndMenu();
  }
  const auto st = live_.status();
  const std::string title =
      (doc_.path().empty() ? std::string("untitled") : doc_.path()) + (doc_.is_dirty() ? " *" : "");
  ImGui::TextDisabled("| %s |", title.c_str());
  if (st.is_busy)
    ImGui::Text("evaluating %s %d%%", st.running_node.c_str(), static_cast<int>(st.fraction * 100));
  else if (const auto r = live_.latest())
    ImGui::TextDisabled("evaluated in %.1f ms", r->result.total_ms);
  if (!canvas_.message.empty())
    ImGui::TextColored({1.0f, 0.6f, 0.4f, 1.0f}, "%s", canvas_.message.c_str());
  else if (!status_.empty())
    ImGui::TextColored(
        is_status_warning_ ? ImVec4{1.0f, 0.6f, 0.4f, 1.0f} : ImVec4{0.7f, 0.8f, 0.7f, 1.0f}, "%s",
        status_.c_str());
  ImGui::EndMainMenuBar();
}

}  // namespace grotto::editor
