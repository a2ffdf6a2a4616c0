// glTF 2.0 binary (.glb) encoding and decoding. The only file that sees tinygltf.
//
// tinygltf 2.7 builds, writes and parses the model. On untrusted input this file checks what it
// does not: the GLB container (tinygltf's BIN chunk bound ignores the 8-byte chunk header, so a
// crafted length makes it copy bytes past the end of the input), JSON nesting depth (it converts
// `extras` to its Value type recursively, so deep nesting overflows the stack), file access (its
// default callbacks would open any path a buffer or image uri names) and every accessor's type,
// range and stride against its buffer view and buffer (it checks none of them).
#include "nodes/kernels/gltf.hpp"

#include <tiny_gltf.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <exception>
#include <initializer_list>
#include <limits>
#include <numeric>
#include <optional>
#include <ostream>
#include <span>
#include <streambuf>
#include <string_view>
#include <utility>

#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

namespace grotto::kernels {
namespace {

static_assert(std::endian::native == std::endian::little,
              "glTF buffers are little-endian and this file copies them as host numbers");

constexpr std::uint32_t kGlbMagic = 0x46546C67;  // "glTF"
constexpr std::uint32_t kGlbVersion = 2;
constexpr std::uint32_t kChunkJson = 0x4E4F534A;  // "JSON"
constexpr std::uint32_t kChunkBin = 0x004E4942;  // "BIN\0"
constexpr std::size_t kGlbHeaderBytes = 12;
constexpr std::size_t kChunkHeaderBytes = 8;
constexpr std::uint64_t kMaxGlbBytes = std::numeric_limits<std::uint32_t>::max();

// Room left for the JSON chunk when checking that the geometry fits in one .glb.
constexpr std::uint64_t kJsonReserveBytes = std::uint64_t{1} << 20;
constexpr std::uint64_t kJsonBytesPerMesh = 2048;
// An escaped name character takes at most 6 bytes, and each name is written twice (mesh, node).
constexpr std::uint64_t kJsonBytesPerNameByte = 12;
// An instance node: a name, a mesh index and 16 matrix numbers of up to ~25 characters each.
constexpr std::uint64_t kJsonBytesPerInstance = 640;
constexpr const char* kGpuInstancing = "EXT_mesh_gpu_instancing";

// The glTF schema nests about 6 levels; the rest is headroom for `extras`.
constexpr int kMaxJsonDepth = 64;
// Instancing lets a small file name a huge output; refuse past this many decoded bytes.
constexpr std::uint64_t kMaxDecodedBytes = std::uint64_t{1} << 31;

// Vertex counts up to this use 16-bit indices. The largest index is then 65534: glTF reserves
// the maximum value of the index type (primitive restart).
constexpr std::size_t kMaxShortIndexedVertexCount = 65535;
// A normal whose length is this close to 1 is unit up to float rounding: keep its bits.
constexpr double kUnitLengthTolerance = 1e-6;

// Linear-space PBR factors for the one default material: a matte, neutral grey-brown rock.
constexpr std::array<double, 4> kRockBaseColor = {0.40, 0.37, 0.33, 1.0};
constexpr double kRockMetallic = 0.0;
constexpr double kRockRoughness = 0.9;
constexpr const char* kRockMaterialName = "Grotto rock";

std::uint32_t read_u32(const std::uint8_t* p) {
  std::uint32_t value = 0;
  std::memcpy(&value, p, sizeof(value));
  return value;
}

std::uint64_t align4(std::uint64_t n) { return (n + 3) & ~std::uint64_t{3}; }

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

bool is_finite(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
bool is_finite(const glm::vec2& v) { return std::isfinite(v.x) && std::isfinite(v.y); }

// `n` scaled to unit length, or `n` itself when it is unit up to float rounding, so that its
// bits survive a round trip. Zero stays zero.
glm::vec3 to_unit(const glm::vec3& n) {
  const glm::dvec3 d(n);
  const double length = glm::length(d);
  if (std::abs(length - 1.0) <= kUnitLengthTolerance || length == 0.0) return n;
  return glm::vec3(d / length);
}

// ---------------------------------------------------------------------------------------------
// GLB container

struct GlbLayout {
  std::size_t json_offset = 0;  // byte offset of the JSON text in the file
  std::size_t json_size = 0;  // bytes of JSON text, trailing padding included
};

// Checks the 12-byte header and that every chunk lies inside the declared length, before
// tinygltf reads any of it.
KernelResult<GlbLayout> read_glb_layout(std::span<const std::uint8_t> bytes) {
  const auto bad = [](std::string message) { return invalid_input("glb", std::move(message)); };
  GlbLayout layout;
  if (bytes.size() < kGlbHeaderBytes || read_u32(bytes.data()) != kGlbMagic) {
    return bad(
        "The file is not a glTF binary (.glb): it does not start with the \"glTF\" header; "
        "pick a .glb file.");
  }
  const std::uint32_t version = read_u32(bytes.data() + 4);
  if (version != kGlbVersion) {
    return bad("The .glb is container version " + std::to_string(version) +
               "; only glTF 2.0 (version 2) can be read, so re-export it as glTF 2.0.");
  }
  const std::uint64_t length = read_u32(bytes.data() + 8);
  if (length > bytes.size()) {
    return bad("The .glb is truncated: its header declares " + std::to_string(length) +
               " bytes but only " + std::to_string(bytes.size()) +
               " are there; copy or export it again.");
  }
  if (length < bytes.size()) {
    return bad("The .glb has " + std::to_string(bytes.size() - length) +
               " unexpected bytes after the end its header declares (" + std::to_string(length) +
               " bytes); the file is damaged, export it again.");
  }
  std::size_t offset = kGlbHeaderBytes;
  int chunk_index = 0;
  for (; offset < length; ++chunk_index) {
    const std::string chunk = "chunk " + std::to_string(chunk_index);
    if (length - offset < kChunkHeaderBytes) {
      return bad("The .glb is damaged: the header of " + chunk + " is cut off; export it again.");
    }
    const std::uint64_t chunk_length = read_u32(bytes.data() + offset);
    const std::uint32_t chunk_type = read_u32(bytes.data() + offset + 4);
    if (chunk_length > length - offset - kChunkHeaderBytes) {
      return bad("The .glb is damaged: " + chunk + " declares " + std::to_string(chunk_length) +
                 " bytes, past the end of the file; export it again.");
    }
    if (chunk_length % 4 != 0) {
      return bad("The .glb is damaged: " + chunk + " is " + std::to_string(chunk_length) +
                 " bytes long, but glTF chunks are padded to a multiple of 4; export it again.");
    }
    if (chunk_index == 0) {
      if (chunk_type != kChunkJson || chunk_length == 0) {
        return bad(
            "The .glb is damaged: its first chunk is not the JSON description; export it "
            "again.");
      }
      layout.json_offset = offset + kChunkHeaderBytes;
      layout.json_size = static_cast<std::size_t>(chunk_length);
    } else if (chunk_index == 1 && chunk_type != kChunkBin) {
      return bad(
          "The .glb has an unknown chunk where its binary (BIN) chunk belongs; re-export it "
          "without extensions.");
    }
    offset += kChunkHeaderBytes + static_cast<std::size_t>(chunk_length);
  }
  if (chunk_index == 0) {
    return bad("The .glb is damaged: it has no JSON chunk; export it again.");
  }
  return layout;
}

// Deepest nesting of arrays and objects in JSON text; strings are skipped. Malformed JSON is
// left for the parser to report.
bool json_depth_within(std::span<const std::uint8_t> text, int max_depth) {
  int depth = 0;
  bool is_in_string = false;
  bool is_escaped = false;
  for (const std::uint8_t c : text) {
    if (is_in_string) {
      if (is_escaped) {
        is_escaped = false;
      } else if (c == '\\') {
        is_escaped = true;
      } else if (c == '"') {
        is_in_string = false;
      }
    } else if (c == '"') {
      is_in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > max_depth) return false;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return true;
}

// ---------------------------------------------------------------------------------------------
// Encoding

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

// Writes the mesh's attributes and indices into the BIN chunk data at `buffer`.
void write_mesh_data(const GltfMeshRef& entry, const MeshLayout& layout, std::uint8_t* buffer) {
  const Mesh& mesh = *entry.mesh;
  const std::size_t n = mesh.positions.size();
  std::memcpy(buffer + layout.positions_offset, mesh.positions.data(), n * sizeof(glm::vec3));
  if (!mesh.normals.empty()) write_normals(mesh.normals, buffer + layout.normals_offset);
  if (!mesh.uvs.empty()) std::memcpy(buffer + layout.uvs_offset, mesh.uvs.data(), n * sizeof(glm::vec2));
  write_indices(mesh, layout, buffer + layout.indices_offset);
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

  const int positions_view = add_buffer_view(model, layout.positions_offset, n * sizeof(glm::vec3),
                                             TINYGLTF_TARGET_ARRAY_BUFFER);
  const int positions =
      add_accessor(model, positions_view, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, n);
  // glTF requires POSITION min/max; a float converts to double exactly, so they are exact.
  glm::vec3 lo = mesh.positions[0];
  glm::vec3 hi = mesh.positions[0];
  for (const glm::vec3& p : mesh.positions) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  model.accessors[static_cast<std::size_t>(positions)].minValues = {lo.x, lo.y, lo.z};
  model.accessors[static_cast<std::size_t>(positions)].maxValues = {hi.x, hi.y, hi.z};
  primitive.attributes["POSITION"] = positions;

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

  tinygltf::Value extras;
  if (!entry.role.empty()) {
    tinygltf::Value::Object role{{"role", tinygltf::Value(entry.role)}};
    extras = tinygltf::Value(tinygltf::Value::Object{{"grotto", tinygltf::Value(std::move(role))}});
  }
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

void put_u32(std::uint8_t* out, std::uint32_t v) { std::memcpy(out, &v, sizeof v); }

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
    for (int c = 0; c < 4; ++c) {
      for (int r = 0; r < 4; ++r) {
        if (!std::isfinite(m[c][r])) {
          return bad("has a transform that is not finite at instance " + std::to_string(i) + ".");
        }
      }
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
  const glm::dquat q = glm::normalize(glm::quat_cast(glm::dmat3(columns[0], columns[1], columns[2])));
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
  const int pv = add_buffer_view(model, extra.line_positions, n * sizeof(glm::vec3),
                                 TINYGLTF_TARGET_ARRAY_BUFFER);
  const int positions =
      add_accessor(model, pv, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, n);
  glm::vec3 lo = lines.positions[0], hi = lines.positions[0];
  for (const glm::vec3& p : lines.positions) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  model.accessors[static_cast<std::size_t>(positions)].minValues = {lo.x, lo.y, lo.z};
  model.accessors[static_cast<std::size_t>(positions)].maxValues = {hi.x, hi.y, hi.z};
  primitive.attributes["POSITION"] = positions;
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

KernelResult<GlbDocument> encode_checked(const GltfExport& scene) {
  if (scene.meshes.empty()) {
    return invalid_input("meshes", "The scene has no meshes to export; connect at least one mesh.");
  }
  if (scene.lines) {
    if (auto error = check_lines(*scene.lines)) return std::move(*error);
  }
  nlohmann::json extras;  // null: no asset.extras
  if (!scene.asset_extras.empty()) {
    extras = nlohmann::json::parse(scene.asset_extras, nullptr, /*allow_exceptions=*/false);
    if (!extras.is_object())
      return invalid_input("asset_extras",
                           "asset_extras must be a JSON object such as {\"studio\": \"x\"}, or empty.");
  }
  if (!is_valid_utf8(scene.generator)) {
    return invalid_input("generator",
                         "The generator name is not valid UTF-8 text; use plain "
                         "characters.");
  }
  for (std::size_t i = 0; i < scene.meshes.size(); ++i) {
    if (auto error = check_entry(scene.meshes[i], i)) return std::move(*error);
  }

  // Every glTF mesh: the scene's meshes, then each distinct asset once.
  std::vector<GltfMeshRef> all = scene.meshes;
  std::vector<std::vector<std::size_t>> mesh_of_asset(scene.instances.size());
  std::uint64_t instance_count = 0;
  for (std::size_t k = 0; k < scene.instances.size(); ++k) {
    const Instances& in = *scene.instances[k];
    if (auto error = check_instances(in, k)) return std::move(*error);
    instance_count += in.transforms.size();
    for (std::size_t a = 0; a < in.assets.size(); ++a) {
      std::size_t m = scene.meshes.size();
      while (m < all.size() && all[m].mesh != in.assets[a].get()) ++m;
      if (m == all.size()) {
        all.push_back({asset_name(in, a), in.assets[a].get(), ""});
        if (auto error = check_entry(all.back(), m)) {
          error->field = "instances[" + std::to_string(k) + "]";
          return std::move(*error);
        }
      }
      mesh_of_asset[k].push_back(m);
    }
  }
  // Per glTF mesh, the transforms of its instances in input order (GPU instancing only).
  std::vector<std::vector<const glm::mat4*>> instances_of_mesh(all.size());
  for (std::size_t k = 0; k < scene.instances.size() && scene.use_gpu_instancing; ++k) {
    const Instances& in = *scene.instances[k];
    for (std::size_t i = 0; i < in.transforms.size(); ++i) {
      instances_of_mesh[mesh_of_asset[k][in.asset_index[i]]].push_back(&in.transforms[i]);
    }
  }

  const BufferPlan plan = plan_buffer(all);
  ExtraLayout extra;
  std::uint64_t buffer_bytes = plan.byte_count;
  if (scene.lines) {
    extra.line_positions = buffer_bytes;
    extra.line_colors = buffer_bytes + scene.lines->positions.size() * sizeof(glm::vec3);
    buffer_bytes = extra.line_colors + scene.lines->colors.size() * sizeof(glm::vec3);
  }
  extra.trs.assign(all.size(), 0);
  for (std::size_t m = 0; m < all.size(); ++m) {
    extra.trs[m] = buffer_bytes;
    buffer_bytes += instances_of_mesh[m].size() * (sizeof(glm::vec3) * 2 + sizeof(glm::vec4));
  }
  std::uint64_t json_bytes = kJsonReserveBytes + scene.generator.size() * kJsonBytesPerNameByte +
                             instance_count * kJsonBytesPerInstance;
  for (const GltfMeshRef& entry : all) {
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

  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = scene.generator;
  model.buffers.emplace_back();  // its data goes straight into the BIN chunk below
  model.scenes.emplace_back();
  model.defaultScene = 0;

  tinygltf::Material material;
  material.name = kRockMaterialName;
  material.pbrMetallicRoughness.baseColorFactor.assign(kRockBaseColor.begin(),
                                                       kRockBaseColor.end());
  material.pbrMetallicRoughness.metallicFactor = kRockMetallic;
  material.pbrMetallicRoughness.roughnessFactor = kRockRoughness;
  model.materials.push_back(std::move(material));

  for (std::size_t i = 0; i < all.size(); ++i) {
    add_mesh(model, all[i], plan.meshes[i], i < scene.meshes.size());
  }
  for (std::size_t k = 0; k < scene.instances.size() && !scene.use_gpu_instancing; ++k) {
    const Instances& in = *scene.instances[k];
    tinygltf::Node parent;
    parent.name = "instances_" + std::to_string(k);
    for (std::size_t i = 0; i < in.transforms.size(); ++i) {
      tinygltf::Node node;
      node.name = asset_name(in, in.asset_index[i]) + "." + std::to_string(i);
      node.mesh = static_cast<int>(mesh_of_asset[k][in.asset_index[i]]);
      const float* m = glm::value_ptr(in.transforms[i]);
      node.matrix.assign(m, m + 16);
      model.nodes.push_back(std::move(node));
      parent.children.push_back(static_cast<int>(model.nodes.size() - 1));
    }
    model.nodes.push_back(std::move(parent));
    model.scenes[0].nodes.push_back(static_cast<int>(model.nodes.size() - 1));
  }
  for (std::size_t m = 0; m < all.size(); ++m) {
    const std::size_t count = instances_of_mesh[m].size();
    if (count == 0) continue;
    const std::uint64_t t = extra.trs[m];
    const std::uint64_t r = t + count * sizeof(glm::vec3);
    const std::uint64_t s = r + count * sizeof(glm::vec4);
    tinygltf::Value::Object attributes;
    attributes["TRANSLATION"] = tinygltf::Value(add_accessor(
        model, add_buffer_view(model, t, count * sizeof(glm::vec3), 0),
        TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, count));
    attributes["ROTATION"] = tinygltf::Value(add_accessor(
        model, add_buffer_view(model, r, count * sizeof(glm::vec4), 0),
        TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4, count));
    attributes["SCALE"] = tinygltf::Value(add_accessor(
        model, add_buffer_view(model, s, count * sizeof(glm::vec3), 0),
        TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, count));
    tinygltf::Value::Object extension;
    extension["attributes"] = tinygltf::Value(std::move(attributes));
    tinygltf::Node node;
    node.name = all[m].name + ".instances";
    node.mesh = static_cast<int>(m);
    node.extensions[kGpuInstancing] = tinygltf::Value(std::move(extension));
    model.nodes.push_back(std::move(node));
    model.scenes[0].nodes.push_back(static_cast<int>(model.nodes.size() - 1));
  }
  if (scene.use_gpu_instancing && instance_count > 0) model.extensionsUsed.push_back(kGpuInstancing);
  if (scene.lines) add_lines(model, *scene.lines, scene.lines_name, extra);

  std::string json = model_json(model, buffer_bytes, extras);
  if (json.empty())
    return KernelError{KernelErrc::kFailed, "", "Writing the .glb failed inside tinygltf."};
  json.resize(align4(json.size()), ' ');  // the JSON chunk is padded with spaces

  GlbDocument document;
  const std::size_t bin_bytes = static_cast<std::size_t>(buffer_bytes);
  const std::size_t total = kGlbHeaderBytes + kChunkHeaderBytes + json.size() + kChunkHeaderBytes +
                            bin_bytes;
  document.bytes.resize(total);  // zeroed, so the BIN chunk's alignment padding is zeros
  std::uint8_t* out = document.bytes.data();
  put_u32(out, kGlbMagic);
  put_u32(out + 4, kGlbVersion);
  put_u32(out + 8, static_cast<std::uint32_t>(total));
  out += kGlbHeaderBytes;
  put_u32(out, static_cast<std::uint32_t>(json.size()));
  put_u32(out + 4, kChunkJson);
  std::memcpy(out + kChunkHeaderBytes, json.data(), json.size());
  out += kChunkHeaderBytes + json.size();
  put_u32(out, static_cast<std::uint32_t>(bin_bytes));
  put_u32(out + 4, kChunkBin);
  std::uint8_t* bin = out + kChunkHeaderBytes;
  for (std::size_t i = 0; i < all.size(); ++i) write_mesh_data(all[i], plan.meshes[i], bin);
  if (scene.lines) {
    const std::size_t n = scene.lines->positions.size();
    std::memcpy(bin + extra.line_positions, scene.lines->positions.data(), n * sizeof(glm::vec3));
    std::memcpy(bin + extra.line_colors, scene.lines->colors.data(), n * sizeof(glm::vec3));
  }
  for (std::size_t m = 0; m < all.size(); ++m) {
    const std::vector<const glm::mat4*>& list = instances_of_mesh[m];
    std::uint8_t* t = bin + extra.trs[m];
    std::uint8_t* r = t + list.size() * sizeof(glm::vec3);
    std::uint8_t* s = r + list.size() * sizeof(glm::vec4);
    for (std::size_t i = 0; i < list.size(); ++i) {
      const Trs trs = decompose(*list[i]);
      std::memcpy(t + i * sizeof(glm::vec3), &trs.translation, sizeof(glm::vec3));
      std::memcpy(r + i * sizeof(glm::vec4), &trs.rotation, sizeof(glm::vec4));
      std::memcpy(s + i * sizeof(glm::vec3), &trs.scale, sizeof(glm::vec3));
    }
  }
  if (auto layout = read_glb_layout(document.bytes); !layout.ok()) {
    return KernelError{
        KernelErrc::kFailed, "",
        "tinygltf wrote a malformed .glb (" + layout.error().message + ") Report this bug."};
  }
  return document;
}

// ---------------------------------------------------------------------------------------------
// Decoding

KernelError damaged(const std::string& detail) {
  return invalid_input("glb", "The .glb is damaged: " + detail + "; export it again.");
}

std::string component_name(int component_type) {
  static constexpr const char* kNames[] = {"signed bytes",    "unsigned bytes", "signed shorts",
                                           "unsigned shorts", "signed ints",    "unsigned ints",
                                           "floats"};
  const int k = component_type - TINYGLTF_COMPONENT_TYPE_BYTE;  // the types are 5120..5126
  if (k >= 0 && k < 7) return kNames[k];
  if (component_type == TINYGLTF_COMPONENT_TYPE_DOUBLE) return "doubles";
  return "component type " + std::to_string(component_type);
}

std::string type_name(int type) {
  if (type == TINYGLTF_TYPE_SCALAR) return "SCALAR";
  if (type >= TINYGLTF_TYPE_VEC2 && type <= TINYGLTF_TYPE_VEC4) return "VEC" + std::to_string(type);
  return "matrices";
}

std::size_t component_bytes(int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 1;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return 4;
    default:
      return 0;  // not read by this file
  }
}

// An accessor's elements, checked to lie inside its buffer: element i starts at data + i*stride.
struct ElementSpan {
  const std::uint8_t* data = nullptr;
  std::size_t count = 0;
  std::size_t stride = 0;
  int component_type = 0;
};

// `role` names the accessor in messages ("POSITION of mesh \"cave\""). The accessor must be of
// `type` with one of `component_types`.
KernelResult<ElementSpan> element_span(const tinygltf::Model& model, int index,
                                       const std::string& role, int type,
                                       std::initializer_list<int> component_types) {
  if (index < 0 || static_cast<std::size_t>(index) >= model.accessors.size()) {
    return damaged(role + " refers to accessor " + std::to_string(index) +
                   ", which does not exist");
  }
  const tinygltf::Accessor& accessor = model.accessors[static_cast<std::size_t>(index)];
  const std::string name = role + " (accessor " + std::to_string(index) + ")";
  if (accessor.sparse.isSparse || accessor.bufferView < 0) {
    return invalid_input("glb", "The .glb stores " + name +
                                    " as a sparse or implicit accessor, which Grotto cannot read; "
                                    "re-export it without sparse accessors.");
  }
  if (accessor.type != type || std::find(component_types.begin(), component_types.end(),
                                         accessor.componentType) == component_types.end()) {
    std::string wanted;
    for (const int c : component_types)
      wanted += (wanted.empty() ? "" : " or ") + component_name(c);
    return invalid_input("glb", "The .glb stores " + name + " as " + type_name(accessor.type) +
                                    " of " + component_name(accessor.componentType) +
                                    "; Grotto reads " + type_name(type) + " of " + wanted +
                                    ", so re-export it without quantization or compression.");
  }
  if (static_cast<std::size_t>(accessor.bufferView) >= model.bufferViews.size()) {
    return damaged(name + " refers to buffer view " + std::to_string(accessor.bufferView) +
                   ", which does not exist");
  }
  const tinygltf::BufferView& view =
      model.bufferViews[static_cast<std::size_t>(accessor.bufferView)];
  if (view.buffer < 0 || static_cast<std::size_t>(view.buffer) >= model.buffers.size()) {
    return damaged("buffer view " + std::to_string(accessor.bufferView) + " refers to buffer " +
                   std::to_string(view.buffer) + ", which does not exist");
  }
  const std::vector<unsigned char>& buffer =
      model.buffers[static_cast<std::size_t>(view.buffer)].data;
  if (view.byteOffset > buffer.size() || view.byteLength > buffer.size() - view.byteOffset) {
    return damaged("buffer view " + std::to_string(accessor.bufferView) + " covers bytes " +
                   std::to_string(view.byteOffset) + " to " +
                   std::to_string(view.byteOffset + view.byteLength) + " of a " +
                   std::to_string(buffer.size()) + "-byte buffer");
  }
  const std::size_t element_bytes =
      component_bytes(accessor.componentType) *
      static_cast<std::size_t>(tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(type)));
  const std::size_t stride = view.byteStride == 0 ? element_bytes : view.byteStride;
  if (stride < element_bytes) {
    return damaged("buffer view " + std::to_string(accessor.bufferView) + " has a stride of " +
                   std::to_string(stride) + " bytes, less than the " +
                   std::to_string(element_bytes) + "-byte elements of " + name);
  }
  const bool fits =
      accessor.byteOffset <= view.byteLength &&
      (accessor.count == 0 ||
       (view.byteLength - accessor.byteOffset >= element_bytes &&
        accessor.count - 1 <= (view.byteLength - accessor.byteOffset - element_bytes) / stride));
  if (!fits) {
    return damaged(name + " has " + std::to_string(accessor.count) +
                   " elements, more than its buffer view holds");
  }
  return ElementSpan{buffer.data() + view.byteOffset + accessor.byteOffset, accessor.count, stride,
                     accessor.componentType};
}

// Counts decoded bytes against kMaxDecodedBytes before each allocation.
class DecodeBudget {
 public:
  std::optional<KernelError> take(std::uint64_t bytes) {
    used_ += bytes;
    if (used_ <= kMaxDecodedBytes) return std::nullopt;
    return too_large("glb", "The .glb expands to more than " +
                                std::to_string(kMaxDecodedBytes >> 30) +
                                " GiB of geometry; import a smaller file or fewer instances.");
  }

 private:
  std::uint64_t used_ = 0;
};

// Reads a float VEC2 or VEC3 accessor into glm vectors of that size.
template <class Vec>
KernelResult<std::vector<Vec>> read_floats(const tinygltf::Model& model, int index,
                                           const std::string& role, DecodeBudget& budget) {
  static_assert(sizeof(Vec) == sizeof(float) * Vec::length(), "Vec must be packed floats");
  constexpr int kType = Vec::length() == 4   ? TINYGLTF_TYPE_VEC4
                       : Vec::length() == 3 ? TINYGLTF_TYPE_VEC3
                                            : TINYGLTF_TYPE_VEC2;
  auto span = element_span(model, index, role, kType, {TINYGLTF_COMPONENT_TYPE_FLOAT});
  if (!span.ok()) return span.error();
  const ElementSpan& s = span.value();
  if (auto error = budget.take(std::uint64_t{s.count} * sizeof(Vec))) return std::move(*error);
  std::vector<Vec> out(s.count);
  for (std::size_t i = 0; i < s.count; ++i) {
    std::memcpy(&out[i], s.data + i * s.stride, sizeof(Vec));
  }
  return out;
}

KernelResult<std::vector<std::uint32_t>> read_indices(const tinygltf::Model& model, int index,
                                                      const std::string& role,
                                                      std::size_t vertex_count,
                                                      DecodeBudget& budget) {
  auto span =
      element_span(model, index, role, TINYGLTF_TYPE_SCALAR,
                   {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                    TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT});
  if (!span.ok()) return span.error();
  const ElementSpan& s = span.value();
  if (s.count % 3 != 0) {
    return damaged(role + " has " + std::to_string(s.count) +
                   " indices, which is not a multiple of 3");
  }
  if (auto error = budget.take(std::uint64_t{s.count} * sizeof(std::uint32_t))) {
    return std::move(*error);
  }
  std::vector<std::uint32_t> out(s.count);
  for (std::size_t i = 0; i < s.count; ++i) {
    const std::uint8_t* p = s.data + i * s.stride;
    std::uint32_t value = 0;
    if (s.component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) {
      value = *p;
    } else if (s.component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) {
      std::uint16_t v16 = 0;
      std::memcpy(&v16, p, sizeof(v16));
      value = v16;
    } else {
      std::memcpy(&value, p, sizeof(value));
    }
    if (value >= vertex_count) {
      return damaged(role + " has index " + std::to_string(value) + " but only " +
                     std::to_string(vertex_count) + " vertices");
    }
    out[i] = value;
  }
  return out;
}

// The node's local transform (glTF: matrix, or T * R * S), column-major.
KernelResult<glm::dmat4> local_transform(const tinygltf::Node& node, int node_index) {
  const std::string name = "node " + std::to_string(node_index);
  if (!node.matrix.empty()) {
    if (node.matrix.size() != 16) return damaged(name + " has a matrix without 16 numbers");
    return glm::make_mat4(node.matrix.data());
  }
  glm::dmat4 m(1.0);
  if (!node.translation.empty()) {
    if (node.translation.size() != 3) return damaged(name + " has a translation without 3 numbers");
    m = glm::translate(m, glm::make_vec3(node.translation.data()));
  }
  if (!node.rotation.empty()) {
    if (node.rotation.size() != 4) return damaged(name + " has a rotation without 4 numbers");
    // glTF stores quaternions as (x, y, z, w); glm's constructor takes w first.
    glm::dquat q(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
    const double length = glm::length(q);
    if (!(length > 0.0) || !std::isfinite(length)) {
      return damaged(name + " has a zero rotation quaternion");
    }
    m = m * glm::mat4_cast(q / length);
  }
  if (!node.scale.empty()) {
    if (node.scale.size() != 3) return damaged(name + " has a scale without 3 numbers");
    m = glm::scale(m, glm::make_vec3(node.scale.data()));
  }
  return m;
}

bool is_finite(const glm::dmat4& m) {
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) {
      if (!std::isfinite(m[c][r])) return false;
    }
  }
  return true;
}

// Applies `world` to the mesh and makes its normals unit length. The identity is skipped so
// that every value (even -0) survives a round trip exactly.
std::optional<KernelError> place_mesh(const glm::dmat4& world, int node_index, Mesh& mesh) {
  if (world != glm::dmat4(1.0)) {
    const glm::dmat3 linear(world);
    const double det = glm::determinant(linear);
    if (!(std::abs(det) > 0.0) || !std::isfinite(det)) {
      return damaged("node " + std::to_string(node_index) + " has a zero or invalid scale");
    }
    for (glm::vec3& p : mesh.positions) p = glm::vec3(world * glm::dvec4(glm::dvec3(p), 1.0));
    const glm::dmat3 normal_matrix = glm::inverseTranspose(linear);
    for (glm::vec3& n : mesh.normals) n = glm::vec3(glm::normalize(normal_matrix * glm::dvec3(n)));
    // A mirroring transform turns counter-clockwise faces clockwise; swap to keep them front.
    if (det < 0.0) {
      for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        std::swap(mesh.indices[t + 1], mesh.indices[t + 2]);
      }
    }
  }
  for (glm::vec3& n : mesh.normals) n = to_unit(n);
  return std::nullopt;
}

// Vertex data a kernel can use: finite everywhere, normals of unit length.
std::optional<KernelError> check_vertices(const Mesh& mesh, const std::string& role) {
  const auto is_unit = [](const glm::vec3& n) { return is_finite(n) && glm::length(n) > 0.5f; };
  const bool ok = std::all_of(mesh.positions.begin(), mesh.positions.end(),
                              [](const glm::vec3& v) { return is_finite(v); }) &&
                  std::all_of(mesh.normals.begin(), mesh.normals.end(), is_unit) &&
                  std::all_of(mesh.uvs.begin(), mesh.uvs.end(),
                              [](const glm::vec2& v) { return is_finite(v); });
  if (ok) return std::nullopt;
  return invalid_input("glb", "The .glb has vertex data in " + role +
                                  " that is not a finite number, or a zero-length normal; fix "
                                  "the file in the program that made it.");
}

// Decodes the triangle primitives of one mesh, placed by `world`, onto `out`.
std::optional<KernelError> decode_mesh(const tinygltf::Model& model, const tinygltf::Node& node,
                                       int node_index, const glm::dmat4& world,
                                       DecodeBudget& budget, std::vector<GltfMeshEntry>& out) {
  if (static_cast<std::size_t>(node.mesh) >= model.meshes.size()) {
    return damaged("node " + std::to_string(node_index) + " refers to mesh " +
                   std::to_string(node.mesh) + ", which does not exist");
  }
  const tinygltf::Mesh& gltf_mesh = model.meshes[static_cast<std::size_t>(node.mesh)];
  const std::string mesh_name =
      "mesh " + (gltf_mesh.name.empty() ? std::to_string(node.mesh) : "\"" + gltf_mesh.name + "\"");
  for (std::size_t k = 0; k < gltf_mesh.primitives.size(); ++k) {
    const tinygltf::Primitive& primitive = gltf_mesh.primitives[k];
    if (primitive.mode != TINYGLTF_MODE_TRIANGLES) continue;  // points, lines, strips, fans
    const std::string role = mesh_name + " primitive " + std::to_string(k);
    const auto attribute = [&](const char* semantic) {
      const auto it = primitive.attributes.find(semantic);
      return it == primitive.attributes.end() ? std::optional<int>()
                                              : std::optional<int>(it->second);
    };

    GltfMeshEntry entry;
    entry.name = gltf_mesh.name.empty() ? node.name : gltf_mesh.name;
    Mesh& mesh = entry.mesh;
    const std::optional<int> position_index = attribute("POSITION");
    if (!position_index) return damaged(role + " has no POSITION attribute");
    auto positions = read_floats<glm::vec3>(model, *position_index, "POSITION of " + role, budget);
    if (!positions.ok()) return positions.error();
    mesh.positions = std::move(positions).value();
    const std::size_t vertex_count = mesh.positions.size();

    if (const std::optional<int> normal_index = attribute("NORMAL")) {
      auto normals = read_floats<glm::vec3>(model, *normal_index, "NORMAL of " + role, budget);
      if (!normals.ok()) return normals.error();
      mesh.normals = std::move(normals).value();
      if (mesh.normals.size() != vertex_count) {
        return damaged(role + " has " + std::to_string(mesh.normals.size()) + " normals for " +
                       std::to_string(vertex_count) + " vertices");
      }
    }
    if (const std::optional<int> uv_index = attribute("TEXCOORD_0")) {
      auto uvs = read_floats<glm::vec2>(model, *uv_index, "TEXCOORD_0 of " + role, budget);
      if (!uvs.ok()) return uvs.error();
      mesh.uvs = std::move(uvs).value();
      if (mesh.uvs.size() != vertex_count) {
        return damaged(role + " has " + std::to_string(mesh.uvs.size()) + " UVs for " +
                       std::to_string(vertex_count) + " vertices");
      }
    }
    if (primitive.indices >= 0) {
      auto indices =
          read_indices(model, primitive.indices, "indices of " + role, vertex_count, budget);
      if (!indices.ok()) return indices.error();
      mesh.indices = std::move(indices).value();
    } else {
      if (vertex_count % 3 != 0) {
        return damaged(role + " has no indices and " + std::to_string(vertex_count) +
                       " vertices, which is not a multiple of 3");
      }
      if (auto error = budget.take(std::uint64_t{vertex_count} * sizeof(std::uint32_t))) {
        return error;
      }
      mesh.indices.resize(vertex_count);
      std::iota(mesh.indices.begin(), mesh.indices.end(), std::uint32_t{0});
    }
    if (mesh.indices.empty()) continue;

    if (auto error = place_mesh(world, node_index, mesh)) return error;
    if (auto error = check_vertices(mesh, role)) return error;
    out.push_back(std::move(entry));
  }
  return std::nullopt;
}

// The per-instance matrices of an EXT_mesh_gpu_instancing node (T * R * S; absent attributes
// are identity), in the node's space.
KernelResult<std::vector<glm::dmat4>> instance_matrices(const tinygltf::Model& model,
                                                        const tinygltf::Value& extension,
                                                        int node_index, DecodeBudget& budget) {
  const std::string name = "node " + std::to_string(node_index) + "'s " + kGpuInstancing;
  if (!extension.IsObject() || !extension.Get("attributes").IsObject()) {
    return damaged(name + " has no attributes object");
  }
  const tinygltf::Value& attributes = extension.Get("attributes");
  const auto index_of = [&](const char* key) -> std::optional<int> {
    if (!attributes.Has(key)) return std::nullopt;
    const tinygltf::Value& v = attributes.Get(key);
    if (!v.IsInt() && !v.IsNumber()) return -1;
    return v.GetNumberAsInt();
  };
  std::vector<glm::vec3> translations, scales;
  std::vector<glm::vec4> rotations;
  std::optional<std::size_t> count;
  const auto agree = [&](std::size_t n) {
    if (count && *count != n) return false;
    count = n;
    return true;
  };
  if (auto i = index_of("TRANSLATION")) {
    auto r = read_floats<glm::vec3>(model, *i, "TRANSLATION of " + name, budget);
    if (!r.ok()) return r.error();
    translations = std::move(r).value();
    if (!agree(translations.size())) return damaged(name + " attributes differ in count");
  }
  if (auto i = index_of("ROTATION")) {
    auto r = read_floats<glm::vec4>(model, *i, "ROTATION of " + name, budget);
    if (!r.ok()) return r.error();
    rotations = std::move(r).value();
    if (!agree(rotations.size())) return damaged(name + " attributes differ in count");
  }
  if (auto i = index_of("SCALE")) {
    auto r = read_floats<glm::vec3>(model, *i, "SCALE of " + name, budget);
    if (!r.ok()) return r.error();
    scales = std::move(r).value();
    if (!agree(scales.size())) return damaged(name + " attributes differ in count");
  }
  if (!count) return damaged(name + " has no TRANSLATION, ROTATION or SCALE");
  if (auto error = budget.take(*count * sizeof(glm::dmat4))) return std::move(*error);
  std::vector<glm::dmat4> out(*count, glm::dmat4(1.0));
  for (std::size_t i = 0; i < *count; ++i) {
    glm::dmat4& m = out[i];
    if (!translations.empty()) m = glm::translate(m, glm::dvec3(translations[i]));
    if (!rotations.empty()) {
      const glm::vec4& q = rotations[i];
      const glm::dquat dq(q.w, q.x, q.y, q.z);
      const double length = glm::length(dq);
      if (!(length > 0.0) || !std::isfinite(length)) return damaged(name + " has a zero rotation");
      m = m * glm::mat4_cast(dq / length);
    }
    if (!scales.empty()) m = glm::scale(m, glm::dvec3(scales[i]));
  }
  return out;
}

// Skips image decoding: only geometry is read, and stb_image never sees untrusted bytes.
bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                const unsigned char*, int, void*) {
  return true;
}
// File callbacks that refuse everything: a .glb must not make a kernel open other files.
bool no_file_exists(const std::string&, void*) { return false; }
std::string keep_path(const std::string& path, void*) { return path; }
bool refuse_read(std::vector<unsigned char>*, std::string* err, const std::string&, void*) {
  if (err) *err = "external files are not read";
  return false;
}
bool refuse_write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err = "files are not written";
  return false;
}

std::string trim(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  std::replace(text.begin(), text.end(), '\n', ' ');
  return text;
}

KernelResult<GltfScene> decode_checked(const std::vector<std::uint8_t>& bytes) {
  if (bytes.size() > kMaxGlbBytes) {
    return invalid_input("glb", "The file is larger than 4 GiB, so it is not a valid .glb.");
  }
  auto layout = read_glb_layout(bytes);
  if (!layout.ok()) return layout.error();
  if (!json_depth_within(std::span<const std::uint8_t>(bytes).subspan(layout.value().json_offset,
                                                                      layout.value().json_size),
                         kMaxJsonDepth)) {
    return invalid_input("glb", "The .glb's JSON nests deeper than " +
                                    std::to_string(kMaxJsonDepth) +
                                    " levels, which no real glTF file needs; export it again.");
  }

  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&skip_image, nullptr);
  loader.SetFsCallbacks(
      tinygltf::FsCallbacks{&no_file_exists, &keep_path, &refuse_read, &refuse_write, nullptr});
  tinygltf::Model model;
  std::string load_error;
  std::string load_warning;
  if (!loader.LoadBinaryFromMemory(&model, &load_error, &load_warning, bytes.data(),
                                   static_cast<unsigned int>(bytes.size()))) {
    return invalid_input(
        "glb", "The .glb could not be read: " +
                   (load_error.empty() ? std::string("unknown error") : trim(load_error)) + ".");
  }
  if (!model.extensionsRequired.empty()) {
    return invalid_input("glb", "The .glb requires the glTF extension \"" +
                                    model.extensionsRequired[0] +
                                    "\", which Grotto cannot read; re-export it without it.");
  }
  if (model.scenes.empty()) {
    return invalid_input("glb",
                         "The .glb has no scene, so nothing in it is placed; export it "
                         "with a scene.");
  }
  const int scene_index = model.defaultScene < 0 ? 0 : model.defaultScene;
  if (static_cast<std::size_t>(scene_index) >= model.scenes.size()) {
    return damaged("its default scene " + std::to_string(scene_index) + " does not exist");
  }

