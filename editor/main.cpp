// `grotto-editor [GRAPH] [--screenshot OUT.png [--frames N] [--measure]] [--test-dir DIR]`:
// node canvas, inspector and live 3D viewport. This file is the platform layer's entry: GLFW
// window, GL loader, ImGui backends, the event-driven frame loop and the File menu. Exit 0, or 2
// for bad usage.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>
#include <imgui_stdlib.h>

// Static: the PNG writer stays private to this file (another layer may carry its own copy).
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb_image_write.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "editor/canvas/canvas.hpp"
#include "editor/canvas/file_browser.hpp"
#include "editor/canvas/shortcut_overlay.hpp"
#include "editor/model/commands.hpp"
#include "editor/model/document.hpp"
#include "editor/model/grouping.hpp"
#include "editor/model/live_eval.hpp"
#include "editor/model/recovery.hpp"
#include "editor/platform/draw_callbacks.hpp"
#include "editor/platform/gl.hpp"
#include "editor/platform/window_events.hpp"
#include "editor/test_hook.hpp"
#include "editor/viewport/scene.hpp"
#include "editor/viewport/viewport.hpp"
#include "graph/memory.hpp"
#include "graph/serialize.hpp"
#include "nodes/register_all.hpp"

namespace {

using namespace grotto;
using namespace grotto::editor;

double now_s() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

struct Options {
  std::string graph_path, screenshot_path;
  int frames = 3;
  bool is_measure = false;
  bool is_orbit = false;  // --measure --orbit: turn the camera by 1 degree every frame
  std::string select;  // a node to select at start (for documentation screenshots)
  std::string cache_dir;  // persistent cache shared with `grotto eval --cache`
  std::vector<std::string> asset_roots;  // --asset-root DIR (repeatable), as for grotto
  // Test hook: write DIR/state.json whenever the visible state changes, and DIR/shot.png when
  // F12 is pressed (for the real-input UI test).
  std::string test_dir;
};

bool parse_args(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--screenshot" && i + 1 < argc) {
      o.screenshot_path = argv[++i];
    } else if (a == "--frames" && i + 1 < argc) {
      o.frames = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--select" && i + 1 < argc) {
      o.select = argv[++i];
    } else if (a == "--cache" && i + 1 < argc) {
      o.cache_dir = argv[++i];
    } else if (a == "--asset-root" && i + 1 < argc) {
      o.asset_roots.push_back(argv[++i]);
    } else if (a == "--test-dir" && i + 1 < argc) {
      o.test_dir = argv[++i];
    } else if (a == "--measure") {
      o.is_measure = true;
    } else if (a == "--orbit") {
      o.is_orbit = true;
    } else if (a == "--help" || a == "-h" || (!a.empty() && a[0] == '-') || !o.graph_path.empty()) {
      std::fprintf(stderr,
                   "usage: grotto-editor [GRAPH.json] [--screenshot OUT.png [--frames N] "
                   "[--measure [--orbit]] [--select NODE]] [--cache DIR] [--asset-root DIR]... "
                   "[--test-dir DIR]\n");
      return false;
    } else {
      o.graph_path = a;
    }
  }
  return true;
}

// Atomic like every other output: a reader polling for `path` never sees half a PNG.
bool write_screenshot(const std::string& path, int w, int h) {
  std::vector<unsigned char> rgb(static_cast<std::size_t>(w) * h * 3);
  gl::PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl::ReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, rgb.data());
  std::vector<unsigned char> flipped(rgb.size());
  for (int y = 0; y < h; ++y)
    std::memcpy(&flipped[static_cast<std::size_t>(y) * w * 3],
                &rgb[static_cast<std::size_t>(h - 1 - y) * w * 3], static_cast<std::size_t>(w) * 3);
  const std::string tmp = path + ".tmp.png";
  if (!stbi_write_png(tmp.c_str(), w, h, 3, flipped.data(), w * 3)) return false;
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  return !ec;
}

