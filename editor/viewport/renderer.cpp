#include "editor/viewport/renderer.hpp"

#include <algorithm>
#include <chrono>
#include <vector>

#include <glm/gtc/type_ptr.hpp>

#include "editor/platform/gl.hpp"
#include "nodes/kernels/types.hpp"

namespace grotto::editor {
namespace {

// Two-sided headlight: the cave is seen from outside and from inside the passage.
constexpr const char* kMeshVs = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_uv;
layout(location = 3) in mat4 a_instance;
uniform mat4 u_view_proj;
uniform int u_is_instanced;
out vec3 v_normal;
out vec3 v_world;
out vec2 v_uv;
void main() {
  mat4 model = u_is_instanced != 0 ? a_instance : mat4(1.0);
  vec4 world = model * vec4(a_position, 1.0);
  v_world = world.xyz;
  v_normal = mat3(model) * a_normal;
  v_uv = a_uv;
  gl_Position = u_view_proj * world;
}
)";

constexpr const char* kMeshFs = R"(#version 330 core
in vec3 v_normal;
in vec3 v_world;
in vec2 v_uv;
uniform vec3 u_eye;
uniform int u_mode;
uniform vec4 u_flat;
out vec4 o_color;
void main() {
  if (u_flat.a > 0.0) { o_color = u_flat; return; }
  vec3 n = normalize(v_normal);
  vec3 l = normalize(u_eye - v_world);
  float d = abs(dot(n, l));
  if (u_mode == 1) { o_color = vec4(n * 0.5 + 0.5, 1.0); return; }
  vec3 base = vec3(0.72, 0.66, 0.58);
  if (u_mode == 2) {
    vec2 c = floor(v_uv * 8.0);
    base = mod(c.x + c.y, 2.0) < 1.0 ? vec3(0.9) : vec3(0.25, 0.3, 0.45);
  }
  o_color = vec4(base * (0.18 + 0.82 * d), 1.0);
}
)";

constexpr const char* kLineVs = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_color;
uniform mat4 u_view_proj;
out vec3 v_color;
void main() { v_color = a_color; gl_Position = u_view_proj * vec4(a_position, 1.0); }
)";

constexpr const char* kLineFs = R"(#version 330 core
in vec3 v_color;
out vec4 o_color;
void main() { o_color = vec4(v_color, 1.0); }
)";

unsigned compile(GLenum kind, const char* src, std::string& error) {
  const unsigned s = gl::CreateShader(kind);
  gl::ShaderSource(s, 1, &src, nullptr);
  gl::CompileShader(s);
  GLint ok = 0;
  gl::GetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[1024] = {};
    gl::GetShaderInfoLog(s, sizeof log, nullptr, log);
    error += log;
  }
  return s;
}

unsigned link(const char* vs, const char* fs, std::string& error) {
  const unsigned v = compile(GL_VERTEX_SHADER, vs, error);
  const unsigned f = compile(GL_FRAGMENT_SHADER, fs, error);
  const unsigned p = gl::CreateProgram();
  gl::AttachShader(p, v);
  gl::AttachShader(p, f);
  gl::LinkProgram(p);
  GLint ok = 0;
  gl::GetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[1024] = {};
    gl::GetProgramInfoLog(p, sizeof log, nullptr, log);
    error += log;
  }
  gl::DeleteShader(v);
  gl::DeleteShader(f);
  return p;
}

// Interleaves position, normal, uv (8 floats per vertex); missing normals/uvs become zero.
std::vector<float> interleave(const kernels::Mesh& m) {
  std::vector<float> v(m.positions.size() * 8, 0.0f);
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    float* o = &v[i * 8];
    o[0] = m.positions[i].x, o[1] = m.positions[i].y, o[2] = m.positions[i].z;
    if (i < m.normals.size()) o[3] = m.normals[i].x, o[4] = m.normals[i].y, o[5] = m.normals[i].z;
    if (i < m.uvs.size()) o[6] = m.uvs[i].x, o[7] = m.uvs[i].y;
  }
  return v;
}

