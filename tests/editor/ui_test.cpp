// The whole editor under xvfb-run with Mesa's software OpenGL, driven by real X input events from
// xdotool (clicks, key taps), as a designer would. The editor's --test-dir hook writes
// state.json (revision, dirty flag, what the viewport shows, open modal, widget rectangles)
// whenever it changes and shot.png on F12; the test reads those and the files the editor writes.
// It fails, never skips, when xvfb-run or xdotool is missing (scripts/install-deps.sh installs
// both). Every wait is a bounded poll.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <string>
#include <thread>

#include <stb_image.h>
#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string source_dir() {
  const char* env = std::getenv("GROTTO_SOURCE_DIR");
  return env && *env ? env : GROTTO_SOURCE_DIR_DEFAULT;
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

bool has_tool(const char* name) {
  return std::system((std::string("command -v ") + name + " >/dev/null 2>&1").c_str()) == 0;
}

// One editor process in its own X server.
class EditorUi : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(has_tool("xvfb-run")) << "xvfb-run is missing: run scripts/install-deps.sh";
    ASSERT_TRUE(has_tool("xdotool")) << "xdotool is missing: run scripts/install-deps.sh";
    dir_ = fs::path(::testing::TempDir()) /
           ("grotto_ui_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "hook");
    graph_ = dir_ / "cave.json";
    fs::copy_file(source_dir() + "/graphs/paper-default.json", graph_);
  }
  void TearDown() override {
    stop();
    if (!HasFailure()) fs::remove_all(dir_);
  }

  // Starts the editor on the copy of paper-default; waits for its window and the first cave.
  void start(const std::string& args = "") {
    fs::remove(dir_ / "hook" / "state.json");
    fs::remove(dir_ / "env");
    // The inner shell records its pid and the display and auth file xvfb-run chose (the env file
    // last: it says both are there), then becomes the editor (same pid).
    const std::string inner =
        "echo $$ $PPID > '" + (dir_ / "pid").string() + "' && echo \"$DISPLAY " +
        "$XAUTHORITY\" > '" + (dir_ / "env.tmp").string() + "' && mv '" +
        (dir_ / "env.tmp").string() + "' '" + (dir_ / "env").string() + "' && XDG_STATE_HOME='" +
        (dir_ / "state").string() + "' exec " + GROTTO_EDITOR_PATH + " --test-dir '" +
        (dir_ / "hook").string() + "' " + args + " '" + graph_.string() + "'";
    const std::string cmd = "cd '" + dir_.string() +
                            "' && xvfb-run -a -s '" + server_args_ + "' sh -c \"" + escape(inner) +
                            "\" >'" + (dir_ / "editor.log").string() + "' 2>&1 &";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    ASSERT_TRUE(poll([&] { return fs::exists(dir_ / "env"); }, 30)) << log();
    std::istringstream env(read_file(dir_ / "env"));
    env >> display_ >> xauth_;
    ASSERT_FALSE(display_.empty());
    std::istringstream pids(read_file(dir_ / "pid"));
    pids >> pid_ >> xvfb_run_pid_;
    window_ = xdo_output("search --sync --onlyvisible --name '^Grotto$'");
    ASSERT_FALSE(window_.empty()) << log();
    // Focus fails with BadMatch until the window is viewable; retry for a bounded time.
    ASSERT_TRUE(poll([&] { return try_xdo("windowfocus --sync " + window_); }, 20)) << log();
    ASSERT_TRUE(wait_idle()) << "the first evaluation did not reach the screen\n" << log();
  }
  // Kills the editor; xvfb-run then stops its X server. If xvfb-run does not exit in a bounded
  // time, SIGTERM makes it clean up its server (never leave an Xvfb behind).
  void stop() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      poll([&] { return ::kill(pid_, 0) != 0; }, 10);
      pid_ = 0;
    }
    if (xvfb_run_pid_ > 0) {
      if (!poll([&] { return ::kill(xvfb_run_pid_, 0) != 0; }, 10)) ::kill(xvfb_run_pid_, SIGTERM);
      poll([&] { return ::kill(xvfb_run_pid_, 0) != 0; }, 10);
      xvfb_run_pid_ = 0;
    }
  }
  bool is_running() const { return pid_ > 0 && ::kill(pid_, 0) == 0; }

  static std::string escape(const std::string& s) {
    std::string out;
    for (char c : s) {
      if (c == '"' || c == '$' || c == '\\' || c == '`') out += '\\';
      out += c;
    }
    return out;
  }
  // Every xdotool call is bounded: `search --sync` waits at most 30 s.
  std::string xdo_prefix() const {
    return "DISPLAY='" + display_ + "' XAUTHORITY='" + xauth_ + "' timeout 30 xdotool ";
  }
  bool try_xdo(const std::string& args) {
    return std::system((xdo_prefix() + args + " >/dev/null 2>&1").c_str()) == 0;
  }
  void xdo(const std::string& args) {
    const std::string err = (dir_ / "xdo.err").string();
    const std::string cmd = xdo_prefix() + args + " >/dev/null 2>'" + err + "'";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd << "\n" << read_file(err);
  }
  std::string xdo_output(const std::string& args) {
    const std::string out = (dir_ / "xdo.out").string();
    const std::string cmd = xdo_prefix() + args + " > '" + out + "' 2>/dev/null";
    if (std::system(cmd.c_str()) != 0) return "";
    std::string text = read_file(out);
    const auto nl = text.find('\n');
    return nl == std::string::npos ? text : text.substr(0, nl);
  }
  std::string log() const { return "editor log:\n" + read_file(dir_ / "editor.log"); }

  static bool poll(const std::function<bool()>& ok, double timeout_s) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < end) {
      if (ok()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return ok();
  }
  json state() const {
    const std::string text = read_file(dir_ / "hook" / "state.json");
    return json::parse(text, nullptr, false);
  }
  // state.json once the editor stopped drawing frames for 300 ms (it carries the frame number):
  // a popup sizes and centres itself over a few frames, its buttons' rectangles are final then.
  json settled_state() {
    std::string last = read_file(dir_ / "hook" / "state.json");
    poll(
        [&] {
          std::this_thread::sleep_for(std::chrono::milliseconds(300));
          std::string now = read_file(dir_ / "hook" / "state.json");
          const bool is_same = now == last;
          last = std::move(now);
          return is_same;
        },
        10);
    return json::parse(last, nullptr, false);
  }
  // Clicks the middle of the widget `name` of state.json's `group` ("items", "params", "nodes").
  void click_widget(const std::string& group, const std::string& name) {
    const json r = settled_state()[group][name];
    ASSERT_TRUE(r.is_array()) << "state.json has no " << group << " " << name;
    click((r[0].get<double>() + r[2].get<double>()) / 2,
          (r[1].get<double>() + r[3].get<double>()) / 2);
  }
  // Polls state.json until `ok` holds for it.
  bool wait_state(const std::function<bool(const json&)>& ok, double timeout_s = 60) {
    return poll(
        [&] {
          const json s = state();
          return !s.is_discarded() && s.is_object() && ok(s);
        },
        timeout_s);
  }
  // No evaluation running or queued, and the viewport shows the current graph's result.
  bool wait_idle(double timeout_s = 90) {
    return wait_state(
        [](const json& s) {
          return !s["is_busy"].get<bool>() && s["shown_revision"] == s["revision"];
        },
        timeout_s);
  }

  void move_to(double x, double y) {
    xdo("mousemove --window " + window_ + " " + std::to_string(static_cast<int>(x)) + " " +
        std::to_string(static_cast<int>(y)));
  }
  // Clicks at (x, y), then waits (up to 10 s) until the editor has drawn two more frames: the
  // ImGui backend reads the cursor when a frame starts, so a move sent right after the click
  // could otherwise reach the same frame and put the click where the mouse went next.
  void click(double x, double y) {
    move_to(x, y);
    const long f0 = state().value("frame", 0L);
    xdo("click 1");
    (void)wait_state([&](const json& s) { return s.value("frame", 0L) > f0 + 1; }, 10);
  }
  void key(const std::string& keys) { xdo("key --clearmodifiers " + keys); }
  // Presses the left button at (x, y) and waits until the editor drew a frame with it down: the
  // ImGui backend reads the cursor when a frame starts, so moves sent before that frame would
  // make the press land where the drag already went (a loaded machine batches them).
  void press_at(double x, double y) {
    move_to(x, y);
    const json before = settled_state();
    const auto f0 = before["frame"].get<long>();
    xdo("mousedown 1");
    EXPECT_TRUE(wait_state([&](const json& s) { return s["frame"].get<long>() > f0; }, 20));
  }
  // A plain click on an inspector number field turns it into a text field; type `value`, Enter.
  void type_param(const std::string& param, const std::string& value) {
    const json r = settled_state()["params"][param];
    ASSERT_TRUE(r.is_array()) << "the inspector shows no param " << param;
    move_to((r[0].get<double>() + r[2].get<double>()) / 2,
            (r[1].get<double>() + r[3].get<double>()) / 2);
    xdo("click 1");
    ASSERT_TRUE(wait_for_text_field()) << "a click did not open a text field on " << param;
    key("ctrl+a");
    xdo("type --delay 20 " + value);
    key("Return");
  }
  // Keys typed before a text field has the focus would go elsewhere (a loaded machine may
  // batch several xdotool commands into one frame).
  bool wait_for_text_field() {
    return wait_state([](const json& s) { return s["is_typing"].get<bool>(); }, 20);
  }
  // File > Open, the whole path typed into the file browser's name field, Enter.
  void open_through_menu(const fs::path& path) {
    click_widget("items", "menu/File");
    ASSERT_TRUE(wait_state([](const json& s) { return s["items"].contains("menu/Open"); }, 30));
    click_widget("items", "menu/Open");
    ASSERT_TRUE(wait_state([](const json& s) { return s["modal"] == "Open graph"; }, 30));
    ASSERT_TRUE(wait_for_text_field());
    key("ctrl+a");
    xdo("type --delay 10 '" + path.string() + "'");
    key("Return");
  }
  // A point of the viewport away from the control points: its bottom-right corner.
  void click_viewport() { click(1590, 540); }

  // F12 makes the editor write shot.png; returns the number of distinct colours in the
  // viewport (as screenshot_test.cpp measures it), or -1 when no picture came.
  int viewport_colours() {
    const fs::path shot = dir_ / "hook" / "shot.png";
    fs::remove(shot);
    key("F12");
    if (!poll([&] { return fs::exists(shot); }, 20)) return -1;
    int w = 0, h = 0, n = 0;
    unsigned char* px = stbi_load(shot.string().c_str(), &w, &h, &n, 3);
    if (!px) return -1;
    std::set<int> colours;
    for (int y = h / 8; y < h / 2; ++y)
      for (int x = w / 2; x < w - 10; ++x) {
        const unsigned char* p = px + (static_cast<std::size_t>(y) * w + x) * 3;
        colours.insert((p[0] >> 2) << 12 | (p[1] >> 2) << 6 | (p[2] >> 2));
      }
    stbi_image_free(px);
    return static_cast<int>(colours.size());
  }

  // F12's shot.png: the number of its pixels for which `is_match(r, g, b)`, or -1 when no
  // picture came. With GROTTO_TEST_DUMP set, the picture is kept there as `keep_as`.
  int shot_pixels(const std::function<bool(int, int, int)>& is_match, const std::string& keep_as) {
    const fs::path shot = dir_ / "hook" / "shot.png";
    fs::remove(shot);
    key("F12");
    if (!poll([&] { return fs::exists(shot); }, 20)) return -1;
    if (const char* dump = std::getenv("GROTTO_TEST_DUMP"); dump && *dump)
      fs::copy_file(shot, fs::path(dump) / keep_as, fs::copy_options::overwrite_existing);
    int w = 0, h = 0, n = 0;
    unsigned char* px = stbi_load(shot.string().c_str(), &w, &h, &n, 3);
    if (!px) return -1;
    int count = 0;
    for (std::size_t i = 0; i < static_cast<std::size_t>(w) * h; ++i)
      count += is_match(px[3 * i], px[3 * i + 1], px[3 * i + 2]) ? 1 : 0;
    stbi_image_free(px);
    return count;
  }

  // A point inside a node's rectangle from state.json, below its title (away from the eye toggle).
  static std::pair<double, double> centre_of(const json& r) {
    return {(r[0].get<double>() + r[2].get<double>()) / 2,
            (r[1].get<double>() + r[3].get<double>()) / 2 + 10};
  }

  // Click sweep, Shift-click noise, Ctrl+G: paper-default's sweep and noise in a group "group".
  void group_sweep_and_noise() {
    const json nodes = settled_state()["nodes"];
    auto [sx, sy] = centre_of(nodes["sweep"]);
    click(sx, sy);
    auto [nx, ny] = centre_of(nodes["noise"]);
    move_to(nx, ny);
    xdo("keydown shift click 1 keyup shift");
    ASSERT_TRUE(wait_state([](const json& s) { return s["selection"].size() == 2; }, 20))
        << state().dump();
    key("ctrl+g");
    ASSERT_TRUE(wait_state([](const json& s) { return s["nodes"].contains("group"); }, 20))
        << state().dump();
    EXPECT_TRUE(state()["is_dirty"].get<bool>());
    ASSERT_TRUE(wait_idle());
  }

  fs::path dir_, graph_;
  std::string server_args_ = "-screen 0 1600x900x24";  // Xvfb's, set before start()
  std::string display_, xauth_, window_;
  int pid_ = 0;  // the editor
  int xvfb_run_pid_ = 0;  // the xvfb-run script that started it and its X server
};

