#include "nodes/port_types.hpp"

#include "nodes/kernels/gltf.hpp"
#include "nodes/value_codec.hpp"

#include <cmath>

namespace grotto::nodes {
namespace {

template <class T>
std::size_t vector_bytes(const std::vector<T>& v) {
  return v.size() * sizeof(T);
}

// The counts ExportGltf's output shows (--stats, batch reports): zeros for a damaged file.
std::vector<std::pair<std::string, std::int64_t>> glb_counts(const std::vector<std::uint8_t>& glb) {
  auto result = kernels::summarize_glb(glb);
  const kernels::GlbSummary s = result.ok() ? result.value() : kernels::GlbSummary{};
  return {{"vertices", s.vertex_count},
          {"triangles", s.triangle_count},
          {"nodes", s.node_count},
          {"instances", s.instance_count},
          {"volume_l", static_cast<std::int64_t>(std::llround(s.volume_l))}};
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
           vector_bytes(m.indices) + vector_bytes(m.sections);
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
    auto counts = glb_counts(g.bytes);
    counts.emplace_back("bytes", static_cast<std::int64_t>(g.bytes.size()));
    return counts;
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

  graph::PortTypeInfo image;
  image.name = kImageType;
  image.doc = "A rendered picture: 8-bit RGB pixels and the encoded .png file";
  image.color = 0xffc878c8;  // violet
  image.summarize = [](const void* p) {
    const auto& im = *static_cast<const kernels::Image*>(p);
    return std::vector<std::pair<std::string, std::int64_t>>{
        {"width", im.width}, {"height", im.height},
        {"bytes", static_cast<std::int64_t>(im.png.size())}};
  };
  image.byte_size = [](const void* p) {
    const auto& im = *static_cast<const kernels::Image*>(p);
    return vector_bytes(im.rgb) + vector_bytes(im.png);
  };
  image.file_bytes = [](const void* p) {
    const auto& bytes = static_cast<const kernels::Image*>(p)->png;
    return std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  };
  image.file_extension = ".png";
  registry.add_port_type(std::move(image));

  graph::PortTypeInfo instances;
  instances.name = kInstancesType;
  instances.doc = "Placed copies of asset meshes: per-instance asset and transform";
  instances.color = 0xff4cb4f0;  // orange
  instances.summarize = [](const void* p) {
    const auto& in = *static_cast<const kernels::Instances*>(p);
    return std::vector<std::pair<std::string, std::int64_t>>{
        {"instances", static_cast<std::int64_t>(in.transforms.size())},
        {"assets", static_cast<std::int64_t>(in.assets.size())}};
  };
  instances.byte_size = [](const void* p) {
    const auto& in = *static_cast<const kernels::Instances*>(p);
    // The assets are shared with the nodes that made them; count only what this value adds.
    return vector_bytes(in.asset_index) + vector_bytes(in.transforms) +
           vector_bytes(in.categories);
  };
  registry.add_port_type(std::move(instances));

  graph::PortTypeInfo lines;
  lines.name = kLinesType;
  lines.doc = "Coloured line segments, e.g. the rays Scatter cast (red hit, blue miss)";
  lines.color = 0xff5050e6;  // red
  lines.summarize = [](const void* p) {
    const auto& l = *static_cast<const kernels::Lines*>(p);
    return std::vector<std::pair<std::string, std::int64_t>>{
        {"segments", static_cast<std::int64_t>(l.positions.size() / 2)}};
  };
  lines.byte_size = [](const void* p) {
    const auto& l = *static_cast<const kernels::Lines*>(p);
    return vector_bytes(l.positions) + vector_bytes(l.colors);
  };
  registry.add_port_type(std::move(lines));

  graph::PortTypeInfo report;
  report.name = kNavReportType;
  report.doc = "A navigation check: passable, path length, narrowest clearance, blocked spot "
               "(serialised as JSON)";
  report.color = 0xff3cdcdc;  // yellow
  report.summarize = [](const void* p) {
    const auto& r = *static_cast<const kernels::NavigationReport*>(p);
    return std::vector<std::pair<std::string, std::int64_t>>{
        {"passable", r.is_passable ? 1 : 0},
        {"path_length_cm", std::llround(r.path_length_cm)},
        {"clearance_min_cm", std::llround(r.clearance_min_cm)},
        {"islands", static_cast<std::int64_t>(r.island_count)}};
  };
  report.byte_size = [](const void* p) {
    const auto& r = *static_cast<const kernels::NavigationReport*>(p);
    return sizeof r + vector_bytes(r.ends) + vector_bytes(r.routes);
  };
  report.serialize = encode_nav_report;
  report.deserialize = decode_nav_report;
  registry.add_port_type(std::move(report));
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