// The editor's whole UI state besides the document.
struct App {
  Document doc{nodes::builtin_registry()};
  LiveEvaluator live;
  Autosaver autosaver;
  CanvasState canvas;
  Viewport viewport;
  std::string status, pending_export, recovery_text;
  FileBrowser browser;  // of the Open, Save As or Export popup
  std::vector<std::string> recent_files = load_recent_files();
  std::uint64_t status_revision = 0;  // the status line is cleared by the next change
  std::string seen_canvas_message;
  bool is_status_warning = false;
  bool is_open_popup = false, is_save_as_popup = false, is_export_popup = false;
  bool is_quit_popup = false, is_recovery_popup = false, wants_quit = false;
  bool is_save_group_popup = false;
  std::string save_group_node;  // the group "Save group as file..." writes
  bool is_screenshot = false;
  // A pending action that replaces the document (New, Open, drop, restore), held while the user
  // answers "Discard unsaved changes?".
  std::function<void()> pending_replace;
  std::string pending_replace_what;
  bool is_replace_popup = false;
  // A file that failed to load: its path and the loader's whole message (line and column).
  std::pair<std::string, std::string> load_error;
  bool is_load_error_popup = false;
  bool is_shortcuts_shown = false;  // the F1 overlay
  std::string open_modal;  // the modal popup drawn this frame ("" = none), for --test-dir
  std::string drawn_modal;  // open_modal of the frame before
  bool is_layout_changing = false;  // a modal opened or closed: it sizes itself over frames
  // Screen rectangles of the menu items and popup buttons drawn this frame, for --test-dir.
  std::map<std::string, std::array<float, 4>> item_rects;
  void note(const std::string& name) {
    const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
    item_rects[name] = {a.x, a.y, b.x, b.y};
  }
  bool wants_shot = false;  // F12 with --test-dir

  void set_status(std::string text, bool is_warning = false) {
    status = std::move(text);
    is_status_warning = is_warning;
    status_revision = doc.revision();
  }

  std::vector<std::string> targets() const {
    std::vector<std::string> t;
    for (const auto& e : displayed_outputs(doc.graph(), canvas.display_node)) t.push_back(e.node);
    // An inner node of a group ("group/noise"): the evaluation runs it by that id.
    if (canvas.display_node.find('/') != std::string::npos) t.push_back(canvas.display_node);
    for (const auto& c : control_tables(doc.graph())) t.push_back(c.node);
    if (!pending_export.empty())
      for (const auto& [id, n] : doc.graph().nodes())
        for (const auto& p : doc.graph().decl(n).outputs)
          if (const auto* ty = doc.registry().find_port_type(p.type); ty && ty->file_bytes)
            t.push_back(id);
    std::sort(t.begin(), t.end());
    t.erase(std::unique(t.begin(), t.end()), t.end());
    return t;
  }

  // Queues the current graph; a new evaluation first writes the recovery file, so a crash or a
  // kill during it leaves the work that started it.
  void submit() {
    auto graph = with_provenance(doc.snapshot());
    auto wanted = targets();
    ViewportState& vs = viewport.state();
    vs.nav_node.clear();
    if (vs.is_nav_shown) {
      NavProbe probe = with_nav_probe(graph);
      if (!probe.node.empty()) {
        graph = std::move(probe.graph);
        wanted.push_back(probe.node);
        vs.nav_node = probe.node;
      }
    }
    if (live.submit(std::move(graph), doc.revision(), std::move(wanted)) && !is_screenshot)
      if (auto st = autosaver.flush(doc); !st)
        set_status("autosave failed: " + st.error().to_string(), true);
  }

  // Runs `action` (which replaces the document) now if there is nothing unsaved, else after the
  // user chose to discard or save the changes.
  void replace_document(const std::string& what, std::function<void()> action) {
    if (!doc.is_dirty() || is_screenshot) {
      action();
      return;
    }
    pending_replace = std::move(action);
    pending_replace_what = what;
    is_replace_popup = true;
  }
  void replaced() {
    autosaver.forget();  // never delete the old document's recovery file here
    const ImDrawCallback fill = canvas.opaque_fill;  // how the window paints, not the document's
    canvas = CanvasState{};
    canvas.opaque_fill = fill;
    viewport.state().is_framed = false;
  }

  void open_now(const std::string& path) {
    if (auto st = doc.open(path); !st) {
      set_status("could not open " + path + ": " + st.error().to_string(), true);
      load_error = {path, st.error().to_string()};  // the whole message, in a popup
      is_load_error_popup = !is_screenshot;
      std::fprintf(stderr, "error: %s: %s\n", path.c_str(), st.error().to_string().c_str());
      return;
    }
    replaced();
    set_status("opened " + path);
    if (!is_screenshot) recent_files = add_recent_file(path);
    offer_recovery(path);
  }
  void open(const std::string& path) {
    replace_document("open " + path, [this, path] { open_now(path); });
  }
  void offer_recovery(const std::string& path) {
    if (is_screenshot) return;
    if (auto text = find_recovery(path)) {
      recovery_text = *text;
      is_recovery_popup = true;
    }
  }
  void new_document() {
    replace_document("start a new graph", [this] {
      doc.reset();
      replaced();
      set_status("new graph");
    });
  }