// Issue 12: seed 1 -> 0 (and undo/redo, a return to a state computed before) used to leave the
// viewport with "0 tris, 296 inst": only the rocks. Also: Ctrl+Z works from the viewport, and a
// quick key tap (xdotool presses and releases within one frame) is not dropped.
TEST_F(EditorUi, ReturningToAComputedStateKeepsTheCaveAndUndoWorksFromTheViewport) {
  start("--select noise");
  const json first = state();
  const auto tris = first["triangles"].get<int>();
  ASSERT_GT(tris, 1000);
  ASSERT_GT(first["instances"].get<int>(), 0) << "paper-default scatters rocks";

  type_param("seed", "1");
  ASSERT_TRUE(wait_state([](const json& s) { return s["undo_count"] == 1; }, 30))
      << "typing the seed made no edit\n"
      << state().dump();
  ASSERT_TRUE(wait_idle());
  // Another noise seed carves the crossing into a few more or fewer triangles.
  const auto seed_1_tris = state()["triangles"].get<int>();
  EXPECT_GT(seed_1_tris, 1000);

  type_param("seed", "0");  // back to the state evaluated first: all cache hits
  ASSERT_TRUE(wait_state([](const json& s) { return s["undo_count"] == 2; }, 30));
  ASSERT_TRUE(wait_idle());
  EXPECT_EQ(state()["triangles"], tris) << "the cave vanished on seed 1 -> 0";

  click_viewport();
  key("ctrl+z");
  ASSERT_TRUE(wait_state([](const json& s) { return s["undo_count"] == 1; }, 30))
      << "Ctrl+Z with the viewport focused did nothing";
  ASSERT_TRUE(wait_idle());
  EXPECT_EQ(state()["triangles"], seed_1_tris) << "the cave vanished after undo";
  key("ctrl+shift+z");
  ASSERT_TRUE(wait_state([](const json& s) { return s["undo_count"] == 2; }, 30))
      << "Ctrl+Shift+Z with the viewport focused did nothing";
  ASSERT_TRUE(wait_idle());
  EXPECT_EQ(state()["triangles"], tris) << "the cave vanished after redo";
  EXPECT_GT(viewport_colours(), 40) << "the viewport looks blank";
  EXPECT_TRUE(is_running());
}

