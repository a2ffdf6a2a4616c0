// The summary of an encoded .glb (gltf.hpp), read from its JSON chunk with nlohmann::json and
// from the BIN chunk at the offsets the accessors name; no tinygltf, so nothing is copied.
#include <cstring>
#include <exception>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/mat4x4.hpp>

#include "nodes/kernels/gltf.hpp"
#include "nodes/kernels/gltf/common.hpp"
#include "nodes/kernels/gltf/container.hpp"

namespace grotto::kernels {
namespace {

using nlohmann::json;

constexpr int kComponentFloat = 5126;
constexpr int kComponentUnsignedShort = 5123;
constexpr int kComponentUnsignedInt = 5125;
constexpr int kModeTriangles = 4;

// Where a tightly packed accessor's elements lie in the BIN chunk.
struct PackedSpan {
  std::size_t offset = 0;  // bytes from the start of the BIN chunk's data
  std::size_t count = 0;  // elements
};

struct Document {
  const json& doc;
  std::span<const std::uint8_t> bin;  // the BIN chunk's data; empty when there is none

  const json& array(const char* key) const {
    static const json kEmpty = json::array();
    const auto it = doc.find(key);
    return it != doc.end() && it->is_array() ? *it : kEmpty;
  }
  const json* accessor(const json& index) const {
    const json& accessors = array("accessors");
    if (!index.is_number_unsigned() || index.get<std::size_t>() >= accessors.size()) return nullptr;
    const json& a = accessors[index.get<std::size_t>()];
    return a.is_object() ? &a : nullptr;
  }
  std::int64_t count(const json& index) const {
    const json* a = accessor(index);
    return a ? a->value("count", std::int64_t{0}) : 0;
  }
  // The accessor's span when it holds `component` values of `bytes` per element, tightly packed
  // inside the BIN chunk.
  std::optional<PackedSpan> packed(const json& index, int component, std::size_t bytes) const {
    const json* a = accessor(index);
    if (!a || a->value("componentType", 0) != component || !a->contains("bufferView")) {
      return std::nullopt;
    }
    const json& views = array("bufferViews");
    const auto view_index = a->value("bufferView", std::size_t{0});
    if (view_index >= views.size() || views[view_index].contains("byteStride")) return std::nullopt;
    PackedSpan span;
    span.count = a->value("count", std::size_t{0});
    span.offset = views[view_index].value("byteOffset", std::size_t{0}) +
                  a->value("byteOffset", std::size_t{0});
    if (span.offset > bin.size() || span.count > (bin.size() - span.offset) / bytes) {
      return std::nullopt;
    }
    return span;
  }
};

const json& member(const json& object, const char* key) {
  static const json kNull;
  if (!object.is_object()) return kNull;
  const auto it = object.find(key);
  return it == object.end() ? kNull : *it;
}

// Six times the signed volume under a triangle primitive (divergence theorem), its positions
// placed by `world` (nullopt: as stored), or 0 when its accessors are not tightly packed float
// positions with u16/u32 indices inside the BIN chunk.
double primitive_six_volume(const Document& d, const json& prim,
                            const std::optional<glm::dmat4>& world) {
  const auto positions =
      d.packed(member(member(prim, "attributes"), "POSITION"), kComponentFloat, sizeof(glm::vec3));
  if (!positions) return 0;
  const json& index = member(prim, "indices");
  auto indices = d.packed(index, kComponentUnsignedShort, sizeof(std::uint16_t));
  const bool is_short = indices.has_value();
  if (!is_short) indices = d.packed(index, kComponentUnsignedInt, sizeof(std::uint32_t));
  if (!indices) return 0;
  const std::uint8_t* bin = d.bin.data();
  const auto vertex = [&](std::size_t k) {
    glm::vec3 v;
    std::memcpy(&v, bin + positions->offset + sizeof(glm::vec3) * k, sizeof v);
    return world ? glm::dvec3(*world * glm::dvec4(glm::dvec3(v), 1.0)) : glm::dvec3(v);
  };
  double six_volume = 0;
  for (std::size_t t = 0; t + 2 < indices->count; t += 3) {
    std::uint32_t c[3];
    for (std::size_t j = 0; j < 3; ++j) {
      if (is_short) {
        std::uint16_t s16;
        std::memcpy(&s16, bin + indices->offset + 2 * (t + j), 2);
        c[j] = s16;
      } else {
        std::memcpy(&c[j], bin + indices->offset + 4 * (t + j), 4);
      }
      if (c[j] >= positions->count) return 0;
    }
    six_volume += glm::dot(vertex(c[0]), glm::cross(vertex(c[1]), vertex(c[2])));
  }
  return six_volume;
}

// The node's local transform (matrix, or T * R * S), or nullopt when it has none.
std::optional<glm::dmat4> local_transform(const json& node) {
  const auto numbers = [&](const char* key, std::size_t n) -> std::optional<std::vector<double>> {
    const json& v = member(node, key);
    if (!v.is_array() || v.size() != n) return std::nullopt;
    std::vector<double> out;
    for (const json& x : v) {
      if (!x.is_number()) return std::nullopt;
      out.push_back(x.get<double>());
    }
    return out;
  };
  if (const auto m = numbers("matrix", 16)) return glm::make_mat4(m->data());
  const auto t = numbers("translation", 3);
  const auto r = numbers("rotation", 4);
  const auto s = numbers("scale", 3);
  if (!t && !r && !s) return std::nullopt;
  glm::dmat4 m(1.0);
  if (t) m = glm::translate(m, glm::make_vec3(t->data()));
  if (r) m = m * glm::mat4_cast(glm::normalize(glm::dquat((*r)[3], (*r)[0], (*r)[1], (*r)[2])));
  if (s) m = glm::scale(m, glm::make_vec3(s->data()));
  return m;
}

// The enclosed volume, in litres, of the meshes placed by `root` and the nodes under it.
double cave_volume_l(const Document& d, std::size_t root) {
  const json& nodes = d.array("nodes");
  const json& meshes = d.array("meshes");
  struct Pending {
    std::size_t node;
    std::optional<glm::dmat4> world;
  };
  std::vector<Pending> pending = {{root, std::nullopt}};
  std::vector<bool> is_visited(nodes.size(), false);
  double six_volume = 0;
  while (!pending.empty()) {
    const Pending next = pending.back();
    pending.pop_back();
    if (next.node >= nodes.size() || is_visited[next.node]) continue;
    is_visited[next.node] = true;
    const json& node = nodes[next.node];
    std::optional<glm::dmat4> world = next.world;
    if (const auto local = local_transform(node)) world = world ? *world * *local : *local;
    const json& mesh = member(node, "mesh");
    if (mesh.is_number_unsigned() && mesh.get<std::size_t>() < meshes.size()) {
      for (const json& prim : member(meshes[mesh.get<std::size_t>()], "primitives")) {
        if (prim.value("mode", kModeTriangles) == kModeTriangles) {
          six_volume += primitive_six_volume(d, prim, world);
        }
      }
    }
    const json& children = member(node, "children");
    for (auto it = children.rbegin(); children.is_array() && it != children.rend(); ++it) {
      if (it->is_number_unsigned()) pending.push_back({it->get<std::size_t>(), world});
    }
  }
  return six_volume / 6.0 / 1000.0;  // cm^3 -> litres
}

KernelResult<GlbSummary> summarize_checked(const std::vector<std::uint8_t>& bytes) {
  auto layout = gltf::read_glb_layout(bytes);
  if (!layout.ok()) return layout.error();
  const auto json_begin = bytes.begin() + static_cast<std::ptrdiff_t>(layout.value().json_offset);
  const json doc =
      json::parse(json_begin, json_begin + static_cast<std::ptrdiff_t>(layout.value().json_size),
                  nullptr, /*allow_exceptions=*/false);
  if (!doc.is_object()) {
    return invalid_input("glb", "The .glb's JSON chunk is not a JSON object; export it again.");
  }
  const Document d{doc, std::span<const std::uint8_t>(bytes).subspan(layout.value().bin_offset,
                                                                     layout.value().bin_size)};
  GlbSummary summary;
  for (const json& mesh : d.array("meshes")) {
    for (const json& prim : member(mesh, "primitives")) {
      if (prim.value("mode", kModeTriangles) != kModeTriangles) continue;  // not debug lines
      summary.vertex_count += d.count(member(member(prim, "attributes"), "POSITION"));
      summary.triangle_count += d.count(member(prim, "indices")) / 3;
    }
  }
  const json& nodes = d.array("nodes");
  summary.node_count = static_cast<std::int64_t>(nodes.size());
  for (const json& node : nodes) {
    const json& name = member(node, "name");
    const json& children = member(node, "children");
    if (name.is_string() && name.get<std::string>().starts_with("instances_") &&
        children.is_array()) {
      summary.instance_count += static_cast<std::int64_t>(children.size());
    }
    const json& instancing = member(member(node, "extensions"), gltf::kGpuInstancing);
    summary.instance_count += d.count(member(member(instancing, "attributes"), "TRANSLATION"));
  }
  const json& scenes = d.array("scenes");
  const std::size_t scene_index = doc.value("scene", std::size_t{0});
  if (scene_index < scenes.size()) {
    const json& roots = member(scenes[scene_index], "nodes");
    if (roots.is_array() && !roots.empty() && roots[0].is_number_unsigned()) {
      summary.volume_l = cave_volume_l(d, roots[0].get<std::size_t>());
    }
  }
  return summary;
}

}  // namespace

KernelResult<GlbSummary> summarize_glb(const std::vector<std::uint8_t>& bytes) {
  try {
    return summarize_checked(bytes);
  } catch (const std::exception& e) {
    return invalid_input("glb", std::string("The .glb could not be summarised: ") + e.what() + ".");
  }
}

}  // namespace grotto::kernels
