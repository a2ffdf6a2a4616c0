// `grotto-editor [GRAPH] [--screenshot OUT.png [--frames N] [--measure [--orbit]]] [--test-dir
// DIR]`: node canvas, inspector and live 3D viewport (docs/editor.md). This file parses the
// arguments and runs the event-driven frame loop; the window is editor/platform/editor_window.hpp,
// the editor itself editor/app/app.hpp, the --measure harness bench/editor_measure.hpp. Exit 0, 1
// when no window or screenshot could be made, or 2 for bad usage.
#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <optional>
#include <string>
#include <thread>

#include "bench/editor_measure.hpp"
#include "editor/app/app.hpp"
#include "editor/platform/editor_window.hpp"
#include "editor/platform/gl.hpp"
#include "editor/platform/screenshot.hpp"
#include "graph/memory.hpp"
#include "graph/serialize.hpp"

namespace {

using namespace grotto;
using namespace grotto::editor;

double now_s() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

struct Options {
  AppOptions app;
  std::string screenshot_path;
  int frames = 3;
  bool is_orbit = false;  // --measure --orbit: turn the camera by 1 degree every frame
  bool is_full_frames = false;  // --full-frames: redraw and swap the whole window every frame
  // Test hook: write DIR/state.json whenever the visible state changes, and DIR/shot.png when
  // F12 is pressed, with DIR/shot.json: the state of that frame (for the real-input UI test).
  std::string test_dir;
};

bool parse_args(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--screenshot" && has_value) {
      o.screenshot_path = argv[++i];
    } else if (a == "--frames" && has_value) {
      o.frames = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--select" && has_value) {
      o.app.select = argv[++i];
    } else if (a == "--cache" && has_value) {
      o.app.cache_dir = argv[++i];
    } else if (a == "--asset-root" && has_value) {
      o.app.asset_roots.push_back(argv[++i]);
    } else if (a == "--test-dir" && has_value) {
      o.test_dir = argv[++i];
    } else if (a == "--measure") {
      o.app.is_measure = true;
    } else if (a == "--orbit") {
      o.is_orbit = true;
    } else if (a == "--full-frames") {
      o.is_full_frames = true;
    } else if (a == "--help" || a == "-h" || (!a.empty() && a[0] == '-') ||
               !o.app.graph_path.empty()) {
      std::fprintf(stderr,
                   "usage: grotto-editor [GRAPH.json] [--screenshot OUT.png [--frames N] "
                   "[--measure [--orbit]] [--select NODE]] [--cache DIR] [--asset-root DIR]... "
                   "[--test-dir DIR] [--full-frames]\n");
      return false;
    } else {
      o.app.graph_path = a;
    }
  }
  return true;
}