// Issue 12: Noise amplitude was a logarithmic slider over 0..100,000 cm (a 180 px drag went from
// 40 to 22,030 cm) and only Ctrl+click typed. Now a drag scrubs its soft range 0..200 cm, and a
// plain click types any value up to the hard limit, committed once on Enter.
TEST_F(EditorUi, NumberFieldsScrubTheSoftRangeAndTakeAClickToType) {
  start("--select noise");
  ASSERT_EQ(state()["values"]["amplitude"], "40.0");
  const json r = settled_state()["params"]["amplitude"];
  ASSERT_TRUE(r.is_array());
  const int x = static_cast<int>((r[0].get<double>() + r[2].get<double>()) / 2),
            y = static_cast<int>((r[1].get<double>() + r[3].get<double>()) / 2);
  move_to(x, y);
  xdo("mousedown 1");
  for (int dx = 20; dx <= 180; dx += 20) {
    move_to(x + dx, y);
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
  }
  xdo("mouseup 1");
  ASSERT_TRUE(wait_state([](const json& s) { return s["undo_count"] == 1; }, 30))
      << "the drag made no edit\n"
      << state().dump();
  const double dragged = std::stod(state()["values"]["amplitude"].get<std::string>());
  EXPECT_GT(dragged, 40.0);
  EXPECT_LE(dragged, 200.0) << "a 180 px drag went past the soft range";
  EXPECT_FALSE(state()["is_typing"].get<bool>()) << "a drag opened the text field";

  type_param("amplitude", "5000");
  ASSERT_TRUE(wait_state([](const json& s) { return s["undo_count"] == 2; }, 30)) << state().dump();
  EXPECT_EQ(std::stod(state()["values"]["amplitude"].get<std::string>()), 5000.0);
  ASSERT_TRUE(wait_idle());
  EXPECT_GT(state()["triangles"].get<int>(), 1000);
}

// Issue 16: more ways back to a state computed before, each of which made the cave vanish:
// toggling a node's show-output ring on and off, Ctrl+D, Ctrl+C/Ctrl+V, File > Open of a file with
// the same content. Also: after Ctrl+A a plain click selects only that node.
TEST_F(EditorUi, EverydayEditsBackToAComputedStateKeepTheCave) {
  start();
  const auto tris = state()["triangles"].get<int>();
  ASSERT_GT(tris, 1000);
  // A change of what is shown is no edit (the revision stays), so the count is waited for.
  auto shows = [&](const char* what, int expected) {
    ASSERT_TRUE(wait_idle()) << what;
    EXPECT_TRUE(wait_state([&](const json& s) { return s["triangles"] == expected; }, 30))
        << what << ": " << state()["triangles"] << " triangles shown, not " << expected;
  };
  auto cave_is_drawn = [&](const char* what) { shows(what, tris); };
  // The ring at the right of Noise's title bar.
  const json noise = settled_state()["nodes"]["noise"];
  const double zoom = state()["zoom"].get<double>();
  const double ring_x = noise[2].get<double>() - 12 * zoom,
               ring_y = noise[1].get<double>() + 12 * zoom;
  click(ring_x, ring_y);
  ASSERT_TRUE(wait_state([](const json& s) { return s["display_node"] == "noise"; }, 30));
  // Noise's two outputs, tube and tunnel (paper-default: 18560 + 9280), before the Boolean.
  shows("showing Noise's output", 27840);
  click(ring_x, ring_y);
  ASSERT_TRUE(wait_state([](const json& s) { return s["display_node"] == ""; }, 30));
  cave_is_drawn("toggling the show-output ring off");

  move_to(300, 850);
  key("ctrl+a");
  ASSERT_TRUE(wait_state([](const json& s) { return s["selection"].size() == 8; }, 30));
  click_widget("nodes", "noise");
  ASSERT_TRUE(wait_state([](const json& s) { return s["selection"] == json{"noise"}; }, 30))
      << "a click after Ctrl+A kept the selection: " << state()["selection"].dump();

  key("ctrl+d");
  ASSERT_TRUE(wait_state([](const json& s) { return s["node_count"] == 9; }, 30));
  cave_is_drawn("Ctrl+D");
  key("ctrl+c");
  key("ctrl+v");
  ASSERT_TRUE(wait_state([](const json& s) { return s["node_count"] == 10; }, 30));
  cave_is_drawn("Ctrl+V");

  // File > Open of a file with the same content as the one already evaluated.
  fs::copy_file(graph_, dir_ / "same.json");
  open_through_menu(dir_ / "same.json");
  ASSERT_TRUE(
      wait_state([](const json& s) { return s["modal"] == "Discard unsaved changes?"; }, 30))
      << "Open with unsaved changes did not ask";
  click_widget("items", "popup/Discard changes");
  ASSERT_TRUE(wait_state([&](const json& s) {
    return s["path"] == (dir_ / "same.json").string() && s["node_count"] == 8;
  }));
  cave_is_drawn("File > Open of the same content");
}

// Issue 11 item 5: an error (inner > outer radius) shows on its node and the last good cave stays
// on screen, marked stale; a kill during an evaluation leaves a recovery file the next start
// offers.
TEST_F(EditorUi, AFailedEvaluationKeepsTheCaveAndAKillLeavesARecoveryFile) {
  start("--select sweep");
  const auto tris = state()["triangles"].get<int>();
  ASSERT_GT(tris, 1000);
  type_param("inner_radius", "900");
  ASSERT_TRUE(wait_state([](const json& s) { return s["is_stale"].get<bool>(); }, 60))
      << state().dump();
  EXPECT_EQ(state()["triangles"], tris) << "the viewport went blank after an error";
  EXPECT_GT(viewport_colours(), 40);
  EXPECT_TRUE(state()["is_dirty"].get<bool>());
  // Saving it keeps the user's work but says it does not evaluate.
  move_to(300, 850);
  key("ctrl+s");
  ASSERT_TRUE(wait_state([](const json& s) { return !s["is_dirty"].get<bool>(); }, 30));
  EXPECT_NE(state()["status"].get<std::string>().find("does not evaluate"), std::string::npos)
      << state()["status"];

  // The recovery file is written when the evaluation starts, not after seconds of idling.
  type_param("inner_radius", "200");
  ASSERT_TRUE(wait_state([](const json& s) { return s["undo_count"] == 2; }, 30));
  EXPECT_TRUE(wait_state([](const json& s) { return s["status"] == ""; }, 30))
      << "the menu-bar message outlived the next edit: " << state()["status"];
  stop();  // SIGKILL, whether or not the evaluation finished
  const fs::path recovery = graph_.string() + ".recovery.json";
  ASSERT_TRUE(fs::exists(recovery)) << "no recovery file after a kill";
  EXPECT_NE(read_file(recovery).find("200"), std::string::npos) << "the last edit is not in it";

  start();
  EXPECT_TRUE(wait_state([](const json& s) { return s["modal"] == "Recover unsaved work?"; }, 30))
      << state().dump();
}

// Issue 16: a broken file's message was cut off at the window edge of the menu bar. A popup shows
// all of it, with the file name, line and column; the work on screen stays.
TEST_F(EditorUi, ABrokenFileShowsItsWholeMessageInAPopup) {
  start();
  const auto nodes = state()["node_count"].get<int>();
  {
    std::ofstream broken(dir_ / "broken.json");
    broken << "{\n  \"format\": \"grotto-graph\",\n  \"version\": ]\n}\n";
  }
  open_through_menu(dir_ / "broken.json");
  ASSERT_TRUE(
      wait_state([](const json& s) { return s["modal"] == "Could not open the graph"; }, 30))
      << state().dump();
  EXPECT_NE(state()["status"].get<std::string>().find("line 3, column 14"), std::string::npos)
      << state()["status"];
  EXPECT_EQ(state()["node_count"], nodes) << "the work on screen was replaced";
  click_widget("items", "popup/OK");
  EXPECT_TRUE(wait_state([](const json& s) { return s["modal"] == ""; }, 30));
}

// Issue 12: Save As is a file browser: it shows the current folder and adds .json to a name typed
// without it; the saved file then heads File > Open Recent's list.
TEST_F(EditorUi, SaveAsSavesANameAsNameJson) {
  start();
  click_widget("items", "menu/File");
  ASSERT_TRUE(wait_state([](const json& s) { return s["items"].contains("menu/Save As"); }, 30));
  click_widget("items", "menu/Save As");
  ASSERT_TRUE(wait_state([](const json& s) { return s["modal"] == "Save graph as"; }, 30));
  ASSERT_TRUE(wait_for_text_field());
  key("ctrl+a");
  xdo("type --delay 20 mycave");
  key("Return");
  ASSERT_TRUE(poll([&] { return fs::exists(dir_ / "mycave.json"); }, 30)) << state().dump();
  EXPECT_TRUE(
      wait_state([&](const json& s) { return s["path"] == (dir_ / "mycave.json").string(); }, 30));
  EXPECT_FALSE(fs::exists(dir_ / "mycave")) << "saved without the extension";
  EXPECT_NE(read_file(dir_ / "state" / "grotto" / "recent.txt").find("mycave.json"),
            std::string::npos);
}