void upload_mesh(const kernels::Mesh& m, unsigned& vao, unsigned& vbo, unsigned& ibo) {
  gl::GenVertexArrays(1, &vao);
  gl::BindVertexArray(vao);
  gl::GenBuffers(1, &vbo);
  gl::BindBuffer(GL_ARRAY_BUFFER, vbo);
  const auto v = interleave(m);
  gl::BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(v.size() * sizeof(float)), v.data(),
                 GL_STATIC_DRAW);
  gl::EnableVertexAttribArray(0);
  gl::VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 32, reinterpret_cast<void*>(0));
  gl::EnableVertexAttribArray(1);
  gl::VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 32, reinterpret_cast<void*>(12));
  gl::EnableVertexAttribArray(2);
  gl::VertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, 32, reinterpret_cast<void*>(24));
  gl::GenBuffers(1, &ibo);
  gl::BindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo);
  gl::BufferData(GL_ELEMENT_ARRAY_BUFFER,
                 static_cast<GLsizeiptr>(m.indices.size() * sizeof(std::uint32_t)),
                 m.indices.data(), GL_STATIC_DRAW);
}

}  // namespace

Renderer::Renderer() {
  program_ = link(kMeshVs, kMeshFs, error_);
  line_program_ = link(kLineVs, kLineFs, error_);
  gl::GenVertexArrays(1, &line_vao_);
  gl::GenBuffers(1, &line_vbo_);
}

Renderer::~Renderer() {
  for (auto& [k, m] : meshes_) release(m);
  for (auto& m : instanced_) release(m);
  gl::DeleteProgram(program_);
  gl::DeleteProgram(line_program_);
  gl::DeleteVertexArrays(1, &line_vao_);
  gl::DeleteBuffers(1, &line_vbo_);
  for (auto& t : targets_) {
    if (t.fbo) gl::DeleteFramebuffers(1, &t.fbo);
    if (t.color) gl::DeleteTextures(1, &t.color);
    if (t.depth) gl::DeleteRenderbuffers(1, &t.depth);
  }
}

void Renderer::release(GpuMesh& m) {
  gl::DeleteVertexArrays(1, &m.vao);
  gl::DeleteBuffers(1, &m.vbo);
  gl::DeleteBuffers(1, &m.ibo);
  if (m.instance_vbo) gl::DeleteBuffers(1, &m.instance_vbo);
  if (m.coarse_ibo) gl::DeleteBuffers(1, &m.coarse_ibo);
  m = {};
}

void Renderer::set_scene(const Scene& scene) {
  is_drawing_ = false;  // its slices name meshes released below
  std::map<const void*, GpuMesh> kept;
  for (auto& m : instanced_) release(m);
  instanced_.clear();
  // Meshes that are not in the new scene go first: the new buffers then reuse their memory
  // (kept by the allocator) instead of faulting in fresh pages, 10-15 us each on a VM.
  for (auto it = meshes_.begin(); it != meshes_.end();) {
    const bool is_shown = std::any_of(scene.meshes.begin(), scene.meshes.end(), [&](const SceneMesh& sm) {
      return sm.mesh && sm.transforms.empty() && sm.mesh.get() == it->first;
    });
    if (is_shown) {
      ++it;
    } else {
      release(it->second);
      it = meshes_.erase(it);
    }
  }
  for (const auto& sm : scene.meshes) {
    if (!sm.mesh) continue;
    if (!sm.transforms.empty()) {
      GpuMesh g;
      upload_mesh(*sm.mesh, g.vao, g.vbo, g.ibo);
      gl::GenBuffers(1, &g.instance_vbo);
      gl::BindBuffer(GL_ARRAY_BUFFER, g.instance_vbo);
      gl::BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(sm.transforms.size() * sizeof(float)),
                     sm.transforms.data(), GL_STATIC_DRAW);
      for (int c = 0; c < 4; ++c) {
        gl::EnableVertexAttribArray(3 + c);
        gl::VertexAttribPointer(3 + c, 4, GL_FLOAT, GL_FALSE, 64,
                                reinterpret_cast<void*>(static_cast<std::uintptr_t>(16 * c)));
        gl::VertexAttribDivisor(3 + c, 1);
      }
      g.index_count = static_cast<int>(sm.mesh->indices.size());
      g.instance_count = static_cast<int>(sm.transforms.size() / 16);
      g.is_instanced = true;
      instanced_.push_back(g);
      continue;
    }
    const void* key = sm.mesh.get();
    if (kept.count(key)) continue;  // the same mesh twice: one upload
    if (auto it = meshes_.find(key); it != meshes_.end()) {
      if (it->second.coarse_ibo) gl::DeleteBuffers(1, &it->second.coarse_ibo);
      it->second.coarse_ibo = 0;
      it->second.coarse_index_count = 0;
      kept[key] = it->second;
      meshes_.erase(it);
      continue;
    }
    GpuMesh g;
    upload_mesh(*sm.mesh, g.vao, g.vbo, g.ibo);
    g.index_count = static_cast<int>(sm.mesh->indices.size());
    kept[key] = g;
  }
  // What is left of meshes_ was released before the uploads, or moved into `kept`.
  meshes_ = std::move(kept);
  has_coarse_ = false;
  // Debug lines, then curves as line strips, in one buffer: position + colour.
  std::vector<float> lines;
  for (std::size_t i = 0; i < scene.line_positions.size(); ++i) {
    const auto& p = scene.line_positions[i];
    const auto& c = scene.line_colors[i];
    lines.insert(lines.end(), {p.x, p.y, p.z, c.x, c.y, c.z});
  }
  curve_first_ = static_cast<int>(scene.line_positions.size());
  curve_counts_.clear();
  for (const auto& curve : scene.curves) {
    for (const auto& p : curve.positions)
      lines.insert(lines.end(), {p.x, p.y, p.z, 1.0f, 0.8f, 0.2f});
    curve_counts_.push_back(static_cast<int>(curve.positions.size()));
  }
  line_vertex_count_ = static_cast<int>(lines.size() / 6);
  gl::BindVertexArray(line_vao_);
  gl::BindBuffer(GL_ARRAY_BUFFER, line_vbo_);
  gl::BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(lines.size() * sizeof(float)),
                 lines.data(), GL_DYNAMIC_DRAW);
  gl::EnableVertexAttribArray(0);
  gl::VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 24, reinterpret_cast<void*>(0));
  gl::EnableVertexAttribArray(1);
  gl::VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 24, reinterpret_cast<void*>(12));
  gl::BindVertexArray(0);
}

