#include "nodes/kernels/render.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "nodes/kernels/png.hpp"
#include "nodes/kernels/sweep.hpp"

using namespace grotto::kernels;

namespace {

// A straight 40 m passage along +Z with the identity frame: from inside, only the far opening
// (a small disc) is not wall, so almost every pixel must hit geometry.
Curve straight_curve(int samples = 21, float length = 4000) {
  Curve c;
  for (int i = 0; i < samples; ++i) {
    const float z = length * static_cast<float>(i) / static_cast<float>(samples - 1);
    c.positions.push_back({0, 0, z});
    c.rotations.push_back(glm::quat(1, 0, 0, 0));
    c.scales.push_back(1);
    c.arc_lengths.push_back(z);
  }
  return c;
}

Mesh tube_of(const Curve& c) {
  SweepParams p;
  p.resolution = 24;
  auto r = sweep_annulus(c, p);
  EXPECT_TRUE(r.ok());
  return r.ok() ? r.value().tube : Mesh{};
}

RenderParams small_params(const Camera& cam, int w = 96, int h = 54) {
  RenderParams p;
  p.width = w;
  p.height = h;
  p.camera = cam;
  p.ao_samples = 4;
  return p;
}

Camera camera_for(const Mesh& m, const Curve* c, CameraMode mode, double t = 0) {
  CameraParams cp;
  cp.mode = mode;
  cp.t = t;
  auto cam = place_camera(m, c, cp);
  EXPECT_TRUE(cam.ok()) << (cam.ok() ? "" : cam.error().message);
  return cam.ok() ? cam.value() : Camera{};
}

double mean_level(const Image& im) {
  double sum = 0;
  for (auto v : im.rgb) sum += v;
  return sum / static_cast<double>(im.rgb.size());
}

std::uint32_t be32(const std::vector<std::uint8_t>& b, std::size_t at) {
  return (std::uint32_t{b[at]} << 24) | (std::uint32_t{b[at + 1]} << 16) | (std::uint32_t{b[at + 2]} << 8) | b[at + 3];
}

}  // namespace

TEST(Render, InsideCameraSeesWallAlmostEverywhere) {
  const Curve c = straight_curve();
  const Mesh tube = tube_of(c);
  const Camera cam = camera_for(tube, &c, CameraMode::kInside);
  EXPECT_NEAR(cam.eye.z, 400, 1e-3);  // a tenth of the length
  EXPECT_NEAR(cam.forward.z, 1, 1e-5);
  auto r = render_image({&tube, {}}, small_params(cam));
  ASSERT_TRUE(r.ok()) << r.error().message;
  const auto pixels = 96 * 54;
  EXPECT_GT(r.value().geometry_pixel_count, pixels * 95 / 100);
  EXPECT_LT(r.value().geometry_pixel_count, pixels);  // the far opening shows the background
  EXPECT_GT(mean_level(r.value().image), 20);          // lit, not black
}

TEST(Render, OutsideCameraShowsASilhouette) {
  const Curve c = straight_curve();
  const Mesh tube = tube_of(c);
  auto r = render_image({&tube, {}}, small_params(camera_for(tube, nullptr, CameraMode::kOutside)));
  ASSERT_TRUE(r.ok()) << r.error().message;
  const auto pixels = 96 * 54;
  EXPECT_GT(r.value().geometry_pixel_count, pixels / 20);
  EXPECT_LT(r.value().geometry_pixel_count, pixels * 9 / 10);
  // Corners of the frame are outside the bounding sphere's silhouette: background.
  const auto& rgb = r.value().image.rgb;
  EXPECT_EQ(rgb[0], rgb[(96 * 54 - 1) * 3]);
}

TEST(Render, SameBytesWithOneThreadOrAll) {
  // A curved passage (the spline bends) so rays hit at many angles and distances.
  Curve c = straight_curve();
  for (std::size_t i = 0; i < c.positions.size(); ++i) c.positions[i].x = 0.0005f * c.positions[i].z * c.positions[i].z;
  const Mesh tube = tube_of(c);
  const auto params = small_params(camera_for(tube, &c, CameraMode::kAlong, 0.3), 80, 40);
  auto all = render_image({&tube, {}}, params);
  std::vector<std::uint8_t> one;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    auto r = render_image({&tube, {}}, params);
    ASSERT_TRUE(r.ok());
    one = r.value().image.rgb;
  }
  ASSERT_TRUE(all.ok());
  EXPECT_EQ(all.value().image.rgb, one);
  EXPECT_EQ(encode_png(all.value().image).value(), encode_png(all.value().image).value());
}

TEST(Render, PngHeaderHasTheRequestedSize) {
  const Curve c = straight_curve();
  const Mesh tube = tube_of(c);
  auto r = render_image({&tube, {}}, small_params(camera_for(tube, &c, CameraMode::kInside), 37, 23));
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.value().image.rgb.size(), 37u * 23u * 3u);
  auto png = encode_png(r.value().image);
  ASSERT_TRUE(png.ok());
  const auto& b = png.value();
  ASSERT_GT(b.size(), 33u);
  EXPECT_EQ(std::string(b.begin() + 1, b.begin() + 4), "PNG");
  EXPECT_EQ(std::string(b.begin() + 12, b.begin() + 16), "IHDR");
  EXPECT_EQ(be32(b, 16), 37u);
  EXPECT_EQ(be32(b, 20), 23u);
}