// Issue 12: Export .glb's default out/cave.glb failed when out/ did not exist.
TEST_F(EditorUi, ExportToTheDefaultPathCreatesItsFolder) {
  start();
  ASSERT_FALSE(fs::exists(dir_ / "out"));
  click_widget("items", "menu/File");
  ASSERT_TRUE(wait_state([](const json& s) { return s["items"].contains("menu/Export"); }, 30));
  click_widget("items", "menu/Export");
  ASSERT_TRUE(wait_state([](const json& s) { return s["modal"] == "Export .glb"; }, 30));
  ASSERT_TRUE(wait_for_text_field());
  key("Return");  // the default path, relative to the editor's folder (dir_)
  ASSERT_TRUE(poll([&] { return fs::exists(dir_ / "out" / "cave.glb"); }, 60)) << state()["status"];
  EXPECT_GT(fs::file_size(dir_ / "out" / "cave.glb"), 10000u);
  EXPECT_TRUE(wait_state([](const json& s) { return s["status"] == "exported out/cave.glb"; }, 30));
}

// Issues 12 and 16: File > New with unsaved changes asks first; Cancel keeps the work and its
// recovery file; "Discard changes" replaces the document and removes the recovery file.
TEST_F(EditorUi, NewWithUnsavedChangesAsksFirst) {
  start("--select noise");
  const auto nodes = state()["node_count"].get<int>();
  move_to(300, 850);  // the canvas, away from the nodes
  key("Delete");  // removes the selected Noise node
  ASSERT_TRUE(wait_state([&](const json& s) { return s["node_count"] == nodes - 1; }, 30))
      << "Delete on the canvas did nothing";
  ASSERT_TRUE(wait_state([](const json& s) { return s["is_dirty"].get<bool>(); }));
  const fs::path recovery = graph_.string() + ".recovery.json";
  ASSERT_TRUE(poll([&] { return fs::exists(recovery); }, 20));

  click_widget("items", "menu/File");
  ASSERT_TRUE(wait_state([](const json& s) { return s["items"].contains("menu/New"); }, 30));
  click_widget("items", "menu/New");
  ASSERT_TRUE(
      wait_state([](const json& s) { return s["modal"] == "Discard unsaved changes?"; }, 30))
      << "File > New did not ask\n"
      << state().dump();
  EXPECT_EQ(state()["node_count"], nodes - 1) << "the work was replaced before the answer";
  click_widget("items", "popup/Cancel");
  ASSERT_TRUE(wait_state([](const json& s) { return s["modal"] == ""; }, 30));
  EXPECT_EQ(state()["node_count"], nodes - 1);
  EXPECT_TRUE(fs::exists(recovery)) << "Cancel must keep the recovery file";

  click_widget("items", "menu/File");
  ASSERT_TRUE(wait_state([](const json& s) { return s["items"].contains("menu/New"); }, 30));
  click_widget("items", "menu/New");
  ASSERT_TRUE(
      wait_state([](const json& s) { return s["modal"] == "Discard unsaved changes?"; }, 30));
  click_widget("items", "popup/Discard changes");
  ASSERT_TRUE(wait_state([](const json& s) { return s["node_count"] == 0; }, 30));
  EXPECT_FALSE(state()["is_dirty"].get<bool>());
  EXPECT_FALSE(fs::exists(recovery)) << "the user discarded: the recovery file goes";
}

// Issue 15: the viewport's "navmesh" toggle, clicked with the mouse, has the editor check the cave
// as `grotto check` does and draw the navmesh, the path and the blocked spot over the picture.
// paper-table2 keeps Table 2's Apply Intersections off: its walk stops at the crossing's walls.
TEST_F(EditorUi, NavmeshToggleDrawsTheNavmeshAndMarksTheBlockedSpot) {
  fs::copy_file(source_dir() + "/graphs/paper-table2.json", graph_,
                fs::copy_options::overwrite_existing);
  start();
  ASSERT_FALSE(state()["nav"]["is_shown"].get<bool>());
  auto is_overlay_cyan = [](int r, int g, int b) { return b > 190 && g > 150 && r < 150; };
  auto is_marker_red = [](int r, int g, int b) { return r > 200 && g < 90 && b < 90; };
  const int cyan_before = shot_pixels(is_overlay_cyan, "navmesh-off.png");
  const int red_before = shot_pixels(is_marker_red, "navmesh-off.png");
  ASSERT_GE(cyan_before, 0);

  click_widget("items", "viewport.navmesh");
  ASSERT_TRUE(wait_state([](const json& s) { return s["nav"]["is_shown"].get<bool>(); }, 30))
      << "clicking the navmesh toggle did not tick it\n"
      << state().dump();
  move_to(1590, 540);  // off the toggle (once the click is in): no tooltip over the summary
  ASSERT_TRUE(wait_state([](const json& s) { return s["nav"]["has_result"].get<bool>(); }, 90))
      << "the navigation check did not reach the viewport\n"
      << state().dump() << log();
  ASSERT_TRUE(wait_idle());
  const json shown = settled_state();
  EXPECT_TRUE(shown["nav"]["is_shown"].get<bool>());
  EXPECT_FALSE(shown["nav"]["is_passable"].get<bool>());
  EXPECT_TRUE(shown["nav"]["is_blocked"].get<bool>());
  EXPECT_GT(shown["nav"]["edges"].get<int>(), 50);
  EXPECT_NE(shown["nav"]["summary"].get<std::string>().find("blocked"), std::string::npos)
      << shown["nav"].dump();
  EXPECT_FALSE(shown["is_dirty"].get<bool>()) << "showing the navmesh must not edit the graph";
  const int cyan_after = shot_pixels(is_overlay_cyan, "navmesh-on.png");
  const int red_after = shot_pixels(is_marker_red, "navmesh-on.png");
  EXPECT_GT(cyan_after, cyan_before + 500) << "no navmesh drawn";
  EXPECT_GT(red_after, red_before + 40) << "no blocked marker or red path drawn";

  click_widget("items", "viewport.navmesh");
  ASSERT_TRUE(wait_state([](const json& s) { return !s["nav"]["is_shown"].get<bool>(); }, 30));
  ASSERT_TRUE(wait_idle());
  EXPECT_LT(shot_pixels(is_overlay_cyan, "navmesh-off-again.png"), cyan_before + 200);
}

}  // namespace

