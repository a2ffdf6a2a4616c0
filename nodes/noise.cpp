// Noise: improved-Perlin displacement of meshes along their normals (paper §3.3).
#include "graph/registry.hpp"
#include "nodes/kernels/noise.hpp"
#include "nodes/port_types.hpp"
#include "nodes/register_all.hpp"

namespace grotto::nodes {
namespace {

// ---- Declaration -------------------------------------------------------------------------
graph::NodeDecl declaration() {
  graph::NodeDecl d;
  d.type_id = "Noise";
  d.category = "Mesh";
  d.doc = "Displaces vertices along their normals by 3D improved-Perlin noise; a field of "
          "position, so meshes that share a surface move together";
  d.version = 1;
  d.inputs = {
      {"mesh", kMeshType, true, false, "Mesh to displace (e.g. Sweep's tube)"},
      {"tunnel", kMeshType, false, false,
       "Optional second mesh displaced by the same field (e.g. Sweep's tunnel, for Boolean)"},
  };
  d.outputs = {
      {"mesh", kMeshType, true, false, "Displaced mesh with recomputed normals"},
      {"tunnel", kMeshType, true, false, "Displaced second mesh (only when its input is connected)"},
  };
  d.pass_through = {{"mesh", "mesh"}, {"tunnel", "tunnel"}};  // bypassed: no displacement
  d.params = {
      graph::float_param("amplitude", 1.0, 0, 1e5, "cm",
                         "Largest displacement of any vertex (paper Table 2: 1.0)")
          .with_soft_range(0, 200),
      graph::float_param("scale", 0.005, 0, 10, "1/cm",
                         "Spatial frequency: lower gives broad bulges, higher fine detail. The "
                         "paper's default 0 gives no variation, so Grotto defaults to 0.005")
          .with_soft_range(0, 0.05),
      graph::int_param("seed", 0, 0, 4294967295LL, "", "Seed for reproducible variation")
          .with_soft_range(0, 1000),
      graph::int_param("octaves", 1, 1, 8, "",
                       "Noise layers; each adds detail at twice the frequency and half the weight"),
  };
  return d;
}

kernels::NoiseParams unpack(const graph::ParamSet& ps) {
  kernels::NoiseParams p;
  p.amplitude = ps.get_float("amplitude");
  p.scale = ps.get_float("scale");
  p.seed = static_cast<std::uint64_t>(ps.get_int("seed"));
  p.octaves = static_cast<int>(ps.get_int("octaves"));
  return p;
}

// ---- Execute -----------------------------------------------------------------------------
void execute(graph::ExecContext& ctx) {
  const kernels::NoiseParams params = unpack(ctx.params());
  for (const char* port : {"mesh", "tunnel"}) {
    const auto* mesh = input_as<kernels::Mesh>(ctx, port);
    if (!mesh) continue;
    auto displaced = kernels::displace_mesh(*mesh, params);
    if (!displaced.ok()) {
      kernels::KernelError e = displaced.error();
      if (e.field == "mesh") e.field = port;
      return fail_from_kernel(ctx, e);
    }
    output_as(ctx, port, std::move(displaced).value());
  }
}

}  // namespace

// ---- Registration ------------------------------------------------------------------------
void register_noise(graph::Registry& registry) {
  graph::NodeDecl d = declaration();
  d.validate = [](const graph::ParamSet& ps) -> std::optional<graph::ParamIssue> {
    if (auto e = kernels::check_noise_params(unpack(ps))) return graph::ParamIssue{e->field, e->message};
    return std::nullopt;
  };
  d.execute = execute;
  registry.add_node(std::move(d));
}

}  // namespace grotto::nodes
