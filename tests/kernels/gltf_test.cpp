// glTF kernel tests. The .glb bytes are checked independently of tinygltf: the container is
// parsed here by hand and the JSON chunk with nlohmann::json.
#include "nodes/kernels/gltf.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace grotto::kernels {
namespace {

using nlohmann::json;

constexpr int kFloat = 5126;
constexpr int kUnsignedShort = 5123;
constexpr int kUnsignedInt = 5125;
constexpr int kArrayBuffer = 34962;
constexpr int kElementArrayBuffer = 34963;

// A unit cube with one vertex per corner per face (24): each corner position appears three
// times with different normals and UVs, and the round trip must keep them apart.
Mesh make_cube() {
  Mesh mesh;
  struct Face {
    glm::vec3 normal, u, v;
  };
  const Face faces[] = {
      {{1, 0, 0}, {0, 0, -1}, {0, 1, 0}}, {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
      {{0, 1, 0}, {1, 0, 0}, {0, 0, -1}}, {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
      {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},  {{0, 0, -1}, {-1, 0, 0}, {0, 1, 0}},
  };
  for (const Face& f : faces) {
    const auto base = static_cast<std::uint32_t>(mesh.positions.size());
    const glm::vec2 corners[] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    for (const glm::vec2& c : corners) {
      mesh.positions.push_back(0.5f * f.normal + (c.x - 0.5f) * f.u + (c.y - 0.5f) * f.v);
      mesh.normals.push_back(f.normal);
      mesh.uvs.push_back(c);
    }
    for (const std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) mesh.indices.push_back(base + i);
  }
  return mesh;
}

// A width x depth grid of vertices in the XZ plane, two triangles per cell, facing +Y.
Mesh make_grid(std::uint32_t width, std::uint32_t depth) {
  Mesh mesh;
  for (std::uint32_t z = 0; z < depth; ++z) {
    for (std::uint32_t x = 0; x < width; ++x) {
      mesh.positions.push_back({0.5f * static_cast<float>(x), 0.01f * static_cast<float>(x % 7),
                                -0.5f * static_cast<float>(z)});
      mesh.normals.push_back({0, 1, 0});
      mesh.uvs.push_back({static_cast<float>(x) / 8.0f, static_cast<float>(z) / 8.0f});
    }
  }
  for (std::uint32_t z = 0; z + 1 < depth; ++z) {
    for (std::uint32_t x = 0; x + 1 < width; ++x) {
      const std::uint32_t a = z * width + x;
      const std::uint32_t b = a + 1;
      const std::uint32_t c = a + width;
      const std::uint32_t d = c + 1;
      mesh.indices.insert(mesh.indices.end(), {a, b, d, a, d, c});
    }
  }
  return mesh;
}

GltfScene scene_of(Mesh mesh, std::string name = "cube") {
  GltfScene scene;
  scene.meshes.push_back({std::move(name), std::move(mesh)});
  return scene;
}

void dump(const std::string& file_name, const std::vector<std::uint8_t>& bytes) {
  const char* dir = std::getenv("GROTTO_TEST_DUMP");
  if (dir == nullptr || *dir == '\0') return;
  std::ofstream out(std::filesystem::path(dir) / file_name, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
}

std::uint32_t u32_at(const std::vector<std::uint8_t>& bytes, std::size_t offset) {
  std::uint32_t v = 0;
  std::memcpy(&v, bytes.data() + offset, 4);
  return v;
}

// The two chunks of a .glb, located by reading its header by hand.
struct GlbChunks {
  std::uint32_t json_length = 0;
  std::string json_text;  // the JSON chunk's bytes, padding included
  std::uint32_t bin_length = 0;
  std::size_t bin_offset = 0;  // of the BIN chunk's data in the file
};

GlbChunks split_glb(const std::vector<std::uint8_t>& bytes) {
  GlbChunks chunks;
  EXPECT_GE(bytes.size(), 28u);
  if (bytes.size() < 28) return chunks;
  EXPECT_EQ(u32_at(bytes, 16), 0x4E4F534Au) << "first chunk must be JSON";
  chunks.json_length = u32_at(bytes, 12);
  chunks.json_text.assign(reinterpret_cast<const char*>(bytes.data()) + 20, chunks.json_length);
  const std::size_t bin_header = 20 + std::size_t{chunks.json_length};
  EXPECT_LE(bin_header + 8, bytes.size());
  if (bin_header + 8 > bytes.size()) return chunks;
  EXPECT_EQ(u32_at(bytes, bin_header + 4), 0x004E4942u) << "second chunk must be BIN";
  chunks.bin_length = u32_at(bytes, bin_header);
  chunks.bin_offset = bin_header + 8;
  return chunks;
}

json json_of(const std::vector<std::uint8_t>& bytes) {
  return json::parse(split_glb(bytes).json_text);
}

std::vector<std::uint8_t> encode_ok(const GltfScene& scene) {
  auto result = encode_glb(scene);
  EXPECT_TRUE(result.ok()) << (result.ok() ? "" : result.error().message);
  return result.ok() ? result.value().bytes : std::vector<std::uint8_t>{};
}

GltfScene decode_ok(const std::vector<std::uint8_t>& bytes) {
  auto result = decode_glb(bytes);
  EXPECT_TRUE(result.ok()) << (result.ok() ? "" : result.error().message);
  return result.ok() ? result.value() : GltfScene{};
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

// Equal values and equal bits: == alone would let -0 come back as +0.
void expect_same_mesh(const Mesh& expected, const Mesh& actual) {
  EXPECT_EQ(expected.positions, actual.positions);
  EXPECT_EQ(expected.normals, actual.normals);
  EXPECT_EQ(expected.uvs, actual.uvs);
  EXPECT_EQ(expected.indices, actual.indices);
  EXPECT_TRUE(same_bits(expected.positions, actual.positions));
  EXPECT_TRUE(same_bits(expected.normals, actual.normals));
  EXPECT_TRUE(same_bits(expected.uvs, actual.uvs));
}

// A .glb container around any JSON text and BIN bytes, padded as the spec says.
std::vector<std::uint8_t> make_glb(std::string json_text, std::vector<std::uint8_t> bin) {
  while (json_text.size() % 4 != 0) json_text.push_back(' ');
  while (bin.size() % 4 != 0) bin.push_back(0);
  std::vector<std::uint8_t> out;
  const auto put = [&out](std::uint32_t v) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    out.insert(out.end(), p, p + 4);
  };
  const auto total =
      static_cast<std::uint32_t>(12 + 8 + json_text.size() + (bin.empty() ? 0 : 8 + bin.size()));
  put(0x46546C67u);
  put(2);
  put(total);
  put(static_cast<std::uint32_t>(json_text.size()));
  put(0x4E4F534Au);
  out.insert(out.end(), json_text.begin(), json_text.end());
  if (!bin.empty()) {
    put(static_cast<std::uint32_t>(bin.size()));
    put(0x004E4942u);
    out.insert(out.end(), bin.begin(), bin.end());
  }
  return out;
}

// One triangle written by hand, not by the encoder: the base that decode tests edit. BIN holds
// positions (36 bytes at 0), normals (36 at 36), 16-bit indices (6 at 72) and 2 padding bytes.
struct HandMadeGlb {
  json gltf;
  std::vector<std::uint8_t> bin;

  std::vector<std::uint8_t> bytes() const { return make_glb(gltf.dump(), bin); }
};

HandMadeGlb hand_made_triangle() {
  HandMadeGlb glb;
  const float positions[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const float normals[] = {0, 0, 1, 0, 0, 1, 0, 0, 1};
  const std::uint16_t indices[] = {0, 1, 2, 0};
  glb.bin.resize(80);
  std::memcpy(glb.bin.data(), positions, 36);
  std::memcpy(glb.bin.data() + 36, normals, 36);
  std::memcpy(glb.bin.data() + 72, indices, 8);
  glb.gltf = json::parse(R"({
    "asset": {"version": "2.0", "generator": "hand"},
    "buffers": [{"byteLength": 80}],
    "bufferViews": [
      {"buffer": 0, "byteOffset": 0, "byteLength": 36},
      {"buffer": 0, "byteOffset": 36, "byteLength": 36},
      {"buffer": 0, "byteOffset": 72, "byteLength": 6}
    ],
    "accessors": [
      {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
       "min": [0, 0, 0], "max": [1, 1, 0]},
      {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3"},
      {"bufferView": 2, "componentType": 5123, "count": 3, "type": "SCALAR"}
    ],
    "meshes": [{"name": "tri", "primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1},
                                               "indices": 2}]}],
    "nodes": [{"name": "tri_node", "mesh": 0}],
    "scenes": [{"nodes": [0]}],
    "scene": 0
  })");
  return glb;
}

void expect_glb_error(const KernelResult<GltfScene>& result) {
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().code, KernelErrc::kInvalidInput);
  EXPECT_EQ(result.error().field, "glb");
  EXPECT_FALSE(result.error().message.empty());
}

// --- Encoding ---------------------------------------------------------------------------------

TEST(Gltf, RoundTripKeepsCubeExactly) {
  const GltfScene scene = scene_of(make_cube(), "cube");
  const std::vector<std::uint8_t> bytes = encode_ok(scene);
  dump("gltf_cube.glb", bytes);
  const GltfScene back = decode_ok(bytes);
  ASSERT_EQ(back.meshes.size(), 1u);
  EXPECT_EQ(back.meshes[0].name, "cube");
  EXPECT_EQ(back.generator, "Grotto");
  EXPECT_EQ(back.meshes[0].mesh.vertex_count(), 24u);
  EXPECT_EQ(back.meshes[0].mesh.triangle_count(), 12u);
  expect_same_mesh(scene.meshes[0].mesh, back.meshes[0].mesh);
}

TEST(Gltf, RoundTripKeepsMeshOrderAndOmitsMissingAttributes) {
  // Mixed attributes: the second mesh has neither normals nor UVs, the third only UVs, so the
  // buffer layout and accessor numbering differ per mesh. The -0 coordinate must stay -0.
  GltfScene scene = scene_of(make_cube(), "a");
  Mesh bare = make_cube();
  bare.normals.clear();
  bare.uvs.clear();
  for (glm::vec3& p : bare.positions) p += glm::vec3(3.0f, 0.0f, 0.1f);
  bare.positions[0].y = -0.0f;
  scene.meshes.push_back({"b", bare});
  Mesh uvs_only = make_grid(3, 2);
  uvs_only.normals.clear();
  scene.meshes.push_back({"", uvs_only});
  scene.generator = "Grotto test";

  const std::vector<std::uint8_t> bytes = encode_ok(scene);
  dump("gltf_three_meshes.glb", bytes);
  const GltfScene back = decode_ok(bytes);
  ASSERT_EQ(back.meshes.size(), 3u);
  EXPECT_EQ(back.generator, "Grotto test");
  for (std::size_t i = 0; i < 3; ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(back.meshes[i].name, scene.meshes[i].name);
    expect_same_mesh(scene.meshes[i].mesh, back.meshes[i].mesh);
  }
  EXPECT_TRUE(back.meshes[1].mesh.normals.empty());
  EXPECT_TRUE(back.meshes[2].mesh.normals.empty());
  EXPECT_EQ(back.meshes[2].mesh.uvs.size(), 6u);
}

TEST(Gltf, ModelHasOneSharedRockMaterialNodesAndDefaultScene) {
  GltfScene scene = scene_of(make_cube(), "first");
  scene.meshes.push_back({"second", make_grid(2, 2)});
  const json gltf = json_of(encode_ok(scene));
  EXPECT_EQ(gltf["asset"]["version"], "2.0");
  EXPECT_EQ(gltf["asset"]["generator"], "Grotto");
  EXPECT_EQ(gltf["scene"], 0);
  EXPECT_EQ(gltf["scenes"][0]["nodes"], json::array({0, 1}));
  ASSERT_EQ(gltf["buffers"].size(), 1u);
  EXPECT_FALSE(gltf["buffers"][0].contains("uri"));
  ASSERT_EQ(gltf["materials"].size(), 1u);
  const json& pbr = gltf["materials"][0]["pbrMetallicRoughness"];
  EXPECT_EQ(pbr["metallicFactor"], 0.0);
  EXPECT_NEAR(pbr["roughnessFactor"].get<double>(), 0.9, 1e-12);
  ASSERT_EQ(pbr["baseColorFactor"].size(), 4u);
  EXPECT_EQ(pbr["baseColorFactor"][3], 1.0);
  ASSERT_EQ(gltf["meshes"].size(), 2u);
  ASSERT_EQ(gltf["nodes"].size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(gltf["nodes"][i]["mesh"], i);
    EXPECT_EQ(gltf["nodes"][i]["name"], scene.meshes[i].name);
    EXPECT_FALSE(gltf["nodes"][i].contains("translation"));
    EXPECT_EQ(gltf["meshes"][i]["name"], scene.meshes[i].name);
    const json& primitive = gltf["meshes"][i]["primitives"][0];
    EXPECT_EQ(primitive["material"], 0);
    EXPECT_EQ(primitive["mode"], 4);
    for (const char* semantic : {"POSITION", "NORMAL", "TEXCOORD_0"}) {
      const json& accessor = gltf["accessors"][primitive["attributes"][semantic].get<int>()];
      EXPECT_EQ(accessor["componentType"], kFloat) << semantic;
      EXPECT_EQ(gltf["bufferViews"][accessor["bufferView"].get<int>()]["target"], kArrayBuffer)
          << semantic;
    }
    const json& indices = gltf["accessors"][primitive["indices"].get<int>()];
    EXPECT_EQ(indices["type"], "SCALAR");
    EXPECT_EQ(gltf["bufferViews"][indices["bufferView"].get<int>()]["target"], kElementArrayBuffer);
  }
}

int index_component_type(const std::vector<std::uint8_t>& bytes) {
  const json gltf = json_of(bytes);
  const int indices = gltf["meshes"][0]["primitives"][0]["indices"];
  return gltf["accessors"][indices]["componentType"];
}

TEST(Gltf, IndexTypeIsShortUpTo65535VerticesAndIntAbove) {
  // 65535 vertices is the last count whose largest index (65534) stays below the 16-bit
  // primitive-restart value 65535, which glTF forbids as an index.
  EXPECT_EQ(index_component_type(encode_ok(scene_of(make_cube()))), kUnsignedShort);
  EXPECT_EQ(index_component_type(encode_ok(scene_of(make_grid(255, 257)))), kUnsignedShort);
  EXPECT_EQ(index_component_type(encode_ok(scene_of(make_grid(256, 256)))), kUnsignedInt);
}

TEST(Gltf, SeventyThousandVertexMeshRoundTripsWith32BitIndices) {
  const GltfScene scene = scene_of(make_grid(280, 250), "big");
  ASSERT_EQ(scene.meshes[0].mesh.vertex_count(), 70000u);
  const std::vector<std::uint8_t> bytes = encode_ok(scene);
  dump("gltf_grid_70000.glb", bytes);
  EXPECT_EQ(index_component_type(bytes), kUnsignedInt);
  const GltfScene back = decode_ok(bytes);
  ASSERT_EQ(back.meshes.size(), 1u);
  expect_same_mesh(scene.meshes[0].mesh, back.meshes[0].mesh);
  EXPECT_EQ(
      *std::max_element(back.meshes[0].mesh.indices.begin(), back.meshes[0].mesh.indices.end()),
      69999u);
}

TEST(Gltf, PositionMinMaxAreTheExactFloatExtremes) {
  // Values with no short decimal form (0.1f, 1/3) catch min/max written with too few digits;
  // the extremes sit on different vertices per axis, and an unreferenced vertex still counts.
  // All lie nearer than kAutoChunkFromCm, so the mesh is written whole.
  Mesh mesh;
  mesh.positions = {{0.1f, -2.5f, 1.0f / 3.0f},
                    {-7.25f, 3.0e-5f, 2.0f},
                    {4.0f, 5.0e5f, -1.0f / 3.0f},
                    {-0.3f, 0.2f, 9.75f}};
  mesh.indices = {0, 1, 2};
  const json gltf = json_of(encode_ok(scene_of(mesh)));
  const json& accessor =
      gltf["accessors"][gltf["meshes"][0]["primitives"][0]["attributes"]["POSITION"].get<int>()];
  const std::vector<double> lo = accessor["min"];
  const std::vector<double> hi = accessor["max"];
  EXPECT_EQ(lo, (std::vector<double>{-7.25f, -2.5f, -1.0f / 3.0f}));
  EXPECT_EQ(hi, (std::vector<double>{4.0f, 5.0e5f, 9.75f}));
  EXPECT_EQ(accessor["count"], 4);
}

TEST(Gltf, GlbHeaderLengthAndChunkPaddingFollowTheSpec) {
  // Names of four lengths give every JSON length mod 4; a 3-vertex mesh with 16-bit indices
  // ends the index data 2 bytes short of a 4-byte boundary.
  Mesh triangle;
  triangle.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  triangle.indices = {0, 1, 2};
  int padded_json_count = 0;
  for (const std::string name : {"t", "tt", "ttt", "tttt"}) {
    SCOPED_TRACE(name);
    GltfScene scene = scene_of(make_cube(), name);
    scene.meshes.push_back({name, triangle});
    const std::vector<std::uint8_t> bytes = encode_ok(scene);
    ASSERT_GE(bytes.size(), 28u);
    EXPECT_EQ(std::memcmp(bytes.data(), "glTF", 4), 0);
    EXPECT_EQ(u32_at(bytes, 4), 2u);
    EXPECT_EQ(u32_at(bytes, 8), bytes.size());

    const GlbChunks chunks = split_glb(bytes);
    EXPECT_EQ(chunks.json_length % 4, 0u);
    const std::size_t text_end = chunks.json_text.find_last_not_of(' ') + 1;
    EXPECT_EQ(chunks.json_text[text_end - 1], '}');
    EXPECT_LE(chunks.json_length - text_end, 3u) << "JSON padding is at most 3 spaces";
    padded_json_count += text_end < chunks.json_length ? 1 : 0;

    EXPECT_EQ(chunks.bin_length % 4, 0u);
    EXPECT_EQ(chunks.bin_offset % 4, 0u);
    EXPECT_EQ(chunks.bin_offset + chunks.bin_length, bytes.size()) << "BIN is the last chunk";
    const json gltf = json::parse(chunks.json_text);
    const std::size_t buffer_length = gltf["buffers"][0]["byteLength"];
    EXPECT_LE(buffer_length, chunks.bin_length);
    EXPECT_GE(buffer_length + 3, chunks.bin_length);

    // Every view starts 4-aligned inside the buffer; every byte outside a view is zero.
    std::vector<bool> is_covered(chunks.bin_length, false);
    for (const json& view : gltf["bufferViews"]) {
      const std::size_t offset = view.value("byteOffset", 0);
      const std::size_t length = view["byteLength"];
      EXPECT_EQ(offset % 4, 0u);
      ASSERT_LE(offset + length, buffer_length);
      for (std::size_t k = offset; k < offset + length; ++k) is_covered[k] = true;
    }
    for (std::size_t k = 0; k < chunks.bin_length; ++k) {
      if (!is_covered[k]) {
        EXPECT_EQ(bytes[chunks.bin_offset + k], 0) << "padding byte " << k;
      }
    }
  }
  EXPECT_GE(padded_json_count, 1) << "no case exercised JSON padding";
}

TEST(Gltf, EncodingTheSameSceneTwiceGivesIdenticalBytes) {
  GltfScene scene = scene_of(make_cube(), "a");
  scene.meshes.push_back({"b", make_grid(5, 4)});
  const std::vector<std::uint8_t> first = encode_ok(scene);
  const GltfScene copy = scene;
  const std::vector<std::uint8_t> second = encode_ok(copy);
  ASSERT_FALSE(first.empty());
  EXPECT_EQ(first, second);
}

TEST(Gltf, NormalsAreWrittenUnitLength) {
  Mesh mesh = make_cube();
  mesh.normals[0] = {0.0f, 0.0f, 2.0f};
  mesh.normals[1] = {3.0f, 4.0f, 0.0f};
  const GltfScene back = decode_ok(encode_ok(scene_of(mesh)));
  ASSERT_EQ(back.meshes.size(), 1u);
  EXPECT_EQ(back.meshes[0].mesh.normals[0], glm::vec3(0.0f, 0.0f, 1.0f));
  EXPECT_EQ(back.meshes[0].mesh.normals[1], glm::vec3(0.6f, 0.8f, 0.0f));
  EXPECT_EQ(back.meshes[0].mesh.normals[2], mesh.normals[2]) << "unit normals keep their bits";
}

// Each bad scene names the one field at fault. The bad mesh is the second, so the index in
// the field path is checked too.
struct BadScene {
  std::string test_name;
  std::function<void(GltfScene&)> spoil;
  std::string field;
};

class GltfBadInput : public testing::TestWithParam<BadScene> {};

TEST_P(GltfBadInput, IsRejectedNamingTheField) {
  GltfScene scene = scene_of(make_cube(), "good");
  scene.meshes.push_back({"bad", make_cube()});
  GetParam().spoil(scene);
  const auto result = encode_glb(scene);
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().code, KernelErrc::kInvalidInput);
  EXPECT_EQ(result.error().field, GetParam().field);
  EXPECT_EQ(result.error().message.back(), '.') << result.error().message;
}

constexpr float kNan = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

Mesh& bad_mesh(GltfScene& scene) { return scene.meshes[1].mesh; }

INSTANTIATE_TEST_SUITE_P(
    Gltf, GltfBadInput,
    testing::Values(
        BadScene{"EmptyScene", [](GltfScene& s) { s.meshes.clear(); }, "meshes"},
        BadScene{"NoVertices", [](GltfScene& s) { bad_mesh(s) = Mesh{}; }, "meshes[1].positions"},
        BadScene{"NoTriangles", [](GltfScene& s) { bad_mesh(s).indices.clear(); },
                 "meshes[1].indices"},
        BadScene{"NormalCountMismatch", [](GltfScene& s) { bad_mesh(s).normals.pop_back(); },
                 "meshes[1].normals"},
        BadScene{"UvCountMismatch",
                 [](GltfScene& s) {
                   bad_mesh(s).uvs.push_back({0, 0});
                 },
                 "meshes[1].uvs"},
        BadScene{"IndexCountNotMultipleOfThree",
                 [](GltfScene& s) { bad_mesh(s).indices.pop_back(); }, "meshes[1].indices"},
        BadScene{"IndexOutOfRange", [](GltfScene& s) { bad_mesh(s).indices[4] = 24; },
                 "meshes[1].indices[4]"},
        BadScene{"NanPosition", [](GltfScene& s) { bad_mesh(s).positions[2].y = kNan; },
                 "meshes[1].positions[2]"},
        BadScene{"InfinitePosition", [](GltfScene& s) { bad_mesh(s).positions[5].x = -kInf; },
                 "meshes[1].positions[5]"},
        BadScene{"InfiniteNormal", [](GltfScene& s) { bad_mesh(s).normals[1].z = kInf; },
                 "meshes[1].normals[1]"},
        BadScene{"ZeroNormal", [](GltfScene& s) { bad_mesh(s).normals[0] = glm::vec3(0.0f); },
                 "meshes[1].normals[0]"},
        BadScene{"NanUv", [](GltfScene& s) { bad_mesh(s).uvs[3].x = kNan; }, "meshes[1].uvs[3]"},
        BadScene{"NameNotUtf8", [](GltfScene& s) { s.meshes[1].name = "cave\xC3("; },
                 "meshes[1].name"},
        BadScene{"GeneratorNotUtf8", [](GltfScene& s) { s.generator = "\xED\xA0\x80"; },
                 "generator"}),
    [](const testing::TestParamInfo<BadScene>& p) { return p.param.test_name; });

// --- Decoding ---------------------------------------------------------------------------------

TEST(Gltf, DecodeAppliesNodeTranslation) {
  HandMadeGlb glb = hand_made_triangle();
  glb.gltf["nodes"][0]["translation"] = {10.0, -20.0, 0.5};
  const GltfScene scene = decode_ok(glb.bytes());
  ASSERT_EQ(scene.meshes.size(), 1u);
  const Mesh& mesh = scene.meshes[0].mesh;
  EXPECT_EQ(scene.meshes[0].name, "tri");
  EXPECT_EQ(scene.generator, "hand");
  EXPECT_EQ(mesh.positions,
            (std::vector<glm::vec3>{{10, -20, 0.5f}, {11, -20, 0.5f}, {10, -19, 0.5f}}));
  EXPECT_EQ(mesh.normals, (std::vector<glm::vec3>(3, {0, 0, 1})));
  EXPECT_EQ(mesh.indices, (std::vector<std::uint32_t>{0, 1, 2}));
  EXPECT_TRUE(mesh.uvs.empty());
}

TEST(Gltf, DecodeComposesParentAndChildTransforms) {
  // Parent: a quarter turn about +Y (glTF quaternion order x, y, z, w), then the child's
  // translation and scale. The normal must turn with the parent but not be scaled.
  HandMadeGlb glb = hand_made_triangle();
  const double h = std::sqrt(0.5);
  glb.gltf["nodes"] = json::parse(R"([{"name": "parent", "children": [1]},
                                      {"name": "child", "mesh": 0}])");
  glb.gltf["nodes"][0]["rotation"] = {0.0, h, 0.0, h};
  glb.gltf["nodes"][1]["translation"] = {1.0, 0.0, 0.0};
  glb.gltf["nodes"][1]["scale"] = {2.0, 2.0, 2.0};
  const GltfScene scene = decode_ok(glb.bytes());
  ASSERT_EQ(scene.meshes.size(), 1u);
  const Mesh& mesh = scene.meshes[0].mesh;
  // Child maps (x, y, z) to (2x + 1, 2y, 2z); the turn maps (x, y, z) to (z, y, -x).
  const glm::vec3 expected[] = {{0, 0, -1}, {0, 0, -3}, {0, 2, -1}};
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(mesh.positions[i].x, expected[i].x, 1e-6f);
    EXPECT_NEAR(mesh.positions[i].y, expected[i].y, 1e-6f);
    EXPECT_NEAR(mesh.positions[i].z, expected[i].z, 1e-6f);
    EXPECT_NEAR(mesh.normals[i].x, 1.0f, 1e-6f);
    EXPECT_NEAR(mesh.normals[i].y, 0.0f, 1e-6f);
    EXPECT_NEAR(mesh.normals[i].z, 0.0f, 1e-6f);
  }
  EXPECT_EQ(mesh.indices, (std::vector<std::uint32_t>{0, 1, 2}));
}