// Issue 13, with real input: Shift-click two nodes and Ctrl+G; double-click the group to enter
// it (breadcrumb "graph > group"); right-click an inner param > Expose under a typed name;
// bypass Noise from its menu; Escape back up; the group's inspector shows the exposed param and
// typing a value there changes the cave's param inside. Every step is undoable and dirties.
TEST_F(EditorUi, EnterAGroupExposeAParamBypassAndComeBackUp) {
  start();
  ASSERT_NO_FATAL_FAILURE(group_sweep_and_noise());
  const int tris = state()["triangles"].get<int>();
  EXPECT_GT(tris, 1000) << "the grouped cave evaluates as before";

  auto [gx, gy] = centre_of(settled_state()["nodes"]["group"]);
  move_to(gx, gy);
  xdo("click --repeat 2 --delay 150 1");
  ASSERT_TRUE(wait_state([](const json& s) { return s["scope"] == json::array({"group"}); }, 20))
      << "a double-click did not enter the group\n"
      << state().dump();
  json inside = settled_state();
  EXPECT_TRUE(inside["nodes"].contains("sweep"));
  EXPECT_FALSE(inside["nodes"].contains("spline"));
  EXPECT_TRUE(inside["items"].contains("crumb/graph"));
  EXPECT_TRUE(inside["items"].contains("crumb/graph/group"));

  // Expose sweep.outer_radius on the group's interface, named by hand.
  auto [ix, iy] = centre_of(inside["nodes"]["sweep"]);
  click(ix, iy);
  ASSERT_TRUE(wait_state([](const json& s) { return s["params"].contains("outer_radius"); }, 20));
  const json with_sweep = settled_state();
  const json outer_radius = with_sweep["values"]["outer_radius"];
  const json r = with_sweep["params"]["outer_radius"];
  move_to((r[0].get<double>() + r[2].get<double>()) / 2,
          (r[1].get<double>() + r[3].get<double>()) / 2);
  xdo("click 3");
  ASSERT_TRUE(wait_state([](const json& s) { return s["params"].contains("menu/Expose"); }, 20))
      << "no param menu\n"
      << state().dump();
  if (!wait_for_text_field()) shot_pixels([](int, int, int) { return true; }, "fail.png");
  ASSERT_TRUE(wait_for_text_field()) << state().dump();
  key("ctrl+a");
  xdo("type --delay 20 wall_radius");
  key("Return");
  ASSERT_TRUE(wait_state(
      [](const json& s) {
        return s["exposed"].is_array() && std::find(s["exposed"].begin(), s["exposed"].end(),
                                                    "wall_radius") != s["exposed"].end();
      },
      20))
      << state().dump();

  // Bypass Noise from its node menu: drawn dimmed with the link running through.
  auto [bx, by] = centre_of(settled_state()["nodes"]["noise"]);
  move_to(bx, by);
  xdo("click 3");
  ASSERT_TRUE(
      wait_state([](const json& s) { return s["items"].contains("node_menu/Bypass"); }, 20));
  click_widget("items", "node_menu/Bypass");
  ASSERT_TRUE(wait_state([](const json& s) { return s["bypassed"] == json::array({"noise"}); }, 20))
      << state().dump();
  ASSERT_TRUE(wait_idle());
  EXPECT_GT(shot_pixels([](int, int, int) { return true; }, "group-inside.png"), 0);
  const int undo_inside = state()["undo_count"].get<int>();

  // The eye of the inner sweep: the viewport shows its tube and tunnel, not the carved cave.
  const int cave_tris = state()["triangles"].get<int>();
  const json sweep_rect = settled_state()["nodes"]["sweep"];
  click(sweep_rect[2].get<double>() - 12 * state()["zoom"].get<double>(),
        sweep_rect[1].get<double>() + 12 * state()["zoom"].get<double>());
  ASSERT_TRUE(wait_state([](const json& s) { return s["display_node"] == "group/sweep"; }, 20))
      << state().dump();
  // No edit: the revision stays, so wait for the picture itself.
  EXPECT_TRUE(wait_state([&](const json& s) { return s["triangles"] != cave_tris; }, 60))
      << state().dump();
  click(sweep_rect[2].get<double>() - 12 * state()["zoom"].get<double>(),
        sweep_rect[1].get<double>() + 12 * state()["zoom"].get<double>());
  ASSERT_TRUE(wait_state([](const json& s) { return s["display_node"] == ""; }, 20));

  // Escape (with the mouse over the canvas) goes back up; the group is selected.
  move_to(100, 400);
  key("Escape");
  ASSERT_TRUE(wait_state([](const json& s) { return s["scope"].empty(); }, 20)) << state().dump();
  EXPECT_EQ(state()["undo_count"].get<int>(), undo_inside) << "moving about is no edit";
  auto [ox, oy] = centre_of(settled_state()["nodes"]["group"]);
  click(ox, oy);
  ASSERT_TRUE(wait_state([](const json& s) { return s["params"].contains("wall_radius"); }, 20))
      << "the group's inspector does not show its exposed param\n"
      << state().dump();
  EXPECT_EQ(state()["values"]["wall_radius"], outer_radius) << "its default is the value it had";
  type_param("wall_radius", "340");
  ASSERT_TRUE(wait_state([](const json& s) { return s["values"]["wall_radius"] == "340.0"; }, 20))
      << state().dump();
  ASSERT_TRUE(wait_idle());
  EXPECT_NE(state()["triangles"].get<int>(), 0);
  EXPECT_GT(shot_pixels([](int, int, int) { return true; }, "group-outside.png"), 0);
  // Back inside (double-click, once the editor has settled: two clicks drawn in one slow frame
  // are one click) and out by the crumb.
  move_to(ox, oy);
  settled_state();
  xdo("click --repeat 2 --delay 150 1");
  ASSERT_TRUE(wait_state([](const json& s) { return s["scope"].size() == 1; }, 20))
      << state().dump();
  click_widget("items", "crumb/graph");
  ASSERT_TRUE(wait_state([](const json& s) { return s["scope"].empty(); }, 20));
  // Undo, step by step (the value, the bypass, the exposure, the grouping, and any move a
  // click made): back to the file as opened.
  for (int i = 0; i < 10 && state()["is_dirty"].get<bool>(); ++i) {
    ASSERT_TRUE(wait_idle());  // a key tap while a heavy picture is drawn may be lost
    const int undo_count = settled_state()["undo_count"].get<int>();
    key("ctrl+z");
    ASSERT_TRUE(wait_state([&](const json& s) { return s["undo_count"] == undo_count - 1; }, 20))
        << "undo " << i << "\n"
        << state().dump();
  }
  EXPECT_FALSE(state()["is_dirty"].get<bool>()) << state().dump();
  EXPECT_FALSE(state()["nodes"].contains("group"));
}

// Issue 13: right-click a group > Save group as file..., a name typed into the file browser:
// the file is written, the group is a Subgraph node running it (saved so), the cave unchanged.
TEST_F(EditorUi, SaveGroupAsFileWritesItAndTheCaveStaysTheSame) {
  fs::create_directories(dir_ / "lib");
  start();
  ASSERT_NO_FATAL_FAILURE(group_sweep_and_noise());
  const int tris = state()["triangles"].get<int>();
  auto [gx, gy] = centre_of(settled_state()["nodes"]["group"]);
  move_to(gx, gy);
  xdo("click 3");
  ASSERT_TRUE(wait_state(
      [](const json& s) { return s["items"].contains("node_menu/Save group as file"); }, 20));
  click_widget("items", "node_menu/Save group as file");
  ASSERT_TRUE(wait_state([](const json& s) { return s["modal"] == "Save group as file"; }, 30))
      << state().dump();
  ASSERT_TRUE(wait_for_text_field());
  key("ctrl+a");
  xdo("type --delay 10 '" + (dir_ / "lib" / "tunnel.json").string() + "'");
  key("Return");
  ASSERT_TRUE(wait_state(
      [](const json& s) {
        return s["status"].get<std::string>().find("Subgraph") != std::string::npos;
      },
      30))
      << state().dump();
  ASSERT_TRUE(fs::exists(dir_ / "lib" / "tunnel.json"));
  EXPECT_NE(read_file(dir_ / "lib" / "tunnel.json").find("\"sweep\""), std::string::npos);
  ASSERT_TRUE(wait_idle());
  EXPECT_EQ(state()["triangles"].get<int>(), tris);
  key("ctrl+s");
  ASSERT_TRUE(wait_state([](const json& s) { return !s["is_dirty"].get<bool>(); }, 20));
  const json saved = json::parse(read_file(graph_));
  EXPECT_EQ(saved["nodes"]["group"]["type"], "Subgraph");
  EXPECT_EQ(saved["nodes"]["group"]["params"]["path"], "lib/tunnel.json");
}