  void save(const std::string& path) {
    const std::string before = doc.path();
    auto st = path.empty() ? doc.save() : doc.save_as(path);
    if (!st) {
      set_status("save failed: " + st.error().to_string(), true);
      return;
    }
    autosaver.discard(doc);
    if (before != doc.path()) remove_recovery(before);  // saved under another name
    if (!is_screenshot) recent_files = add_recent_file(doc.path());
    set_status("saved " + doc.path());
    // A graph that does not evaluate is saved (it is the user's work) but not silently: `grotto
    // eval` would refuse it.
    if (const auto r = live.latest(); r && !r->result.ok() && !live.status().is_busy)
      for (const auto& n : r->result.nodes)
        if (n.status == graph::NodeStatus::kFailed) {
          set_status(
              "saved " + doc.path() +
                  ", but it does not evaluate (grotto eval will fail): " + n.error.to_string(),
              true);
          break;
        }
  }

  // Writes the export node's file once an evaluation of the current graph has produced it.
  void finish_export() {
    if (pending_export.empty() || live.status().is_busy) return;
    const auto r = live.latest();
    if (!r) return;
    for (const auto& [id, n] : r->graph->nodes())
      for (const auto& p : r->graph->decl(n).outputs) {
        const graph::Value v = r->result.output(id, p.name, *r->graph);
        if (!v || !v.type || !v.type->file_bytes) continue;
        std::error_code ec;
        const auto parent = std::filesystem::path(pending_export).parent_path();
        if (!parent.empty()) std::filesystem::create_directories(parent, ec);
        auto st = graph::write_file_atomic(pending_export, v.type->file_bytes(v.data.get()));
        if (st)
          set_status("exported " + pending_export);
        else
          set_status("export failed: " + st.error().to_string(), true);
        pending_export.clear();
        return;
      }
    if (!r->result.ok()) {
      set_status("export failed: the graph does not evaluate (see the red nodes)", true);
      pending_export.clear();
    }
  }

  // Opens the modal `name` when `is_requested` (and clears it); true while it is drawn.
  bool begin_modal(const char* name, bool& is_requested) {
    if (is_requested) {
      ImGui::OpenPopup(name);
      is_requested = false;
    }
    if (!ImGui::BeginPopupModal(name, nullptr, ImGuiWindowFlags_AlwaysAutoResize)) return false;
    open_modal = name;
    return true;
  }

