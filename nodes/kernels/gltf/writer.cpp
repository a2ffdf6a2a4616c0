// glTF writer: the scene's meshes, instances and lines as a tinygltf model whose JSON goes into
// the JSON chunk, with the geometry written once, straight into the BIN chunk (gltf.hpp).
// This file and reader.cpp are the only ones that see tinygltf.
#include <tiny_gltf.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <exception>
#include <optional>
#include <string_view>
#include <utility>

#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

#include "graph/format.hpp"
#include "nodes/kernels/gltf.hpp"
#include "nodes/kernels/gltf/chunks.hpp"
#include "nodes/kernels/gltf/common.hpp"
#include "nodes/kernels/gltf/container.hpp"
#include "nodes/kernels/math.hpp"

namespace grotto::kernels {
namespace {

using gltf::align4;
using gltf::kGpuInstancing;
using gltf::kMaxGlbBytes;
using gltf::to_unit;

// Room left for the JSON chunk when checking that the geometry fits in one .glb.
constexpr std::uint64_t kJsonReserveBytes = std::uint64_t{1} << 20;
constexpr std::uint64_t kJsonBytesPerMesh = 2048;
// An escaped name character takes at most 6 bytes, and each name is written twice (mesh, node).
constexpr std::uint64_t kJsonBytesPerNameByte = 12;
// An instance node: a name, a mesh index and 16 matrix numbers of up to ~25 characters each.
constexpr std::uint64_t kJsonBytesPerInstance = 640;

// Vertex counts up to this use 16-bit indices. The largest index is then 65534: glTF reserves
// the maximum value of the index type (primitive restart).
constexpr std::size_t kMaxShortIndexedVertexCount = 65535;

// Linear-space PBR factors for the one default material: a matte, neutral grey-brown rock.
constexpr std::array<double, 4> kRockBaseColor = {0.40, 0.37, 0.33, 1.0};
constexpr double kRockMetallic = 0.0;
constexpr double kRockRoughness = 0.9;
constexpr const char* kRockMaterialName = "Grotto rock";

// Unicode 15 table 3-7: rejects overlong forms, surrogates and code points past U+10FFFF, as
// the JSON writer does (it throws on them).
bool is_valid_utf8(std::string_view text) {
  std::size_t i = 0;
  while (i < text.size()) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x80) {
      ++i;
      continue;
    }
    int extra = 0;
    unsigned char lo = 0x80;
    unsigned char hi = 0xBF;
    if (c >= 0xC2 && c <= 0xDF) {
      extra = 1;
    } else if (c >= 0xE0 && c <= 0xEF) {
      extra = 2;
      if (c == 0xE0) lo = 0xA0;
      if (c == 0xED) hi = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
      extra = 3;
      if (c == 0xF0) lo = 0x90;
      if (c == 0xF4) hi = 0x8F;
    } else {
      return false;
    }
    if (text.size() - i <= static_cast<std::size_t>(extra)) return false;
    for (int k = 1; k <= extra; ++k) {
      const auto b = static_cast<unsigned char>(text[i + static_cast<std::size_t>(k)]);
      if (b < (k == 1 ? lo : 0x80) || b > (k == 1 ? hi : 0xBF)) return false;
    }
    i += static_cast<std::size_t>(extra) + 1;
  }
  return true;
}

std::string mesh_label(const GltfMeshRef& entry, std::size_t i) {
  if (entry.name.empty() || !is_valid_utf8(entry.name)) return "Mesh " + std::to_string(i);
  return "Mesh \"" + entry.name + "\"";
}

