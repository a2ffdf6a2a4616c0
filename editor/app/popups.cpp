// The modal popups. App::modal_ says which one is shown: asking for a modal (show_modal) while
// another is up replaces it, so two are never open at once.
#include <imgui.h>

#include "editor/app/app.hpp"

namespace grotto::editor {

const char* modal_title(Modal modal) {
  switch (modal) {
    case Modal::kNone:
      return "";
    case Modal::kLoadError:
      return "Could not open the graph";
    case Modal::kOpen:
      return "Open graph";
    case Modal::kSaveAs:
      return "Save graph as";
    case Modal::kExport:
      return "Export .glb";
    case Modal::kSaveGroup:
      return "Save group as file";
    case Modal::kRecovery:
      return "Recover unsaved work?";
    case Modal::kReplace:
      return "Discard unsaved changes?";
    case Modal::kQuit:
      return "Unsaved changes";
  }
  return "";
}

void App::show_modal(Modal modal) {
  modal_ = modal;
  is_modal_opening_ = modal != Modal::kNone;
}

// Closes the modal being drawn; a modal asked for while it was drawn stays asked for.
void App::close_modal() {
  ImGui::CloseCurrentPopup();
  if (!is_modal_opening_) modal_ = Modal::kNone;
}

// Begins the popup of modal_ (opening it first when it was just asked for); true while it is
// drawn, then the caller ends it.
bool App::begin_modal() {
  const char* title = modal_title(modal_);
  if (is_modal_opening_) {
    // Opened from the top level, a popup replaces any other one open.
    ImGui::OpenPopup(title);
    is_modal_opening_ = false;
  }
  if (!ImGui::BeginPopupModal(title, nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    modal_ = Modal::kNone;  // closed by ImGui
    return false;
  }
  drawn_modal_ = title;
  return true;
}

void App::popups() {
  if (modal_ == Modal::kNone || !begin_modal()) return;
  switch (modal_) {
    case Modal::kNone:
      break;
    case Modal::kLoadError:
      load_error_popup();
      break;
    case Modal::kOpen:
      path_popup("Open", &App::open);
      break;
    case Modal::kSaveAs:
      path_popup("Save", &App::save);
      break;
    case Modal::kExport:
      path_popup("Export", &App::start_export);
      break;
    case Modal::kSaveGroup:
      path_popup("Save", &App::save_group);
      break;
    case Modal::kRecovery:
      recovery_popup();
      break;
    case Modal::kReplace:
      replace_popup();
      break;
    case Modal::kQuit:
      quit_popup();
      break;
  }
  ImGui::EndPopup();
}

void App::load_error_popup() {
  ImGui::Text("%s", load_error_.first.c_str());
  ImGui::PushTextWrapPos(ImGui::GetFontSize() * 50);
  ImGui::TextColored({1.0f, 0.6f, 0.4f, 1.0f}, "%s", load_error_.second.c_str());
  ImGui::PopTextWrapPos();
  ImGui::TextDisabled("Your current work is unchanged.");
  const bool is_ok = ImGui::Button("OK");
  note("popup/OK");
  if (is_ok || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape), false)) close_modal();
}

// Open, Save As, Export and Save group: the file browser (editor/canvas/file_browser.hpp).
void App::path_popup(const char* button, void (App::*action)(const std::string&)) {
  const bool is_enter = draw_file_browser(browser_, 560);
  note("popup/path");
  const bool is_pressed = ImGui::Button(button);
  note(std::string("popup/") + button);
  if ((is_pressed || is_enter) && accept_file_browser(browser_)) {
    close_modal();
    (this->*action)(chosen_path(browser_));
  }
  ImGui::SameLine();
  if (ImGui::Button("Cancel")) close_modal();
  note("popup/Cancel");
}

void App::recovery_popup() {
  ImGui::Text("The last session of %s ended with unsaved changes.",
              doc_.path().empty() ? "an untitled graph" : doc_.path().c_str());
  const bool is_restore = ImGui::Button("Restore");
  note("popup/Restore");
  if (is_restore) {
    close_modal();
    replace_document("restore the recovered work", [this, path = doc_.path()] {
      if (auto st = doc_.restore(recovery_text_, path); !st)
        set_status("recovery file unreadable: " + st.error().to_string(), true);
      else
        set_status("restored the unsaved work of the last session");
    });
  }
  ImGui::SameLine();
  if (ImGui::Button("Discard")) {
    remove_recovery(doc_.path());
    close_modal();
  }
  note("popup/Discard");
}

void App::replace_popup() {
  ImGui::Text("%s has unsaved changes. Save them before you %s?",
              doc_.path().empty() ? "The untitled graph" : doc_.path().c_str(),
              pending_replace_what_.c_str());
  auto go = [this] {
    auto action = std::move(pending_replace_);
    pending_replace_ = nullptr;
    if (action) action();
  };
  if (!doc_.path().empty()) {
    const bool is_save = ImGui::Button("Save");
    note("popup/Save");
    if (is_save) {
      close_modal();
      save("");
      if (!doc_.is_dirty()) go();
    }
    ImGui::SameLine();
  }
  const bool is_discard = ImGui::Button("Discard changes");
  note("popup/Discard changes");
  if (is_discard) {
    close_modal();
    autosaver_.discard(doc_);  // the user chose: the recovery file goes too
    go();
  }
  ImGui::SameLine();
  if (ImGui::Button("Cancel")) {
    pending_replace_ = nullptr;
    close_modal();
  }
  note("popup/Cancel");
}

void App::quit_popup() {
  ImGui::Text("Save changes to %s before quitting?",
              doc_.path().empty() ? "untitled" : doc_.path().c_str());
  if (ImGui::Button("Save")) {
    close_modal();
    if (doc_.path().empty()) {
      browse(Modal::kSaveAs, "", ".json", false);
    } else {
      save("");
      if (!doc_.is_dirty()) wants_quit_ = true;
    }
  }
  ImGui::SameLine();
  if (ImGui::Button("Quit without saving")) {
    autosaver_.discard(doc_);
    doc_.reset();  // clean: the next quit check passes
    wants_quit_ = true;
    close_modal();
  }
  ImGui::SameLine();
  if (ImGui::Button("Cancel")) close_modal();
}

}  // namespace grotto::editor