TEST(Gltf, DecodeReadsNodeMatrixAndKeepsFrontFacesUnderMirroring) {
  // A column-major matrix that mirrors X: faces would turn clockwise, so the winding flips
  // back and the mirrored normal still points out of the front face.
  HandMadeGlb glb = hand_made_triangle();
  glb.gltf["nodes"][0]["matrix"] = {-1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 5, 0, 0, 1};
  const GltfScene scene = decode_ok(glb.bytes());
  ASSERT_EQ(scene.meshes.size(), 1u);
  const Mesh& mesh = scene.meshes[0].mesh;
  EXPECT_EQ(mesh.positions, (std::vector<glm::vec3>{{5, 0, 0}, {4, 0, 0}, {5, 1, 0}}));
  EXPECT_EQ(mesh.indices, (std::vector<std::uint32_t>{0, 2, 1}));
  const glm::vec3 e1 = mesh.positions[mesh.indices[1]] - mesh.positions[mesh.indices[0]];
  const glm::vec3 e2 = mesh.positions[mesh.indices[2]] - mesh.positions[mesh.indices[0]];
  EXPECT_GT(glm::dot(glm::cross(e1, e2), mesh.normals[0]), 0.0f);
}

TEST(Gltf, DecodeGeneratesIndicesForUnindexedPrimitive) {
  HandMadeGlb glb = hand_made_triangle();
  glb.gltf["meshes"][0]["primitives"][0].erase("indices");
  const GltfScene scene = decode_ok(glb.bytes());
  ASSERT_EQ(scene.meshes.size(), 1u);
  EXPECT_EQ(scene.meshes[0].mesh.indices, (std::vector<std::uint32_t>{0, 1, 2}));
}