// Issue 12, Layout: the panels are split by draggable splitters. Dragging the canvas's edge 200 px
// left widens the viewport and inspector by as much; dragging the viewport's bottom edge 150 px
// up shortens it and raises the inspector. The split stays, also in the next session.
TEST_F(EditorUi, SplittersResizeThePanels) {
  start();
  const json before = settled_state()["items"];
  ASSERT_TRUE(before["splitter/canvas"].is_array()) << before.dump();
  auto drag = [&](const json& r, int dx, int dy) {
    const int x = static_cast<int>((r[0].get<double>() + r[2].get<double>()) / 2),
              y = static_cast<int>((r[1].get<double>() + r[3].get<double>()) / 2);
    move_to(x, y);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    xdo("mousedown 1");
    // The backend reads the cursor when it draws a frame: a move sent before the press's frame
    // would make the press land beside the 6 px splitter. The splitter then follows the cursor.
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    for (int k = 1; k <= 5; ++k) {
      move_to(x + dx * k / 5, y + dy * k / 5);
      std::this_thread::sleep_for(std::chrono::milliseconds(40));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    xdo("mouseup 1");
  };
  const double viewport_x = before["panel/viewport"][0].get<double>();
  drag(before["splitter/canvas"], -200, 0);
  ASSERT_TRUE(wait_state(
      [&](const json& s) {
        return std::abs(s["items"]["panel/viewport"][0].get<double>() - (viewport_x - 200)) <= 2;
      },
      30))
      << "the canvas splitter did not move the viewport: " << state()["items"].dump();
  EXPECT_NEAR(state()["items"]["panel/canvas"][2].get<double>(), viewport_x - 200, 2);

  const json mid = settled_state()["items"];
  const double inspector_y = mid["panel/inspector"][1].get<double>();
  drag(mid["splitter/viewport"], 0, -150);
  ASSERT_TRUE(wait_state(
      [&](const json& s) {
        return std::abs(s["items"]["panel/inspector"][1].get<double>() - (inspector_y - 150)) <= 2;
      },
      30))
      << "the viewport splitter did not move the inspector: " << state()["items"].dump();
  const json after = settled_state()["items"];
  EXPECT_NEAR(after["panel/viewport"][3].get<double>(), inspector_y - 150, 2);
  EXPECT_NEAR(after["panel/viewport"][0].get<double>(), viewport_x - 200, 2)
      << "the first split was not kept";
  EXPECT_EQ(state()["undo_count"], 0) << "moving a splitter is no edit";
  EXPECT_GT(viewport_colours(), 40) << "the viewport looks blank after the resize";
  // The next session starts with the same split (kept in the state folder).
  stop();
  start();
  const json again = settled_state()["items"];
  EXPECT_NEAR(again["panel/viewport"][0].get<double>(), viewport_x - 200, 2);
  EXPECT_NEAR(again["panel/inspector"][1].get<double>(), inspector_y - 150, 2);
}

// Issue 12, Inspection: the Spreadsheet tab beside the inspector shows the viewed output's
// numbers; on paper-default the export's cave (the triangles the viewport counts) and the
// scattered rocks, one row each, with the ranges of positions, normals and UVs (and sections on
// Noise's swept mesh).
TEST_F(EditorUi, SpreadsheetShowsTheViewedOutputsCounts) {
  start();
  const json first = state();
  EXPECT_TRUE(first["spreadsheet"].is_null());
  click_widget("items", "tab/Spreadsheet");
  ASSERT_TRUE(wait_state([](const json& s) { return s["spreadsheet"].is_object(); }, 30))
      << "the Spreadsheet tab did not open";
  const json sheet = state()["spreadsheet"];
  EXPECT_EQ(sheet["triangles"], first["triangles"]);
  EXPECT_GT(sheet["triangles"].get<int>(), 1000);
  EXPECT_EQ(sheet["instances"], first["instances"]);
  EXPECT_EQ(sheet["instance_rows"], first["instances"]);
  auto has_attributes = [](const json& attributes, std::initializer_list<const char*> names) {
    for (const char* a : names)
      EXPECT_NE(std::find(attributes.begin(), attributes.end(), a), attributes.end())
          << a << " missing from " << attributes.dump();
  };
  // The Boolean's cave carries no sweep sections any more.
  has_attributes(sheet["attributes"], {"position", "normal", "normal length", "uv"});
  // It keeps showing what the viewport shows: Noise's output (tube and tunnel, 18560 + 9280).
  const json noise = settled_state()["nodes"]["noise"];
  const double zoom = state()["zoom"].get<double>();
  click(noise[2].get<double>() - 12 * zoom, noise[1].get<double>() + 12 * zoom);
  ASSERT_TRUE(wait_state([](const json& s) { return s["display_node"] == "noise"; }, 30));
  ASSERT_TRUE(wait_idle());
  EXPECT_TRUE(wait_state([](const json& s) { return s["spreadsheet"]["triangles"] == 27840; }, 30))
      << state()["spreadsheet"].dump();
  has_attributes(state()["spreadsheet"]["attributes"], {"position", "normal", "uv", "section"});
  // The picture for docs/images/editor-spreadsheet.png (kept with GROTTO_TEST_DUMP).
  click(noise[2].get<double>() - 12 * zoom, noise[1].get<double>() + 12 * zoom);
  ASSERT_TRUE(wait_state([](const json& s) { return s["display_node"] == ""; }, 30));
  ASSERT_TRUE(wait_idle());
  EXPECT_GT(shot_pixels([](int, int, int) { return true; }, "editor-spreadsheet.png"), 0);
}

// Issue 16: the show-output views of Sweep and Scatter did not draw the guide curve that the
// automatic view draws: with Sweep (or Scatter) a cache hit, the Spline it reads was "not needed"
// and its curve missing from the result. Fixed in the evaluator (5749c56: every target produces
// its output); this test fails with that change taken out.
TEST_F(EditorUi, ShowOutputOfSweepAndScatterDrawsTheGuideCurve) {
  start();
  ASSERT_GE(state()["curves"].get<int>(), 1) << "the automatic view draws the guide curve";
  const double zoom = state()["zoom"].get<double>();
  for (const char* node : {"sweep", "scatter"}) {
    const json r = settled_state()["nodes"][node];
    ASSERT_TRUE(r.is_array()) << node;
    const double ring_x = r[2].get<double>() - 12 * zoom, ring_y = r[1].get<double>() + 12 * zoom;
    click(ring_x, ring_y);
    ASSERT_TRUE(wait_state([&](const json& s) { return s["display_node"] == node; }, 30)) << node;
    ASSERT_TRUE(wait_idle());
    EXPECT_TRUE(wait_state([](const json& s) { return s["curves"].get<int>() >= 1; }, 20))
        << "showing " << node << "'s output hid the guide curve";
    click(ring_x, ring_y);
    ASSERT_TRUE(wait_state([](const json& s) { return s["display_node"] == ""; }, 30)) << node;
  }
}

namespace grotto::editor {
namespace {

// Issue 16: the spline table's "+", clicked with the real mouse, inserts a point halfway to the
// next one (an exact copy of the row made two points coincide, an error); the cave still
// evaluates, and the saved file has the new point.
TEST_F(EditorUi, TheTablesPlusInsertsAPointHalfwayToTheNext) {
  start("--select spline");
  ASSERT_GT(state()["triangles"].get<int>(), 1000);
  auto points_of = [](const json& g) { return g["nodes"]["spline"]["params"]["points"]; };
  const json before = points_of(json::parse(read_file(graph_)));
  ASSERT_GT(before.size(), 3u);
  ASSERT_TRUE(wait_state([](const json& s) { return s["params"].contains("points[1].+"); }, 30))
      << "the table's + is not on screen";
  click_widget("params", "points[1].+");
  ASSERT_TRUE(wait_state([](const json& s) { return s["undo_count"] == 1; }, 30))
      << "the click on + made no edit: " << state()["status"];
  ASSERT_TRUE(wait_idle());
  EXPECT_FALSE(state()["is_stale"].get<bool>()) << "the insert broke the spline: "
                                                << state()["status"];
  EXPECT_GT(state()["triangles"].get<int>(), 1000);
  move_to(300, 850);
  key("ctrl+s");
  ASSERT_TRUE(wait_state([](const json& s) { return !s["is_dirty"].get<bool>(); }, 30));
  const json after = points_of(json::parse(read_file(graph_)));
  ASSERT_EQ(after.size(), before.size() + 1);
  for (int k = 0; k < 3; ++k) {
    const double mid = (before[1]["position"][k].get<double>() +
                        before[2]["position"][k].get<double>()) / 2;
    EXPECT_DOUBLE_EQ(after[2]["position"][k].get<double>(), mid) << "coordinate " << k;
  }
  EXPECT_EQ(after[3], before[2]) << "the rows after it moved down by one";
}

// Issue 16: orbiting a big cave with the real mouse (right-drag) shows coarse pictures that follow
// the camera in every frame, of the document's revision and with the cave in them; once the
// button is released and the camera rests, the full picture replaces them.
TEST_F(EditorUi, OrbitingABigCaveDrawsCoarsePicturesThenTheFullOne) {
  fs::copy_file(source_dir() + "/graphs/long-cave-128.json", graph_,
                fs::copy_options::overwrite_existing);
  start();
  ASSERT_GT(state()["triangles"].get<int>(), 200000) << "not the long cave";
  EXPECT_FALSE(state()["is_picture_coarse"].get<bool>()) << "the camera has not moved yet";
  // Closer, so that the passage is wider than the guide curve drawn over it; then hide the
  // curve.
  move_to(1150, 300);
  for (int i = 0; i < 30; ++i) xdo("click 4");
  ASSERT_TRUE(wait_idle());
  click_widget("items", "viewport.curve");
  // The cave's shaded wall: warm grey (the curve is yellow, the background blue-grey).
  auto is_wall = [](int r, int g, int b) { return r > 70 && r > b + 8 && b * 10 > r * 6 && g > b; };
  const fs::path shot = dir_ / "hook" / "shot.png", shot_state = dir_ / "hook" / "shot.json";
  move_to(1300, 300);
  const long f0 = settled_state()["frame"].get<long>();
  xdo("mousedown 3");
  ASSERT_TRUE(wait_state([&](const json& s) { return s["frame"].get<long>() > f0; }, 20));
  int coarse_wall_pixels = -1;
  bool is_revision_kept = true;
  for (int step = 0; step < 40 && coarse_wall_pixels < 0; ++step) {
    fs::remove(shot);
    fs::remove(shot_state);
    // F12 between two moves: the frame that takes it has the camera moving (no
    // --clearmodifiers: it would let go of the mouse button).
    move_to(1300 - 3 * step, 300);
    xdo("key F12");
    move_to(1299 - 3 * step, 301);
    if (!poll([&] { return fs::exists(shot_state); }, 10)) continue;
    const json s = json::parse(read_file(shot_state), nullptr, false);
    if (!s.is_object() || !s["is_picture_coarse"].get<bool>()) continue;
    is_revision_kept = s["shown_revision"] == s["revision"];
    coarse_wall_pixels = shot_pixels(is_wall, "orbit-coarse.png");
  }
  xdo("mouseup 3");
  EXPECT_GE(coarse_wall_pixels, 0) << "no coarse picture while orbiting the long cave\n" << log();
  EXPECT_GT(coarse_wall_pixels, 2000) << "the coarse picture has no cave in it";
  EXPECT_TRUE(is_revision_kept) << "the coarse picture was not of the document's revision";
  EXPECT_TRUE(wait_state([](const json& s) { return !s["is_picture_coarse"].get<bool>(); }, 20))
      << "the full picture did not come back once the camera rested";
  EXPECT_GT(shot_pixels(is_wall, "orbit-full.png"), 2000);
  EXPECT_TRUE(wait_idle());
}

}  // namespace
}  // namespace grotto::editor

// Issue 12, Wiring: drag a link from Noise's mesh output, drop it on empty canvas, type a
// type's name, Enter: the node comes connected, Boolean taking both solid and cut.
TEST_F(EditorUi, DroppingALinkOnEmptyCanvasAddsAConnectedBoolean) {
  start();
  const json s0 = settled_state();
  const double zoom = s0["zoom"].get<double>();
  const json noise = s0["nodes"]["noise"], exporter = s0["nodes"]["export"];
  // Noise's first output row (mesh): the pin on its right edge, half a row below the title.
  const double px = noise[2].get<double>(), py = noise[1].get<double>() + (24 + 11) * zoom;
  // Below the export node: nothing there in paper-default.
  const double dx = exporter[0].get<double>() + 30, dy = exporter[3].get<double>() + 90 * zoom;
  press_at(px, py);
  for (int i = 1; i <= 8; ++i) move_to(px + (dx - px) * i / 8, py + (dy - py) * i / 8);
  xdo("mouseup 1");
  ASSERT_TRUE(wait_for_text_field()) << "the drop opened no search\n" << state().dump();
  EXPECT_EQ(state()["node_count"], 8) << "a drop adds nothing until a type is chosen";
  xdo("type --delay 20 boolean");
  key("Return");
  ASSERT_TRUE(wait_state([](const json& s) { return s["nodes"].contains("boolean_2"); }, 30))
      << state().dump();
  EXPECT_EQ(state()["undo_count"], 1) << "adding and wiring is one undo step";
  const json r = state()["nodes"]["boolean_2"];
  EXPECT_NEAR(r[0].get<double>(), dx, 3) << "the node is placed at the drop point";
  move_to(dx, dy + 200 * zoom);
  key("ctrl+s");
  ASSERT_TRUE(wait_state([](const json& s) { return !s["is_dirty"].get<bool>(); }, 30));
  const json saved = json::parse(read_file(graph_));
  int wired = 0;
  for (const auto& l : saved["links"]) {
    if (l["from"] == "noise.mesh" && l["to"] == "boolean_2.solid") ++wired;
    if (l["from"] == "noise.tunnel" && l["to"] == "boolean_2.cut") ++wired;
  }
  EXPECT_EQ(wired, 2) << saved["links"].dump();
}

// Issue 12, Layout: a comment frame stored in the file's "view"; dragging its title with the
// real mouse moves it and the nodes inside it, and the saved file has the new positions.
TEST_F(EditorUi, DraggingAFrameMovesTheNodesInsideIt) {
  json g = json::parse(read_file(graph_));
  g["view"] = {{"frames",
                {{{"color", "#4f8a4f"}, {"title", "Tube"}, {"x", -30}, {"y", -60}, {"w", 510},
                  {"h", 190}}}}};
  std::ofstream(graph_, std::ios::binary) << g.dump(2);
  start();
  const json s0 = settled_state();
  ASSERT_TRUE(s0["items"].contains("frame/0/title")) << s0.dump();
  const double zoom = s0["zoom"].get<double>();
  const json t = s0["items"]["frame/0/title"];
  const double x = t[0].get<double>() + 60, y = (t[1].get<double>() + t[3].get<double>()) / 2;
  press_at(x, y);
  for (int i = 1; i <= 8; ++i) move_to(x + 15 * i, y + 10 * i);
  xdo("mouseup 1");
  ASSERT_TRUE(wait_state([](const json& s) { return s["undo_count"] == 1; }, 30)) << state().dump();
  // The drag's undo step is there from its first move; the release may not have reached a frame
  // yet (a loaded machine). A move in the same frame as the release would carry the frame along
  // (the backend reads the cursor once a frame): wait until the editor has drawn it.
  (void)settled_state();
  move_to(x + 120, y + 300);
  key("ctrl+s");
  ASSERT_TRUE(wait_state([](const json& s) { return !s["is_dirty"].get<bool>(); }, 30));
  const json saved = json::parse(read_file(graph_));
  const double dx = 120 / zoom, dy = 80 / zoom;
  EXPECT_NEAR(saved["nodes"]["spline"]["ui"]["x"].get<double>(), dx, 2) << saved["nodes"].dump();
  EXPECT_NEAR(saved["nodes"]["sweep"]["ui"]["x"].get<double>(), 260 + dx, 2);
  EXPECT_NEAR(saved["nodes"]["sweep"]["ui"]["y"].get<double>(), dy, 2);
  EXPECT_EQ(saved["nodes"]["noise"]["ui"]["x"].get<double>(), 520) << "a node outside moved";
  EXPECT_NEAR(saved["view"]["frames"][0]["x"].get<double>(), -30 + dx, 2);
  EXPECT_EQ(saved["view"]["frames"][0]["title"], "Tube");
}

namespace {

// Xvfb's screen as the X server holds it (`-fbdir DIR` keeps it in DIR/Xvfb_screen0, an XWD
// file): what a user sees, as opposed to the editor's back buffer (shot.png). RGB, rows from the
// top; false when the file is not a 32-bit XWD.
bool read_xvfb_screen(const fs::path& file, int& width, int& height,
                      std::vector<unsigned char>& rgb) {
  const std::string bytes = read_file(file);
  if (bytes.size() < 100) return false;
  const auto* b = reinterpret_cast<const unsigned char*>(bytes.data());
  auto be = [&](std::size_t at) {
    return std::uint32_t{b[at]} << 24 | std::uint32_t{b[at + 1]} << 16 |
           std::uint32_t{b[at + 2]} << 8 | b[at + 3];
  };
  auto field = [&](int i) { return be(static_cast<std::size_t>(4 * i)); };  // header: big-endian
  if (field(1) != 7 || field(11) != 32) return false;  // XWD version 7, 32 bits per pixel
  width = static_cast<int>(field(4));
  height = static_cast<int>(field(5));
  const bool is_lsb_first = field(7) == 0;
  const std::uint32_t masks[3] = {field(14), field(15), field(16)}, line = field(12);
  const std::size_t data = field(0) + std::size_t{field(19)} * 12;  // header, then colours
  if (bytes.size() < data + std::size_t{line} * static_cast<std::size_t>(height)) return false;
  rgb.assign(static_cast<std::size_t>(width) * height * 3, 0);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const unsigned char* p = b + data + std::size_t{line} * y + 4 * static_cast<std::size_t>(x);
      const std::uint32_t v = is_lsb_first ? std::uint32_t{p[0]} | std::uint32_t{p[1]} << 8 |
                                                 std::uint32_t{p[2]} << 16 |
                                                 std::uint32_t{p[3]} << 24
                                           : be(static_cast<std::size_t>(p - b));
      for (int c = 0; c < 3; ++c)
        rgb[(static_cast<std::size_t>(y) * width + x) * 3 + c] =
            static_cast<unsigned char>((v & masks[c]) >> __builtin_ctz(masks[c]));
    }
  return true;
}

}  // namespace