std::optional<KernelError> check_entry(const GltfMeshRef& entry, std::size_t i) {
  const std::string field = "meshes[" + std::to_string(i) + "]";
  const std::string label = mesh_label(entry, i);
  if (!entry.mesh) return invalid_input(field, label + " is missing.");
  const Mesh& mesh = *entry.mesh;
  const std::size_t vertex_count = mesh.positions.size();
  if (!is_valid_utf8(entry.name)) {
    return invalid_input(field + ".name", label +
                                              " has a name that is not valid UTF-8 text; rename "
                                              "it with plain characters.");
  }
  if (vertex_count == 0) {
    return invalid_input(field + ".positions",
                         label + " has no vertices; remove it or connect a mesh with geometry.");
  }
  if (!mesh.normals.empty() && mesh.normals.size() != vertex_count) {
    return invalid_input(field + ".normals", label + " has " + std::to_string(mesh.normals.size()) +
                                                 " normals for " + std::to_string(vertex_count) +
                                                 " vertices; give one normal per vertex or none.");
  }
  if (!mesh.uvs.empty() && mesh.uvs.size() != vertex_count) {
    return invalid_input(field + ".uvs", label + " has " + std::to_string(mesh.uvs.size()) +
                                             " UVs for " + std::to_string(vertex_count) +
                                             " vertices; give one UV per vertex or none.");
  }
  if (mesh.indices.empty()) {
    return invalid_input(field + ".indices",
                         label + " has no triangles; remove it or connect a mesh with faces.");
  }
  if (mesh.indices.size() % 3 != 0) {
    return invalid_input(field + ".indices", label + " has " + std::to_string(mesh.indices.size()) +
                                                 " indices, which is not a multiple of 3 (one "
                                                 "triple per triangle).");
  }
  for (std::size_t k = 0; k < mesh.indices.size(); ++k) {
    if (mesh.indices[k] >= vertex_count) {
      return invalid_input(field + ".indices[" + std::to_string(k) + "]",
                           label + " has index " + std::to_string(mesh.indices[k]) + " at " +
                               std::to_string(k) + " but only " + std::to_string(vertex_count) +
                               " vertices; the mesh is corrupt upstream.");
    }
  }
  for (std::size_t k = 0; k < vertex_count; ++k) {
    if (!is_finite(mesh.positions[k])) {
      return invalid_input(field + ".positions[" + std::to_string(k) + "]",
                           label + " has a position that is not a finite number at vertex " +
                               std::to_string(k) + "; check the params that shape it.");
    }
  }
  for (std::size_t k = 0; k < mesh.normals.size(); ++k) {
    const glm::vec3& n = mesh.normals[k];
    if (!is_finite(n) || (n.x == 0.0f && n.y == 0.0f && n.z == 0.0f)) {
      return invalid_input(field + ".normals[" + std::to_string(k) + "]",
                           label + " has a normal that is zero or not a finite number at vertex " +
                               std::to_string(k) + "; recompute the normals.");
    }
  }
  for (std::size_t k = 0; k < mesh.uvs.size(); ++k) {
    if (!is_finite(mesh.uvs[k])) {
      return invalid_input(field + ".uvs[" + std::to_string(k) + "]",
                           label + " has a UV that is not a finite number at vertex " +
                               std::to_string(k) + "; check the UV params.");
    }
  }
  return std::nullopt;
}

// Where one mesh's arrays sit in the single buffer. Each starts on a 4-byte boundary.
struct MeshLayout {
  std::uint64_t positions_offset = 0;
  std::uint64_t normals_offset = 0;
  std::uint64_t uvs_offset = 0;
  std::uint64_t indices_offset = 0;
  std::uint64_t indices_bytes = 0;
  bool is_short_indexed = false;
};

struct BufferPlan {
  std::vector<MeshLayout> meshes;  // one per scene mesh, in order
  std::uint64_t byte_count = 0;  // a multiple of 4
};

BufferPlan plan_buffer(const std::vector<GltfMeshRef>& meshes) {
  BufferPlan plan;
  plan.meshes.reserve(meshes.size());
  std::uint64_t offset = 0;
  for (const GltfMeshRef& entry : meshes) {
    const Mesh& mesh = *entry.mesh;
    const std::uint64_t n = mesh.positions.size();
    MeshLayout layout;
    layout.is_short_indexed = n <= kMaxShortIndexedVertexCount;
    layout.positions_offset = offset;
    offset += n * sizeof(glm::vec3);
    layout.normals_offset = offset;
    offset += mesh.normals.empty() ? 0 : n * sizeof(glm::vec3);
    layout.uvs_offset = offset;
    offset += mesh.uvs.empty() ? 0 : n * sizeof(glm::vec2);
    layout.indices_offset = offset;
    layout.indices_bytes = mesh.indices.size() * (layout.is_short_indexed ? sizeof(std::uint16_t)
                                                                          : sizeof(std::uint32_t));
    offset = align4(offset + layout.indices_bytes);
    plan.meshes.push_back(layout);
  }
  plan.byte_count = offset;
  return plan;
}

void write_normals(const std::vector<glm::vec3>& normals, std::uint8_t* out) {
  for (const glm::vec3& n : normals) {
    const glm::vec3 unit = to_unit(n);
    std::memcpy(out, &unit, sizeof(unit));
    out += sizeof(unit);
  }
}

void write_indices(const Mesh& mesh, const MeshLayout& layout, std::uint8_t* out) {
  if (!layout.is_short_indexed) {
    std::memcpy(out, mesh.indices.data(), mesh.indices.size() * sizeof(std::uint32_t));
    return;
  }
  for (const std::uint32_t index : mesh.indices) {
    const auto short_index = static_cast<std::uint16_t>(index);
    std::memcpy(out, &short_index, sizeof(short_index));
    out += sizeof(short_index);
  }
}