void Renderer::set_coarse(const Scene& scene,
                          const std::vector<std::vector<std::uint32_t>>& indices) {
  if (is_coarse_) is_drawing_ = false;  // its slices are counted in the buffers replaced here
  std::size_t instanced = 0;
  for (std::size_t i = 0; i < scene.meshes.size() && i < indices.size(); ++i) {
    const SceneMesh& sm = scene.meshes[i];
    if (!sm.mesh) continue;
    GpuMesh* g = nullptr;
    if (!sm.transforms.empty()) {
      if (instanced < instanced_.size()) g = &instanced_[instanced];
      ++instanced;
    } else if (auto it = meshes_.find(sm.mesh.get()); it != meshes_.end()) {
      g = &it->second;
    }
    if (!g || indices[i].empty()) continue;
    // Uploaded through a target that is no vertex array's state (the element buffer binding
    // is, and in a core context there is none without one); draw_slice binds it.
    if (!g->coarse_ibo) gl::GenBuffers(1, &g->coarse_ibo);
    gl::BindBuffer(GL_COPY_WRITE_BUFFER, g->coarse_ibo);
    gl::BufferData(GL_COPY_WRITE_BUFFER,
                   static_cast<GLsizeiptr>(indices[i].size() * sizeof(std::uint32_t)),
                   indices[i].data(), GL_STATIC_DRAW);
    gl::BindBuffer(GL_COPY_WRITE_BUFFER, 0);
    g->coarse_index_count = static_cast<int>(indices[i].size());
  }
  has_coarse_ = true;
}

void Renderer::resize(Target& t, int w, int h) {
  if (w == t.width && h == t.height && t.fbo) return;
  t.width = w;
  t.height = h;
  if (!t.fbo) {
    gl::GenFramebuffers(1, &t.fbo);
    gl::GenTextures(1, &t.color);
    gl::GenRenderbuffers(1, &t.depth);
  }
  gl::BindTexture(GL_TEXTURE_2D, t.color);
  gl::TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  gl::BindRenderbuffer(GL_RENDERBUFFER, t.depth);
  gl::RenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w, h);
  gl::BindFramebuffer(GL_FRAMEBUFFER, t.fbo);
  gl::FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, t.color, 0);
  gl::FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, t.depth);
  if (gl::CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    error_ = "the viewport framebuffer is incomplete";
  gl::BindFramebuffer(GL_FRAMEBUFFER, 0);
}

