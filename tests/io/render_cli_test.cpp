// End to end: `grotto render` on the shipped graphs, small pictures to stay fast.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "tests/io/cli_runner.hpp"

using namespace grotto;

namespace {

const std::string kSmall = " --width 64 --height 36 ";

// Width and height from a PNG file's IHDR chunk (bytes 16..23, big-endian), or {0, 0}.
std::pair<std::uint32_t, std::uint32_t> png_size(const std::filesystem::path& p) {
  const std::string b = tests::read_text(p);
  if (b.size() < 24 || b.compare(1, 3, "PNG") != 0 || b.compare(12, 4, "IHDR") != 0) return {0, 0};
  auto be32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<std::uint8_t>(b[at + i]);
    return v;
  };
  return {be32(16), be32(20)};
}

}  // namespace

TEST(RenderCli, InsideWritesAPngOfTheRequestedSize) {
  const auto dir = tests::scratch_dir("render_size");
  const auto out = dir / "sub" / "inside.png";
  const auto r = tests::run_grotto("render graphs/paper-default.json -o '" + out.string() + "' --width 40 --height 24");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(png_size(out), (std::pair<std::uint32_t, std::uint32_t>{40, 24}));
  EXPECT_TRUE(r.err.empty()) << "no progress when stderr is not a terminal: " << r.err;
  std::filesystem::remove_all(dir);
}

TEST(RenderCli, SameBytesWithOneThreadOrAllAndCamerasDiffer) {
  const auto dir = tests::scratch_dir("render_determinism");
  const auto a = dir / "a.png", b = dir / "b.png", c = dir / "c.png";
  ASSERT_EQ(tests::run_grotto("render graphs/paper-default.json -o '" + a.string() + "'" + kSmall).exit_code, 0);
  ASSERT_EQ(tests::run_grotto("--threads 1 render graphs/paper-default.json -o '" + b.string() + "'" + kSmall).exit_code, 0);
  ASSERT_EQ(tests::run_grotto("render graphs/paper-default.json -o '" + c.string() + "' --camera outside" + kSmall).exit_code, 0);
  EXPECT_EQ(tests::read_text(a), tests::read_text(b));
  EXPECT_NE(tests::read_text(a), tests::read_text(c));
  std::filesystem::remove_all(dir);
}

TEST(RenderCli, BadCameraArgumentsExitTwoNamingTheFlag) {
  const auto dir = tests::scratch_dir("render_bad_camera");
  const std::string out = (dir / "x.png").string();
  for (const char* camera : {"sideways", "along:", "along:abc", "along:1.5", "along:-0.1"}) {
    const auto r = tests::run_grotto("render graphs/paper-default.json -o '" + out + "' --camera '" + camera + "'");
    EXPECT_EQ(r.exit_code, 2) << camera;
    EXPECT_NE(r.err.find("--camera"), std::string::npos) << r.err;
  }
  const auto range = tests::run_grotto("render graphs/paper-default.json -o '" + out + "' --camera along:1.5");
  EXPECT_NE(range.err.find("param \"t\""), std::string::npos) << range.err;
  const auto width = tests::run_grotto("render graphs/paper-default.json -o '" + out + "' --width 3");
  EXPECT_EQ(width.exit_code, 2);
  EXPECT_NE(width.err.find("--width"), std::string::npos) << width.err;
  const auto sheet = tests::run_grotto("render graphs/paper-default.json -o '" + out + "' --contact-sheet s.png");
  EXPECT_EQ(sheet.exit_code, 2);
  EXPECT_NE(sheet.err.find("--frames"), std::string::npos) << sheet.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  std::filesystem::remove_all(dir);
}

TEST(RenderCli, GraphWithoutAnExportNodeExitsTwo) {
  const auto dir = tests::scratch_dir("render_no_export");
  const auto graph = dir / "no-export.json";
  std::ofstream(graph) << R"({"format": "grotto-graph", "version": 1, "nodes": {
    "spline": {"type": "Spline"}, "sweep": {"type": "Sweep"}},
    "links": [{"from": "spline.curve", "to": "sweep.curve"}]})";
  const auto r = tests::run_grotto("render '" + graph.string() + "' -o '" + (dir / "x.png").string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no export node"), std::string::npos) << r.err;
  std::filesystem::remove_all(dir);
}

TEST(RenderCli, FramesAlongTheSplineAndAContactSheet) {
  const auto dir = tests::scratch_dir("render_frames");
  const auto r = tests::run_grotto("render graphs/paper-default.json -o '" + (dir / "fly.png").string() +
                                   "' --frames 3 --contact-sheet '" + (dir / "sheet.png").string() + "'" + kSmall);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"fly_0000.png", "fly_0001.png", "fly_0002.png"})
    EXPECT_EQ(png_size(dir / f), (std::pair<std::uint32_t, std::uint32_t>{64, 36})) << f;
  EXPECT_FALSE(std::filesystem::exists(dir / "fly_0003.png"));
  EXPECT_NE(tests::read_text(dir / "fly_0000.png"), tests::read_text(dir / "fly_0002.png"));
  // Three tiles in one row with the ContactSheet default 4 px gaps.
  EXPECT_EQ(png_size(dir / "sheet.png"), (std::pair<std::uint32_t, std::uint32_t>{3 * 64 + 4 * 4, 36 + 2 * 4}));
  std::filesystem::remove_all(dir);
}

TEST(RenderCli, ProgressOnlyOnATerminalAndNotWithQuiet) {
  if (std::system("command -v script >/dev/null 2>&1") != 0) GTEST_SKIP() << "util-linux script is not installed";
  const auto dir = tests::scratch_dir("render_progress");
  auto run_in_tty = [&](const std::string& extra) {
    const auto log = dir / "tty.txt";
    const std::string inner = "cd '" + tests::source_dir() + "' && '" + std::string(GROTTO_CLI_PATH) +
                              "' render graphs/paper-default.json -o '" + (dir / "p.png").string() + "'" + kSmall + extra +
                              " >/dev/null";
    const std::string cmd = "script -qec \"" + inner + "\" /dev/null >'" + log.string() + "' 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0);
    return tests::read_text(log);
  };
  const std::string shown = run_in_tty("");
  EXPECT_NE(shown.find("Render"), std::string::npos) << shown;
  EXPECT_NE(shown.find("Sweep"), std::string::npos) << shown;
  EXPECT_NE(shown.find("%"), std::string::npos) << shown;
  EXPECT_EQ(run_in_tty(" --quiet").find("Render"), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(RenderCli, EvalAcceptsQuietAndKeepsStatsClean) {
  const auto dir = tests::scratch_dir("eval_quiet");
  const auto r = tests::run_grotto("eval graphs/paper-default.json -o '" + (dir / "c.glb").string() + "' --quiet --stats");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.front(), '{');
  EXPECT_TRUE(r.err.empty());
  std::filesystem::remove_all(dir);
}