int add_buffer_view(tinygltf::Model& model, std::uint64_t offset, std::uint64_t length,
                    int target) {
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = static_cast<std::size_t>(offset);
  view.byteLength = static_cast<std::size_t>(length);
  view.target = target;
  model.bufferViews.push_back(std::move(view));
  return static_cast<int>(model.bufferViews.size() - 1);
}

int add_accessor(tinygltf::Model& model, int view, int component_type, int type,
                 std::size_t count) {
  tinygltf::Accessor accessor;
  accessor.bufferView = view;
  accessor.byteOffset = 0;
  accessor.componentType = component_type;
  accessor.type = type;
  accessor.count = count;
  model.accessors.push_back(std::move(accessor));
  return static_cast<int>(model.accessors.size() - 1);
}

// A POSITION accessor over `positions` (not empty) at `offset`, with the min/max glTF requires;
// a float converts to double exactly, so they are the exact extremes.
int add_positions(tinygltf::Model& model, std::uint64_t offset,
                  const std::vector<glm::vec3>& positions) {
  const std::size_t n = positions.size();
  const int view =
      add_buffer_view(model, offset, n * sizeof(glm::vec3), TINYGLTF_TARGET_ARRAY_BUFFER);
  const int accessor =
      add_accessor(model, view, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, n);
  glm::vec3 lo = positions[0];
  glm::vec3 hi = positions[0];
  for (const glm::vec3& p : positions) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  model.accessors[static_cast<std::size_t>(accessor)].minValues = {lo.x, lo.y, lo.z};
  model.accessors[static_cast<std::size_t>(accessor)].maxValues = {hi.x, hi.y, hi.z};
  return accessor;
}

// Writes the mesh's attributes and indices into the BIN chunk data at `buffer`.
void write_mesh_data(const GltfMeshRef& entry, const MeshLayout& layout, std::uint8_t* buffer) {
  const Mesh& mesh = *entry.mesh;
  const std::size_t n = mesh.positions.size();
  std::memcpy(buffer + layout.positions_offset, mesh.positions.data(), n * sizeof(glm::vec3));
  if (!mesh.normals.empty()) write_normals(mesh.normals, buffer + layout.normals_offset);
  if (!mesh.uvs.empty())
    std::memcpy(buffer + layout.uvs_offset, mesh.uvs.data(), n * sizeof(glm::vec2));
  write_indices(mesh, layout, buffer + layout.indices_offset);
}

// extras {"grotto": {"role": role, "chunk_size_cm": chunk_size}}, each key only when set (a
// role not empty, a chunk size > 0); no extras when neither is.
tinygltf::Value grotto_extras(const std::string& role, double chunk_size) {
  tinygltf::Value::Object grotto;
  if (chunk_size > 0.0) grotto["chunk_size_cm"] = tinygltf::Value(chunk_size);
  if (!role.empty()) grotto["role"] = tinygltf::Value(role);
  if (grotto.empty()) return {};
  return tinygltf::Value(tinygltf::Value::Object{{"grotto", tinygltf::Value(std::move(grotto))}});
}

// Adds the mesh's buffer views, accessors and mesh to the model (no data), and a root node at
// the origin when `has_node`.
void add_mesh(tinygltf::Model& model, const GltfMeshRef& entry, const MeshLayout& layout,
              bool has_node) {
  const Mesh& mesh = *entry.mesh;
  const std::size_t n = mesh.positions.size();
  tinygltf::Primitive primitive;
  primitive.mode = TINYGLTF_MODE_TRIANGLES;
  primitive.material = 0;

  primitive.attributes["POSITION"] = add_positions(model, layout.positions_offset, mesh.positions);

  if (!mesh.normals.empty()) {
    const int view = add_buffer_view(model, layout.normals_offset, n * sizeof(glm::vec3),
                                     TINYGLTF_TARGET_ARRAY_BUFFER);
    primitive.attributes["NORMAL"] =
        add_accessor(model, view, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, n);
  }
  if (!mesh.uvs.empty()) {
    const int view = add_buffer_view(model, layout.uvs_offset, n * sizeof(glm::vec2),
                                     TINYGLTF_TARGET_ARRAY_BUFFER);
    primitive.attributes["TEXCOORD_0"] =
        add_accessor(model, view, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2, n);
  }

  const int indices_view = add_buffer_view(model, layout.indices_offset, layout.indices_bytes,
                                           TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  primitive.indices = add_accessor(model, indices_view,
                                   layout.is_short_indexed ? TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT
                                                           : TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT,
                                   TINYGLTF_TYPE_SCALAR, mesh.indices.size());

  tinygltf::Value extras = grotto_extras(entry.role, 0.0);
  tinygltf::Mesh gltf_mesh;
  gltf_mesh.name = entry.name;
  gltf_mesh.extras = extras;
  gltf_mesh.primitives.push_back(std::move(primitive));
  model.meshes.push_back(std::move(gltf_mesh));
  if (!has_node) return;

  tinygltf::Node node;
  node.name = entry.name;
  node.extras = std::move(extras);
  node.mesh = static_cast<int>(model.meshes.size() - 1);
  model.nodes.push_back(std::move(node));
  model.scenes[0].nodes.push_back(static_cast<int>(model.nodes.size() - 1));
}

// The model's JSON as tinygltf writes it, with buffer 0 made the GLB-stored buffer of
// `buffer_bytes` (tinygltf only knows a buffer's length from data it holds, which it would copy
// twice more).
std::string model_json(const tinygltf::Model& model, std::uint64_t buffer_bytes,
                       const nlohmann::json& asset_extras) {
  std::ostringstream text;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&model, text, /*prettyPrint=*/false, /*writeBinary=*/false))
    return {};
  nlohmann::json doc = nlohmann::json::parse(text.str());
  doc["buffers"] = nlohmann::json::array({{{"byteLength", buffer_bytes}}});
  if (!asset_extras.is_null()) doc["asset"]["extras"] = asset_extras;
  return doc.dump();
}

