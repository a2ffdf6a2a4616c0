// Scatter: ray-cast placement of floor and ceiling assets on the cave (paper §3.4, Table 2).
#include "graph/registry.hpp"
#include "nodes/kernels/scatter.hpp"
#include "nodes/port_types.hpp"
#include "nodes/register_all.hpp"

namespace grotto::nodes {
namespace {

// ---- Declaration -------------------------------------------------------------------------
graph::NodeDecl declaration() {
  graph::NodeDecl d;
  d.type_id = "Scatter";
  d.category = "Instances";
  d.doc = "Casts rays up and down from points along the curve and places floor assets (rocks) "
          "and ceiling assets (stalactites) on the cave surface they hit; world up is +Y";
  d.version = 1;
  d.inputs = {
      {"cave", kMeshType, true, false, "The final cave mesh the rays hit (e.g. Noise's mesh)"},
      {"curve", kCurveType, true, false, "The Spline's curve, sampled every `spacing` cm"},
      {"floor_asset", kMeshType, false, false, "Mesh placed on floor hits (e.g. a Rock)"},
      {"ceiling_asset", kMeshType, false, false, "Mesh hung from ceiling hits (e.g. a Stalactite)"},
  };
  d.outputs = {
      {"instances", kInstancesType, true, false, "Placed assets, for ExportGltf's instances"},
      {"rays", kLinesType, true, false,
       "Every cast ray (red: hit, yellow: hit from behind, blue: miss), for ExportGltf's "
       "debug_rays"},
  };
  d.params = {
      graph::float_param("spacing", 200, 0.01, 1e6, "cm",
                         "Arc length between samples along the curve; lower is denser "
                         "(paper Table 2: 200)")
          .with_soft_range(20, 1000),
      graph::int_param("candidates", 4, 1, 64, "",
                       "Ray origins spread across the passage per sample")
          .with_soft_range(1, 16),
      graph::float_param("inner_radius", 250, 0.5, 1e6, "cm",
                         "Passage radius at radius scale 1: keep it equal to the Sweep's "
                         "inner_radius")
          .with_soft_range(50, 1500),
      graph::float_param("offset_fraction", 0.8, 0, 1, "",
                         "Sideways offsets stay within this fraction of the local passage radius"),
      graph::float_param("floor_density", 0.5, 0, 1, "",
                         "Probability that a floor hit gets an asset"),
      graph::float_param("ceiling_density", 0.5, 0, 1, "",
                         "Probability that a ceiling hit gets an asset"),
      graph::range_param("floor_scale", {0.8, 1.5}, 0.001, 1000, "",
                         "Random uniform scale of floor assets (paper Table 2: 0.8-1.5)")
          .with_soft_range(0.1, 5),
      graph::range_param("ceiling_scale", {0.8, 1.5}, 0.001, 1000, "",
                         "Random uniform scale of ceiling assets (paper Table 2: 0.8-1.5)")
          .with_soft_range(0.1, 5),
      graph::float_param("floor_up_blend", 0, 0, 1, "",
                         "0 tilts floor assets with the surface, 1 keeps them upright"),
      graph::float_param("ceiling_up_blend", 1, 0, 1, "",
                         "0 tilts ceiling assets with the surface, 1 hangs them straight down"),
      graph::float_param("max_slope_deg", 60, 0, 90, "deg",
                         "Surfaces steeper than this from horizontal get no assets"),
      graph::int_param("seed", 0, 0, 4294967295LL, "", "Seed for scale, rotation and offsets")
          .with_soft_range(0, 1000),
  };
  return d;
}

kernels::ScatterParams unpack(const graph::ParamSet& ps) {
  kernels::ScatterParams p;
  p.spacing = ps.get_float("spacing");
  p.candidates = static_cast<int>(ps.get_int("candidates"));
  p.inner_radius = ps.get_float("inner_radius");
  p.offset_fraction = ps.get_float("offset_fraction");
  const double slope = ps.get_float("max_slope_deg");
  for (const char* name : {"floor", "ceiling"}) {
    const std::string n = name;
    kernels::ScatterCategoryParams& c = n == "floor" ? p.floor : p.ceiling;
    c.density = ps.get_float(n + "_density");
    const graph::Range scale = ps.get_range(n + "_scale");
    c.scale_min = scale.min;
    c.scale_max = scale.max;
    c.up_blend = ps.get_float(n + "_up_blend");
    c.max_slope_deg = slope;
  }
  p.miss_ray_length = 2.0 * p.inner_radius;
  p.seed = static_cast<std::uint64_t>(ps.get_int("seed"));
  return p;
}

std::shared_ptr<const kernels::Mesh> asset(const graph::ExecContext& ctx, const char* port) {
  const graph::Value v = ctx.input(port);
  if (!v) return nullptr;
  input_as<kernels::Mesh>(v);  // checks the port's type
  // Aliasing constructor: shares ownership with the cached value, no copy of the mesh.
  return std::shared_ptr<const kernels::Mesh>(v.data, static_cast<const kernels::Mesh*>(v.data.get()));
}

// ---- Execute -----------------------------------------------------------------------------
void execute(graph::ExecContext& ctx) {
  kernels::ScatterAssets assets;
  assets.floor = asset(ctx, "floor_asset");
  assets.ceiling = asset(ctx, "ceiling_asset");
  if (!assets.floor && !assets.ceiling) {
    return ctx.fail_input("floor_asset",
                          "no asset is connected: connect a mesh (e.g. a Rock) to floor_asset "
                          "or one (e.g. a Stalactite) to ceiling_asset");
  }
  assets.floor_name = ctx.node_id() + ".floor";
  assets.ceiling_name = ctx.node_id() + ".ceiling";
  auto placed = kernels::scatter(*input_as<kernels::Mesh>(ctx, "cave"),
                                 *input_as<kernels::Curve>(ctx, "curve"), assets,
                                 unpack(ctx.params()));
  if (!placed.ok()) return fail_from_kernel(ctx, placed.error());
  kernels::ScatterResult result = std::move(placed).value();
  output_as(ctx, "instances", std::move(result.instances));
  output_as(ctx, "rays", std::move(result.rays));
}

}  // namespace

// ---- Registration ------------------------------------------------------------------------
void register_scatter(graph::Registry& registry) {
  graph::NodeDecl d = declaration();
  d.validate = [](const graph::ParamSet& ps) -> std::optional<graph::ParamIssue> {
    if (auto e = kernels::check_scatter_params(unpack(ps))) return graph::ParamIssue{e->field, e->message};
    return std::nullopt;
  };
  d.execute = execute;
  registry.add_node(std::move(d));
}

}  // namespace grotto::nodes
