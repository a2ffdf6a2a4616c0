#include "editor/viewport/camera.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/trigonometric.hpp>

namespace grotto::editor {

glm::vec3 Camera::forward() const {
  const float y = glm::radians(yaw_deg), p = glm::radians(pitch_deg);
  // Orbit pitch looks down at the target from above; fly pitch is the look-up angle.
  return glm::normalize(
      glm::vec3(std::cos(p) * std::cos(y), -std::sin(p), std::cos(p) * std::sin(y)));
}

glm::vec3 Camera::eye() const { return is_fly ? fly_position : target - forward() * distance; }

glm::mat4 Camera::view() const {
  const glm::vec3 e = eye();
  return glm::lookAt(e, e + forward(), glm::vec3(0, 1, 0));
}

glm::mat4 Camera::projection(float aspect) const {
  const float near_cm = is_fly ? 2.0f : std::max(1.0f, distance * 0.001f);
  return glm::perspective(glm::radians(fov_deg), std::max(aspect, 0.01f), near_cm, near_cm * 1e5f);
}

void Camera::orbit(float dx_deg, float dy_deg) {
  yaw_deg += dx_deg;
  pitch_deg = std::clamp(pitch_deg + dy_deg, -89.0f, 89.0f);
}

void Camera::pan(float dx_px, float dy_px, float viewport_height_px) {
  const glm::vec3 f = forward();
  const glm::vec3 r = glm::normalize(glm::cross(f, glm::vec3(0, 1, 0)));
  const glm::vec3 u = glm::cross(r, f);
  const float scale =
      2.0f * distance * std::tan(glm::radians(fov_deg) * 0.5f) / std::max(viewport_height_px, 1.0f);
  const glm::vec3 d = (-dx_px * r + dy_px * u) * scale;
  if (is_fly)
    fly_position += d;
  else
    target += d;
}

void Camera::dolly(float wheel_steps) {
  if (is_fly) {
    fly_position += forward() * (wheel_steps * 100.0f);
    return;
  }
  distance = std::clamp(distance * std::pow(0.85f, wheel_steps), 10.0f, 1e7f);
}

void Camera::fly(const glm::vec3& m) {
  const glm::vec3 f = forward();
  const glm::vec3 r = glm::normalize(glm::cross(f, glm::vec3(0, 1, 0)));
  fly_position += r * m.x + glm::vec3(0, 1, 0) * m.y + f * m.z;
}

void Camera::frame(const glm::vec3& lo, const glm::vec3& hi) {
  is_fly = false;
  target = (lo + hi) * 0.5f;
  const float radius = std::max(glm::length(hi - lo) * 0.5f, 10.0f);
  distance = radius / std::sin(glm::radians(fov_deg) * 0.5f) * 1.05f;
}

void Camera::set_fly(bool fly) {
  if (fly == is_fly) return;
  if (fly) {
    fly_position = eye();
  } else {
    target = fly_position + forward() * distance;
  }
  is_fly = fly;
}

Ray pixel_ray(const Camera& c, float x, float y, float w, float h) {
  const glm::mat4 inv = glm::inverse(c.projection(w / h) * c.view());
  const float nx = 2.0f * x / w - 1.0f, ny = 1.0f - 2.0f * y / h;
  glm::vec4 a = inv * glm::vec4(nx, ny, -1, 1), b = inv * glm::vec4(nx, ny, 1, 1);
  a /= a.w;
  b /= b.w;
  return {glm::vec3(a), glm::normalize(glm::vec3(b - a))};
}

bool project(const Camera& c, const glm::vec3& p, float w, float h, float& x, float& y) {
  const glm::vec4 clip = c.projection(w / h) * c.view() * glm::vec4(p, 1);
  if (clip.w <= 1e-6f) return false;
  x = (clip.x / clip.w * 0.5f + 0.5f) * w;
  y = (0.5f - clip.y / clip.w * 0.5f) * h;
  return true;
}

}  // namespace grotto::editor