std::optional<KernelError> check_instances(const Instances& in, std::size_t k) {
  const std::string field = "instances[" + std::to_string(k) + "]";
  const auto bad = [&](std::string message) {
    return invalid_input(field, "Instances input " + std::to_string(k) + " " + std::move(message));
  };
  if (in.asset_index.size() != in.transforms.size()) {
    return bad("has " + std::to_string(in.asset_index.size()) + " asset indices for " +
               std::to_string(in.transforms.size()) + " transforms; it is corrupt upstream.");
  }
  for (std::size_t a = 0; a < in.assets.size(); ++a) {
    if (!in.assets[a]) return bad("has a missing asset mesh " + std::to_string(a) + ".");
  }
  for (std::size_t i = 0; i < in.asset_index.size(); ++i) {
    if (in.asset_index[i] >= in.assets.size()) {
      return bad("places asset " + std::to_string(in.asset_index[i]) + " but has only " +
                 std::to_string(in.assets.size()) + " assets; it is corrupt upstream.");
    }
    const glm::mat4& m = in.transforms[i];
    if (!is_finite(m)) {
      return bad("has a transform that is not finite at instance " + std::to_string(i) + ".");
    }
    if (!(std::abs(glm::determinant(glm::mat3(m))) > 0.0f)) {
      return bad("has a zero-scale transform at instance " + std::to_string(i) + ".");
    }
  }
  return std::nullopt;
}

std::string asset_name(const Instances& in, std::size_t a) {
  if (a < in.asset_names.size() && !in.asset_names[a].empty() && is_valid_utf8(in.asset_names[a])) {
    return in.asset_names[a];
  }
  return "asset_" + std::to_string(a);
}

// Translation, rotation (x, y, z, w) and scale of an affine T * R * S matrix. A mirroring
// matrix gets a negative x scale.
struct Trs {
  glm::vec3 translation{0.0f};
  glm::vec4 rotation{0.0f, 0.0f, 0.0f, 1.0f};
  glm::vec3 scale{1.0f};
};
Trs decompose(const glm::mat4& m) {
  const glm::dmat4 d(m);
  glm::dvec3 columns[3] = {glm::dvec3(d[0]), glm::dvec3(d[1]), glm::dvec3(d[2])};
  glm::dvec3 scale(glm::length(columns[0]), glm::length(columns[1]), glm::length(columns[2]));
  if (glm::determinant(glm::dmat3(d)) < 0.0) scale.x = -scale.x;
  for (int c = 0; c < 3; ++c) columns[c] /= scale[c];
  const glm::dquat q =
      glm::normalize(glm::quat_cast(glm::dmat3(columns[0], columns[1], columns[2])));
  Trs out;
  out.translation = glm::vec3(d[3]);
  out.rotation = glm::vec4(glm::vec4(static_cast<float>(q.x), static_cast<float>(q.y),
                                     static_cast<float>(q.z), static_cast<float>(q.w)));
  out.scale = glm::vec3(scale);
  return out;
}

// Where the lines and the per-asset instance attributes sit in the buffer, after the meshes.
struct ExtraLayout {
  std::uint64_t line_positions = 0;
  std::uint64_t line_colors = 0;
  std::vector<std::uint64_t> trs;  // per glTF mesh: offset of T, then R and S follow
};

