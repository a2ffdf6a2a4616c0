// `grotto-editor [GRAPH] [--screenshot OUT.png [--frames N] [--measure]]`: node canvas,
// inspector and live 3D viewport. This file is the platform layer's entry: GLFW window, GL
// loader, ImGui backends, the frame loop and the File menu. Exit 0, or 2 for bad usage.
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
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "editor/canvas/canvas.hpp"
#include "editor/model/commands.hpp"
#include "editor/model/document.hpp"
#include "editor/model/live_eval.hpp"
#include "editor/model/recovery.hpp"
#include "editor/platform/gl.hpp"
#include "editor/viewport/scene.hpp"
#include "editor/viewport/viewport.hpp"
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
  std::string select;  // a node to select at start (for documentation screenshots)
  std::string cache_dir;  // persistent cache shared with `grotto eval --cache`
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
    } else if (a == "--measure") {
      o.is_measure = true;
    } else if (a == "--help" || a == "-h" || (!a.empty() && a[0] == '-') || !o.graph_path.empty()) {
      std::fprintf(stderr,
                   "usage: grotto-editor [GRAPH.json] [--screenshot OUT.png [--frames N] "
                   "[--measure] [--select NODE]] [--cache DIR]\n");
      return false;
    } else {
      o.graph_path = a;
    }
  }
  return true;
}

bool write_screenshot(const std::string& path, int w, int h) {
  std::vector<unsigned char> rgb(static_cast<std::size_t>(w) * h * 3);
  gl::PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl::ReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, rgb.data());
  std::vector<unsigned char> flipped(rgb.size());
  for (int y = 0; y < h; ++y)
    std::memcpy(&flipped[static_cast<std::size_t>(y) * w * 3],
                &rgb[static_cast<std::size_t>(h - 1 - y) * w * 3], static_cast<std::size_t>(w) * 3);
  return stbi_write_png(path.c_str(), w, h, 3, flipped.data(), w * 3) != 0;
}

// The editor's whole UI state besides the document.
struct App {
  Document doc{nodes::builtin_registry()};
  LiveEvaluator live;
  Autosaver autosaver;
  CanvasState canvas;
  Viewport viewport;
  std::string status, path_input, pending_export, recovery_text;
  bool is_open_popup = false, is_save_as_popup = false, is_export_popup = false;
  bool is_quit_popup = false, is_recovery_popup = false, wants_quit = false;
  bool is_screenshot = false;

