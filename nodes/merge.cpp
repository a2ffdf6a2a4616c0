// Merge: several meshes as one, so several Spline -> Sweep -> Noise chains become one cave when
// a single Boolean carves them (true branching, the paper's future work, §5).
#include "graph/registry.hpp"
#include "nodes/kernels/boolean.hpp"
#include "nodes/port_types.hpp"
#include "nodes/register_all.hpp"

namespace grotto::nodes {
namespace {

// ---- Declaration -------------------------------------------------------------------------
graph::NodeDecl declaration() {
  graph::NodeDecl d;
  d.type_id = "Merge";
  d.category = "Mesh";
  d.doc = "Joins several meshes into one (they may overlap); feed merged tubes and merged "
          "tunnels to one Boolean for branching caves";
  d.version = 1;
  d.inputs = {{"meshes", kMeshType, true, true,
               "Meshes to join, in link order (e.g. the tubes of several Sweep/Noise chains)"}};
  d.outputs = {{"mesh", kMeshType, true, false,
                "All input meshes in one: vertices and triangles appended in order"}};
  return d;
}

// ---- Execute -----------------------------------------------------------------------------
void execute(graph::ExecContext& ctx) {
  std::vector<const kernels::Mesh*> meshes;
  for (const graph::Value& v : ctx.inputs("meshes")) meshes.push_back(input_as<kernels::Mesh>(v));
  auto merged = kernels::concatenate_meshes(meshes);
  if (!merged.ok()) return fail_from_kernel(ctx, merged.error());
  output_as(ctx, "mesh", std::move(merged).value());
}

}  // namespace

// ---- Registration ------------------------------------------------------------------------
void register_merge(graph::Registry& registry) {
  graph::NodeDecl d = declaration();
  d.execute = execute;
  registry.add_node(std::move(d));
}

}  // namespace grotto::nodes