TEST(Gltf, DecodeHonoursByteStrideAndByteIndices) {
  // Positions interleaved with normals (stride 24) and 8-bit indices: layouts other exporters
  // write and the encoder never does.
  HandMadeGlb glb = hand_made_triangle();
  const float interleaved[] = {0, 0, 0, 0, 0, 1, 1, 0, 0, 0, 0, 1, 0, 1, 0, 0, 0, 1};
  glb.bin.assign(76, 0);
  std::memcpy(glb.bin.data(), interleaved, sizeof(interleaved));
  const std::uint8_t indices[] = {2, 0, 1};
  std::memcpy(glb.bin.data() + 72, indices, 3);
  glb.gltf["buffers"][0]["byteLength"] = 76;
  glb.gltf["bufferViews"] = json::parse(R"([
    {"buffer": 0, "byteOffset": 0, "byteLength": 72, "byteStride": 24},
    {"buffer": 0, "byteOffset": 72, "byteLength": 3}])");
  glb.gltf["accessors"][1]["bufferView"] = 0;
  glb.gltf["accessors"][1]["byteOffset"] = 12;
  glb.gltf["accessors"][2]["bufferView"] = 1;
  glb.gltf["accessors"][2]["componentType"] = 5121;
  const GltfScene scene = decode_ok(glb.bytes());
  ASSERT_EQ(scene.meshes.size(), 1u);
  const Mesh& mesh = scene.meshes[0].mesh;
  EXPECT_EQ(mesh.positions, (std::vector<glm::vec3>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}));
  EXPECT_EQ(mesh.normals, (std::vector<glm::vec3>(3, {0, 0, 1})));
  EXPECT_EQ(mesh.indices, (std::vector<std::uint32_t>{2, 0, 1}));
}

