// glTF 2.0 binary (.glb) encoding and decoding, with tinygltf (this is the only file that sees it).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "nodes/kernels/result.hpp"
#include "nodes/kernels/types.hpp"

namespace grotto::kernels {

struct GltfMeshEntry {
  std::string name;  // glTF mesh and node name
  Mesh mesh;         // positions required; normals and uvs written when present
};

struct GltfScene {
  std::vector<GltfMeshEntry> meshes;  // one glTF node per entry, in order, at the origin
  std::string generator = "Grotto";   // asset.generator
};

// What encode_glb writes, borrowing the meshes so nothing is copied before encoding.
struct GltfMeshRef {
  std::string name;            // glTF mesh and node name
  const Mesh* mesh = nullptr;  // not null; must outlive the call
};
struct GltfExport {
  std::vector<GltfMeshRef> meshes;   // one glTF node per entry, in order, at the origin
  std::string generator = "Grotto";  // asset.generator
};

// Encodes a valid glTF 2.0 .glb (Khronos spec): one buffer, tightly packed accessors with
// min/max on POSITION, 4-byte aligned buffer views, UNSIGNED_INT or UNSIGNED_SHORT indices,
// a default material. Byte-for-byte deterministic for the same scene.
// Errors: kInvalidInput ("meshes") for an empty scene, mismatched attribute sizes, indices out
// of range or non-finite positions.
// tinygltf serialises the model's JSON; the geometry is written once, straight into the BIN chunk.
KernelResult<GlbDocument> encode_glb(const GltfExport& scene);
KernelResult<GlbDocument> encode_glb(const GltfScene& scene);  // same, for an owned scene

// Reads every mesh primitive of a .glb (triangles only) into plain meshes, with the node
// transforms of the default scene applied to positions and normals.
// Errors: kInvalidInput ("glb") with tinygltf's message.
KernelResult<GltfScene> decode_glb(const std::vector<std::uint8_t>& bytes);

}  // namespace grotto::kernels
