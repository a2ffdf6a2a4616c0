// glTF reader: a .glb back into plain meshes (gltf.hpp). This file and writer.cpp are the only
// ones that see tinygltf.
//
// tinygltf 2.7 parses the model. On untrusted input this file checks what it does not: the GLB
// container (container.cpp, before tinygltf reads it), JSON nesting depth (it converts `extras`
// to its Value type recursively, so deep nesting overflows the stack), file access (its default
// callbacks would open any path a buffer or image uri names) and every accessor's type, range
// and stride against its buffer view and buffer (it checks none of them).
#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <initializer_list>
#include <limits>
#include <numeric>
#include <optional>
#include <span>
#include <utility>

#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

#include "nodes/kernels/gltf.hpp"
#include "nodes/kernels/gltf/common.hpp"
#include "nodes/kernels/gltf/container.hpp"
#include "nodes/kernels/math.hpp"

namespace grotto::kernels {
namespace {

using gltf::kGpuInstancing;
using gltf::kMaxGlbBytes;
using gltf::to_unit;

// The glTF schema nests about 6 levels; the rest is headroom for `extras`.
constexpr int kMaxJsonDepth = 64;
// Instancing lets a small file name a huge output; refuse past this many decoded bytes.
constexpr std::uint64_t kMaxDecodedBytes = std::uint64_t{1} << 31;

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
  auto layout = gltf::read_glb_layout(bytes);
  if (!layout.ok()) return layout.error();
  if (!gltf::json_depth_within(std::span<const std::uint8_t>(bytes).subspan(
                                   layout.value().json_offset, layout.value().json_size),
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
        scene.nodes.push_back({is_instanced ? node.name + "[" + std::to_string(i) + "]" : node.name,
                               model.meshes[static_cast<std::size_t>(node.mesh)].name,
                               glm::mat4(worlds[i])});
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
    if (has_normals)
      out.normals.insert(out.normals.end(), e.mesh.normals.begin(), e.mesh.normals.end());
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