void Renderer::blit(int x, int y, int w, int h) const {
  const Target& front = targets_[front_];
  if (!front.fbo || w < 1 || h < 1) return;
  gl::BindFramebuffer(GL_READ_FRAMEBUFFER, front.fbo);
  const bool is_same_size = w == front.width && h == front.height;
  gl::BlitFramebuffer(0, 0, front.width, front.height, x, y, x + w, y + h, GL_COLOR_BUFFER_BIT,
                      is_same_size ? GL_NEAREST : GL_LINEAR);
  gl::BindFramebuffer(GL_READ_FRAMEBUFFER, 0);
}

void Renderer::start(int w, int h, const Camera& camera, const ViewOptions& o, bool is_coarse) {
  is_drawing_ = false;
  is_coarse_ = is_coarse && has_coarse_;
  if (w < 1 || h < 1 || !ok()) return;
  Target& back = targets_[1 - front_];
  resize(back, w, h);
  camera_ = camera;
  options_ = o;
  pass_ = 0;
  item_ = 0;
  offset_ = 0;
  items_.clear();
  for (auto& [k, m] : meshes_) items_.push_back(&m);
  for (auto& m : instanced_) items_.push_back(&m);
  gl::BindFramebuffer(GL_FRAMEBUFFER, back.fbo);
  gl::Viewport(0, 0, w, h);
  gl::Disable(GL_SCISSOR_TEST);
  gl::ClearColor(0.11f, 0.12f, 0.14f, 1.0f);
  gl::Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  gl::BindFramebuffer(GL_FRAMEBUFFER, 0);
  is_drawing_ = true;
}

void Renderer::bind_picture() {
  const Target& back = targets_[1 - front_];
  gl::BindFramebuffer(GL_FRAMEBUFFER, back.fbo);
  gl::Viewport(0, 0, back.width, back.height);
  gl::Enable(GL_DEPTH_TEST);
  gl::DepthFunc(GL_LESS);
  gl::Disable(GL_CULL_FACE);
  gl::Disable(GL_SCISSOR_TEST);
  gl::Disable(GL_BLEND);
  const glm::mat4 vp =
      camera_.projection(static_cast<float>(back.width) / static_cast<float>(back.height)) *
      camera_.view();
  const glm::vec3 eye = camera_.eye();
  gl::UseProgram(program_);
  gl::UniformMatrix4fv(gl::GetUniformLocation(program_, "u_view_proj"), 1, GL_FALSE,
                       glm::value_ptr(vp));
  gl::Uniform3f(gl::GetUniformLocation(program_, "u_eye"), eye.x, eye.y, eye.z);
  gl::Uniform1i(gl::GetUniformLocation(program_, "u_mode"), static_cast<int>(options_.shade));
}

long Renderer::draw_slice(long triangles) {
  const GpuMesh& m = *items_[item_];
  const int flat = gl::GetUniformLocation(program_, "u_flat");
  if (pass_ == 0) {
    gl::Uniform4f(flat, 0, 0, 0, 0);
    gl::Enable(GL_POLYGON_OFFSET_FILL);
    gl::PolygonOffset(1.0f, 1.0f);
  } else {
    gl::PolygonMode(GL_FRONT_AND_BACK, GL_LINE);
    gl::Uniform4f(flat, 0.05f, 0.05f, 0.06f, 1.0f);
  }
  gl::Uniform1i(gl::GetUniformLocation(program_, "u_is_instanced"), m.is_instanced ? 1 : 0);
  gl::BindVertexArray(m.vao);
  // The element buffer is the vertex array's state: bind the one this picture draws.
  const bool is_coarse = is_coarse_ && m.coarse_ibo != 0;
  gl::BindBuffer(GL_ELEMENT_ARRAY_BUFFER, is_coarse ? m.coarse_ibo : m.ibo);
  const long mesh_triangles = (is_coarse ? m.coarse_index_count : m.index_count) / 3;
  long drawn = 0;
  if (!m.is_instanced) {
    const long n = std::min(std::max(triangles, 1L), mesh_triangles - offset_);
    gl::DrawElements(GL_TRIANGLES, static_cast<int>(n * 3), GL_UNSIGNED_INT,
                     reinterpret_cast<void*>(static_cast<std::uintptr_t>(offset_ * 3 * 4)));
    offset_ += n;
    drawn = n;
    if (offset_ >= mesh_triangles) ++item_, offset_ = 0;
  } else {
    // No base instance in GL 3.3: point the per-instance attributes at the first one drawn.
    const long n = std::min(std::max(triangles / std::max(mesh_triangles, 1L), 1L),
                            static_cast<long>(m.instance_count) - offset_);
    gl::BindBuffer(GL_ARRAY_BUFFER, m.instance_vbo);
    for (int c = 0; c < 4; ++c)
      gl::VertexAttribPointer(
          3 + c, 4, GL_FLOAT, GL_FALSE, 64,
          reinterpret_cast<void*>(static_cast<std::uintptr_t>(offset_ * 64 + 16 * c)));
    gl::DrawElementsInstanced(GL_TRIANGLES, static_cast<int>(mesh_triangles * 3), GL_UNSIGNED_INT,
                              nullptr,
                              static_cast<int>(n));
    offset_ += n;
    drawn = n * mesh_triangles;
    if (offset_ >= m.instance_count) ++item_, offset_ = 0;
  }
  if (pass_ == 0)
    gl::Disable(GL_POLYGON_OFFSET_FILL);
  else
    gl::PolygonMode(GL_FRONT_AND_BACK, GL_FILL);
  if (item_ >= items_.size()) {
    item_ = 0;
    ++pass_;
  }
  return drawn;
}