void add_lines(tinygltf::Model& model, const Lines& lines, const std::string& name,
               const ExtraLayout& extra) {
  const std::size_t n = lines.positions.size();
  tinygltf::Primitive primitive;
  primitive.mode = TINYGLTF_MODE_LINE;
  primitive.attributes["POSITION"] = add_positions(model, extra.line_positions, lines.positions);
  const int cv = add_buffer_view(model, extra.line_colors, n * sizeof(glm::vec3),
                                 TINYGLTF_TARGET_ARRAY_BUFFER);
  primitive.attributes["COLOR_0"] =
      add_accessor(model, cv, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, n);
  tinygltf::Mesh mesh;
  mesh.name = name;
  mesh.primitives.push_back(std::move(primitive));
  model.meshes.push_back(std::move(mesh));
  tinygltf::Node node;
  node.name = name;
  node.mesh = static_cast<int>(model.meshes.size() - 1);
  model.nodes.push_back(std::move(node));
  model.scenes[0].nodes.push_back(static_cast<int>(model.nodes.size() - 1));
}

std::optional<KernelError> check_lines(const Lines& lines) {
  if (lines.positions.empty() || lines.positions.size() % 2 != 0 ||
      lines.colors.size() != lines.positions.size()) {
    return invalid_input("lines", "The debug rays have " + std::to_string(lines.positions.size()) +
                                      " points and " + std::to_string(lines.colors.size()) +
                                      " colours; they need two points per segment and one colour "
                                      "per point.");
  }
  for (std::size_t i = 0; i < lines.positions.size(); ++i) {
    if (!is_finite(lines.positions[i]) || !is_finite(lines.colors[i])) {
      return invalid_input("lines", "The debug rays have a point that is not a finite number.");
    }
  }
  return std::nullopt;
}

// What the file holds, checked and laid out before any of it is written. Moved, never copied:
// `all` points into the chunks that scene_meshes owns.
struct WritePlan {
  nlohmann::json asset_extras;  // null: no asset.extras
  // Every glTF mesh: the scene meshes' (each whole, or its chunks), then each distinct asset.
  std::vector<GltfMeshRef> all;
  // Per scene mesh: where its glTF meshes start in `all`, and its chunks (empty: written whole).
  struct SceneMesh {
    std::size_t first = 0;
    double chunk_size = 0.0;  // cm; 0 when written whole
    std::vector<gltf::MeshChunk> chunks;  // `all` points into these meshes
  };
  std::vector<SceneMesh> scene_meshes;
  std::size_t scene_mesh_count = 0;  // glTF meshes of the scene meshes, first in `all`
  // Per Instances value, per asset: its index in `all`.
  std::vector<std::vector<std::size_t>> mesh_of_asset;
  // Per glTF mesh, the transforms of its instances in input order (GPU instancing only).
  std::vector<std::vector<const glm::mat4*>> instances_of_mesh;
  std::uint64_t instance_count = 0;
  BufferPlan buffer;
  ExtraLayout extra;
  std::uint64_t buffer_bytes = 0;  // the BIN chunk's length, a multiple of 4
};

// The checks that need no geometry layout: the scene's own fields, lines and meshes.
std::optional<KernelError> check_scene(const GltfExport& scene, nlohmann::json& extras) {
  if (scene.meshes.empty()) {
    return invalid_input("meshes", "The scene has no meshes to export; connect at least one mesh.");
  }
  if (scene.lines) {
    if (auto error = check_lines(*scene.lines)) return error;
  }
  if (!scene.asset_extras.empty()) {
    extras = nlohmann::json::parse(scene.asset_extras, nullptr, /*allow_exceptions=*/false);
    if (!extras.is_object())
      return invalid_input(
          "asset_extras",
          "asset_extras must be a JSON object such as {\"studio\": \"x\"}, or empty.");
  }
  if (!is_valid_utf8(scene.generator)) {
    return invalid_input("generator",
                         "The generator name is not valid UTF-8 text; use plain "
                         "characters.");
  }
  if (!(scene.chunk_size >= 0.0) || !std::isfinite(scene.chunk_size)) {
    return invalid_input("chunk_size", "The chunk size " + graph::format_number(scene.chunk_size) +
                                           " cm is not a size; give a positive size in cm, or 0 "
                                           "for automatic.");
  }
  for (std::size_t i = 0; i < scene.meshes.size(); ++i) {
    if (auto error = check_entry(scene.meshes[i], i)) return error;
  }
  return std::nullopt;
}

