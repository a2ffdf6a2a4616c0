#include <gtest/gtest.h>

#include <string>

#include "tests/nodes/node_test_util.hpp"

using namespace grotto;

namespace {

// The three-point pipeline plus a Render node (and its params) fed by the noise mesh and the
// spline's curve.
graph::Graph render_graph(const std::string& render_params, bool is_curve_linked = true) {
  std::string json = tests::pipeline_json(tests::kThreePoints);
  const std::string nodes_end = R"("export": {"type": "ExportGltf"}},)";
  json.replace(json.find(nodes_end), nodes_end.size(),
               R"("export": {"type": "ExportGltf"}, "render": {"type": "Render", "params": )" + render_params + "}},");
  const std::string links_end = R"({"from": "noise.mesh", "to": "export.mesh"}])";
  json.replace(json.find(links_end), links_end.size(),
               R"({"from": "noise.mesh", "to": "export.mesh"}, {"from": "noise.mesh", "to": "render.mesh"})" +
                   std::string(is_curve_linked ? R"(, {"from": "spline.curve", "to": "render.curve"}])" : "]"));
  return tests::load_or_die(json);
}

std::uint32_t be32(const std::vector<std::uint8_t>& b, std::size_t at) {
  return (std::uint32_t{b[at]} << 24) | (std::uint32_t{b[at + 1]} << 16) | (std::uint32_t{b[at + 2]} << 8) | b[at + 3];
}

}  // namespace

TEST(RenderNode, DeclarationIsValidAndImageIsAFile) {
  const auto& r = nodes::builtin_registry();
  for (const char* id : {"Render", "ContactSheet"}) {
    const auto* d = r.find_node(id);
    ASSERT_NE(d, nullptr) << id;
    EXPECT_TRUE(graph::declaration_problems(*d, r).empty()) << id;
    EXPECT_EQ(d->outputs[0].type, nodes::kImageType);
  }
  const auto* image = r.find_port_type(nodes::kImageType);
  ASSERT_NE(image, nullptr);
  EXPECT_TRUE(image->file_bytes);
  EXPECT_EQ(image->file_extension, ".png");
  // A graph with a Render node round-trips through the file format.
  auto g = render_graph(R"({"width": 48, "height": 32, "camera": "along", "t": 0.5})");
  auto again = graph::load_graph(graph::save_graph(g), r);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(graph::save_graph(again.value()), graph::save_graph(g));
}

TEST(RenderNode, InsideRenderIsAPngOfTheRequestedSizeAndSameBytesTwice) {
  auto g = render_graph(R"({"width": 48, "height": 32, "ao_samples": 2})");
  graph::Cache a, b;
  auto ra = graph::evaluate(g, a);
  graph::EvalOptions serial;
  serial.is_parallel = false;
  auto rb = graph::evaluate(g, b, serial);
  ASSERT_TRUE(ra.ok() && rb.ok());
  const auto* im = tests::output_of<kernels::Image>(ra, g, "render", "image");
  ASSERT_NE(im, nullptr);
  EXPECT_EQ(im->width, 48);
  EXPECT_EQ(im->height, 32);
  ASSERT_GT(im->png.size(), 24u);
  EXPECT_EQ(be32(im->png, 16), 48u);
  EXPECT_EQ(be32(im->png, 20), 32u);
  EXPECT_EQ(im->png, tests::output_of<kernels::Image>(rb, g, "render", "image")->png);
  // Not blank: from inside, the levels vary across the frame.
  int lo = 255, hi = 0;
  for (auto v : im->rgb) lo = std::min<int>(lo, v), hi = std::max<int>(hi, v);
  EXPECT_GT(hi - lo, 40);
}

TEST(RenderNode, AlongWithoutACurveNamesTheCameraParam) {
  auto g = render_graph(R"({"width": 32, "height": 16, "camera": "along"})", false);
  graph::Cache cache;
  auto r = graph::evaluate(g, cache);
  ASSERT_FALSE(r.ok());
  const auto* rep = r.report("render");
  ASSERT_NE(rep, nullptr);
  EXPECT_EQ(rep->error.node, "render");
  EXPECT_EQ(rep->error.param, "camera");
  EXPECT_TRUE(r.has_bad_input());
}

TEST(RenderNode, OutOfRangeSizeNamesTheParam) {
  graph::Graph g(nodes::builtin_registry());
  ASSERT_TRUE(g.add_node("render", "Render"));
  auto s = g.set_param("render", "width", std::int64_t{4});
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().node, "render");
  EXPECT_EQ(s.error().param, "width");
  EXPECT_FALSE(g.set_param("render", "camera", std::string("sideways")));
}

TEST(ContactSheetNode, TilesTwoRendersSideBySide) {
  auto g = render_graph(R"({"width": 32, "height": 16, "ao_samples": 1, "camera": "outside"})");
  ASSERT_TRUE(g.add_node("sheet", "ContactSheet"));
  ASSERT_TRUE(g.set_param("sheet", "gap", std::int64_t{2}));
  ASSERT_TRUE(g.connect({{"render", "image"}, {"sheet", "images"}}));
  ASSERT_TRUE(g.add_node("render2", "Render"));
  ASSERT_TRUE(g.set_param("render2", "width", std::int64_t{32}));
  ASSERT_TRUE(g.set_param("render2", "height", std::int64_t{16}));
  ASSERT_TRUE(g.connect({{"noise", "mesh"}, {"render2", "mesh"}}));
  ASSERT_TRUE(g.connect({{"spline", "curve"}, {"render2", "curve"}}));
  ASSERT_TRUE(g.connect({{"render2", "image"}, {"sheet", "images"}}));
  graph::Cache cache;
  auto r = graph::evaluate(g, cache);
  ASSERT_TRUE(r.ok());
  const auto* sheet = tests::output_of<kernels::Image>(r, g, "sheet", "image");
  ASSERT_NE(sheet, nullptr);
  EXPECT_EQ(sheet->width, 2 * 32 + 3 * 2);
  EXPECT_EQ(sheet->height, 16 + 2 * 2);
  EXPECT_EQ(be32(sheet->png, 16), static_cast<std::uint32_t>(sheet->width));
}

TEST(ContactSheetNode, NoPicturesNamesThePort) {
  graph::Graph g(nodes::builtin_registry());
  ASSERT_TRUE(g.add_node("sheet", "ContactSheet"));
  auto s = g.validate();
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().port, "images");
}