  // Open, Save As and Export: the file browser (editor/canvas/file_browser.hpp) in a modal.
  void path_popup(const char* name, bool& is_open, const char* button,
                  void (App::*action)(const std::string&)) {
    if (!begin_modal(name, is_open)) return;
    const bool is_enter = draw_file_browser(browser, 560);
    note("popup/path");
    const bool is_pressed = ImGui::Button(button);
    note(std::string("popup/") + button);
    if ((is_pressed || is_enter) && accept_file_browser(browser)) {
      ImGui::CloseCurrentPopup();
      (this->*action)(chosen_path(browser));
    }
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) ImGui::CloseCurrentPopup();
    note("popup/Cancel");
    ImGui::EndPopup();
  }
  void browse(bool& is_popup, const std::string& path, const char* extension, bool is_open) {
    is_popup = true;
    browser = make_file_browser(path, extension, is_open);
  }
  void start_export(const std::string& path) {
    pending_export = path;
    set_status("exporting " + path + "...");
  }
  // "Save group as file...": the node menu asked; the file browser starts in the graph's folder.
  void ask_save_group() {
    if (canvas.save_group_node.empty()) return;
    save_group_node = std::move(canvas.save_group_node);
    canvas.save_group_node.clear();
    if (doc.path().empty()) {
      set_status("save the graph first: a subgraph's path is written relative to its file", true);
      return;
    }
    const auto dir = std::filesystem::path(doc.path()).parent_path();
    browse(is_save_group_popup, (dir / (save_group_node + ".json")).string(), ".json", false);
  }
  void save_group(const std::string& path) {
    if (auto st = save_group_as_file(doc, doc.scope(), save_group_node, path); !st)
      set_status("save group: " + st.error().to_string(), true);
    else
      set_status("saved group " + save_group_node + " as " + path + "; it is a Subgraph node now");
  }
  void save_shortcut() {
    if (doc.path().empty())
      browse(is_save_as_popup, "", ".json", false);
    else
      save("");
  }

  void menu_bar() {
    if (!ImGui::BeginMainMenuBar()) return;
    const bool is_file_menu = ImGui::BeginMenu("File");
    note("menu/File");
    if (is_file_menu) {
      if (ImGui::MenuItem("New")) new_document();
      note("menu/New");
      if (ImGui::MenuItem("Open...")) browse(is_open_popup, doc.path(), ".json", true);
      note("menu/Open");
      if (ImGui::BeginMenu("Open Recent", !recent_files.empty())) {
        for (const auto& f : recent_files)
          if (ImGui::MenuItem(f.c_str())) open(f);
        ImGui::EndMenu();
      }
      if (ImGui::MenuItem("Save", "Ctrl+S")) save_shortcut();
      note("menu/Save");
      if (ImGui::MenuItem("Save As...")) browse(is_save_as_popup, doc.path(), ".json", false);
      note("menu/Save As");
      if (ImGui::MenuItem("Export .glb...")) browse(is_export_popup, "out/cave.glb", ".glb", false);
      note("menu/Export");
      ImGui::Separator();
      if (ImGui::MenuItem("Quit")) wants_quit = true;
      note("menu/Quit");
      ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("Edit")) {
      const std::string u = "Undo " + doc.undo_label(), r = "Redo " + doc.redo_label();
      if (ImGui::MenuItem(u.c_str(), "Ctrl+Z", false, doc.can_undo())) doc.undo();
      if (ImGui::MenuItem(r.c_str(), "Ctrl+Shift+Z", false, doc.can_redo())) doc.redo();
      ImGui::Separator();
      const bool has_selection = !doc.selection().empty();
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
          run_canvas_command(doc, canvas, item.command);
      if (ImGui::MenuItem("Frame all", "Home"))
        run_canvas_command(doc, canvas, CanvasCommand::kFrameAll);
      ImGui::EndMenu();
    }
    const auto st = live.status();
    const std::string title =
        (doc.path().empty() ? std::string("untitled") : doc.path()) + (doc.is_dirty() ? " *" : "");
    ImGui::TextDisabled("| %s |", title.c_str());
    if (st.is_busy)
      ImGui::Text("evaluating %s %d%%", st.running_node.c_str(),
                  static_cast<int>(st.fraction * 100));
    else if (const auto r = live.latest())
      ImGui::TextDisabled("evaluated in %.1f ms", r->result.total_ms);
    if (!canvas.message.empty())
      ImGui::TextColored({1.0f, 0.6f, 0.4f, 1.0f}, "%s", canvas.message.c_str());
    else if (!status.empty())
      ImGui::TextColored(
          is_status_warning ? ImVec4{1.0f, 0.6f, 0.4f, 1.0f} : ImVec4{0.7f, 0.8f, 0.7f, 1.0f}, "%s",
          status.c_str());
    ImGui::EndMainMenuBar();
  }

  // The menu-bar messages describe the last action: the next change of the graph clears them.
  void age_messages() {
    if (canvas.message != seen_canvas_message) {
      seen_canvas_message = canvas.message;
      status.clear();  // a newer message from the canvas or inspector
      status_revision = doc.revision();
    }
    if (doc.revision() != status_revision) {
      status.clear();
      canvas.message.clear();
      seen_canvas_message.clear();
      status_revision = doc.revision();
    }
  }

  void popups() {
    if (begin_modal("Could not open the graph", is_load_error_popup)) {
      ImGui::Text("%s", load_error.first.c_str());
      ImGui::PushTextWrapPos(ImGui::GetFontSize() * 50);
      ImGui::TextColored({1.0f, 0.6f, 0.4f, 1.0f}, "%s", load_error.second.c_str());
      ImGui::PopTextWrapPos();
      ImGui::TextDisabled("Your current work is unchanged.");
      const bool is_ok = ImGui::Button("OK");
      note("popup/OK");
      if (is_ok || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape), false))
        ImGui::CloseCurrentPopup();
      ImGui::EndPopup();
    }
    path_popup("Open graph", is_open_popup, "Open", &App::open);
    path_popup("Save graph as", is_save_as_popup, "Save", &App::save);
    path_popup("Export .glb", is_export_popup, "Export", &App::start_export);
    path_popup("Save group as file", is_save_group_popup, "Save", &App::save_group);
    if (begin_modal("Recover unsaved work?", is_recovery_popup)) {
      ImGui::Text("The last session of %s ended with unsaved changes.",
                  doc.path().empty() ? "an untitled graph" : doc.path().c_str());
      const bool is_restore = ImGui::Button("Restore");
      note("popup/Restore");
      if (is_restore) {
        ImGui::CloseCurrentPopup();
        replace_document("restore the recovered work", [this, path = doc.path()] {
          if (auto st = doc.restore(recovery_text, path); !st)
            set_status("recovery file unreadable: " + st.error().to_string(), true);
          else
            set_status("restored the unsaved work of the last session");
        });
      }
      ImGui::SameLine();
      if (ImGui::Button("Discard")) {
        remove_recovery(doc.path());
        ImGui::CloseCurrentPopup();
      }
      note("popup/Discard");
      ImGui::EndPopup();
    }
    if (begin_modal("Discard unsaved changes?", is_replace_popup)) {
      ImGui::Text("%s has unsaved changes. Save them before you %s?",
                  doc.path().empty() ? "The untitled graph" : doc.path().c_str(),
                  pending_replace_what.c_str());
      auto go = [this] {
        auto action = std::move(pending_replace);
        pending_replace = nullptr;
        if (action) action();
      };
      if (!doc.path().empty()) {
        const bool is_save = ImGui::Button("Save");
        note("popup/Save");
        if (is_save) {
          ImGui::CloseCurrentPopup();
          save("");
          if (!doc.is_dirty()) go();
        }
        ImGui::SameLine();
      }
      const bool is_discard = ImGui::Button("Discard changes");
      note("popup/Discard changes");
      if (is_discard) {
        ImGui::CloseCurrentPopup();
        autosaver.discard(doc);  // the user chose: the recovery file goes too
        go();
      }
      ImGui::SameLine();
      if (ImGui::Button("Cancel")) {
        pending_replace = nullptr;
        ImGui::CloseCurrentPopup();
      }
      note("popup/Cancel");
      ImGui::EndPopup();
    }
    if (begin_modal("Unsaved changes", is_quit_popup)) {
      ImGui::Text("Save changes to %s before quitting?",
                  doc.path().empty() ? "untitled" : doc.path().c_str());
      if (ImGui::Button("Save")) {
        if (doc.path().empty()) {
          is_save_as_popup = true;
        } else {
          save("");
          if (!doc.is_dirty()) wants_quit = true;
        }
        ImGui::CloseCurrentPopup();
      }
      ImGui::SameLine();
      if (ImGui::Button("Quit without saving")) {
        autosaver.discard(doc);
        doc.reset();  // clean: the next quit check passes
        wants_quit = true;
        ImGui::CloseCurrentPopup();
      }
      ImGui::SameLine();
      if (ImGui::Button("Cancel")) ImGui::CloseCurrentPopup();
      ImGui::EndPopup();
    }
  }

  // Something moves on screen without input: the loop keeps drawing frames.
  bool is_animating() {
    const Camera& cam = viewport.state().camera;
    bool is_flying = false;
    if (cam.is_fly && !ImGui::GetIO().WantTextInput)
      for (const int k : {'W', 'A', 'S', 'D', 'Q', 'E'})
        is_flying = is_flying || ImGui::IsKeyDown(k);
    // A text field waiting for the keys takes them a frame or two after it is drawn.
    const bool is_focus_pending = canvas.is_expose_focus_wanted || canvas.is_rename_focus_wanted;
    return !pending_export.empty() || is_flying || viewport.is_drawing() || is_focus_pending;
  }

  void frame(float width, float height) {
    age_messages();
    item_rects.clear();
    submit();
    const auto latest = live.latest();
    viewport.update(doc, latest, canvas.display_node);
    canvas.derived_tangents = derived_tangents(viewport.scene(), doc.graph());
    finish_export();
    if (!is_screenshot) (void)autosaver.tick(doc, now_s());
    open_modal.clear();

    menu_bar();
    const float top = ImGui::GetFrameHeight();
    const float left_w = std::floor(width * 0.42f), right_w = width - left_w;
    const float view_h = std::floor((height - top) * 0.62f);
    const ImGuiWindowFlags fixed = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                                   ImGuiWindowFlags_NoCollapse |
                                   ImGuiWindowFlags_NoBringToFrontOnFocus;
    ImGui::SetNextWindowPos({0, top});
    ImGui::SetNextWindowSize({left_w, height - top});
    // The panels draw no window backgrounds: the window is cleared to their colour, and the
    // canvas and the viewport fill their areas with GL clears and blits (see
    // editor/platform/draw_callbacks.hpp). On software GL each background is a blended quad.
    ImGui::Begin("Graph", nullptr,
                 fixed | ImGuiWindowFlags_NoBackground | ImGuiWindowFlags_NoScrollbar |
                     ImGuiWindowFlags_NoScrollWithMouse);
    CanvasEval eval;
    const auto st = live.status();
    if (latest) eval.result = &latest->result;
    eval.is_stale = !latest || st.is_busy;
    eval.running_node = st.running_node;
    eval.fraction = st.fraction;
    draw_canvas(doc, canvas, eval);
    const bool is_canvas_focused =
        ImGui::IsWindowFocused(ImGuiFocusedFlags_RootAndChildWindows) || ImGui::IsWindowHovered();
    ImGui::End();

    ImGui::SetNextWindowPos({left_w, top});
    ImGui::SetNextWindowSize({right_w, view_h});
    ImGui::Begin("Viewport", nullptr,
                 fixed | ImGuiWindowFlags_NoBackground | ImGuiWindowFlags_NoScrollbar |
                     ImGuiWindowFlags_NoScrollWithMouse);
    const PickedPoint picked_before = canvas.picked_point;
    viewport.draw(doc, canvas.active_node, st.is_busy, canvas.picked_point);
    if (!canvas.picked_point.is(picked_before.node, picked_before.row)) {
      canvas.is_pick_from_viewport = true;
      canvas.active_node = canvas.picked_point.node;  // the inspector shows its table
    }
    ImGui::End();

    ImGui::SetNextWindowPos({left_w, top + view_h});
    ImGui::SetNextWindowSize({right_w, height - top - view_h});
    ImGui::Begin("Inspector", nullptr, fixed | ImGuiWindowFlags_NoBackground);
    draw_inspector(doc, canvas);
    ImGui::End();
    ask_save_group();

    // Undo/redo from any panel (the viewport, the inspector, or with the mouse over either);
    // the canvas's own shortcuts only while it has focus or the mouse.
    if (!ImGui::IsPopupOpen(nullptr, ImGuiPopupFlags_AnyPopupId))
      handle_shortcuts(doc, canvas, is_canvas_focused);
    ImGuiIO& io = ImGui::GetIO();
    if (!io.WantTextInput && (io.KeyCtrl || io.KeySuper) && ImGui::IsKeyPressed('S', false))
      save_shortcut();
    if (ImGui::IsKeyPressed(GLFW_KEY_F12, false)) wants_shot = true;
    if (ImGui::IsKeyPressed(GLFW_KEY_F1, false)) is_shortcuts_shown = !is_shortcuts_shown;
    draw_shortcut_overlay(is_shortcuts_shown);
    if (!ImGui::IsAnyItemActive() && !ImGui::IsMouseDown(ImGuiMouseButton_Left))
      doc.end_coalescing();
    popups();
    is_layout_changing = open_modal != drawn_modal;
    drawn_modal = open_modal;
    // Edits made this frame start evaluating now, not a frame later.
    submit();
  }

  std::string state_json() const {
    return test_hook_state(
        {doc, canvas, viewport, live.status().is_busy, open_modal, status, item_rects});
  }
};

}  // namespace