// The frame loop; returns the exit code.
int run(EditorWindow& window, const Options& opt) {
  App app(!opt.screenshot_path.empty());
  if (std::string error; !app.start(opt.app, WindowEvents::wake_up, error)) {
    std::fprintf(stderr, "error: %s\n", error.c_str());
    return 2;
  }
  std::optional<EditorMeasure> measure;
  if (opt.app.is_measure && app.is_screenshot()) {  // --measure belongs to --screenshot
    auto edits = choose_measure_edits(app.doc().graph());
    if (edits.empty()) {
      std::fprintf(stderr,
                   "error: --measure: the graph has no int param `seed` and no "
                   "control-point table to edit\n");
      return 2;
    }
    measure.emplace(
        std::move(edits), [] { gl::Finish(); }, now_s);
  }
  // Event-driven: a frame is drawn after input, while something animates, and for a few frames
  // after either (ImGui settles hover and focus a frame late). Otherwise the loop sleeps in
  // glfwWaitEventsTimeout, waking for input, the evaluation worker, or the autosave timer.
  // While an evaluation runs and nothing else moves, a frame every 100 ms shows its progress:
  // on software GL each frame costs both cores ~10 ms, which the evaluation needs more.
  // --measure paces its frames the same way, but draws idle frames back to back (and every
  // frame with --orbit, which stands for a user dragging the camera).
  constexpr double kIdleWakeS = 1.0, kFrameS = 1.0 / 60, kBusyFrameS = 0.1;
  constexpr int kSettleFrames = 3;
  // A frame aims at 25 ms in all: the picture's slices get what the rest of the frame (UI,
  // ImGui's drawing, the swap; measured, smoothed) leaves, 2 to 12 ms.
  // While an evaluation runs it takes its share of the cores and frames vary more: aim lower.
  constexpr double kFrameTargetMs = 25, kBusyFrameTargetMs = 20, kMinSliceMs = 2,
                   kMaxSliceMs = 12;
  double rest_of_frame_ms = 10;
  int settle_frames = kSettleFrames, ready_frames = 0, exit_code = 0;
  bool is_framed = false;
  const double start = now_s();
  double frame_start = 0;
  std::shared_ptr<const LiveResult> drawn_result;
  std::string written_state;
  FrameStats frames;
  WindowEvents& events = window.events();
  while (true) {
    if (app.is_screenshot() && !measure) {
      window.poll_events();
    } else {
      const bool is_busy = app.live().status().is_busy;
      const bool is_animating = settle_frames > 0 || app.is_animating() ||
                                events.has_deferred() || (measure && (!is_busy || opt.is_orbit));
      if (is_animating && !measure) {
        // At most 60 frames a second: the evaluation shares the cores.
        const double wait = frame_start + kFrameS - now_s();
        if (wait > 0) std::this_thread::sleep_for(std::chrono::duration<double>(wait));
      }
      const double busy_wait = frame_start + kBusyFrameS - now_s();
      const bool has_input =
          events.pump(is_animating ? 0 : is_busy ? std::max(busy_wait, 0.0) : kIdleWakeS);
      const bool has_result = app.live().latest() != drawn_result;
      const bool is_progress_due = is_busy && now_s() >= frame_start + kBusyFrameS;
      if (has_input || has_result) settle_frames = kSettleFrames;
      if (!has_input && !has_result && !is_animating && !is_progress_due &&
          !window.is_close_requested()) {
        if (!app.is_screenshot()) (void)app.autosaver().tick(app.doc(), now_s());
        continue;  // woken by the timer or nothing to draw yet
      }
      if (settle_frames > 0) --settle_frames;
      for (const auto& path : events.take_dropped()) app.open(path);
    }
    frame_start = now_s();
    if (measure) measure->begin_frame();
    drawn_result = app.live().latest();
    if (window.take_close_request()) app.request_quit();
    if (app.may_quit()) break;
    int w = 0, h = 0;
    window.begin_frame(w, h);
    app.frame(static_cast<float>(w), static_cast<float>(h));
    if (app.is_layout_changing()) settle_frames = kSettleFrames;
    if (!is_framed && app.canvas().size.x > 0) {
      frame_nodes(app.canvas(), app.doc(), false);
      is_framed = true;
    }
    // A screenshot (F12) is of the whole frame, redrawn; the screen still gets only what
    // changed, so a test can tell whether the screen shows the frame.
    const bool is_shot = !opt.test_dir.empty() && app.take_shot_request();
    window.end_frame(w, h, {app.viewport().take_changed_picture()}, is_shot);
    frames.is_partial = window.is_partial();
    frames.redrawn_fraction = window.redrawn_fraction();
    if (frames.redrawn_fraction < 1) ++frames.partial_frames;
    if (!opt.test_dir.empty()) {
      // shot.json, written after the picture, is the state of the frame shot.png shows.
      if (is_shot &&
          (!write_framebuffer_png(opt.test_dir + "/shot.png", w, h) ||
           !graph::write_file_atomic(opt.test_dir + "/shot.json", app.state_json(frames)).ok()))
        std::fprintf(stderr, "error: could not write %s/shot.png\n", opt.test_dir.c_str());
      if (std::string state = app.state_json(frames); state != written_state) {
        (void)graph::write_file_atomic(opt.test_dir + "/state.json", state);
        written_state = std::move(state);
      }
    }
    if (app.is_screenshot()) {
      const bool is_current =
          !app.live().status().is_busy && app.viewport().picture_revision() == app.doc().revision();
      ready_frames = is_current ? ready_frames + 1 : 0;
      if (measure && opt.is_orbit) app.viewport().state().camera.orbit(1.0f, 0.0f);
      if (measure && measure->after_frame(app.doc(), is_current)) ready_frames = 0;
      const bool is_done =
          measure ? measure->is_done(ready_frames > 0) : ready_frames >= opt.frames;
      const bool is_timed_out = now_s() - start > 120;
      if (is_done || is_timed_out) {
        if (is_timed_out) std::fprintf(stderr, "warning: the evaluation did not finish in time\n");
        if (!write_framebuffer_png(opt.screenshot_path, w, h)) {
          std::fprintf(stderr, "error: could not write %s\n", opt.screenshot_path.c_str());
          exit_code = 1;
        }
        break;
      }
    }
    window.swap();
    if (measure) measure->end_frame();
    if (!app.is_screenshot() || measure) {
      const double rest_ms = (now_s() - frame_start) * 1000 - app.viewport().picture_ms();
      rest_of_frame_ms = 0.8 * rest_of_frame_ms + 0.2 * rest_ms;
      app.viewport().set_frame_budget_ms(
          std::clamp((app.live().status().is_busy ? kBusyFrameTargetMs : kFrameTargetMs) -
                         rest_of_frame_ms,
                     kMinSliceMs, kMaxSliceMs));
    }
  }
  if (measure && measure->has_frames()) std::printf("%s\n", measure->json().c_str());
  app.finish();
  return exit_code;
}

}  // namespace

int main(int argc, char** argv) {
  // As the CLI: each evaluation's buffers are reused and backed by huge pages, not page-faulted
  // in again (docs/scaling.md); on self-crossing this is a fifth of every edit's evaluation.
  graph::restart_with_huge_pages(argv);
  graph::keep_freed_memory_for_reuse();
  Options opt;
  if (!parse_args(argc, argv, opt)) return 2;
  // --screenshot alone writes its last frame: whole frames, each redrawn in full.
  const bool is_full_frames =
      opt.is_full_frames || (!opt.screenshot_path.empty() && !opt.app.is_measure);
  EditorWindow window(1600, 900, opt.screenshot_path.empty(), is_full_frames);
  if (!window.ok()) {
    std::fprintf(stderr, "error: %s\n", window.error().c_str());
    return 1;
  }
  configure_editor_io(ImGui::GetIO());
  return run(window, opt);
}
