#include "editor/viewport/renderer.hpp"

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
  if (fbo_) gl::DeleteFramebuffers(1, &fbo_);
  if (color_) gl::DeleteTextures(1, &color_);
  if (depth_) gl::DeleteRenderbuffers(1, &depth_);
}

void Renderer::release(GpuMesh& m) {
  gl::DeleteVertexArrays(1, &m.vao);
  gl::DeleteBuffers(1, &m.vbo);
  gl::DeleteBuffers(1, &m.ibo);
  if (m.instance_vbo) gl::DeleteBuffers(1, &m.instance_vbo);
  m = {};
}

void Renderer::set_scene(const Scene& scene) {
  std::map<const void*, GpuMesh> kept;
  for (auto& m : instanced_) release(m);
  instanced_.clear();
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
    if (auto it = meshes_.find(key); it != meshes_.end()) {
      kept[key] = it->second;
      meshes_.erase(it);
      continue;
    }
    GpuMesh g;
    upload_mesh(*sm.mesh, g.vao, g.vbo, g.ibo);
    g.index_count = static_cast<int>(sm.mesh->indices.size());
    kept[key] = g;
  }
  for (auto& [k, m] : meshes_) release(m);
  meshes_ = std::move(kept);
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

void Renderer::resize(int w, int h) {
  if (w == width_ && h == height_ && fbo_) return;
  width_ = w;
  height_ = h;
  if (!fbo_) {
    gl::GenFramebuffers(1, &fbo_);
    gl::GenTextures(1, &color_);
    gl::GenRenderbuffers(1, &depth_);
  }
  gl::BindTexture(GL_TEXTURE_2D, color_);
  gl::TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  gl::BindRenderbuffer(GL_RENDERBUFFER, depth_);
  gl::RenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w, h);
  gl::BindFramebuffer(GL_FRAMEBUFFER, fbo_);
  gl::FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color_, 0);
  gl::FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_);
  if (gl::CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    error_ = "the viewport framebuffer is incomplete";
  gl::BindFramebuffer(GL_FRAMEBUFFER, 0);
}

unsigned Renderer::render(int w, int h, const Camera& camera, const ViewOptions& o) {
  if (w < 1 || h < 1 || !ok()) return color_;
  resize(w, h);
  gl::BindFramebuffer(GL_FRAMEBUFFER, fbo_);
  gl::Viewport(0, 0, w, h);
  gl::ClearColor(0.11f, 0.12f, 0.14f, 1.0f);
  gl::Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  gl::Enable(GL_DEPTH_TEST);
  gl::DepthFunc(GL_LESS);
  gl::Disable(GL_CULL_FACE);
  gl::Disable(GL_SCISSOR_TEST);
  gl::Disable(GL_BLEND);
  const glm::mat4 vp =
      camera.projection(static_cast<float>(w) / static_cast<float>(h)) * camera.view();
  const glm::vec3 eye = camera.eye();

  gl::UseProgram(program_);
  gl::UniformMatrix4fv(gl::GetUniformLocation(program_, "u_view_proj"), 1, GL_FALSE,
                       glm::value_ptr(vp));
  gl::Uniform3f(gl::GetUniformLocation(program_, "u_eye"), eye.x, eye.y, eye.z);
  gl::Uniform1i(gl::GetUniformLocation(program_, "u_mode"), static_cast<int>(o.shade));
  const int flat = gl::GetUniformLocation(program_, "u_flat");
  const int instanced = gl::GetUniformLocation(program_, "u_is_instanced");
  auto draw_all = [&] {
    gl::Uniform1i(instanced, 0);
    for (const auto& [k, m] : meshes_) {
      gl::BindVertexArray(m.vao);
      gl::DrawElements(GL_TRIANGLES, m.index_count, GL_UNSIGNED_INT, nullptr);
    }
    gl::Uniform1i(instanced, 1);
    for (const auto& m : instanced_) {
      gl::BindVertexArray(m.vao);
      gl::DrawElementsInstanced(GL_TRIANGLES, m.index_count, GL_UNSIGNED_INT, nullptr,
                                m.instance_count);
    }
  };
  gl::Uniform4f(flat, 0, 0, 0, 0);
  gl::Enable(GL_POLYGON_OFFSET_FILL);
  gl::PolygonOffset(1.0f, 1.0f);
  draw_all();
  gl::Disable(GL_POLYGON_OFFSET_FILL);
  if (o.is_wireframe) {
    gl::PolygonMode(GL_FRONT_AND_BACK, GL_LINE);
    gl::Uniform4f(flat, 0.05f, 0.05f, 0.06f, 1.0f);
    draw_all();
    gl::PolygonMode(GL_FRONT_AND_BACK, GL_FILL);
  }

  if (line_vertex_count_ > 0) {
    gl::UseProgram(line_program_);
    gl::UniformMatrix4fv(gl::GetUniformLocation(line_program_, "u_view_proj"), 1, GL_FALSE,
                         glm::value_ptr(vp));
    gl::BindVertexArray(line_vao_);
    if (curve_first_ > 0) gl::DrawArrays(GL_LINES, 0, curve_first_);
    if (o.is_curve_shown) {
      gl::Disable(GL_DEPTH_TEST);  // the guide curve runs inside the tube: always visible
      int first = curve_first_;
      for (int n : curve_counts_) {
        gl::DrawArrays(GL_LINE_STRIP, first, n);
        first += n;
      }
    }
  }
  gl::BindVertexArray(0);
  gl::UseProgram(0);
  gl::Disable(GL_DEPTH_TEST);
  gl::BindFramebuffer(GL_FRAMEBUFFER, 0);
  return color_;
}

}  // namespace grotto::editor