// Issue 16, big caves: frames redraw and show only what changed (GLX_MESA_copy_sub_buffer), so
// the screen must always be the whole frame. After each thing a designer does (orbiting the
// long cave, the full picture coming back once the camera rests, selecting a node, opening and
// closing a menu), the X server's screen is compared, pixel for pixel, with the editor's back
// buffer (F12's shot.png).
TEST_F(EditorUi, TheScreenShowsTheWholeFrameAfterPartialRedraws) {
  fs::copy_file(source_dir() + "/graphs/long-cave-128.json", graph_,
                fs::copy_options::overwrite_existing);
  const fs::path screen_dir = dir_ / "screen";
  fs::create_directories(screen_dir);
  // A screen bigger than the window, so that the pointer can rest outside it (Xvfb draws the
  // cursor into its screen).
  server_args_ = "-screen 0 1700x1000x24 -fbdir " + screen_dir.string();
  start();
  ASSERT_TRUE(state()["frames"]["is_partial"].get<bool>())
      << "Mesa's GLX has GLX_MESA_copy_sub_buffer: frames should be partial";
  const fs::path shot = dir_ / "hook" / "shot.png";
  auto compare = [&](const std::string& what) {
    move_to(1650, 950);  // outside the window
    (void)settled_state();
    fs::remove(shot);
    xdo("key F12");
    ASSERT_TRUE(poll([&] { return fs::exists(shot); }, 20)) << what;
    (void)settled_state();
    int w = 0, h = 0, n = 0, sw = 0, sh = 0;
    std::vector<unsigned char> screen;
    ASSERT_TRUE(read_xvfb_screen(screen_dir / "Xvfb_screen0", sw, sh, screen)) << what;
    unsigned char* px = stbi_load(shot.string().c_str(), &w, &h, &n, 3);
    ASSERT_NE(px, nullptr) << what;
    ASSERT_TRUE(w <= sw && h <= sh) << what;
    long differing = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        for (int c = 0; c < 3; ++c)
          if (px[(static_cast<std::size_t>(y) * w + x) * 3 + c] !=
              screen[(static_cast<std::size_t>(y) * sw + x) * 3 + c]) {
            ++differing;
            break;
          }
    if (const char* dump = std::getenv("GROTTO_TEST_DUMP"); dump && *dump && differing > 0) {
      fs::copy_file(shot, fs::path(dump) / "partial-back-buffer.png",
                    fs::copy_options::overwrite_existing);
      fs::copy_file(screen_dir / "Xvfb_screen0", fs::path(dump) / "partial-screen.xwd",
                    fs::copy_options::overwrite_existing);
    }
    stbi_image_free(px);
    EXPECT_EQ(differing, 0) << "pixels on screen that are not the frame's, " << what;
  };
  compare("after the first cave");
  const long partial_before = state()["frames"]["partial"].get<long>();
  // Orbit: right-drag across the viewport; coarse pictures follow the camera.
  move_to(1300, 300);
  xdo("mousedown 3");
  for (int i = 1; i <= 12; ++i) move_to(1300 - 20 * i, 300 + 4 * i);
  // Let go outside the window: then nothing under the pointer changes afterwards, and the full
  // picture comes back once the camera rests with no draw list changing (only the picture).
  move_to(1650, 950);
  xdo("mouseup 3");
  ASSERT_TRUE(wait_state([](const json& s) { return !s["is_picture_coarse"].get<bool>(); }, 30));
  compare("after orbiting, with the full picture back");
  EXPECT_GT(state()["frames"]["partial"].get<long>(), partial_before)
      << "orbiting redrew the whole window every frame";
  // Hide the guide curve: the checkbox and the picture change.
  click_widget("items", "viewport.curve");
  compare("after hiding the curve");
  // Select a node: the canvas and the inspector change.
  const json nodes = settled_state()["nodes"];
  ASSERT_TRUE(nodes.contains("noise")) << nodes.dump();
  auto [nx, ny] = centre_of(nodes["noise"]);
  click(nx, ny);
  compare("after selecting a node");
  // Drag it, then undo: the canvas returns to an earlier picture.
  press_at(nx, ny);
  for (int i = 1; i <= 5; ++i) move_to(nx + 20 * i, ny + 10 * i);
  xdo("mouseup 1");
  ASSERT_TRUE(wait_state([](const json& s) { return s["undo_count"].get<int>() >= 1; }, 30));
  (void)settled_state();
  key("ctrl+z");
  ASSERT_TRUE(wait_state([](const json& s) { return s["undo_count"].get<int>() == 0; }, 30));
  compare("after dragging a node and undoing it");
  // A menu over the canvas, opened and closed.
  click_widget("items", "menu/File");
  ASSERT_TRUE(wait_state([](const json& s) { return s["items"].contains("menu/Open"); }, 10));
  compare("with the File menu open");
  key("Escape");
  compare("after the File menu closed");
}