TEST(Gltf, DecodeGivesOneMeshPerTrianglePrimitiveAndSkipsLines) {
  HandMadeGlb glb = hand_made_triangle();
  json& primitives = glb.gltf["meshes"][0]["primitives"];
  primitives.push_back(primitives[0]);
  primitives[1]["mode"] = 1;  // lines
  primitives.push_back(primitives[0]);
  primitives[2].erase("indices");
  const GltfScene scene = decode_ok(glb.bytes());
  ASSERT_EQ(scene.meshes.size(), 2u);
  EXPECT_EQ(scene.meshes[0].name, "tri");
  EXPECT_EQ(scene.meshes[1].name, "tri");
  EXPECT_EQ(scene.meshes[1].mesh.positions, scene.meshes[0].mesh.positions);
}

TEST(Gltf, DecodeMakesNormalsUnitLength) {
  HandMadeGlb glb = hand_made_triangle();
  const float long_normal[] = {0.0f, 3.0f, 4.0f};
  std::memcpy(glb.bin.data() + 48, long_normal, sizeof(long_normal));  // the second normal
  const GltfScene scene = decode_ok(glb.bytes());
  ASSERT_EQ(scene.meshes.size(), 1u);
  EXPECT_EQ(scene.meshes[0].mesh.normals[1], glm::vec3(0.0f, 0.6f, 0.8f));
  EXPECT_EQ(scene.meshes[0].mesh.normals[0], glm::vec3(0.0f, 0.0f, 1.0f));
}