  GltfScene scene;
  scene.generator = model.asset.generator;
  DecodeBudget budget;
  struct Pending {
    int node = -1;
    glm::dmat4 parent{1.0};
  };
  // Depth-first, parents before children, in file order; a stack, not recursion, so a deep
  // hierarchy cannot overflow the call stack.
  std::vector<Pending> pending;
  const std::vector<int>& roots = model.scenes[static_cast<std::size_t>(scene_index)].nodes;
  for (auto it = roots.rbegin(); it != roots.rend(); ++it)
    pending.push_back({*it, glm::dmat4(1.0)});
  std::vector<bool> is_visited(model.nodes.size(), false);
  while (!pending.empty()) {
    const Pending next = pending.back();
    pending.pop_back();
    if (next.node < 0 || static_cast<std::size_t>(next.node) >= model.nodes.size()) {
      return damaged("a scene or node refers to node " + std::to_string(next.node) +
                     ", which does not exist");
    }
    const auto index = static_cast<std::size_t>(next.node);
    if (is_visited[index]) {
      return damaged("node " + std::to_string(next.node) +
                     " is reached twice, but glTF nodes must form a tree");
    }
    is_visited[index] = true;
    const tinygltf::Node& node = model.nodes[index];
    auto local = local_transform(node, next.node);
    if (!local.ok()) return local.error();
    const glm::dmat4 world = next.parent * local.value();
    if (!is_finite(world)) {
      return damaged("node " + std::to_string(next.node) + " has a transform that overflows");
    }
    if (node.mesh >= 0) {
      std::vector<glm::dmat4> worlds = {world};
      const auto extension = node.extensions.find(kGpuInstancing);
      const bool is_instanced = extension != node.extensions.end();
      if (is_instanced) {
        auto locals = instance_matrices(model, extension->second, next.node, budget);
        if (!locals.ok()) return locals.error();
        worlds.clear();
        for (const glm::dmat4& m : locals.value()) worlds.push_back(world * m);
      }
      for (std::size_t i = 0; i < worlds.size(); ++i) {
        if (!is_finite(worlds[i])) {
          return damaged("node " + std::to_string(next.node) + " has a transform that overflows");
        }
        const std::size_t before = scene.meshes.size();
        if (auto error = decode_mesh(model, node, next.node, worlds[i], budget, scene.meshes)) {
          return std::move(*error);
        }
        if (scene.meshes.size() == before) continue;  // lines or points only
        scene.nodes.push_back(
            {is_instanced ? node.name + "[" + std::to_string(i) + "]" : node.name,
             model.meshes[static_cast<std::size_t>(node.mesh)].name, glm::mat4(worlds[i])});
      }
    }
    for (auto it = node.children.rbegin(); it != node.children.rend(); ++it) {
      pending.push_back({*it, world});
    }
  }
  if (scene.meshes.empty()) {
    return invalid_input("glb",
                         "The .glb has no triangle meshes in its scene; export one with "
                         "at least one triangle mesh.");
  }
  return scene;
}

}  // namespace

