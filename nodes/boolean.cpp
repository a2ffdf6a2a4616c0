// Boolean: carves the passages out of the tube solid where they cross (paper §3.2, "Apply
// Intersections"). The strategy, its preconditions and its limits are in docs/boolean.md.
#include <string>

#include "graph/registry.hpp"
#include "nodes/kernels/boolean.hpp"
#include "nodes/port_types.hpp"
#include "nodes/register_all.hpp"

namespace grotto::nodes {
namespace {

// ---- Declaration -------------------------------------------------------------------------
graph::NodeDecl declaration() {
  graph::NodeDecl d;
  d.type_id = "Boolean";
  d.category = "Mesh";
  d.doc =
      "Subtracts the passage volume from the tube solid so crossing passages open into each "
      "other: a closed, self-intersection-free cave with normals and UVs";
  d.version = 3;  // 2: carved span by span; 3: spans widened one by one from no margin (same
                  // cave, fewer triangles carved)
  d.inputs = {
      {"solid", kMeshType, true, false,
       "Closed solid to carve; may cross itself (e.g. Noise's mesh from Sweep's tube, or Merge)"},
      {"cut", kMeshType, true, false,
       "Closed volume to remove; may cross itself (e.g. Noise's tunnel from Sweep's tunnel)"},
  };
  d.outputs = {{"mesh", kMeshType, true, false,
                "The carved cave: closed, 2-manifold, outward, no self-intersections"}};
  d.pass_through = {{"solid", "mesh"}};  // bypassed: as with enabled off
  d.params = {
      graph::bool_param("enabled", true,
                        "Apply intersections (paper Table 2 default: false). When off, the solid "
                        "passes through unchanged and crossing walls stay in place"),
      graph::float_param("min_fragment", 1e4, 0, 1e12, "cm^2",
                         "Pieces of the result with less surface area than this are removed "
                         "(1 m^2 by default): slivers and sealed pockets left at crossings")
          .with_soft_range(0, 1e6),
      graph::int_param("max_triangles", 4194304, 12, 67108864, "",
                       "Refuse inputs with more triangles than this (solid + cut), so a "
                       "pathological graph fails fast instead of running for minutes"),
  };
  return d;
}

// ---- Execute -----------------------------------------------------------------------------
void execute(graph::ExecContext& ctx) {
  const auto* solid = input_as<kernels::Mesh>(ctx, "solid");
  const auto* cut = input_as<kernels::Mesh>(ctx, "cut");
  const graph::ParamSet& ps = ctx.params();
  if (!ps.get_bool("enabled")) {
    ctx.set_output("mesh", ctx.input("solid").data);
    return;
  }
  kernels::BooleanParams params;
  params.min_fragment = ps.get_float("min_fragment");
  params.max_triangle_count = static_cast<std::size_t>(ps.get_int("max_triangles"));
  params.is_cancelled = [&ctx] { return ctx.is_cancelled(); };
  params.report_progress = [&ctx](double f) { ctx.report_progress(f); };
  auto carved = kernels::subtract_meshes(*solid, *cut, params);
  if (!carved.ok()) {
    kernels::KernelError e = carved.error();
    if (e.code == kernels::KernelErrc::kTooLarge) e.field = "max_triangles";
    return fail_from_kernel(ctx, e);
  }
  output_as(ctx, "mesh", std::move(carved).value().mesh);
}

}  // namespace

// ---- Registration ------------------------------------------------------------------------
void register_boolean(graph::Registry& registry) {
  graph::NodeDecl d = declaration();
  d.execute = execute;
  registry.add_node(std::move(d));
}

}  // namespace grotto::nodes