// Adds the scene meshes to plan.all, each whole or as its chunks (GltfExport::chunk_size).
std::optional<KernelError> collect_scene_meshes(const GltfExport& scene, WritePlan& plan) {
  plan.scene_meshes.resize(scene.meshes.size());
  for (std::size_t i = 0; i < scene.meshes.size(); ++i) {
    const GltfMeshRef& entry = scene.meshes[i];
    WritePlan::SceneMesh& out = plan.scene_meshes[i];
    out.first = plan.all.size();
    const double size = gltf::resolve_chunk_size(*entry.mesh, scene.chunk_size);
    if (size > 0.0) {
      auto chunks = gltf::split_into_chunks(*entry.mesh, size);
      if (!chunks.ok()) return chunks.error();
      out.chunks = std::move(chunks).value();
    }
    if (out.chunks.empty()) {  // not chunked, or a mesh without triangles
      plan.all.push_back(entry);
      continue;
    }
    out.chunk_size = size;
    for (const gltf::MeshChunk& chunk : out.chunks) {
      plan.all.push_back({entry.name, &chunk.mesh, entry.role});
    }
  }
  plan.scene_mesh_count = plan.all.size();
  return std::nullopt;
}

// Adds each distinct asset of the instances to plan.all once, checked.
std::optional<KernelError> collect_assets(const GltfExport& scene, WritePlan& plan) {
  plan.mesh_of_asset.resize(scene.instances.size());
  for (std::size_t k = 0; k < scene.instances.size(); ++k) {
    const Instances& in = *scene.instances[k];
    if (auto error = check_instances(in, k)) return error;
    plan.instance_count += in.transforms.size();
    for (std::size_t a = 0; a < in.assets.size(); ++a) {
      std::size_t m = plan.scene_mesh_count;
      while (m < plan.all.size() && plan.all[m].mesh != in.assets[a].get()) ++m;
      if (m == plan.all.size()) {
        plan.all.push_back({asset_name(in, a), in.assets[a].get(), ""});
        if (auto error = check_entry(plan.all.back(), m)) {
          error->field = "instances[" + std::to_string(k) + "]";
          return error;
        }
      }
      plan.mesh_of_asset[k].push_back(m);
    }
  }
  plan.instances_of_mesh.resize(plan.all.size());
  for (std::size_t k = 0; k < scene.instances.size() && scene.use_gpu_instancing; ++k) {
    const Instances& in = *scene.instances[k];
    for (std::size_t i = 0; i < in.transforms.size(); ++i) {
      plan.instances_of_mesh[plan.mesh_of_asset[k][in.asset_index[i]]].push_back(&in.transforms[i]);
    }
  }
  return std::nullopt;
}

// Lays out the BIN chunk (meshes, then lines, then instance attributes) and refuses a scene
// whose geometry and JSON would not fit in one .glb.
std::optional<KernelError> lay_out_buffer(const GltfExport& scene, WritePlan& plan) {
  plan.buffer = plan_buffer(plan.all);
  std::uint64_t buffer_bytes = plan.buffer.byte_count;
  if (scene.lines) {
    plan.extra.line_positions = buffer_bytes;
    plan.extra.line_colors = buffer_bytes + scene.lines->positions.size() * sizeof(glm::vec3);
    buffer_bytes = plan.extra.line_colors + scene.lines->colors.size() * sizeof(glm::vec3);
  }
  plan.extra.trs.assign(plan.all.size(), 0);
  for (std::size_t m = 0; m < plan.all.size(); ++m) {
    plan.extra.trs[m] = buffer_bytes;
    buffer_bytes += plan.instances_of_mesh[m].size() * (sizeof(glm::vec3) * 2 + sizeof(glm::vec4));
  }
  plan.buffer_bytes = buffer_bytes;
  std::uint64_t json_bytes = kJsonReserveBytes + scene.generator.size() * kJsonBytesPerNameByte +
                             plan.instance_count * kJsonBytesPerInstance;
  for (const GltfMeshRef& entry : plan.all) {
    json_bytes += kJsonBytesPerMesh + entry.name.size() * kJsonBytesPerNameByte;
  }
  for (const Instances* in : scene.instances) {
    for (std::size_t i = 0; i < in->asset_index.size(); ++i) {
      json_bytes += asset_name(*in, in->asset_index[i]).size() * kJsonBytesPerNameByte;
    }
  }
  if (buffer_bytes + json_bytes > kMaxGlbBytes) {
    return too_large("meshes", "The scene needs " + std::to_string(buffer_bytes >> 20) +
                                   " MiB of geometry but a .glb holds at most 4 GiB; export "
                                   "fewer or smaller meshes.");
  }
  return std::nullopt;
}

