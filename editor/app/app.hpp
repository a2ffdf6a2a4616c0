// The editor's controller: the document, the live evaluation, the three panels and their
// layout, the menus, the modal popups and the files/recovery flow. It draws one ImGui frame at a
// time into the current context (frame()); the window, GL context and frame loop belong to
// editor/main.cpp and editor/platform/. No GLFW or GL call is made here except through the
// viewport (app.cpp uses GLFW's key codes, which ImGui 1.86's GLFW backend indexes keys by).
#pragma once

#include <array>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "editor/app/layout.hpp"
#include "editor/canvas/canvas.hpp"
#include "editor/canvas/file_browser.hpp"
#include "editor/model/document.hpp"
#include "editor/model/live_eval.hpp"
#include "editor/model/recovery.hpp"
#include "editor/test_hook.hpp"
#include "editor/viewport/viewport.hpp"

namespace grotto::editor {

// The modal popup open (or about to open). One value, so two modals are never open at once:
// asking for one while another is up replaces it.
enum class Modal {
  kNone,
  kLoadError,  // a file failed to load: the loader's whole message
  kOpen,  // file browser: Open graph
  kSaveAs,  // file browser: Save graph as
  kExport,  // file browser: Export .glb
  kSaveGroup,  // file browser: Save group as file
  kRecovery,  // "Recover unsaved work?"
  kReplace,  // "Discard unsaved changes?" before New, Open, drop or restore
  kQuit,  // "Unsaved changes" before quitting
};
// The popup's title, as ImGui and the test hook's `modal` know it ("" for kNone).
const char* modal_title(Modal modal);

// What the editor starts with (its command-line options).
struct AppOptions {
  std::string graph_path;  // opened at start ("" = an empty graph; its recovery file is offered)
  std::string select;  // a node to select at start (for documentation screenshots)
  std::string cache_dir;  // persistent cache shared with `grotto eval --cache` ("" = none)
  std::vector<std::string> asset_roots;  // --asset-root DIR (repeatable), as for grotto
  bool is_measure = false;  // --measure: pictures are drawn in slices as in the window
};

class App {
 public:
  // `is_screenshot`: a --screenshot run: never asks (no modal), never autosaves, writes no
  // recent-files list, and uses the default panel layout.
  explicit App(bool is_screenshot);
  // Applies `options` (disk cache, asset roots, the graph and the selection). `wake_up` is
  // called from the evaluation worker, at most every 10 ms, when a node starts, progresses or a
  // result is ready (it must be thread-safe). False, with the message, when --cache cannot be
  // opened.
  bool start(const AppOptions& options, std::function<void()> wake_up, std::string& error);

  Document& doc() { return doc_; }
  LiveEvaluator& live() { return live_; }
  Viewport& viewport() { return viewport_; }
  CanvasState& canvas() { return canvas_; }
  Autosaver& autosaver() { return autosaver_; }
  bool is_screenshot() const { return is_screenshot_; }

  // Opens `path` now, replacing the document whatever it holds (the start-up file). A file
  // that fails to load leaves the document as it was and shows the loader's message.
  void open_now(const std::string& path);
  // Opens `path`, first asking when there are unsaved changes (File > Open, a dropped file).
  void open(const std::string& path);
  // Offers to restore the recovery file left for `path` ("" = untitled), if there is one.
  void offer_recovery(const std::string& path);

  // Draws one frame of the whole window (menu bar, panels, popups) of `width` x `height`
  // pixels into the current ImGui frame and applies what the user did.
  void frame(float width, float height);
  // Something moves on screen without input (an export, a fly key held, a picture drawn in
  // slices, a text field about to take the keys): keep drawing frames. A running evaluation is
  // not counted: the frame loop paces its progress frames itself.
  bool is_animating();
  // A modal opened or closed this frame: it sizes itself over the next frames.
  bool is_layout_changing() const { return is_layout_changing_; }

  // The window was asked to close.
  void request_quit() { wants_quit_ = true; }
  // A quit was asked for (request_quit(), File > Quit, or the quit modal's answer): true when
  // the editor may quit now. With unsaved changes the "Unsaved changes" modal is shown instead
  // and the quit waits for its answer.
  bool may_quit();
  // F12 was pressed (with --test-dir): true once per press.
  bool take_shot_request();
  // The test hook's state.json (docs/editor.md, Test hook), with how the window shows frames.
  std::string state_json(const FrameStats& frames = {}) const;
  // The editor is quitting: a clean document's recovery file goes.
  void finish();

 private:
  // Evaluation.
  std::vector<std::string> targets() const;
  void submit();
  void finish_export();
  // Files and recovery (files.cpp).
  void replace_document(const std::string& what, std::function<void()> action);
  void replaced();
  void new_document();
  void save(const std::string& path);
  void save_shortcut();
  void start_export(const std::string& path);
  void ask_save_group();
  void save_group(const std::string& path);
  void browse(Modal modal, const std::string& path, const char* extension, bool is_open);
  void set_status(std::string text, bool is_warning = false);
  void age_messages();
  // Menus (menus.cpp), panels (app.cpp) and popups (popups.cpp).
  void menu_bar();
  // Draws the three panels; true when the canvas has the focus or the mouse.
  bool panels(float width, float height);
  void splitters(const PanelRects& rects, float width, float height);
  void show_modal(Modal modal);
  void close_modal();
  void popups();
  bool begin_modal();
  void path_popup(const char* button, void (App::*action)(const std::string&));
  void load_error_popup();
  void recovery_popup();
  void replace_popup();
  void quit_popup();
  // Remembers the last item's screen rectangle as `name` for the test hook.
  void note(const std::string& name);

  Document doc_;
  LiveEvaluator live_;
  Autosaver autosaver_;
  CanvasState canvas_;
  Viewport viewport_;
  bool is_screenshot_ = false;
  std::string status_;  // the menu bar's message
  bool is_status_warning_ = false;
  std::uint64_t status_revision_ = 0;  // the status line is cleared by the next change
  std::string seen_canvas_message_;
  std::string pending_export_;  // the .glb to write once the evaluation has produced it
  std::vector<std::string> recent_files_;
  PanelSplit split_;  // where the splitters are, kept in state_dir()/layout.txt
  bool is_splitter_dragged_ = false;  // a splitter is held: the split is saved on release
  bool is_spreadsheet_shown_ = false;  // the Spreadsheet tab is selected (else the Inspector)

  Modal modal_ = Modal::kNone;  // the modal shown, or asked for
  bool is_modal_opening_ = false;  // modal_ was asked for: ImGui opens it at the next popups()
  std::string drawn_modal_;  // the title of the modal drawn this frame, for the test hook
  std::string previous_modal_;  // drawn_modal_ of the frame before
  bool is_layout_changing_ = false;
  FileBrowser browser_;  // of the Open, Save As, Export and Save group popups
  std::string recovery_text_;  // the recovery file offered by kRecovery
  // kReplace: the action that replaces the document, held until the user answers.
  std::function<void()> pending_replace_;
  std::string pending_replace_what_;
  std::pair<std::string, std::string> load_error_;  // kLoadError: path and whole message
  std::string save_group_node_;  // the group "Save group as file..." writes
  bool wants_quit_ = false;  // a quit was asked for and not yet answered
  bool is_shortcuts_shown_ = false;  // the F1 overlay
  bool wants_shot_ = false;  // F12 with --test-dir
  // Screen rectangles of the menu items, popup buttons, panels and splitters drawn this frame.
  std::map<std::string, std::array<float, 4>> item_rects_;
};

}  // namespace grotto::editor