TEST(Gltf, DecodeOfEveryTruncationFailsCleanly) {
  const std::vector<std::uint8_t> bytes = encode_ok(scene_of(make_cube()));
  ASSERT_FALSE(bytes.empty());
  for (std::size_t size = 0; size < bytes.size(); ++size) {
    SCOPED_TRACE(size);
    expect_glb_error(decode_glb(std::vector<std::uint8_t>(bytes.begin(), bytes.begin() + size)));
  }
}

TEST(Gltf, DecodeOfRandomGarbageFailsCleanly) {
  std::mt19937 rng(1234);
  std::uniform_int_distribution<int> byte(0, 255);
  for (const std::size_t size : {1u, 11u, 12u, 20u, 64u, 1000u, 65536u}) {
    for (const bool has_header : {false, true}) {
      SCOPED_TRACE(testing::Message() << size << (has_header ? " with header" : ""));
      std::vector<std::uint8_t> bytes(size);
      for (std::uint8_t& b : bytes) b = static_cast<std::uint8_t>(byte(rng));
      if (has_header && size >= 20) {
        // A correct header and JSON chunk type get the garbage past the first checks.
        const std::uint32_t header[] = {0x46546C67u, 2, static_cast<std::uint32_t>(size),
                                        static_cast<std::uint32_t>(size - 20), 0x4E4F534Au};
        std::memcpy(bytes.data(), header, sizeof(header));
      }
      expect_glb_error(decode_glb(bytes));
    }
  }
}

