// ExportGltf: encodes the cave as a glTF 2.0 binary. The bytes are an output value; the CLI and
// the editor write them to disk atomically, so no node does file I/O.
#include "graph/registry.hpp"
#include "nodes/kernels/gltf.hpp"
#include "nodes/port_types.hpp"
#include "nodes/register_all.hpp"

namespace grotto::nodes {
namespace {

// ---- Declaration -------------------------------------------------------------------------
graph::NodeDecl declaration() {
  graph::NodeDecl d;
  d.type_id = "ExportGltf";
  d.category = "Output";
  d.doc = "Encodes the cave as a glTF 2.0 binary (.glb): positions, normals, UVs, indices";
  d.version = 1;
  d.inputs = {
      {"mesh", kMeshType, true, false, "The cave mesh"},
      {"instances", kInstancesType, false, true,
       "Placed assets (e.g. Scatter's instances): one mesh per asset, one node per instance"},
      {"debug_rays", kLinesType, false, false,
       "Optional line geometry (e.g. Scatter's rays), written as a LINES mesh"},
      {"navmesh", kMeshType, false, false,
       "Optional navigation mesh (Navigation's navmesh), written as its own mesh \"<mesh_name>_navmesh\" "
       "marked extras.grotto.role = \"navmesh\""},
  };
  d.outputs = {{"glb", kGltfType, true, false, "The encoded .glb file"}};
  d.params = {
      graph::string_param("mesh_name", "cave", 128, "Name of the cave mesh and node in the file"),
      graph::bool_param("gpu_instancing", false,
                        "Write instances with EXT_mesh_gpu_instancing (one node per asset) instead "
                        "of one node per instance"),
      graph::string_param("asset_extras", "", 65536,
                          "A JSON object stored in the file's asset.extras; grotto eval adds its "
                          "provenance (graph hash, version, seeds, overrides) under \"grotto\""),
  };
  return d;
}

// ---- Execute -----------------------------------------------------------------------------
void execute(graph::ExecContext& ctx) {
  kernels::GltfExport scene;
  scene.meshes.push_back({ctx.params().get_string("mesh_name"), input_as<kernels::Mesh>(ctx, "mesh"), ""});
  if (const auto* navmesh = input_as<kernels::Mesh>(ctx, "navmesh"); navmesh && navmesh->triangle_count() > 0)
    scene.meshes.push_back({ctx.params().get_string("mesh_name") + "_navmesh", navmesh, "navmesh"});
  for (const graph::Value& v : ctx.inputs("instances")) {
    scene.instances.push_back(input_as<kernels::Instances>(v));
  }
  scene.lines = input_as<kernels::Lines>(ctx, "debug_rays");
  scene.use_gpu_instancing = ctx.params().get_bool("gpu_instancing");
  scene.asset_extras = ctx.params().get_string("asset_extras");
  auto glb = kernels::encode_glb(scene);
  if (!glb.ok()) {
    kernels::KernelError e = glb.error();
    e.field = e.field.starts_with("instances")  ? "instances"
              : e.field.starts_with("meshes[1]") ? "navmesh"
              : e.field == "lines"            ? "debug_rays"
              : e.field == "asset_extras"     ? "asset_extras"
                                              : "mesh";
    return fail_from_kernel(ctx, e);
  }
  output_as(ctx, "glb", std::move(glb).value());
}

}  // namespace

// ---- Registration ------------------------------------------------------------------------
void register_export_gltf(graph::Registry& registry) {
  graph::NodeDecl d = declaration();
  d.execute = execute;
  registry.add_node(std::move(d));
}

}  // namespace grotto::nodes
