// glTF 2.0 binary (.glb) encoding and decoding. tinygltf is seen only by gltf/writer.cpp and
// gltf/reader.cpp; the GLB container framing is gltf/container.cpp.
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

// A node of the default scene that places a mesh, as decode_glb read it back.
struct GltfNodeEntry {
  std::string name;       // glTF node name; "name[i]" for instance i of an EXT_mesh_gpu_instancing node
  std::string mesh_name;  // the glTF mesh it places
  glm::mat4 world{1.0f};  // mesh space -> world (parents and instance TRS applied)
};

struct GltfScene {
  std::vector<GltfMeshEntry> meshes;  // encode: one root node per entry, in order (chunked when
                                      // far, as GltfExport); decode: one per placed primitive
  std::vector<GltfNodeEntry> nodes;   // decode_glb only: every node placing a mesh, in scene order
  std::string generator = "Grotto";   // asset.generator
};

// What encode_glb writes, borrowing the meshes so nothing is copied before encoding.
struct GltfMeshRef {
  std::string name;            // glTF mesh and node name
  const Mesh* mesh = nullptr;  // not null; must outlive the call
  // "" or what the mesh is for (e.g. "navmesh"): written on the mesh and its node as
  // extras {"grotto": {"role": role}}, so tools can tell it from the cave.
  std::string role;
};
struct GltfExport {
  std::vector<GltfMeshRef> meshes;   // one root glTF node per entry, in order (see chunk_size)
  // Placed assets: one glTF mesh per distinct asset (the same shared_ptr is written once), and
  // per Instances value one parent node "instances_<k>" with one child node per instance
  // ("<asset name>.<i>", its transform as a matrix). Not null; must outlive the call.
  std::vector<const Instances*> instances;
  // EXT_mesh_gpu_instancing (listed in extensionsUsed, not required): instead of one node per
  // instance, one node per asset whose TRANSLATION/ROTATION/SCALE accessors hold its instances.
  // Viewers without the extension show each asset once, at the origin.
  bool use_gpu_instancing = false;
  const Lines* lines = nullptr;        // optional: one node with a LINES primitive and COLOR_0
  std::string lines_name = "debug_rays";  // its glTF mesh and node name
  std::string generator = "Grotto";    // asset.generator
  // A JSON object written as asset.extras (grotto eval puts provenance there), or "" for none.
  std::string asset_extras;
  // Spatial chunks of the scene meshes (not assets, not lines), cm, >= 0. A chunked mesh is one
  // root node (its name) whose children "<name>.chunk_<i>_<j>_<k>" each place a mesh (also
  // named <name>) by a translation: the cells are cubes of this size along the world axes,
  // each triangle in the cell of its centroid, vertices copied where triangles of several cells
  // share them, chunks in ascending (i, j, k) order. A chunk's translation is its cell's corner
  // nearest the world origin and its positions are stored relative to it, so float32 steps by
  // about size * 2^-23 cm or less anywhere; for a power-of-two size (the automatic one) the
  // file holds the input's float32 positions exactly. The root node carries extras
  // {"grotto": {"chunk_size_cm": size}} (and "role" if set). 0: automatic, chunks
  // of kAutoChunkSizeCm for a mesh with a vertex kAutoChunkFromCm or farther from the origin on
  // some axis, else one node at the origin (the layout above, unchanged).
  double chunk_size = 0.0;
};

// The automatic chunking rule (GltfExport::chunk_size = 0). At 2^19 cm (5.2 km) from the origin
// float32 positions step by 1/16 cm (0.625 mm), above half a millimetre; nearer, by at most
// 1/32 cm. Cells of 2^15 cm (328 m) keep local positions within about 2^15 cm of their origin,
// where float32 steps by 1/256 cm (0.04 mm).
constexpr double kAutoChunkFromCm = 524288.0;
constexpr double kAutoChunkSizeCm = 32768.0;

// Encodes a valid glTF 2.0 .glb (Khronos spec): one buffer, tightly packed accessors with
// min/max on POSITION, 4-byte aligned buffer views, UNSIGNED_INT or UNSIGNED_SHORT indices,
// a default material. Byte-for-byte deterministic for the same scene.
// Errors: kInvalidInput ("meshes") for an empty scene, mismatched attribute sizes, indices out
// of range or non-finite positions; kInvalidInput ("chunk_size") for a negative chunk size or
// one too small for the meshes' extent.
// tinygltf serialises the model's JSON; the geometry is written once, straight into the BIN chunk.
KernelResult<GlbDocument> encode_glb(const GltfExport& scene);
KernelResult<GlbDocument> encode_glb(const GltfScene& scene);  // same, for an owned scene

// Reads every mesh primitive of a .glb (triangles only) into plain meshes, with the node
// transforms of the default scene applied to positions and normals (in double, then rounded to
// float32 once: a chunked file reads back as the world-space cave it was written from), and
// lists the nodes that place them. An EXT_mesh_gpu_instancing node gives one placed mesh and one node per instance.
// Errors: kInvalidInput ("glb") with tinygltf's message.
KernelResult<GltfScene> decode_glb(const std::vector<std::uint8_t>& bytes);

// What an encoded .glb holds, read from its JSON chunk (and the cave's positions for its
// volume) without decoding the geometry, so a cached file needs nothing upstream to be described.
struct GlbSummary {
  std::int64_t vertex_count = 0;    // of every triangle primitive of every glTF mesh, each once
  std::int64_t triangle_count = 0;  // likewise (indexed primitives only)
  std::int64_t node_count = 0;      // glTF nodes
  // Placed assets: children of the "instances_<k>" nodes, plus EXT_mesh_gpu_instancing counts.
  std::int64_t instance_count = 0;
  // The cave's enclosed volume in litres (divergence theorem): the triangle meshes placed by the
  // scene's first root node and the nodes under it, their node transforms applied (so a cave
  // written as chunks counts whole). 0 where an accessor is not tightly packed in the BIN chunk.
  double volume_l = 0.0;
};

// Summarises a .glb as encode_glb writes it; other valid files are summarised as far as they
// follow the same layout. Errors: kInvalidInput ("glb") for a damaged container or JSON chunk.
KernelResult<GlbSummary> summarize_glb(const std::vector<std::uint8_t>& bytes);

// Every mesh of the scene in one mesh, in order: normals kept only when every mesh has them,
// UVs likewise. Errors: kInvalidInput ("glb") for an empty scene or more than 2^32 vertices.
KernelResult<Mesh> merge_meshes(const GltfScene& scene);

}  // namespace grotto::kernels
