#include "editor/app/app.hpp"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <chrono>

#include "editor/app/spreadsheet.hpp"
#include "editor/canvas/shortcut_overlay.hpp"
#include "editor/model/commands.hpp"
#include "editor/platform/draw_callbacks.hpp"
#include "editor/test_hook.hpp"
#include "editor/viewport/scene.hpp"
#include "nodes/register_all.hpp"

namespace grotto::editor {
namespace {

double now_s() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

constexpr ImGuiWindowFlags kPanelFlags = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                                         ImGuiWindowFlags_NoCollapse |
                                         ImGuiWindowFlags_NoBringToFrontOnFocus;
constexpr ImGuiWindowFlags kNoScroll =
    ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse;

void begin_panel(const char* name, const PanelRect& r, ImGuiWindowFlags flags) {
  ImGui::SetNextWindowPos({r.x, r.y});
  ImGui::SetNextWindowSize({r.width, r.height});
  ImGui::Begin(name, nullptr, kPanelFlags | flags);
}

std::string layout_path() { return state_dir() + "/layout.txt"; }

std::array<float, 4> rect_of(const PanelRect& r) {
  return {r.x, r.y, r.x + r.width, r.y + r.height};
}

}  // namespace

App::App(bool is_screenshot)
    : doc_(nodes::builtin_registry()),
      is_screenshot_(is_screenshot),
      recent_files_(load_recent_files()) {
  if (!is_screenshot_) split_ = load_panel_split(layout_path());
}

bool App::start(const AppOptions& o, std::function<void()> wake_up, std::string& error) {
  // The worker wakes the sleeping UI loop as soon as a result is ready. Progress needs no wake:
  // while an evaluation runs the loop draws a frame every so often anyway (editor/main.cpp).
  live_.set_on_change([wake = std::move(wake_up)](bool is_finished) {
    if (is_finished) wake();
  });
  canvas_.opaque_fill = gl::opaque_fill_callback;
  if (!o.cache_dir.empty()) {
    auto disk = graph::DiskCache::open(o.cache_dir, nodes::builtin_registry());
    if (!disk) {
      error = "--cache: " + disk.error().to_string();
      return false;
    }
    live_.attach_disk_cache(disk.value());
  }
  doc_.set_asset_roots(o.asset_roots);
  if (is_screenshot_ && !o.is_measure) viewport_.set_frame_budget_ms(1e9);
  if (!o.graph_path.empty())
    open_now(o.graph_path);
  else
    offer_recovery("");
  if (doc_.graph().find_node(o.select)) {
    doc_.selection() = {o.select};
    canvas_.active_node = o.select;
  }
  return true;
}

std::vector<std::string> App::targets() const {
  std::vector<std::string> t;
  for (const auto& e : displayed_outputs(doc_.graph(), canvas_.display_node)) t.push_back(e.node);
  // An inner node of a group ("group/noise"): the evaluation runs it by that id.
  if (canvas_.display_node.find('/') != std::string::npos) t.push_back(canvas_.display_node);
  for (const auto& c : control_tables(doc_.graph())) t.push_back(c.node);
  if (!pending_export_.empty())
    for (const auto& [id, n] : doc_.graph().nodes())
      for (const auto& p : doc_.graph().decl(n).outputs)
        if (const auto* ty = doc_.registry().find_port_type(p.type); ty && ty->file_bytes)
          t.push_back(id);
  std::sort(t.begin(), t.end());
  t.erase(std::unique(t.begin(), t.end()), t.end());
  return t;
}

// A new evaluation first writes the recovery file, so a crash or a kill during it leaves the
// work that started it.
void App::submit() {
  auto graph = with_provenance(doc_.snapshot());
  auto wanted = targets();
  ViewportState& vs = viewport_.state();
  vs.nav_node.clear();
  if (vs.is_nav_shown) {
    NavProbe probe = with_nav_probe(graph);
    if (!probe.node.empty()) {
      graph = std::move(probe.graph);
      wanted.push_back(probe.node);
      vs.nav_node = probe.node;
    }
  }
  if (live_.submit(std::move(graph), doc_.revision(), std::move(wanted)) && !is_screenshot_)
    if (auto st = autosaver_.flush(doc_); !st)
      set_status("autosave failed: " + st.error().to_string(), true);
}

bool App::is_animating() {
  const Camera& cam = viewport_.state().camera;
  bool is_flying = false;
  if (cam.is_fly && !ImGui::GetIO().WantTextInput)
    for (const int k : {'W', 'A', 'S', 'D', 'Q', 'E'}) is_flying = is_flying || ImGui::IsKeyDown(k);
  // A text field waiting for the keys takes them a frame or two after it is drawn.
  const bool is_focus_pending = canvas_.is_expose_focus_wanted || canvas_.is_rename_focus_wanted;
  return !pending_export_.empty() || is_flying || viewport_.is_drawing() || is_focus_pending;
}

bool App::may_quit() {
  if (!wants_quit_) return false;
  if (!doc_.is_dirty() || is_screenshot_) return true;
  wants_quit_ = false;
  show_modal(Modal::kQuit);
  return false;
}

bool App::take_shot_request() {
  const bool is_wanted = wants_shot_;
  wants_shot_ = false;
  return is_wanted;
}

void App::finish() {
  if (!is_screenshot_ && !doc_.is_dirty()) autosaver_.discard(doc_);
}

void App::note(const std::string& name) {
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  item_rects_[name] = {a.x, a.y, b.x, b.y};
}

void App::frame(float width, float height) {
  age_messages();
  item_rects_.clear();
  submit();
  const auto latest = live_.latest();
  viewport_.update(doc_, latest, canvas_.display_node);
  canvas_.derived_tangents = derived_tangents(viewport_.scene(), doc_.graph());
  finish_export();
  if (!is_screenshot_) (void)autosaver_.tick(doc_, now_s());
  drawn_modal_.clear();

  menu_bar();
  const bool is_canvas_focused = panels(width, height);
  ask_save_group();

  // Undo/redo from any panel (the viewport, the inspector, or with the mouse over either); the
  // canvas's own shortcuts only while it has focus or the mouse.
  if (!ImGui::IsPopupOpen(nullptr, ImGuiPopupFlags_AnyPopupId))
    handle_shortcuts(doc_, canvas_, is_canvas_focused);
  ImGuiIO& io = ImGui::GetIO();
  if (!io.WantTextInput && (io.KeyCtrl || io.KeySuper) && ImGui::IsKeyPressed('S', false))
    save_shortcut();
  if (ImGui::IsKeyPressed(GLFW_KEY_F12, false)) wants_shot_ = true;
  if (ImGui::IsKeyPressed(GLFW_KEY_F1, false)) is_shortcuts_shown_ = !is_shortcuts_shown_;
  draw_shortcut_overlay(is_shortcuts_shown_);
  if (!ImGui::IsAnyItemActive() && !ImGui::IsMouseDown(ImGuiMouseButton_Left))
    doc_.end_coalescing();
  popups();
  is_layout_changing_ = drawn_modal_ != previous_modal_;
  previous_modal_ = drawn_modal_;
  // Edits made this frame start evaluating now, not a frame later.
  submit();
}

bool App::panels(float width, float height) {
  const float top = ImGui::GetFrameHeight();
  const PanelRects rects =
      layout_panels(is_screenshot_ ? PanelSplit{} : split_, width, height, top);
  item_rects_["panel/canvas"] = rect_of(rects.canvas);
  item_rects_["panel/viewport"] = rect_of(rects.viewport);
  item_rects_["panel/inspector"] = rect_of(rects.inspector);

  // The panels draw no window backgrounds: the window is cleared to their colour, and the
  // canvas and the viewport fill their areas with GL clears and blits (see
  // editor/platform/draw_callbacks.hpp). On software GL each background is a blended quad.
  begin_panel("Graph", rects.canvas, kNoScroll | ImGuiWindowFlags_NoBackground);
  CanvasEval eval;
  const auto st = live_.status();
  const auto latest = live_.latest();
  if (latest) eval.result = &latest->result;
  eval.is_stale = !latest || st.is_busy;
  eval.running_node = st.running_node;
  eval.fraction = st.fraction;
  draw_canvas(doc_, canvas_, eval);
  const bool is_canvas_focused =
      ImGui::IsWindowFocused(ImGuiFocusedFlags_RootAndChildWindows) || ImGui::IsWindowHovered();
  ImGui::End();

  begin_panel("Viewport", rects.viewport, kNoScroll | ImGuiWindowFlags_NoBackground);
  const PickedPoint picked_before = canvas_.picked_point;
  viewport_.draw(doc_, canvas_.active_node, st.is_busy, canvas_.picked_point);
  const bool is_picked_now = !canvas_.picked_point.is(picked_before.node, picked_before.row);
  if (is_picked_now) {
    canvas_.is_pick_from_viewport = true;
    canvas_.active_node = canvas_.picked_point.node;  // the inspector shows its table
  }
  ImGui::End();

  begin_panel("Inspector", rects.inspector, ImGuiWindowFlags_NoBackground);
  is_spreadsheet_shown_ = false;
  if (ImGui::BeginTabBar("##inspector_tabs")) {
    // A point picked in the viewport shows its row in the inspector's table.
    const bool is_inspector_tab = ImGui::BeginTabItem(
        "Inspector", nullptr, is_picked_now ? ImGuiTabItemFlags_SetSelected : 0);
    note("tab/Inspector");
    if (is_inspector_tab) {
      draw_inspector(doc_, canvas_);
      ImGui::EndTabItem();
    }
    const bool is_sheet_tab = ImGui::BeginTabItem("Spreadsheet");
    note("tab/Spreadsheet");
    if (is_sheet_tab) {
      is_spreadsheet_shown_ = true;
      draw_spreadsheet(viewport_.output_stats());
      ImGui::EndTabItem();
    }
    ImGui::EndTabBar();
  }
  ImGui::End();

  if (!is_screenshot_) splitters(rects, width, height);
  return is_canvas_focused;
}

// Each splitter is a thin borderless window over the panels' common edge (drawn after them, so
// on top), holding one invisible button that drags it.
void App::splitters(const PanelRects& r, float width, float height) {
  constexpr float kGrip = 6;  // the grab's thickness, pixels, centred on the edge
  const ImGuiWindowFlags flags = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoBackground |
                                 ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoMove |
                                 ImGuiWindowFlags_NoFocusOnAppearing;
  const float top = r.canvas.y;
  auto splitter = [&](const char* name, ImVec2 pos, ImVec2 size, ImGuiMouseCursor cursor) {
    ImGui::SetNextWindowPos(pos);
    ImGui::SetNextWindowSize(size);
    ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, {0, 0});
    ImGui::PushStyleVar(ImGuiStyleVar_WindowMinSize, {1, 1});
    ImGui::Begin(name, nullptr, flags);
    ImGui::InvisibleButton("##grip", size);
    const bool is_active = ImGui::IsItemActive();
    if (ImGui::IsItemHovered() || is_active) {
      ImGui::SetMouseCursor(cursor);
      const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
      ImGui::GetWindowDrawList()->AddRectFilled(a, b,
                                                ImGui::GetColorU32(ImGuiCol_SeparatorHovered));
    }
    item_rects_[std::string("splitter/") + (name + 2)] = {pos.x, pos.y, pos.x + size.x,
                                                          pos.y + size.y};
    ImGui::End();
    ImGui::PopStyleVar(2);
    return is_active;
  };
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  const bool is_canvas_edge = splitter("##canvas", {r.canvas.width - kGrip / 2, top},
                                       {kGrip, r.canvas.height}, ImGuiMouseCursor_ResizeEW);
  if (is_canvas_edge) split_ = split_at_x(split_, mouse.x, width);
  const bool is_viewport_edge =
      splitter("##viewport", {r.viewport.x + kGrip / 2, r.inspector.y - kGrip / 2},
               {r.viewport.width - kGrip / 2, kGrip}, ImGuiMouseCursor_ResizeNS);
  if (is_viewport_edge) split_ = split_at_y(split_, mouse.y, height, top);
  const bool is_dragged = is_canvas_edge || is_viewport_edge;
  if (is_splitter_dragged_ && !is_dragged && !save_panel_split(layout_path(), split_))
    set_status("could not save the panel layout in " + layout_path(), true);
  is_splitter_dragged_ = is_dragged;
}

std::string App::state_json(const FrameStats& frames) const {
  return test_hook_state({doc_, canvas_, viewport_, live_.status().is_busy, drawn_modal_, status_,
                          item_rects_,
                          is_spreadsheet_shown_ ? &viewport_.output_stats() : nullptr, frames});
}

}  // namespace grotto::editor
