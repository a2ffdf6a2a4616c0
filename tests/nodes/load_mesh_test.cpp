#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <tuple>

#include "nodes/kernels/assets.hpp"
#include "nodes/kernels/gltf.hpp"
#include "tests/nodes/node_test_util.hpp"

using namespace grotto;

namespace {

std::string load_json(const std::string& path) {
  return R"({"format": "grotto-graph", "version": 1, "nodes": {"load": {"type": "LoadMesh", "params": {"path": ")" +
         path + R"("}}}, "links": []})";
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("grotto_load_mesh_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
           "_" + name))
      .string();
}

void write_bytes(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
}

// What a LoadMesh node gives for `bytes` written to a temporary file `name`; empty (and a test
// failure) when it fails.
kernels::Mesh load_back(const std::vector<std::uint8_t>& bytes, const std::string& name) {
  const std::string path = temp_path(name);
  write_bytes(path, bytes);
  auto g = tests::load_or_die(load_json(path));
  graph::Cache cache;
  auto r = graph::evaluate(g, cache);
  std::filesystem::remove(path);
  EXPECT_TRUE(r.ok()) << r.report("load")->error.to_string();
  const auto* m = r.ok() ? tests::output_of<kernels::Mesh>(r, g, "load", "mesh") : nullptr;
  EXPECT_NE(m, nullptr);
  return m ? *m : kernels::Mesh{};
}

}  // namespace

TEST(LoadMeshNode, DeclarationHasAPathParamAndAMeshOutput) {
  const auto* d = nodes::builtin_registry().find_node("LoadMesh");
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->find_param("path")->type, graph::ParamType::kString);
  EXPECT_EQ(d->outputs.at(0).type, nodes::kMeshType);
  auto g = tests::load_or_die(load_json("rock.glb"));
  EXPECT_EQ(
      graph::save_graph(graph::load_graph(graph::save_graph(g), nodes::builtin_registry()).value()),
      graph::save_graph(g));
}

TEST(LoadMeshNode, ReadsBackWhatExportWrote) {
  // Two meshes in one file: the node merges them, offsetting the second one's indices.
  const kernels::Mesh rock = kernels::make_rock({}).value();
  const kernels::Mesh spike = kernels::make_stalactite({}).value();
  kernels::GltfExport scene;
  scene.meshes = {{"rock", &rock, ""}, {"spike", &spike, ""}};
  const kernels::Mesh loaded = load_back(kernels::encode_glb(scene).value().bytes, "two.glb");
  const kernels::Mesh* m = &loaded;
  ASSERT_EQ(m->vertex_count(), rock.vertex_count() + spike.vertex_count());
  EXPECT_EQ(m->triangle_count(), rock.triangle_count() + spike.triangle_count());
  EXPECT_EQ(m->positions[rock.vertex_count()], spike.positions[0]);
  EXPECT_EQ(m->indices[rock.indices.size()], spike.indices[0] + rock.vertex_count());
}

TEST(LoadMeshNode, ReadsAFarCaveWrittenInChunksBackInWorldSpace) {
  // A rock ~10 km out on x and z: ExportGltf's automatic rule writes it as spatial chunks whose
  // nodes carry the translation; LoadMesh must apply it and give the same float32 positions.
  kernels::Mesh far = kernels::make_rock({}).value();
  for (glm::vec3& p : far.positions) p += glm::vec3(1.0e6f, 0.0f, -1.0e6f);
  kernels::GltfExport scene;
  scene.meshes = {{"cave", &far, ""}};
  const std::vector<std::uint8_t> bytes = kernels::encode_glb(scene).value().bytes;
  const std::string text(bytes.begin(), bytes.end());
  ASSERT_NE(text.find("\"cave.chunk_"), std::string::npos) << "the file must be chunked";
  const kernels::Mesh loaded = load_back(bytes, "far.glb");
  const kernels::Mesh* m = &loaded;
  EXPECT_EQ(m->triangle_count(), far.triangle_count());
  const auto sorted = [](std::vector<glm::vec3> v) {
    std::sort(v.begin(), v.end(), [](const glm::vec3& a, const glm::vec3& b) {
      return std::tie(a.x, a.y, a.z) < std::tie(b.x, b.y, b.z);
    });
    v.erase(std::unique(v.begin(), v.end()), v.end());
    return v;
  };
  EXPECT_EQ(sorted(m->positions), sorted(far.positions));
}

TEST(LoadMeshNode, MissingOrBrokenFileNamesTheParam) {
  for (const std::string& path : {std::string(""), temp_path("does-not-exist.glb")}) {
    auto g = tests::load_or_die(load_json(path));
    graph::Cache cache;
    auto r = graph::evaluate(g, cache);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.report("load")->error.node, "load");
    EXPECT_EQ(r.report("load")->error.param, "path");
  }
  const std::string junk = temp_path("junk.glb");
  write_bytes(junk, {'n', 'o', 't', ' ', 'g', 'l', 'b'});
  auto g = tests::load_or_die(load_json(junk));
  graph::Cache cache;
  auto r = graph::evaluate(g, cache);
  std::filesystem::remove(junk);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.report("load")->error.param, "path");
  EXPECT_NE(r.report("load")->error.message.find("glTF"), std::string::npos);
}