KernelResult<WritePlan> plan_write(const GltfExport& scene) {
  WritePlan plan;
  if (auto error = check_scene(scene, plan.asset_extras)) return std::move(*error);
  if (auto error = collect_scene_meshes(scene, plan)) return std::move(*error);
  if (auto error = collect_assets(scene, plan)) return std::move(*error);
  if (auto error = lay_out_buffer(scene, plan)) return std::move(*error);
  return plan;
}

void add_material(tinygltf::Model& model) {
  tinygltf::Material material;
  material.name = kRockMaterialName;
  material.pbrMetallicRoughness.baseColorFactor.assign(kRockBaseColor.begin(),
                                                       kRockBaseColor.end());
  material.pbrMetallicRoughness.metallicFactor = kRockMetallic;
  material.pbrMetallicRoughness.roughnessFactor = kRockRoughness;
  model.materials.push_back(std::move(material));
}

// Per Instances value k, a root node "instances_<k>" with one child per instance.
void add_instance_nodes(tinygltf::Model& model, const GltfExport& scene, const WritePlan& plan) {
  for (std::size_t k = 0; k < scene.instances.size(); ++k) {
    const Instances& in = *scene.instances[k];
    tinygltf::Node parent;
    parent.name = "instances_" + std::to_string(k);
    for (std::size_t i = 0; i < in.transforms.size(); ++i) {
      tinygltf::Node node;
      node.name = asset_name(in, in.asset_index[i]) + "." + std::to_string(i);
      node.mesh = static_cast<int>(plan.mesh_of_asset[k][in.asset_index[i]]);
      const float* m = glm::value_ptr(in.transforms[i]);
      node.matrix.assign(m, m + 16);
      model.nodes.push_back(std::move(node));
      parent.children.push_back(static_cast<int>(model.nodes.size() - 1));
    }
    model.nodes.push_back(std::move(parent));
    model.scenes[0].nodes.push_back(static_cast<int>(model.nodes.size() - 1));
  }
}

// Per instanced glTF mesh, a root node "<mesh>.instances" with EXT_mesh_gpu_instancing.
void add_gpu_instancing_nodes(tinygltf::Model& model, const WritePlan& plan) {
  for (std::size_t m = 0; m < plan.all.size(); ++m) {
    const std::size_t count = plan.instances_of_mesh[m].size();
    if (count == 0) continue;
    const std::uint64_t t = plan.extra.trs[m];
    const std::uint64_t r = t + count * sizeof(glm::vec3);
    const std::uint64_t s = r + count * sizeof(glm::vec4);
    tinygltf::Value::Object attributes;
    attributes["TRANSLATION"] =
        tinygltf::Value(add_accessor(model, add_buffer_view(model, t, count * sizeof(glm::vec3), 0),
                                     TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, count));
    attributes["ROTATION"] =
        tinygltf::Value(add_accessor(model, add_buffer_view(model, r, count * sizeof(glm::vec4), 0),
                                     TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4, count));
    attributes["SCALE"] =
        tinygltf::Value(add_accessor(model, add_buffer_view(model, s, count * sizeof(glm::vec3), 0),
                                     TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, count));
    tinygltf::Value::Object extension;
    extension["attributes"] = tinygltf::Value(std::move(attributes));
    tinygltf::Node node;
    node.name = plan.all[m].name + ".instances";
    node.mesh = static_cast<int>(m);
    node.extensions[kGpuInstancing] = tinygltf::Value(std::move(extension));
    model.nodes.push_back(std::move(node));
    model.scenes[0].nodes.push_back(static_cast<int>(model.nodes.size() - 1));
  }
}

// A scene mesh: its glTF mesh and a root node at the origin, or, chunked, a root node with one
// child per chunk that places the chunk's mesh at the chunk's origin.
void add_scene_mesh(tinygltf::Model& model, const GltfMeshRef& entry,
                    const WritePlan::SceneMesh& meshes, const WritePlan& plan) {
  if (meshes.chunks.empty()) {
    add_mesh(model, entry, plan.buffer.meshes[meshes.first], /*has_node=*/true);
    return;
  }
  tinygltf::Node parent;
  parent.name = entry.name;
  parent.extras = grotto_extras(entry.role, meshes.chunk_size);
  for (std::size_t c = 0; c < meshes.chunks.size(); ++c) {
    const gltf::MeshChunk& chunk = meshes.chunks[c];
    add_mesh(model, plan.all[meshes.first + c], plan.buffer.meshes[meshes.first + c],
             /*has_node=*/false);
    tinygltf::Node node;
    node.name = entry.name + ".chunk_" + std::to_string(chunk.cell[0]) + "_" +
                std::to_string(chunk.cell[1]) + "_" + std::to_string(chunk.cell[2]);
    node.mesh = static_cast<int>(model.meshes.size() - 1);
    node.translation = {chunk.origin.x, chunk.origin.y, chunk.origin.z};
    model.nodes.push_back(std::move(node));
    parent.children.push_back(static_cast<int>(model.nodes.size() - 1));
  }
  model.nodes.push_back(std::move(parent));
  model.scenes[0].nodes.push_back(static_cast<int>(model.nodes.size() - 1));
}

