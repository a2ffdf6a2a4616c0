#include "nodes/port_types.hpp"

#include "nodes/value_codec.hpp"

namespace grotto::nodes {
namespace {

template <class T>
std::size_t vector_bytes(const std::vector<T>& v) {
  return v.size() * sizeof(T);
}

}  // namespace

void register_port_types(graph::Registry& registry) {
  graph::PortTypeInfo curve;
  curve.name = kCurveType;
  curve.doc = "Oriented samples along a spline: position, rotation-minimising frame, radius scale";
  curve.color = 0xff3cc8f0;  // amber
  curve.summarize = [](const void* p) {
    const auto& c = *static_cast<const kernels::Curve*>(p);
    const auto length = c.arc_lengths.empty() ? 0.0f : c.arc_lengths.back();
    return std::vector<std::pair<std::string, std::int64_t>>{
        {"samples", static_cast<std::int64_t>(c.positions.size())},
        {"length_cm", static_cast<std::int64_t>(length)}};
  };
  curve.byte_size = [](const void* p) {
    const auto& c = *static_cast<const kernels::Curve*>(p);
    return vector_bytes(c.positions) + vector_bytes(c.rotations) + vector_bytes(c.scales) +
           vector_bytes(c.arc_lengths);
  };
  curve.serialize = encode_curve;
  curve.deserialize = decode_curve;
  registry.add_port_type(std::move(curve));

  graph::PortTypeInfo mesh;
  mesh.name = kMeshType;
  mesh.doc = "Indexed triangle mesh with normals and UVs";
  mesh.color = 0xff78d778;  // green
  mesh.summarize = [](const void* p) {
    const auto& m = *static_cast<const kernels::Mesh*>(p);
    return std::vector<std::pair<std::string, std::int64_t>>{
        {"vertices", static_cast<std::int64_t>(m.vertex_count())},
        {"triangles", static_cast<std::int64_t>(m.triangle_count())}};
  };
  mesh.byte_size = [](const void* p) {
    const auto& m = *static_cast<const kernels::Mesh*>(p);
    return vector_bytes(m.positions) + vector_bytes(m.normals) + vector_bytes(m.uvs) +
           vector_bytes(m.indices);
  };
  mesh.serialize = encode_mesh;
  mesh.deserialize = decode_mesh;
  registry.add_port_type(std::move(mesh));

  graph::PortTypeInfo gltf;
  gltf.name = kGltfType;
  gltf.doc = "An encoded glTF 2.0 binary (.glb), ready to write to disk";
  gltf.color = 0xffd28c50;  // blue
  gltf.summarize = [](const void* p) {
    const auto& g = *static_cast<const kernels::GlbDocument*>(p);
    return std::vector<std::pair<std::string, std::int64_t>>{
        {"bytes", static_cast<std::int64_t>(g.bytes.size())}};
  };
  gltf.byte_size = [](const void* p) {
    return static_cast<const kernels::GlbDocument*>(p)->bytes.size();
  };
  gltf.file_bytes = [](const void* p) {
    const auto& bytes = static_cast<const kernels::GlbDocument*>(p)->bytes;
    return std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  };
  gltf.file_extension = ".glb";
  gltf.serialize = encode_glb;
  gltf.deserialize = decode_glb;
  registry.add_port_type(std::move(gltf));
}

void fail_from_kernel(graph::ExecContext& ctx, const kernels::KernelError& error) {
  const graph::NodeDecl& decl = ctx.decl();
  const std::string head = error.field.substr(0, error.field.find_first_of(".["));
  if (!head.empty() && decl.find_param(head) &&
      error.code != kernels::KernelErrc::kFailed) {
    ctx.fail_param(head, error.message);
  } else if (!head.empty() && decl.find_input(head)) {
    ctx.fail_input(head, error.message);
  } else {
    ctx.fail(error.message);
  }
}

}  // namespace grotto::nodes