int main(int argc, char** argv) {
  // As the CLI: each evaluation's buffers are reused and backed by huge pages, not page-faulted
  // in again (docs/scaling.md); on self-crossing this is a fifth of every edit's evaluation.
  graph::restart_with_huge_pages(argv);
  graph::keep_freed_memory_for_reuse();
  Options opt;
  if (!parse_args(argc, argv, opt)) return 2;
  if (!glfwInit()) {
    std::fprintf(stderr, "error: could not initialise GLFW (no display?)\n");
    return 1;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  GLFWwindow* window = glfwCreateWindow(1600, 900, "Grotto", nullptr, nullptr);
  if (!window) {
    std::fprintf(stderr, "error: could not open an OpenGL 3.3 core window\n");
    glfwTerminate();
    return 1;
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(opt.screenshot_path.empty() ? 1 : 0);
  if (const char* missing = gl::load(glfwGetProcAddress)) {
    std::fprintf(stderr, "error: OpenGL function %s is missing\n", missing);
    return 1;
  }
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;
  ImGui::StyleColorsDark();
  grotto::editor::configure_editor_io(ImGui::GetIO());
  ImGui_ImplGlfw_InitForOpenGL(window, false);  // WindowEvents installs the callbacks
  ImGui_ImplOpenGL3_Init("#version 330 core");
  grotto::editor::WindowEvents events(window);

  int exit_code = 0;
  {
    App app;
    app.canvas.opaque_fill = gl::opaque_fill_callback;
    // The worker wakes the sleeping UI loop as soon as a result is ready. Progress needs no wake:
    // while an evaluation runs the loop draws a frame every kBusyFrameS anyway.
    app.live.set_on_change([](bool is_finished) {
      if (is_finished) WindowEvents::wake_up();
    });
    if (!opt.cache_dir.empty()) {
      auto disk = graph::DiskCache::open(opt.cache_dir, nodes::builtin_registry());
      if (!disk) {
        std::fprintf(stderr, "error: --cache: %s\n", disk.error().to_string().c_str());
        return 2;
      }
      app.live.attach_disk_cache(disk.value());
    }
    app.is_screenshot = !opt.screenshot_path.empty();
    app.doc.set_asset_roots(opt.asset_roots);
    if (app.is_screenshot && !opt.is_measure) app.viewport.set_frame_budget_ms(1e9);
    if (!opt.graph_path.empty())
      app.open_now(opt.graph_path);
    else
      app.offer_recovery("");
    if (app.doc.graph().find_node(opt.select)) {
      app.doc.selection() = {opt.select};
      app.canvas.active_node = opt.select;
    }
    bool is_framed = false;
    int ready_frames = 0;
    const double start = now_s();
    // --measure: frame times once the cave is on screen, then edit-to-screen latencies.
    std::vector<double> frame_ms, latency_ms, busy_frame_ms;
    double edit_time = 0;
    int edit_count = 0;
    std::vector<double>* frame_list = nullptr;  // where this frame's time goes, if measured
    // Event-driven: a frame is drawn after input, while something animates, and for a few
    // frames after either (ImGui settles hover and focus a frame late). Otherwise the loop sleeps
    // in glfwWaitEventsTimeout, waking for input, the evaluation worker, or the autosave timer.
    // While an evaluation runs and nothing else moves, a frame every 100 ms shows its progress:
    // on software GL each frame costs both cores ~10 ms, which the evaluation needs more.
    // --measure paces its frames the same way, but draws idle frames back to back (and every
    // frame with --orbit, which stands for a user dragging the camera).
    constexpr double kIdleWakeS = 1.0, kFrameS = 1.0 / 60, kBusyFrameS = 0.1;
    constexpr int kSettleFrames = 3;
    // A frame aims at 25 ms in all: the picture's slices get what the rest of the frame (UI,
    // ImGui's drawing, the swap; measured, smoothed) leaves, 2 to 12 ms.
    constexpr double kFrameTargetMs = 25, kMinSliceMs = 2, kMaxSliceMs = 12;
    double rest_of_frame_ms = 10;
    int settle_frames = kSettleFrames;
    double frame_start = 0;
    std::shared_ptr<const LiveResult> drawn_result;
    std::string written_state;

    while (true) {
      if (app.is_screenshot && !opt.is_measure) {
        glfwPollEvents();
      } else {
        const bool is_busy = app.live.status().is_busy;
        const bool is_animating = settle_frames > 0 || app.is_animating() ||
                                  events.has_deferred() ||
                                  (opt.is_measure && (!is_busy || opt.is_orbit));
        if (is_animating) {
          // At most 60 frames a second: the evaluation shares the cores.
          const double wait = frame_start + kFrameS - now_s();
          if (wait > 0 && !opt.is_measure)
            std::this_thread::sleep_for(std::chrono::duration<double>(wait));
        }
        const double busy_wait = frame_start + kBusyFrameS - now_s();
        const bool has_input =
            events.pump(is_animating ? 0 : is_busy ? std::max(busy_wait, 0.0) : kIdleWakeS);
        const bool has_result = app.live.latest() != drawn_result;
        const bool is_progress_due = is_busy && now_s() >= frame_start + kBusyFrameS;
        if (has_input || has_result) settle_frames = kSettleFrames;
        if (!has_input && !has_result && !is_animating && !is_progress_due &&
            !glfwWindowShouldClose(window)) {
          if (!app.is_screenshot) (void)app.autosaver.tick(app.doc, now_s());
          continue;  // woken by the timer or the worker's progress only: nothing to draw
        }
        if (settle_frames > 0) --settle_frames;
        for (const auto& path : events.take_dropped()) app.open(path);
      }
      frame_start = now_s();
      drawn_result = app.live.latest();
      if (glfwWindowShouldClose(window)) {
        glfwSetWindowShouldClose(window, GLFW_FALSE);
        app.wants_quit = true;
      }
      if (app.wants_quit) {
        if (!app.doc.is_dirty() || app.is_screenshot) break;
        app.wants_quit = false;
        app.is_quit_popup = true;
      }
      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      ImGui::NewFrame();
      int w = 0, h = 0;
      glfwGetFramebufferSize(window, &w, &h);
      app.frame(static_cast<float>(w), static_cast<float>(h));
      if (app.is_layout_changing) settle_frames = kSettleFrames;
      if (!is_framed && app.canvas.size.x > 0) {
        frame_nodes(app.canvas, app.doc, false);
        is_framed = true;
      }
      ImGui::Render();
      gl::Viewport(0, 0, w, h);
      const ImVec4 bg = ImGui::GetStyle().Colors[ImGuiCol_WindowBg];
      gl::ClearColor(bg.x, bg.y, bg.z, 1.0f);
      gl::Clear(GL_COLOR_BUFFER_BIT);
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
      if (!opt.test_dir.empty()) {
        if (app.wants_shot) {
          app.wants_shot = false;
          if (!write_screenshot(opt.test_dir + "/shot.png", w, h))
            std::fprintf(stderr, "error: could not write %s/shot.png\n", opt.test_dir.c_str());
        }
        if (std::string state = app.state_json(); state != written_state) {
          (void)graph::write_file_atomic(opt.test_dir + "/state.json", state);
          written_state = std::move(state);
        }
      }

      if (app.is_screenshot) {
        const bool is_current =
            !app.live.status().is_busy && app.viewport.picture_revision() == app.doc.revision();
        ready_frames = is_current ? ready_frames + 1 : 0;
        const bool is_timed_out = now_s() - start > 120;
        if (opt.is_measure && opt.is_orbit) app.viewport.state().camera.orbit(1.0f, 0.0f);
        if (opt.is_measure && (ready_frames > 0 || edit_time > 0)) {
          gl::Finish();
          const double t = now_s();
          // A frame's time is from its start (after any wait for input or pacing) to the end
          // of its swap.
          if (edit_time > 0 && is_current) {
            latency_ms.push_back((t - edit_time) * 1000);
            edit_time = 0;
          } else {
            frame_list = edit_time > 0 ? &busy_frame_ms : &frame_ms;  // busy: while evaluating
          }
          if (frame_ms.size() >= 30 && edit_time == 0 && edit_count < 10) {
            // Alternate a Noise seed edit and a Spline control-point edit.
            for (const auto& [id, n] : app.doc.graph().nodes()) {
              if (edit_count % 2 == 0 && n.type == "Noise") {
                (void)set_param(app.doc, id, "seed", std::int64_t{100 + edit_count});
                break;
              }
              if (edit_count % 2 == 1 && n.type == "Spline") {
                auto table = std::get<graph::Table>(n.params.at("points"));
                auto& p = std::get<graph::Vec3>(table.rows[1][0]);
                p.y += 50;
                (void)set_param(app.doc, id, "points", table);
                break;
              }
            }
            edit_time = now_s();
            ++edit_count;
            ready_frames = 0;
          }
        }
        const bool is_done = opt.is_measure
                                 ? edit_count >= 10 && edit_time == 0 && ready_frames >= 1
                                 : ready_frames >= opt.frames;
        if (is_done || is_timed_out) {
          if (is_timed_out)
            std::fprintf(stderr, "warning: the evaluation did not finish in time\n");
          if (!write_screenshot(opt.screenshot_path, w, h)) {
            std::fprintf(stderr, "error: could not write %s\n", opt.screenshot_path.c_str());
            exit_code = 1;
          }
          break;
        }
      }
      glfwSwapBuffers(window);
      const double this_frame_ms = (now_s() - frame_start) * 1000;
      if (frame_list) frame_list->push_back(this_frame_ms);
      if (!app.is_screenshot || opt.is_measure) {
        const double rest_ms = this_frame_ms - app.viewport.picture_ms();
        rest_of_frame_ms = 0.8 * rest_of_frame_ms + 0.2 * rest_ms;
        app.viewport.set_frame_budget_ms(
            std::clamp(kFrameTargetMs - rest_of_frame_ms, kMinSliceMs, kMaxSliceMs));
      }
      frame_list = nullptr;
    }
    if (opt.is_measure && !frame_ms.empty()) {
      std::sort(frame_ms.begin(), frame_ms.end());
      std::sort(latency_ms.begin(), latency_ms.end());
      std::sort(busy_frame_ms.begin(), busy_frame_ms.end());
      auto median = [](const std::vector<double>& v) { return v.empty() ? 0.0 : v[v.size() / 2]; };
      auto max_of = [](const std::vector<double>& v) { return v.empty() ? 0.0 : v.back(); };
      std::printf(
          "{\"frame_ms_median\": %.2f, \"frame_ms_max\": %.2f, \"busy_frame_ms_median\": %.2f, "
          "\"busy_frame_ms_max\": %.2f, \"latency_ms_median\": %.1f, \"latency_ms_max\": %.1f, "
          "\"edits\": %zu}\n",
          median(frame_ms), max_of(frame_ms), median(busy_frame_ms), max_of(busy_frame_ms),
          median(latency_ms), max_of(latency_ms), latency_ms.size());
    }
    if (!app.is_screenshot && !app.doc.is_dirty()) app.autosaver.discard(app.doc);
  }
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window);
  glfwTerminate();
  return exit_code;
}
