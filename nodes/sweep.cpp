// Sweep: an annular circular profile swept along oriented samples (paper §3.2).
#include "nodes/kernels/sweep.hpp"
#include "graph/format.hpp"
#include "graph/registry.hpp"
#include "nodes/port_types.hpp"
#include "nodes/register_all.hpp"

namespace grotto::nodes {
namespace {

// ---- Declaration -------------------------------------------------------------------------
graph::NodeDecl declaration() {
  graph::NodeDecl d;
  d.type_id = "Sweep";
  d.category = "Mesh";
  d.doc =
      "Sweeps an annular circular profile along a curve: a closed thick-walled tube whose "
      "inner wall is the walkable cave surface, plus the passage volume for Boolean";
  d.version = 3;  // 2: meshes carry sections; 3: tight bends eased instead of folded
  d.inputs = {{"curve", kCurveType, true, false, "Oriented samples to sweep along"}};
  d.outputs = {
      {"tube", kMeshType, true, false,
       "Closed thick-walled tube; inner wall normals face the passage"},
      {"tunnel", kMeshType, true, false,
       "Closed passage volume at the inner radius (what Boolean subtracts)"},
  };
  d.params = {
      graph::int_param("resolution", 32, 3, 1024, "",
                       "Vertices around the circular profile (paper Table 2: 32)")
          .with_soft_range(3, 128),
      graph::float_param("outer_radius", 300, 1, 1e6, "cm",
                         "Outer radius of the tube wall (paper Table 2: 300)")
          .with_soft_range(50, 1500),
      graph::float_param("inner_radius", 250, 0.5, 1e6, "cm",
                         "Inner radius: the passage wall; must be below outer_radius (paper: 250)")
          .with_soft_range(50, 1500),
      graph::float_param("texture_size", 200, 1, 1e6, "cm",
                         "World size of one texture repeat for the cylindrical UVs")
          .with_soft_range(50, 1000),
      graph::enum_param("ends", "open", {"open", "sealed"},
                        "Tunnel ends: open entrances (the passage runs out through the end caps; "
                        "carved, one connected surface) or sealed (outer skin and a cavity that "
                        "stops one wall thickness short of each end; carved, two closed surfaces)"),
  };
  return d;
}

kernels::SweepParams unpack(const graph::ParamSet& ps) {
  kernels::SweepParams p;
  p.resolution = static_cast<int>(ps.get_int("resolution"));
  p.outer_radius = ps.get_float("outer_radius");
  p.inner_radius = ps.get_float("inner_radius");
  p.texture_size = ps.get_float("texture_size");
  p.is_sealed = ps.get_string("ends") == "sealed";
  return p;
}

std::optional<graph::ParamIssue> validate(const graph::ParamSet& ps) {
  if (auto e = kernels::check_sweep_params(unpack(ps)))
    return graph::ParamIssue{e->field, e->message};
  return std::nullopt;
}

// ---- Execute -----------------------------------------------------------------------------
void execute(graph::ExecContext& ctx) {
  const auto* curve = input_as<kernels::Curve>(ctx, "curve");
  auto swept = kernels::sweep_annulus(*curve, unpack(ctx.params()));
  if (!swept.ok()) return fail_from_kernel(ctx, swept.error());
  kernels::SweepResult result = std::move(swept).value();
  if (result.eased_section_count > 0) {
    ctx.warn(std::to_string(result.eased_section_count) +
             " cross-sections lie on bends tighter than the tube (the first " +
             graph::format_number(result.first_eased_arc_length) +
             " cm along the curve); their inside was pinched so the wall does not fold through "
             "itself. For a round passage there, move the control points apart or lower "
             "outer_radius.");
  }
  output_as(ctx, "tube", std::move(result.tube));
  output_as(ctx, "tunnel", std::move(result.tunnel));
}

}  // namespace

// ---- Registration ------------------------------------------------------------------------
void register_sweep(graph::Registry& registry) {
  graph::NodeDecl d = declaration();
  d.validate = validate;
  d.execute = execute;
  registry.add_node(std::move(d));
}

}  // namespace grotto::nodes