void Renderer::draw_lines() {
  if (line_vertex_count_ <= 0) return;
  const Target& back = targets_[1 - front_];
  const glm::mat4 vp =
      camera_.projection(static_cast<float>(back.width) / static_cast<float>(back.height)) *
      camera_.view();
  gl::UseProgram(line_program_);
  gl::UniformMatrix4fv(gl::GetUniformLocation(line_program_, "u_view_proj"), 1, GL_FALSE,
                       glm::value_ptr(vp));
  gl::BindVertexArray(line_vao_);
  if (curve_first_ > 0) gl::DrawArrays(GL_LINES, 0, curve_first_);
  if (options_.is_curve_shown) {
    gl::Disable(GL_DEPTH_TEST);  // the guide curve runs inside the tube: always visible
    int first = curve_first_;
    for (int n : curve_counts_) {
      gl::DrawArrays(GL_LINE_STRIP, first, n);
      first += n;
    }
  }
}

bool Renderer::step(double budget_ms) {
  if (!is_drawing_) return false;
  using Clock = std::chrono::steady_clock;
  const auto begin = Clock::now();
  auto elapsed_ms = [&] {
    return std::chrono::duration<double, std::milli>(Clock::now() - begin).count();
  };
  bind_picture();
  const int pass_count = options_.is_wireframe ? 2 : 1;
  const int kind = is_coarse_ ? 1 : 0;
  double& overall = triangles_per_ms_[kind];
  long drawn = 0;
  while (pass_ < pass_count && !items_.empty()) {
    const double left_ms = budget_ms - elapsed_ms();
    if (left_ms <= 0) break;
    GpuMesh& item = *items_[item_];
    double& rate = item.triangles_per_ms[kind] > 0 ? item.triangles_per_ms[kind] : overall;
    // Three quarters of what the time left holds at the mesh's measured rate, so that a
    // misjudged rate (a new camera, the first slice's clear) seldom overshoots; stop when what
    // is left would hold less than 2,000 triangles.
    if (drawn > 0 && left_ms * rate < 2000) break;
    const double slice_begin_ms = elapsed_ms();
    const long n = draw_slice(static_cast<long>(std::max(1000.0, 0.75 * left_ms * rate)));
    drawn += n;
    // Software GL draws asynchronously: finish, so that the time measured is the slice's.
    gl::Finish();
    if (const double ms = elapsed_ms() - slice_begin_ms; ms > 0.5 && n > 0) {
      const double measured = std::clamp(n / ms, 100.0, 1e7);
      item.triangles_per_ms[kind] =
          item.triangles_per_ms[kind] > 0 ? 0.5 * item.triangles_per_ms[kind] + 0.5 * measured
                                          : measured;
      overall = 0.5 * overall + 0.5 * measured;
    }
  }
  bool is_finished = pass_ >= pass_count || items_.empty();
  if (is_finished) {
    draw_lines();
    front_ = 1 - front_;
    is_drawing_ = false;
  }
  gl::BindVertexArray(0);
  gl::UseProgram(0);
  gl::Disable(GL_DEPTH_TEST);
  gl::BindFramebuffer(GL_FRAMEBUFFER, 0);
  return is_finished;
}

}  // namespace grotto::editor
