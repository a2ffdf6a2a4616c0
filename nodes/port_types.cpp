#include "nodes/port_types.hpp"

#include "nodes/value_codec.hpp"

#include <cmath>
#include <cstring>
#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

namespace grotto::nodes {
namespace {

template <class T>
std::size_t vector_bytes(const std::vector<T>& v) {
  return v.size() * sizeof(T);
}

// The enclosed volume of a glb triangle primitive in litres (divergence theorem), or 0 when its
// accessors are not tightly packed float positions with u16/u32 indices inside the BIN chunk.
double primitive_volume_l(const nlohmann::json& doc, const nlohmann::json& prim,
                          const std::vector<std::uint8_t>& glb, std::size_t bin_offset, std::size_t bin_size) {
  const auto& accessors = doc.value("accessors", nlohmann::json::array());
  const auto& views = doc.value("bufferViews", nlohmann::json::array());
  auto span_of = [&](const nlohmann::json& index, int component, int bytes, std::size_t& count,
                     std::size_t& offset) {
    if (!index.is_number_unsigned() || index.get<std::size_t>() >= accessors.size()) return false;
    const auto& acc = accessors[index.get<std::size_t>()];
    if (acc.value("componentType", 0) != component || !acc.contains("bufferView")) return false;
    const auto view_index = acc.value("bufferView", std::size_t{0});
    if (view_index >= views.size() || views[view_index].contains("byteStride")) return false;
    count = acc.value("count", std::size_t{0});
    offset = views[view_index].value("byteOffset", std::size_t{0}) + acc.value("byteOffset", std::size_t{0});
    return offset <= bin_size && count <= (bin_size - offset) / static_cast<std::size_t>(bytes);
  };
  std::size_t n = 0, p_off = 0, m = 0, i_off = 0;
  if (!span_of(prim["attributes"].value("POSITION", nlohmann::json()), 5126, 12, n, p_off)) return 0;
  const nlohmann::json index = prim.value("indices", nlohmann::json());
  const bool is_short = span_of(index, 5123, 2, m, i_off);
  if (!is_short && !span_of(index, 5125, 4, m, i_off)) return 0;
  const std::uint8_t* bin = glb.data() + bin_offset;
  auto vertex = [&](std::size_t k) {
    float v[3];
    std::memcpy(v, bin + p_off + 12 * k, sizeof v);
    return glm::dvec3(v[0], v[1], v[2]);
  };
  double six_volume = 0;
  for (std::size_t t = 0; t + 2 < m; t += 3) {
    std::uint32_t c[3];
    for (int j = 0; j < 3; ++j) {
      if (is_short) {
        std::uint16_t s16;
        std::memcpy(&s16, bin + i_off + 2 * (t + j), 2);
        c[j] = s16;
      } else {
        std::memcpy(&c[j], bin + i_off + 4 * (t + j), 4);
      }
      if (c[j] >= n) return 0;
    }
    six_volume += glm::dot(vertex(c[0]), glm::cross(vertex(c[1]), vertex(c[2])));
  }
  return six_volume / 6.0 / 1000.0;  // cm^3 -> litres
}

// What an encoded .glb holds, read from its JSON chunk (and the cave's positions for its
// volume), so a cached file needs nothing upstream to be described: unique geometry (each mesh
// once, however many nodes use it), its glTF node count, the placed instances (children of the
// "instances_<k>" nodes, or EXT_mesh_gpu_instancing counts) and the first mesh's (the cave's)
// enclosed volume in litres.
std::vector<std::pair<std::string, std::int64_t>> glb_counts(const std::vector<std::uint8_t>& glb) {
  std::int64_t vertices = 0, triangles = 0, nodes = 0, instances = 0;
  double volume_l = 0;
  std::uint32_t json_size = 0, bin_size = 0;
  if (glb.size() >= 20) std::memcpy(&json_size, glb.data() + 12, sizeof json_size);
  if (json_size > 0 && json_size <= glb.size() - 20) {
    const std::size_t bin_header = 20 + static_cast<std::size_t>(json_size);
    if (glb.size() >= bin_header + 8) std::memcpy(&bin_size, glb.data() + bin_header, sizeof bin_size);
    if (bin_size > glb.size() - std::min(glb.size(), bin_header + 8)) bin_size = 0;
    const auto doc = nlohmann::json::parse(glb.begin() + 20, glb.begin() + 20 + json_size, nullptr, false);
    if (doc.is_object()) {
      const auto& accessors = doc.value("accessors", nlohmann::json::array());
      auto count = [&](const nlohmann::json& index) -> std::int64_t {
        if (!index.is_number_unsigned() || index.get<std::size_t>() >= accessors.size()) return 0;
        return accessors[index.get<std::size_t>()].value("count", std::int64_t{0});
      };
      const auto& meshes = doc.value("meshes", nlohmann::json::array());
      for (std::size_t mi = 0; mi < meshes.size(); ++mi)
        for (const auto& prim : meshes[mi].value("primitives", nlohmann::json::array())) {
          if (prim.value("mode", 4) != 4) continue;  // triangles only (not debug lines)
          vertices += count(prim["attributes"].value("POSITION", nlohmann::json()));
          triangles += count(prim.value("indices", nlohmann::json())) / 3;
          if (mi == 0 && bin_size > 0) volume_l += primitive_volume_l(doc, prim, glb, bin_header + 8, bin_size);
        }
      const auto& all_nodes = doc.value("nodes", nlohmann::json::array());
      nodes = static_cast<std::int64_t>(all_nodes.size());
      for (const auto& node : all_nodes) {
        if (node.value("name", std::string()).rfind("instances_", 0) == 0)
          instances += static_cast<std::int64_t>(node.value("children", nlohmann::json::array()).size());
        if (node.contains("extensions") && node["extensions"].contains("EXT_mesh_gpu_instancing"))
          instances += count(node["extensions"]["EXT_mesh_gpu_instancing"]["attributes"].value("TRANSLATION", nlohmann::json()));
      }
    }
  }
  return {{"vertices", vertices}, {"triangles", triangles}, {"nodes", nodes},
          {"instances", instances}, {"volume_l", static_cast<std::int64_t>(std::llround(volume_l))}};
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