TEST(Gltf, DecodeOfMutatedFilesFailsOrGivesConsistentMeshes) {
  // Random byte edits of a real file hit the JSON (bad counts, offsets, indices) and the
  // BIN chunk (bad index values, NaNs). Either outcome is fine if it is clean.
  const std::vector<std::uint8_t> original = encode_ok(scene_of(make_cube()));
  ASSERT_FALSE(original.empty());
  std::mt19937 rng(99);
  std::uniform_int_distribution<std::size_t> position(0, original.size() - 1);
  std::uniform_int_distribution<int> byte(0, 255);
  int decoded_count = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::vector<std::uint8_t> bytes = original;
    const int edits = 1 + trial % 4;
    for (int e = 0; e < edits; ++e) bytes[position(rng)] = static_cast<std::uint8_t>(byte(rng));
    const auto result = decode_glb(bytes);
    if (!result.ok()) {
      EXPECT_EQ(result.error().field, "glb");
      continue;
    }
    ++decoded_count;
    for (const GltfMeshEntry& entry : result.value().meshes) {
      const Mesh& mesh = entry.mesh;
      EXPECT_EQ(mesh.indices.size() % 3, 0u);
      EXPECT_TRUE(mesh.normals.empty() || mesh.normals.size() == mesh.positions.size());
      EXPECT_TRUE(mesh.uvs.empty() || mesh.uvs.size() == mesh.positions.size());
      for (const std::uint32_t i : mesh.indices) ASSERT_LT(i, mesh.positions.size());
      for (const glm::vec3& p : mesh.positions) ASSERT_TRUE(std::isfinite(p.x + p.y + p.z));
    }
  }
  EXPECT_GT(decoded_count, 0) << "edits inside vertex data should still decode";
}

