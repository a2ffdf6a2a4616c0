// LoadMesh: a user's own .glb as a mesh, e.g. a hand-made rock for Scatter.
//
// STYLE.md §4 keeps file I/O in export nodes. This node is the one input-side exception: a
// user's asset only exists as a file, and no other layer may read it for the graph (graph/ knows
// no geometry, kernels do no I/O). It reads the bytes here and nothing else; decoding and every
// check of the untrusted content happen in kernels::decode_glb. The cache keys on the path, not
// the file's contents: editing the file needs a new evaluation without the cache (a new run).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "graph/registry.hpp"
#include "nodes/kernels/gltf.hpp"
#include "nodes/port_types.hpp"
#include "nodes/register_all.hpp"

namespace grotto::nodes {
namespace {

// Larger files are refused before reading; a .glb cannot exceed 4 GiB anyway.
constexpr std::uintmax_t kMaxFileBytes = std::uintmax_t{1} << 30;

// ---- Declaration -------------------------------------------------------------------------
graph::NodeDecl declaration() {
  graph::NodeDecl d;
  d.type_id = "LoadMesh";
  d.category = "Asset";
  d.doc =
      "Reads the triangle meshes of a glTF binary (.glb) file into one mesh, node "
      "transforms applied";
  d.version = 1;
  d.outputs = {{"mesh", kMeshType, true, false, "Every triangle mesh in the file, merged"}};
  d.params = {
      graph::string_param("path", "", 4096,
                          "Path of the .glb file, relative to the graph file; it must stay in "
                          "the top-level graph's folder or an asset root (--asset-root)"),
  };
  d.params.front().is_file_path = true;
  return d;
}

// ---- Execute -----------------------------------------------------------------------------
void execute(graph::ExecContext& ctx) {
  const std::string path = ctx.resolve_file(ctx.params().get_string("path"));
  if (path.empty()) return ctx.fail_param("path", "is empty: give the path of a .glb file");
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec || !std::filesystem::is_regular_file(path, ec)) {
    return ctx.fail_param("path", "\"" + path + "\" is not a readable file; check the path");
  }
  if (size > kMaxFileBytes) {
    return ctx.fail_param("path", "\"" + path + "\" is larger than 1 GiB; use a smaller asset");
  }
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  std::ifstream in(path, std::ios::binary);
  if (!in || !in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(size))) {
    return ctx.fail_param("path", "\"" + path + "\" could not be read; check its permissions");
  }
  auto scene = kernels::decode_glb(bytes);
  if (!scene.ok()) {
    return ctx.fail_param("path", "\"" + path + "\": " + scene.error().message);
  }
  auto merged = kernels::merge_meshes(scene.value());
  if (!merged.ok()) return ctx.fail_param("path", "\"" + path + "\": " + merged.error().message);
  output_as(ctx, "mesh", std::move(merged).value());
}

}  // namespace

// ---- Registration ------------------------------------------------------------------------
void register_load_mesh(graph::Registry& registry) {
  graph::NodeDecl d = declaration();
  d.execute = execute;
  registry.add_node(std::move(d));
}

}  // namespace grotto::nodes