  std::vector<std::string> targets() const {
    std::vector<std::string> t;
    for (const auto& e : displayed_outputs(doc.graph(), canvas.display_node)) t.push_back(e.node);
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

  void open(const std::string& path) {
    if (auto st = doc.open(path); !st) {
      status = "could not open " + path + ": " + st.error().to_string();
      std::fprintf(stderr, "error: %s: %s\n", path.c_str(), st.error().to_string().c_str());
      return;
    }
    canvas = CanvasState{};
    viewport.state().is_framed = false;
    status = "opened " + path;
  }

  void save(const std::string& path) {
    auto st = path.empty() ? doc.save() : doc.save_as(path);
    if (!st) {
      status = "save failed: " + st.error().to_string();
      return;
    }
    autosaver.discard(doc);
    status = "saved " + doc.path();
  }

  // Writes the export node's file once an evaluation of the current graph has produced it.
  void finish_export() {
    if (pending_export.empty()) return;
    const auto r = live.latest();
    if (!r || r->revision != doc.revision()) return;
    for (const auto& [id, n] : r->graph->nodes())
      for (const auto& p : r->graph->decl(n).outputs) {
        const graph::Value v = r->result.output(id, p.name, *r->graph);
        if (!v || !v.type || !v.type->file_bytes) continue;
        auto st = graph::write_file_atomic(pending_export, v.type->file_bytes(v.data.get()));
        status = st ? "exported " + pending_export : "export failed: " + st.error().to_string();
        pending_export.clear();
        return;
      }
    if (!r->result.ok()) {
      status = "export failed: the graph does not evaluate (see the red nodes)";
      pending_export.clear();
    }
  }

  void path_popup(const char* name, bool& is_open, const char* button,
                  void (App::*action)(const std::string&)) {
    if (is_open) {
      ImGui::OpenPopup(name);
      is_open = false;
    }
    if (!ImGui::BeginPopupModal(name, nullptr, ImGuiWindowFlags_AlwaysAutoResize)) return;
    ImGui::SetNextItemWidth(480);
    if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
    const bool is_enter =
        ImGui::InputText("path", &path_input, ImGuiInputTextFlags_EnterReturnsTrue);
    if (ImGui::Button(button) || is_enter) {
      (this->*action)(path_input);
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }
  void start_export(const std::string& path) {
    pending_export = path;
    status = "exporting " + path + "...";
  }

  void menu_bar() {
    if (!ImGui::BeginMainMenuBar()) return;
    if (ImGui::BeginMenu("File")) {
      if (ImGui::MenuItem("New")) {
        autosaver.flush(doc);
        doc.reset();
        canvas = CanvasState{};
      }
      if (ImGui::MenuItem("Open...")) is_open_popup = true, path_input = doc.path();
      if (ImGui::MenuItem("Save", "Ctrl+S")) {
        if (doc.path().empty())
          is_save_as_popup = true;
        else
          save("");
      }
      if (ImGui::MenuItem("Save As...")) is_save_as_popup = true, path_input = doc.path();
      if (ImGui::MenuItem("Export .glb...")) is_export_popup = true, path_input = "out/cave.glb";
      ImGui::Separator();
      if (ImGui::MenuItem("Quit")) wants_quit = true;
      ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("Edit")) {
      const std::string u = "Undo " + doc.undo_label(), r = "Redo " + doc.redo_label();
      if (ImGui::MenuItem(u.c_str(), "Ctrl+Z", false, doc.can_undo())) doc.undo();
      if (ImGui::MenuItem(r.c_str(), "Ctrl+Shift+Z", false, doc.can_redo())) doc.redo();
      ImGui::Separator();
      if (ImGui::MenuItem("Duplicate", "Ctrl+D", false, !doc.selection().empty()))
        (void)duplicate_selection(doc, 40, 40);
      if (ImGui::MenuItem("Delete", "Del", false, !doc.selection().empty()))
        (void)remove_nodes(doc, {doc.selection().begin(), doc.selection().end()});
      if (ImGui::MenuItem("Frame all", "Home")) frame_nodes(canvas, doc, false);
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
    const std::string& msg = !canvas.message.empty() ? canvas.message : status;
    if (!msg.empty()) ImGui::TextColored({1.0f, 0.6f, 0.4f, 1.0f}, "%s", msg.c_str());
    ImGui::EndMainMenuBar();
  }

  void popups() {
    path_popup("Open graph", is_open_popup, "Open", &App::open);
    path_popup("Save graph as", is_save_as_popup, "Save", &App::save);
    path_popup("Export .glb", is_export_popup, "Export", &App::start_export);
    if (is_recovery_popup) {
      ImGui::OpenPopup("Recover unsaved work?");
      is_recovery_popup = false;
    }
    if (ImGui::BeginPopupModal("Recover unsaved work?", nullptr,
                               ImGuiWindowFlags_AlwaysAutoResize)) {
      ImGui::Text("The last session of %s ended with unsaved changes.",
                  doc.path().empty() ? "an untitled graph" : doc.path().c_str());
      if (ImGui::Button("Restore")) {
        if (auto s = doc.restore(recovery_text, doc.path()); !s)
          status = "recovery file unreadable: " + s.error().to_string();
        ImGui::CloseCurrentPopup();
      }
      ImGui::SameLine();
      if (ImGui::Button("Discard")) {
        autosaver.discard(doc);
        ImGui::CloseCurrentPopup();
      }
      ImGui::EndPopup();
    }
    if (is_quit_popup) {
      ImGui::OpenPopup("Unsaved changes");
      is_quit_popup = false;
    }
    if (ImGui::BeginPopupModal("Unsaved changes", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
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

  void frame(float width, float height) {
    live.submit(with_provenance(doc.snapshot()), doc.revision(), targets());
    const auto latest = live.latest();
    viewport.update(doc, latest, canvas.display_node);
    finish_export();
    if (!is_screenshot) (void)autosaver.tick(doc, now_s());

    menu_bar();
    const float top = ImGui::GetFrameHeight();
    const float left_w = std::floor(width * 0.42f), right_w = width - left_w;
    const float view_h = std::floor((height - top) * 0.62f);
    const ImGuiWindowFlags fixed = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                                   ImGuiWindowFlags_NoCollapse |
                                   ImGuiWindowFlags_NoBringToFrontOnFocus;
    ImGui::SetNextWindowPos({0, top});
    ImGui::SetNextWindowSize({left_w, height - top});
    ImGui::Begin("Graph", nullptr,
                 fixed | ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse);
    CanvasEval eval;
    const auto st = live.status();
    if (latest) eval.result = &latest->result;
    eval.is_stale = !latest || latest->revision != doc.revision();
    eval.running_node = st.running_node;
    eval.fraction = st.fraction;
    draw_canvas(doc, canvas, eval);
    const bool is_canvas_focused =
        ImGui::IsWindowFocused(ImGuiFocusedFlags_RootAndChildWindows) || ImGui::IsWindowHovered();
    ImGui::End();

    ImGui::SetNextWindowPos({left_w, top});
    ImGui::SetNextWindowSize({right_w, view_h});
    ImGui::Begin("Viewport", nullptr,
                 fixed | ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse);
    viewport.draw(doc, canvas.active_node, st.is_busy);
    ImGui::End();

    ImGui::SetNextWindowPos({left_w, top + view_h});
    ImGui::SetNextWindowSize({right_w, height - top - view_h});
    ImGui::Begin("Inspector", nullptr, fixed);
    draw_inspector(doc, canvas);
    ImGui::End();

    if (is_canvas_focused) handle_shortcuts(doc, canvas);
    ImGuiIO& io = ImGui::GetIO();
    if (!io.WantTextInput && (io.KeyCtrl || io.KeySuper) && ImGui::IsKeyPressed('S', false)) {
      if (doc.path().empty())
        is_save_as_popup = true;
      else
        save("");
    }
    if (!ImGui::IsAnyItemActive() && !ImGui::IsMouseDown(ImGuiMouseButton_Left))
      doc.end_coalescing();
    popups();
    // Edits made this frame start evaluating now, not a frame later.
    live.submit(with_provenance(doc.snapshot()), doc.revision(), targets());
  }
};

}  // namespace

int main(int argc, char** argv) {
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
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");

  int exit_code = 0;
  {
    App app;
    if (!opt.cache_dir.empty()) {
      auto disk = graph::DiskCache::open(opt.cache_dir, nodes::builtin_registry());
      if (!disk) {
        std::fprintf(stderr, "error: --cache: %s\n", disk.error().to_string().c_str());
        return 2;
      }
      app.live.attach_disk_cache(disk.value());
    }
    app.is_screenshot = !opt.screenshot_path.empty();
    if (!opt.graph_path.empty()) {
      app.open(opt.graph_path);
      if (!app.is_screenshot)
        if (auto text = find_recovery(app.doc.path().empty() ? "" : app.doc.path())) {
          app.recovery_text = *text;
          app.is_recovery_popup = true;
        }
    } else if (!app.is_screenshot) {
      if (auto text = find_recovery("")) {
        app.recovery_text = *text;
        app.is_recovery_popup = true;
      }
    }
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
    double last_frame = now_s();

    while (true) {
      glfwPollEvents();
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
      if (!is_framed && app.canvas.size.x > 0) {
        frame_nodes(app.canvas, app.doc, false);
        is_framed = true;
      }
      ImGui::Render();
      gl::Viewport(0, 0, w, h);
      gl::ClearColor(0.08f, 0.08f, 0.09f, 1.0f);
      gl::Clear(GL_COLOR_BUFFER_BIT);
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());

      if (app.is_screenshot) {
        const bool is_current =
            !app.live.status().is_busy && app.viewport.shown_revision() == app.doc.revision();
        ready_frames = is_current ? ready_frames + 1 : 0;
        const bool is_timed_out = now_s() - start > 120;
        if (opt.is_measure && (ready_frames > 0 || edit_time > 0)) {
          gl::Finish();
          const double t = now_s();
          if (edit_time > 0 && is_current) {
            latency_ms.push_back((t - edit_time) * 1000);
            edit_time = 0;
          } else if (edit_time > 0) {
            busy_frame_ms.push_back((t - last_frame) * 1000);  // UI frames while evaluating
          } else {
            frame_ms.push_back((t - last_frame) * 1000);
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
        last_frame = now_s();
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
