// The whole editor window under xvfb-run with Mesa's software OpenGL: `--screenshot` renders
// paper-default and the PNG must show geometry (many distinct colours, not one flat fill) and
// the canvas its background.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>

#include <stb_image.h>

namespace {

std::string source_dir() {
  const char* env = std::getenv("GROTTO_SOURCE_DIR");
  return env && *env ? env : GROTTO_SOURCE_DIR_DEFAULT;
}

TEST(EditorScreenshot, ViewportShowsTheCave) {
  // The README's set-up installs xvfb-run, so its absence is a broken set-up, never a pass.
  ASSERT_EQ(std::system("command -v xvfb-run >/dev/null 2>&1"), 0)
      << "xvfb-run is not installed: run scripts/install-deps.sh (package xvfb)";
  const std::string out = ::testing::TempDir() + "grotto_editor_screenshot.png";
  std::remove(out.c_str());
  const std::string cmd = std::string("xvfb-run -a -s '-screen 0 1600x900x24' ") +
                          GROTTO_EDITOR_PATH + " --screenshot " + out + " --frames 2 " +
                          source_dir() + "/graphs/paper-default.json";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  int w = 0, h = 0, n = 0;
  unsigned char* px = stbi_load(out.c_str(), &w, &h, &n, 3);
  ASSERT_NE(px, nullptr) << "no PNG written at " << out;
  EXPECT_EQ(w, 1600);
  EXPECT_EQ(h, 900);
  // The viewport is the right 58% of the window, below the menu bar; the cave is shaded, so
  // it covers many grey levels. A blank or uniform viewport has a handful of colours.
  std::set<int> colours;
  int lit = 0;
  for (int y = h / 8; y < h / 2; ++y)
    for (int x = w / 2; x < w - 10; ++x) {
      const unsigned char* p = px + (static_cast<std::size_t>(y) * w + x) * 3;
      colours.insert((p[0] >> 2) << 12 | (p[1] >> 2) << 6 | (p[2] >> 2));
      lit += p[0] > 80 && p[1] > 70 && p[2] > 60;
    }
  // The canvas paints its background with an opaque GL fill (no window background under it):
  // most of an empty stretch of canvas is its colour, RGB (28, 30, 34), between grid lines.
  int canvas = 0, canvas_bg = 0;
  for (int y = h / 10; y < h / 4; ++y)
    for (int x = 20; x < w * 2 / 5; ++x, ++canvas) {
      const unsigned char* p = px + (static_cast<std::size_t>(y) * w + x) * 3;
      canvas_bg += p[0] == 28 && p[1] == 30 && p[2] == 34;
    }
  stbi_image_free(px);
  EXPECT_GT(canvas_bg, canvas * 3 / 4) << "the canvas background is not drawn";
  EXPECT_GT(colours.size(), 40u) << "viewport looks blank";
  EXPECT_GT(lit, 2000) << "no shaded geometry in the viewport";
  std::remove(out.c_str());
}

}  // namespace