KernelResult<GlbDocument> encode_glb(const GltfScene& scene) {
  GltfExport refs;
  refs.generator = scene.generator;
  for (const GltfMeshEntry& entry : scene.meshes) refs.meshes.push_back({entry.name, &entry.mesh, ""});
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

KernelResult<Mesh> merge_meshes(const GltfScene& scene) {
  if (scene.meshes.empty()) return invalid_input("glb", "The .glb has no triangle meshes.");
  bool has_normals = true, has_uvs = true;
  std::uint64_t vertex_count = 0;
  for (const GltfMeshEntry& e : scene.meshes) {
    has_normals = has_normals && !e.mesh.normals.empty();
    has_uvs = has_uvs && !e.mesh.uvs.empty();
    vertex_count += e.mesh.positions.size();
  }
  if (vertex_count > std::numeric_limits<std::uint32_t>::max()) {
    return too_large("glb", "The .glb has more than 2^32 vertices; import a smaller file.");
  }
  Mesh out;
  for (const GltfMeshEntry& e : scene.meshes) {
    const auto base = static_cast<std::uint32_t>(out.positions.size());
    out.positions.insert(out.positions.end(), e.mesh.positions.begin(), e.mesh.positions.end());
    if (has_normals) out.normals.insert(out.normals.end(), e.mesh.normals.begin(), e.mesh.normals.end());
    if (has_uvs) out.uvs.insert(out.uvs.end(), e.mesh.uvs.begin(), e.mesh.uvs.end());
    for (const std::uint32_t i : e.mesh.indices) out.indices.push_back(base + i);
  }
  return out;
}

KernelResult<GltfScene> decode_glb(const std::vector<std::uint8_t>& bytes) {
  try {
    return decode_checked(bytes);
  } catch (const std::exception& e) {
    return invalid_input("glb", std::string("The .glb could not be read: ") + e.what() + ".");
  }
}

}  // namespace grotto::kernels