// Issue 16, Smaller (the mouse's share of "quick taps are dropped"): the 1.86 backend reads the
// live cursor once a frame, so a release and a move that reach the editor in one frame ended a
// node's drag where the mouse went next. The release and a far move are sent in one xdotool
// call, while the editor is still drawing the drag's frames: the node stays where it was let go.
TEST_F(EditorUi, ADragEndsWhereTheButtonWasReleased) {
  start();
  const json s0 = settled_state();
  const double zoom = s0["zoom"].get<double>();
  const double x0 = json::parse(read_file(graph_))["nodes"]["noise"]["ui"]["x"].get<double>();
  auto [nx, ny] = centre_of(s0["nodes"]["noise"]);
  press_at(nx, ny);
  for (int i = 1; i <= 5; ++i) move_to(nx + 20 * i, ny);
  xdo("mouseup 1 mousemove --window " + window_ + " " + std::to_string(static_cast<int>(nx) + 400) +
      " " + std::to_string(static_cast<int>(ny) + 200));
  ASSERT_TRUE(wait_state([](const json& s) { return s["undo_count"] == 1; }, 30)) << state().dump();
  (void)settled_state();
  key("ctrl+s");
  ASSERT_TRUE(wait_state([](const json& s) { return !s["is_dirty"].get<bool>(); }, 30));
  const json saved = json::parse(read_file(graph_));
  EXPECT_NEAR(saved["nodes"]["noise"]["ui"]["x"].get<double>(), x0 + 100 / zoom, 2)
      << "the node followed the mouse after its release";
}