TEST(Render, AmbientOcclusionOnlyDarkens) {
  // Inside a tube every occlusion ray that leaves the wall at a grazing angle hits the wall
  // again within ao_radius, so occlusion must lower the mean level, never raise it.
  const Curve c = straight_curve();
  const Mesh tube = tube_of(c);
  auto p = small_params(camera_for(tube, &c, CameraMode::kInside));
  p.ao_samples = 0;
  auto plain = render_image({&tube, {}}, p);
  p.ao_samples = 8;
  p.ao_radius = 600;
  auto occluded = render_image({&tube, {}}, p);
  ASSERT_TRUE(plain.ok() && occluded.ok());
  EXPECT_LT(mean_level(occluded.value().image), mean_level(plain.value().image));
}

TEST(Render, InstancesAreDrawnWithTheirOwnMesh) {
  // A small tube placed across the passage in front of the camera must cover the centre.
  const Curve c = straight_curve();
  const Mesh tube = tube_of(c);
  const Mesh rock = tube_of(straight_curve(3, 200));
  Instances inst;
  inst.assets = {std::make_shared<const Mesh>(rock)};
  inst.asset_names = {"rock"};
  inst.asset_index = {0};
  inst.transforms = {glm::translate(glm::mat4(1), glm::vec3(0, -100, 1200)) *
                     glm::scale(glm::mat4(1), glm::vec3(0.2f))};
  const auto params = small_params(camera_for(tube, &c, CameraMode::kInside));
  auto without = render_image({&tube, {}}, params);
  auto with = render_image({&tube, {&inst}}, params);
  ASSERT_TRUE(without.ok());
  ASSERT_TRUE(with.ok()) << with.error().message;
  EXPECT_NE(without.value().image.rgb, with.value().image.rgb);
  EXPECT_GE(with.value().geometry_pixel_count, without.value().geometry_pixel_count);

  inst.asset_index = {3};  // no such asset
  auto bad = render_image({&tube, {&inst}}, params);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().field, "instances[0]");
}

TEST(Render, ProgressEndsAtOneAndCancelStops) {
  const Curve c = straight_curve();
  const Mesh tube = tube_of(c);
  auto p = small_params(camera_for(tube, &c, CameraMode::kInside));
  std::atomic<int> calls{0};
  std::atomic<bool> saw_end{false};
  p.on_progress = [&](double f) {
    ++calls;
    if (f == 1.0) saw_end = true;
  };
  ASSERT_TRUE(render_image({&tube, {}}, p).ok());
  EXPECT_GT(calls.load(), 1);
  EXPECT_TRUE(saw_end.load());
  p.is_cancelled = [] { return true; };
  auto cancelled = render_image({&tube, {}}, p);
  ASSERT_FALSE(cancelled.ok());
  EXPECT_EQ(cancelled.error().code, KernelErrc::kFailed);
}

TEST(Render, BadInputsNameTheField) {
  const Curve c = straight_curve();
  const Mesh tube = tube_of(c);
  const Camera cam = camera_for(tube, &c, CameraMode::kInside);
  auto p = small_params(cam);
  p.width = 0;
  EXPECT_EQ(render_image({&tube, {}}, p).error().field, "width");
  const Mesh empty;
  EXPECT_EQ(render_image({&empty, {}}, small_params(cam)).error().field, "mesh");
  Mesh broken = tube;
  broken.indices[5] = 1u << 30;  // an index past the vertices: must be refused, not read
  EXPECT_EQ(render_image({&broken, {}}, small_params(cam)).error().field, "mesh");

  CameraParams cp;
  cp.mode = CameraMode::kAlong;
  EXPECT_EQ(place_camera(tube, nullptr, cp).error().field, "curve");  // along needs a curve
  cp.t = 2;
  EXPECT_EQ(place_camera(tube, &c, cp).error().field, "t");
  Curve point = straight_curve(2, 0);  // zero length: no direction to look along
  cp.t = 0.5;
  EXPECT_EQ(place_camera(tube, &point, cp).error().field, "curve");
  cp.mode = CameraMode::kOutside;
  EXPECT_EQ(place_camera(empty, nullptr, cp).error().field, "mesh");
}

TEST(ContactSheet, TilesInOrderWithGaps) {
  // Three 2x1 pictures of distinct levels, two columns: a 2 x 2 grid with one empty cell.
  std::vector<Image> images(3);
  for (int i = 0; i < 3; ++i) {
    images[i].width = 2;
    images[i].height = 1;
    images[i].rgb.assign(6, static_cast<std::uint8_t>(100 + i));
  }
  ContactSheetParams p;
  p.columns = 2;
  p.gap = 1;
  auto sheet = contact_sheet({&images[0], &images[1], &images[2]}, p);
  ASSERT_TRUE(sheet.ok());
  const Image& s = sheet.value();
  EXPECT_EQ(s.width, 2 * 3 + 1);
  EXPECT_EQ(s.height, 2 * 2 + 1);
  auto at = [&](int x, int y) { return s.rgb[(static_cast<std::size_t>(y) * s.width + x) * 3]; };
  EXPECT_EQ(at(0, 0), p.background);
  EXPECT_EQ(at(1, 1), 100);
  EXPECT_EQ(at(4, 1), 101);
  EXPECT_EQ(at(1, 3), 102);
  EXPECT_EQ(at(4, 3), p.background);  // the empty cell
}

TEST(ContactSheet, RefusesNoPicturesAndBrokenOnes) {
  EXPECT_EQ(contact_sheet({}, {}).error().field, "images");
  Image broken;
  broken.width = 4;
  broken.height = 4;  // but no pixels
  EXPECT_EQ(contact_sheet({&broken}, {}).error().field, "images[0]");
  EXPECT_EQ(encode_png(broken).error().field, "image");
}
