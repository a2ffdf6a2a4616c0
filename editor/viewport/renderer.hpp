// OpenGL 3.3 core renderer of a Scene into an offscreen framebuffer, shown by the viewport panel
// as an ImGui image. Needs a current GL context with editor/platform/gl.hpp loaded.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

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
  // mesh is uploaded once). Abandons a picture in progress.
  void set_scene(const Scene& scene);

  // Pictures are drawn in slices, so that a big cave (hundreds of thousands of triangles, a
  // third of a second on software GL) never holds up a frame: start() begins a picture of size
  // (w, h) pixels into a back target, each step() draws slices of it for about `budget_ms`, and
  // when the last slice is drawn the back target becomes the front one, which blit() copies. A
  // small scene is drawn whole by the first step. start() abandons a picture in progress.
  // `is_coarse`: draw the coarse index buffers (set_coarse) where a mesh has one.
  void start(int width, int height, const Camera& camera, const ViewOptions& options,
             bool is_coarse = false);
  // Returns true when the picture is finished (then blit() copies it), false while slices
  // remain or when no picture is in progress.
  bool step(double budget_ms);
  bool is_drawing() const { return is_drawing_; }
  // Uploads coarse index buffers for the meshes of `scene`, the scene last given to
  // set_scene(): `indices` has one buffer per scene mesh (empty = draw it whole). set_scene()
  // drops them. A full picture in progress goes on; a coarse one is abandoned.
  void set_coarse(const Scene& scene, const std::vector<std::vector<std::uint32_t>>& indices);
  bool has_coarse() const { return has_coarse_; }
  // Copies the last finished picture into the bound draw framebuffer, its lower-left corner at
  // (x, y) and scaled to (width, height) framebuffer pixels (both rows start at the bottom). On
  // software GL a blit is a copy, much cheaper than the textured, blended quad of an ImGui image
  // of the same size. Obeys the scissor box; restores the read framebuffer binding.
  void blit(int x, int y, int width, int height) const;

 private:
  struct GpuMesh {
    unsigned vao = 0, vbo = 0, ibo = 0, instance_vbo = 0;
    int index_count = 0, instance_count = 0;
    unsigned coarse_ibo = 0;  // over the same vertices; 0 = none
    int coarse_index_count = 0;
    bool is_instanced = false;
    // Measured for this mesh, full and coarse (0: not yet, the renderer's rate stands in). A
    // cave's big triangles cost far more than an asset's small ones: one rate for all made
    // slices overrun their budget two- or threefold.
    double triangles_per_ms[2] = {0, 0};
  };
  struct Target {
    unsigned fbo = 0, color = 0, depth = 0;
    int width = 0, height = 0;
  };
  void release(GpuMesh& m);
  void resize(Target& t, int width, int height);
  // Binds the back target and sets the mesh program's state for the picture in progress.
  void bind_picture();
  // Draws about the next `triangles` triangles of the mesh passes (at least one triangle, or one
  // instance); returns how many it drew.
  long draw_slice(long triangles);
  void draw_lines();

  std::string error_;
  unsigned program_ = 0, line_program_ = 0;
  Target targets_[2];
  int front_ = 0;  // targets_[front_] holds the last finished picture
  // The picture in progress: its camera and options, and how far the mesh passes got. Pass 0
  // fills, pass 1 draws the wireframe (when shown); each pass walks the plain meshes, then the
  // instanced ones, by triangles (plain) or by instances (instanced).
  bool is_drawing_ = false, is_coarse_ = false, has_coarse_ = false;
  Camera camera_;
  ViewOptions options_;
  int pass_ = 0;
  std::size_t item_ = 0;
  long offset_ = 0;  // triangles (plain) or instances (instanced) of item_ already drawn
  std::vector<GpuMesh*> items_;
  // Measured, for sizing slices: full pictures and coarse ones (mostly small instances) apart.
  double triangles_per_ms_[2] = {2000, 2000};
  std::map<const void*, GpuMesh> meshes_;  // plain meshes by mesh identity
  std::vector<GpuMesh> instanced_;  // rebuilt on every scene change
  unsigned line_vao_ = 0, line_vbo_ = 0;
  int line_vertex_count_ = 0, curve_first_ = 0;
  std::vector<int> curve_counts_;
};

}  // namespace grotto::editor
