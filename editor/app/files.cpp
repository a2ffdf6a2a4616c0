// The files and recovery flow: New, Open, Save, Save As, Export, Save group as file, and the
// question asked before anything replaces unsaved work.
#include <cstdio>
#include <filesystem>

#include "editor/app/app.hpp"
#include "editor/model/grouping.hpp"
#include "graph/serialize.hpp"

namespace grotto::editor {

void App::set_status(std::string text, bool is_warning) {
  status_ = std::move(text);
  is_status_warning_ = is_warning;
  status_revision_ = doc_.revision();
}

// The menu-bar messages describe the last action: the next change of the graph clears them.
void App::age_messages() {
  if (canvas_.message != seen_canvas_message_) {
    seen_canvas_message_ = canvas_.message;
    status_.clear();  // a newer message from the canvas or inspector
    status_revision_ = doc_.revision();
  }
  if (doc_.revision() != status_revision_) {
    status_.clear();
    canvas_.message.clear();
    seen_canvas_message_.clear();
    status_revision_ = doc_.revision();
  }
}

// Runs `action` (which replaces the document) now if there is nothing unsaved, else after the
// user chose to discard or save the changes.
void App::replace_document(const std::string& what, std::function<void()> action) {
  if (!doc_.is_dirty() || is_screenshot_) {
    action();
    return;
  }
  pending_replace_ = std::move(action);
  pending_replace_what_ = what;
  show_modal(Modal::kReplace);
}

void App::replaced() {
  autosaver_.forget();  // never delete the old document's recovery file here
  const ImDrawCallback fill = canvas_.opaque_fill;  // how the window paints, not the document's
  canvas_ = CanvasState{};
  canvas_.opaque_fill = fill;
  viewport_.state().is_framed = false;
}

void App::open_now(const std::string& path) {
  if (auto st = doc_.open(path); !st) {
    set_status("could not open " + path + ": " + st.error().to_string(), true);
    load_error_ = {path, st.error().to_string()};  // the whole message, in a popup
    if (!is_screenshot_) show_modal(Modal::kLoadError);
    std::fprintf(stderr, "error: %s: %s\n", path.c_str(), st.error().to_string().c_str());
    return;
  }
  replaced();
  set_status("opened " + path);
  if (!is_screenshot_) recent_files_ = add_recent_file(path);
  offer_recovery(path);
}

void App::open(const std::string& path) {
  replace_document("open " + path, [this, path] { open_now(path); });
}

void App::offer_recovery(const std::string& path) {
  if (is_screenshot_) return;
  if (auto text = find_recovery(path)) {
    recovery_text_ = *text;
    show_modal(Modal::kRecovery);
  }
}

void App::new_document() {
  replace_document("start a new graph", [this] {
    doc_.reset();
    replaced();
    set_status("new graph");
  });
}

void App::save(const std::string& path) {
  const std::string before = doc_.path();
  auto st = path.empty() ? doc_.save() : doc_.save_as(path);
  if (!st) {
    set_status("save failed: " + st.error().to_string(), true);
    return;
  }
  autosaver_.discard(doc_);
  if (before != doc_.path()) remove_recovery(before);  // saved under another name
  if (!is_screenshot_) recent_files_ = add_recent_file(doc_.path());
  set_status("saved " + doc_.path());
  // A graph that does not evaluate is saved (it is the user's work) but not silently: `grotto
  // eval` would refuse it.
  if (const auto r = live_.latest(); r && !r->result.ok() && !live_.status().is_busy)
    for (const auto& n : r->result.nodes)
      if (n.status == graph::NodeStatus::kFailed) {
        set_status("saved " + doc_.path() +
                       ", but it does not evaluate (grotto eval will fail): " + n.error.to_string(),
                   true);
        break;
      }
}

void App::save_shortcut() {
  if (doc_.path().empty())
    browse(Modal::kSaveAs, "", ".json", false);
  else
    save("");
}

void App::browse(Modal modal, const std::string& path, const char* extension, bool is_open) {
  browser_ = make_file_browser(path, extension, is_open);
  show_modal(modal);
}

void App::start_export(const std::string& path) {
  pending_export_ = path;
  set_status("exporting " + path + "...");
}

// Writes the export node's file once an evaluation of the current graph has produced it.
void App::finish_export() {
  if (pending_export_.empty() || live_.status().is_busy) return;
  const auto r = live_.latest();
  if (!r) return;
  for (const auto& [id, n] : r->graph->nodes())
    for (const auto& p : r->graph->decl(n).outputs) {
      const graph::Value v = r->result.output(id, p.name, *r->graph);
      if (!v || !v.type || !v.type->file_bytes) continue;
      std::error_code ec;
      const auto parent = std::filesystem::path(pending_export_).parent_path();
      if (!parent.empty()) std::filesystem::create_directories(parent, ec);
      auto st = graph::write_file_atomic(pending_export_, v.type->file_bytes(v.data.get()));
      if (st)
        set_status("exported " + pending_export_);
      else
        set_status("export failed: " + st.error().to_string(), true);
      pending_export_.clear();
      return;
    }
  if (!r->result.ok()) {
    set_status("export failed: the graph does not evaluate (see the red nodes)", true);
    pending_export_.clear();
  }
}

// "Save group as file...": the node menu asked; the file browser starts in the graph's folder.
void App::ask_save_group() {
  if (canvas_.save_group_node.empty()) return;
  save_group_node_ = std::move(canvas_.save_group_node);
  canvas_.save_group_node.clear();
  if (doc_.path().empty()) {
    set_status("save the graph first: a subgraph's path is written relative to its file", true);
    return;
  }
  const auto dir = std::filesystem::path(doc_.path()).parent_path();
  browse(Modal::kSaveGroup, (dir / (save_group_node_ + ".json")).string(), ".json", false);
}

void App::save_group(const std::string& path) {
  if (auto st = save_group_as_file(doc_, doc_.scope(), save_group_node_, path); !st)
    set_status("save group: " + st.error().to_string(), true);
  else
    set_status("saved group " + save_group_node_ + " as " + path + "; it is a Subgraph node now");
}

}  // namespace grotto::editor
