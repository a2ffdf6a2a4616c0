// Stalactite: a tapered, noisy cone to hang from the cave ceiling (paper §3.4).
#include "graph/registry.hpp"
#include "nodes/kernels/assets.hpp"
#include "nodes/port_types.hpp"
#include "nodes/register_all.hpp"

namespace grotto::nodes {
namespace {

// ---- Declaration -------------------------------------------------------------------------
graph::NodeDecl declaration() {
  graph::NodeDecl d;
  d.type_id = "Stalactite";
  d.category = "Asset";
  d.doc = "A stalactite for Scatter: a tapered noisy cone from its base at the origin to its "
          "tip along +Y (away from the ceiling)";
  d.version = 1;
  d.outputs = {{"mesh", kMeshType, true, false, "Closed stalactite mesh with normals"}};
  d.params = {
      graph::float_param("length", 120, 0.1, 1e5, "cm", "From the base to the tip")
          .with_soft_range(10, 500),
      graph::float_param("base_radius", 22, 0.1, 1e5, "cm", "Radius at the base")
          .with_soft_range(2, 100),
      graph::int_param("radial_segments", 12, 3, 256, "", "Vertices around each ring")
          .with_soft_range(3, 64),
      graph::int_param("rings", 10, 1, 512, "", "Rings from the base to the tip")
          .with_soft_range(1, 64),
      graph::float_param("taper", 1.6, 0.2, 8, "",
                         "How fast it narrows: radius follows (1 - t)^taper; 1 is a straight cone"),
      graph::float_param("roughness", 0.2, 0, 1, "", "Bumps as a fraction of the local radius"),
      graph::int_param("seed", 0, 0, 4294967295LL, "", "Seed for reproducible variation")
          .with_soft_range(0, 1000),
  };
  return d;
}

kernels::StalactiteParams unpack(const graph::ParamSet& ps) {
  kernels::StalactiteParams p;
  p.length = ps.get_float("length");
  p.base_radius = ps.get_float("base_radius");
  p.radial_segments = static_cast<int>(ps.get_int("radial_segments"));
  p.rings = static_cast<int>(ps.get_int("rings"));
  p.taper = ps.get_float("taper");
  p.roughness = ps.get_float("roughness");
  p.seed = static_cast<std::uint64_t>(ps.get_int("seed"));
  return p;
}

// ---- Execute -----------------------------------------------------------------------------
void execute(graph::ExecContext& ctx) {
  auto mesh = kernels::make_stalactite(unpack(ctx.params()));
  if (!mesh.ok()) return fail_from_kernel(ctx, mesh.error());
  output_as(ctx, "mesh", std::move(mesh).value());
}

}  // namespace

// ---- Registration ------------------------------------------------------------------------
void register_stalactite(graph::Registry& registry) {
  graph::NodeDecl d = declaration();
  d.validate = [](const graph::ParamSet& ps) -> std::optional<graph::ParamIssue> {
    if (auto e = kernels::check_stalactite_params(unpack(ps))) return graph::ParamIssue{e->field, e->message};
    return std::nullopt;
  };
  d.execute = execute;
  registry.add_node(std::move(d));
}

}  // namespace grotto::nodes
