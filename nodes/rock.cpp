// Rock: a seeded, noise-deformed icosphere to scatter on the cave floor (paper §3.4).
#include "graph/registry.hpp"
#include "nodes/kernels/assets.hpp"
#include "nodes/port_types.hpp"
#include "nodes/register_all.hpp"

namespace grotto::nodes {
namespace {

// ---- Declaration -------------------------------------------------------------------------
graph::NodeDecl declaration() {
  graph::NodeDecl d;
  d.type_id = "Rock";
  d.category = "Asset";
  d.doc = "A rock for Scatter: a noise-deformed icosphere whose origin touches the ground and "
          "whose +Y points away from it";
  d.version = 1;
  d.outputs = {{"mesh", kMeshType, true, false, "Closed rock mesh with normals"}};
  d.params = {
      graph::float_param("radius", 40, 0.1, 1e5, "cm", "Radius of the rock before shaping")
          .with_soft_range(5, 200),
      graph::int_param("subdivisions", 3, 0, 6, "",
                       "Icosphere subdivisions: 20 * 4^n triangles (3 gives 1280)"),
      graph::float_param("roughness", 0.3, 0, 1, "", "Largest bump as a fraction of the radius"),
      graph::float_param("feature_count", 2, 0.01, 100, "",
                         "Noise bumps across one radius: higher gives finer relief")
          .with_soft_range(0.1, 10),
      graph::enum_param("shape", "boulder", {"boulder", "slab", "shard"},
                        "Variant: round boulder, flat slab or tall shard"),
      graph::float_param("embed", 0.2, 0, 1, "",
                         "Fraction of the rock's height sunk below the surface"),
      graph::int_param("seed", 0, 0, 4294967295LL, "", "Seed for reproducible variation")
          .with_soft_range(0, 1000),
  };
  return d;
}

kernels::RockParams unpack(const graph::ParamSet& ps) {
  kernels::RockParams p;
  p.radius = ps.get_float("radius");
  p.subdivisions = static_cast<int>(ps.get_int("subdivisions"));
  p.roughness = ps.get_float("roughness");
  p.feature_count = ps.get_float("feature_count");
  const std::string& shape = ps.get_string("shape");
  p.shape = shape == "slab"    ? kernels::RockShape::kSlab
            : shape == "shard" ? kernels::RockShape::kShard
                               : kernels::RockShape::kBoulder;
  p.embed = ps.get_float("embed");
  p.seed = static_cast<std::uint64_t>(ps.get_int("seed"));
  return p;
}

// ---- Execute -----------------------------------------------------------------------------
void execute(graph::ExecContext& ctx) {
  auto rock = kernels::make_rock(unpack(ctx.params()));
  if (!rock.ok()) return fail_from_kernel(ctx, rock.error());
  output_as(ctx, "mesh", std::move(rock).value());
}

}  // namespace

// ---- Registration ------------------------------------------------------------------------
void register_rock(graph::Registry& registry) {
  graph::NodeDecl d = declaration();
  d.validate = [](const graph::ParamSet& ps) -> std::optional<graph::ParamIssue> {
    if (auto e = kernels::check_rock_params(unpack(ps))) return graph::ParamIssue{e->field, e->message};
    return std::nullopt;
  };
  d.execute = execute;
  registry.add_node(std::move(d));
}

}  // namespace grotto::nodes
