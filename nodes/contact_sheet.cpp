// ContactSheet: tiles several pictures (e.g. fly-through frames) into one, for a README or review.
#include "graph/registry.hpp"
#include "nodes/kernels/png.hpp"
#include "nodes/port_types.hpp"
#include "nodes/register_all.hpp"

namespace grotto::nodes {
namespace {

// ---- Declaration -------------------------------------------------------------------------
graph::NodeDecl declaration() {
  graph::NodeDecl d;
  d.type_id = "ContactSheet";
  d.category = "Output";
  d.doc = "Tiles pictures row by row, in link order, into one picture encoded as a .png file";
  d.version = 1;
  d.inputs = {{"images", kImageType, true, true, "The pictures to tile, in order"}};
  d.outputs = {{"image", kImageType, true, false, "The contact sheet, encoded as a .png file"}};
  d.params = {
      graph::int_param("columns", 4, 1, 64, "", "Pictures per row"),
      graph::int_param("gap", 4, 0, 256, "px", "Dark border between and around the pictures"),
  };
  return d;
}

// ---- Execute -----------------------------------------------------------------------------
void execute(graph::ExecContext& ctx) {
  std::vector<const kernels::Image*> images;
  for (const auto& v : ctx.inputs("images")) images.push_back(input_as<kernels::Image>(v));
  kernels::ContactSheetParams p;
  p.columns = static_cast<int>(ctx.params().get_int("columns"));
  p.gap = static_cast<int>(ctx.params().get_int("gap"));
  auto sheet = kernels::contact_sheet(images, p);
  if (!sheet.ok()) return fail_from_kernel(ctx, sheet.error());
  kernels::Image image = std::move(sheet).value();
  auto png = kernels::encode_png(image);
  if (!png.ok()) return fail_from_kernel(ctx, png.error());
  image.png = std::move(png).value();
  output_as(ctx, "image", std::move(image));
}

}  // namespace

// ---- Registration ------------------------------------------------------------------------
void register_contact_sheet(graph::Registry& registry) {
  graph::NodeDecl d = declaration();
  d.execute = execute;
  registry.add_node(std::move(d));
}

}  // namespace grotto::nodes