// The model's JSON: the material, every mesh, the scene meshes' nodes, then instances and lines.
std::string build_json(const GltfExport& scene, const WritePlan& plan) {
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = scene.generator;
  model.buffers.emplace_back();  // its data goes straight into the BIN chunk
  model.scenes.emplace_back();
  model.defaultScene = 0;
  add_material(model);
  for (std::size_t i = 0; i < scene.meshes.size(); ++i) {
    add_scene_mesh(model, scene.meshes[i], plan.scene_meshes[i], plan);
  }
  for (std::size_t i = plan.scene_mesh_count; i < plan.all.size(); ++i) {
    add_mesh(model, plan.all[i], plan.buffer.meshes[i], /*has_node=*/false);
  }
  if (scene.use_gpu_instancing) {
    add_gpu_instancing_nodes(model, plan);
    if (plan.instance_count > 0) model.extensionsUsed.push_back(kGpuInstancing);
  } else {
    add_instance_nodes(model, scene, plan);
  }
  if (scene.lines) add_lines(model, *scene.lines, scene.lines_name, plan.extra);
  return model_json(model, plan.buffer_bytes, plan.asset_extras);
}

void write_bin(const GltfExport& scene, const WritePlan& plan, std::uint8_t* bin) {
  for (std::size_t i = 0; i < plan.all.size(); ++i) {
    write_mesh_data(plan.all[i], plan.buffer.meshes[i], bin);
  }
  if (scene.lines) {
    const std::size_t n = scene.lines->positions.size();
    std::memcpy(bin + plan.extra.line_positions, scene.lines->positions.data(),
                n * sizeof(glm::vec3));
    std::memcpy(bin + plan.extra.line_colors, scene.lines->colors.data(), n * sizeof(glm::vec3));
  }
  for (std::size_t m = 0; m < plan.all.size(); ++m) {
    const std::vector<const glm::mat4*>& list = plan.instances_of_mesh[m];
    std::uint8_t* t = bin + plan.extra.trs[m];
    std::uint8_t* r = t + list.size() * sizeof(glm::vec3);
    std::uint8_t* s = r + list.size() * sizeof(glm::vec4);
    for (std::size_t i = 0; i < list.size(); ++i) {
      const Trs trs = decompose(*list[i]);
      std::memcpy(t + i * sizeof(glm::vec3), &trs.translation, sizeof(glm::vec3));
      std::memcpy(r + i * sizeof(glm::vec4), &trs.rotation, sizeof(glm::vec4));
      std::memcpy(s + i * sizeof(glm::vec3), &trs.scale, sizeof(glm::vec3));
    }
  }
}

KernelResult<GlbDocument> encode_checked(const GltfExport& scene) {
  auto plan = plan_write(scene);
  if (!plan.ok()) return plan.error();
  std::string json = build_json(scene, plan.value());
  if (json.empty())
    return KernelError{KernelErrc::kFailed, "", "Writing the .glb failed inside tinygltf."};
  gltf::GlbFrame frame =
      gltf::frame_glb(std::move(json), static_cast<std::size_t>(plan.value().buffer_bytes));
  write_bin(scene, plan.value(), frame.bytes.data() + frame.bin_offset);
  if (auto layout = gltf::read_glb_layout(frame.bytes); !layout.ok()) {
    return KernelError{
        KernelErrc::kFailed, "",
        "tinygltf wrote a malformed .glb (" + layout.error().message + ") Report this bug."};
  }
  return GlbDocument{std::move(frame.bytes)};
}

}  // namespace

KernelResult<GlbDocument> encode_glb(const GltfScene& scene) {
  GltfExport refs;
  refs.generator = scene.generator;
  for (const GltfMeshEntry& entry : scene.meshes)
    refs.meshes.push_back({entry.name, &entry.mesh, ""});
  return encode_glb(refs);
}

KernelResult<GlbDocument> encode_glb(const GltfExport& scene) {
  try {
    return encode_checked(scene);
  } catch (const std::exception& e) {
    return KernelError{KernelErrc::kFailed, "",
                       std::string("Writing the .glb failed: ") + e.what()};
  }
}

}  // namespace grotto::kernels