TEST(Gltf, DecodeRejectsBinChunkLongerThanTheFile) {
  // tinygltf 2.7 bounds the BIN chunk without its 8-byte header, so this length would make it
  // copy 8 bytes past the end of the input.
  HandMadeGlb glb = hand_made_triangle();
  glb.gltf["buffers"][0]["byteLength"] = 88;
  std::vector<std::uint8_t> bytes = glb.bytes();
  const std::size_t bin_header = 20 + u32_at(bytes, 12);
  const std::uint32_t too_long = u32_at(bytes, bin_header) + 8;
  std::memcpy(bytes.data() + bin_header, &too_long, 4);
  const std::vector<std::uint8_t> exact(bytes.begin(), bytes.end());  // no spare capacity
  expect_glb_error(decode_glb(exact));
}

TEST(Gltf, DecodeRejectsDeeplyNestedJsonWithoutOverflowingTheStack) {
  HandMadeGlb glb = hand_made_triangle();
  std::string text = glb.gltf.dump();
  text.pop_back();  // reopen the root object
  text += ",\"extras\":" + std::string(200000, '[') + std::string(200000, ']') + "}";
  expect_glb_error(decode_glb(make_glb(text, glb.bin)));
}

TEST(Gltf, DecodeRejectsTrailingBytesAndWrongVersion) {
  std::vector<std::uint8_t> bytes = encode_ok(scene_of(make_cube()));
  ASSERT_FALSE(bytes.empty());
  std::vector<std::uint8_t> longer = bytes;
  longer.insert(longer.end(), 4, 0);
  expect_glb_error(decode_glb(longer));
  bytes[4] = 1;
  expect_glb_error(decode_glb(bytes));
}

// Each edit of the hand-made triangle breaks one rule a hostile or broken file could break.
struct BadFile {
  std::string test_name;
  std::function<void(json&)> spoil;
};

class GltfBadFile : public testing::TestWithParam<BadFile> {};

TEST_P(GltfBadFile, FailsCleanly) {
  HandMadeGlb glb = hand_made_triangle();
  ASSERT_TRUE(decode_glb(glb.bytes()).ok()) << "the unedited file must decode";
  GetParam().spoil(glb.gltf);
  expect_glb_error(decode_glb(glb.bytes()));
}

