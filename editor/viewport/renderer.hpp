// OpenGL 3.3 core renderer of a Scene into an offscreen framebuffer, shown by the viewport panel
// as an ImGui image. Needs a current GL context with editor/platform/gl.hpp loaded.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include "editor/viewport/camera.hpp"
#include "editor/viewport/scene.hpp"

namespace grotto::editor {

enum class ShadeMode { kShaded, kNormals, kUvChecker };

struct ViewOptions {
  ShadeMode shade = ShadeMode::kShaded;
  bool is_wireframe = false;
  bool is_curve_shown = true;
};

class Renderer {
 public:
  Renderer();
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }  // shader compile/link log

  // Uploads what changed since the last call (meshes are matched by identity, so a cached
  // mesh is uploaded once).
  void set_scene(const Scene& scene);
  // Draws into the offscreen target of size (w, h) pixels. Returns the colour texture id.
  unsigned render(int width, int height, const Camera& camera, const ViewOptions& options);

 private:
  struct GpuMesh {
    unsigned vao = 0, vbo = 0, ibo = 0, instance_vbo = 0;
    int index_count = 0, instance_count = 0;
    bool is_instanced = false;
  };
  void release(GpuMesh& m);
  void resize(int width, int height);

  std::string error_;
  unsigned program_ = 0, line_program_ = 0;
  unsigned fbo_ = 0, color_ = 0, depth_ = 0;
  int width_ = 0, height_ = 0;
  std::map<const void*, GpuMesh> meshes_;  // plain meshes by mesh identity
  std::vector<GpuMesh> instanced_;  // rebuilt on every scene change
  unsigned line_vao_ = 0, line_vbo_ = 0;
  int line_vertex_count_ = 0, curve_first_ = 0;
  std::vector<int> curve_counts_;
};

}  // namespace grotto::editor