INSTANTIATE_TEST_SUITE_P(
    Gltf, GltfBadFile,
    testing::Values(
        BadFile{"AccessorCountPastBufferView", [](json& g) { g["accessors"][0]["count"] = 4; }},
        BadFile{"HugeAccessorCount",
                [](json& g) { g["accessors"][1]["count"] = 0x4000000000000000ull; }},
        BadFile{"AccessorOffsetPastBufferView",
                [](json& g) { g["accessors"][0]["byteOffset"] = 4; }},
        BadFile{"BufferViewPastBuffer", [](json& g) { g["bufferViews"][1]["byteLength"] = 48; }},
        BadFile{"HugeBufferViewOffset",
                [](json& g) { g["bufferViews"][2]["byteOffset"] = 0xFFFFFFFFFFFFFFF0ull; }},
        BadFile{"BufferLongerThanBinChunk", [](json& g) { g["buffers"][0]["byteLength"] = 84; }},
        BadFile{"StrideShorterThanElement", [](json& g) { g["bufferViews"][0]["byteStride"] = 4; }},
        BadFile{"MissingBufferView", [](json& g) { g["accessors"][0]["bufferView"] = 7; }},
        BadFile{"MissingAccessor",
                [](json& g) { g["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = 9; }},
        BadFile{"AccessorWithoutBufferView",
                [](json& g) { g["accessors"][1].erase("bufferView"); }},
        BadFile{"SparseAccessor",
                [](json& g) {
                  g["accessors"][0]["sparse"] = json::parse(
                      R"({"count": 1, "indices": {"bufferView": 2, "componentType": 5123},
                          "values": {"bufferView": 1}})");
                }},
        BadFile{"IndexCountNotMultipleOfThree", [](json& g) { g["accessors"][2]["count"] = 2; }},
        BadFile{"ShortPositions", [](json& g) { g["accessors"][0]["componentType"] = 5122; }},
        BadFile{"Vec2Normals", [](json& g) { g["accessors"][1]["type"] = "VEC2"; }},
        BadFile{"SignedIndices", [](json& g) { g["accessors"][2]["componentType"] = 5122; }},
        BadFile{"NormalCountDiffers", [](json& g) { g["accessors"][1]["count"] = 2; }},
        BadFile{"NoPosition",
                [](json& g) { g["meshes"][0]["primitives"][0]["attributes"].erase("POSITION"); }},
        BadFile{"NodeIsItsOwnChild", [](json& g) { g["nodes"][0]["children"] = {0}; }},
        BadFile{"NodeReachedTwice",
                [](json& g) {
                  g["scenes"][0]["nodes"] = {0, 0};
                }},
        BadFile{"SceneNodeMissing", [](json& g) { g["scenes"][0]["nodes"] = {3}; }},
        BadFile{"NodeMeshMissing", [](json& g) { g["nodes"][0]["mesh"] = 2; }},
        BadFile{"DefaultSceneMissing", [](json& g) { g["scene"] = 1; }},
        BadFile{"NoScenes",
                [](json& g) {
                  g.erase("scenes");
                  g.erase("scene");
                }},
        BadFile{"MatrixOfFiveNumbers",
                [](json& g) {
                  g["nodes"][0]["matrix"] = {1, 0, 0, 0, 1};
                }},
        BadFile{"ZeroScale",
                [](json& g) {
                  g["nodes"][0]["scale"] = {1.0, 0.0, 1.0};
                }},
        BadFile{"ZeroQuaternion",
                [](json& g) {
                  g["nodes"][0]["rotation"] = {0, 0, 0, 0};
                }},
        BadFile{"OverflowingTransform",
                [](json& g) {
                  g["nodes"][0]["scale"] = {1e300, 1e300, 1e300};
                }},
        BadFile{"RequiredExtension",
                [](json& g) { g["extensionsRequired"] = {"KHR_draco_mesh_compression"}; }},
        BadFile{"ExternalBufferFile", [](json& g) { g["buffers"][0]["uri"] = "/etc/hostname"; }},
        BadFile{"OnlyLines", [](json& g) { g["meshes"][0]["primitives"][0]["mode"] = 1; }},
        BadFile{"NoAssetVersion", [](json& g) { g.erase("asset"); }}),
    [](const testing::TestParamInfo<BadFile>& p) { return p.param.test_name; });

TEST(Gltf, DecodeRejectsBadIndexNonFiniteValuesAndZeroNormals) {
  HandMadeGlb glb = hand_made_triangle();
  const std::uint16_t bad_index = 3;
  std::memcpy(glb.bin.data() + 74, &bad_index, 2);
  expect_glb_error(decode_glb(glb.bytes()));

  glb = hand_made_triangle();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(glb.bin.data() + 40, &nan, 4);  // the first normal's y
  expect_glb_error(decode_glb(glb.bytes()));

  glb = hand_made_triangle();
  const float zero[] = {0.0f, 0.0f, 0.0f};
  std::memcpy(glb.bin.data() + 60, zero, sizeof(zero));  // the third normal
  expect_glb_error(decode_glb(glb.bytes()));
}

TEST(Gltf, DecodeNeverDecodesImages) {
  // Only geometry is read: an image whose bytes are no PNG at all (they are the indices) would
  // fail any image decoder, and must not fail the import.
  HandMadeGlb glb = hand_made_triangle();
  glb.gltf["images"] = json::parse(R"([{"bufferView": 2, "mimeType": "image/png"}])");
  const GltfScene scene = decode_ok(glb.bytes());
  EXPECT_EQ(scene.meshes.size(), 1u);
}

// Instances: a shared asset is written once, each instance is a node with its matrix.
TEST(GltfInstances, SharedAssetWrittenOnceAndInstancesReadBack) {
  // One triangle as the asset; two Instances values share the same pointer.
  auto asset = std::make_shared<const Mesh>(Mesh{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {}, {}, {0, 1, 2}, {}});
  const Mesh cave{{{0, 0, 0}, {0, 0, 1}, {1, 0, 0}}, {}, {}, {0, 1, 2}, {}};
  Instances a;
  a.assets = {asset};
  a.asset_names = {"pebble"};
  a.asset_index = {0, 0};
  a.transforms = {glm::mat4(1.0f), glm::mat4(2.0f)};
  a.transforms[1][3] = glm::vec4(5, 6, 7, 1);
  Instances b = a;
  GltfExport scene;
  scene.meshes = {{"cave", &cave, ""}};
  scene.instances = {&a, &b};
  const GlbDocument glb = encode_glb(scene).value();
  auto back = decode_glb(glb.bytes);
  ASSERT_TRUE(back.ok()) << back.error().message;
  ASSERT_EQ(back.value().nodes.size(), 5u);
  EXPECT_EQ(back.value().nodes[4].mesh_name, "pebble");
  EXPECT_EQ(back.value().nodes[4].world, b.transforms[1]);
  EXPECT_EQ(back.value().meshes[4].mesh.positions[1], glm::vec3(7, 6, 7));  // 2 * (1,0,0) + (5,6,7)
  // Two glTF meshes (the cave and the one shared asset); nodes: cave, 2 parents, 4 instances.
  std::uint32_t json_length = 0;
  std::memcpy(&json_length, glb.bytes.data() + 12, sizeof(json_length));
  const auto doc = nlohmann::json::parse(glb.bytes.begin() + 20, glb.bytes.begin() + 20 + json_length);
  EXPECT_EQ(doc["meshes"].size(), 2u);
  EXPECT_EQ(doc["nodes"].size(), 7u);
}

TEST(GltfInstances, BadAssetIndexOrLinesNameTheInput) {
  const Mesh cave{{{0, 0, 0}, {0, 0, 1}, {1, 0, 0}}, {}, {}, {0, 1, 2}, {}};
  Instances bad;
  bad.assets = {std::make_shared<const Mesh>(cave)};
  bad.asset_index = {1};  // only asset 0 exists
  bad.transforms = {glm::mat4(1.0f)};
  GltfExport scene;
  scene.meshes = {{"cave", &cave, ""}};
  scene.instances = {&bad};
  EXPECT_EQ(encode_glb(scene).error().field, "instances[0]");
  scene.instances.clear();
  Lines odd;
  odd.positions = {{0, 0, 0}};  // half a segment
  odd.colors = {{1, 0, 0}};
  scene.lines = &odd;
  EXPECT_EQ(encode_glb(scene).error().field, "lines");
}

TEST(GltfInstances, LinesBecomeALinesPrimitiveThatDecodingSkips) {
  const Mesh cave{{{0, 0, 0}, {0, 0, 1}, {1, 0, 0}}, {}, {}, {0, 1, 2}, {}};
  Lines rays;
  rays.positions = {{0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {1, -1, 0}};
  rays.colors = {{1, 0, 0}, {1, 0, 0}, {0, 0, 1}, {0, 0, 1}};
  GltfExport scene;
  scene.meshes = {{"cave", &cave, ""}};
  scene.lines = &rays;
  const GlbDocument glb = encode_glb(scene).value();
  const std::string text(glb.bytes.begin(), glb.bytes.end());
  EXPECT_NE(text.find("\"mode\":1"), std::string::npos);
  EXPECT_NE(text.find("\"COLOR_0\""), std::string::npos);
  EXPECT_NE(text.find("\"debug_rays\""), std::string::npos);
  auto back = decode_glb(glb.bytes);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back.value().meshes.size(), 1u);  // triangles only
  EXPECT_EQ(back.value().nodes.size(), 1u);
}

}  // namespace
}  // namespace grotto::kernels
