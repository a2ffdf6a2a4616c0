// Viewport cameras: an orbit camera around a target, and a fly camera (WASD + mouse look) to
// walk inside the cave. Plain math on GLM, no GL. World is +Y up, centimetres.
#pragma once

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

namespace grotto::editor {

struct Camera {
  bool is_fly = false;
  glm::vec3 target{0};  // orbit centre
  float distance = 5000;  // orbit radius, cm
  float yaw_deg = -45, pitch_deg = 35;  // orbit and fly look direction
  glm::vec3 fly_position{0};  // fly camera eye, cm
  float fov_deg = 55;

  glm::vec3 forward() const;  // unit view direction
  glm::vec3 eye() const;
  glm::mat4 view() const;
  glm::mat4 projection(float aspect) const;

  void orbit(float dx_deg, float dy_deg);
  void pan(float dx_px, float dy_px, float viewport_height_px);
  void dolly(float wheel_steps);
  // Moves the fly camera: local axes (right, up, forward) in cm.
  void fly(const glm::vec3& local_move);
  // Looks at the box from outside (orbit mode).
  void frame(const glm::vec3& bounds_min, const glm::vec3& bounds_max);
  // Switches mode keeping the current eye and direction.
  void set_fly(bool fly);
};

// A ray from the eye through a viewport pixel (x right, y down, in [0, size)).
struct Ray {
  glm::vec3 origin, direction;
};
Ray pixel_ray(const Camera& camera, float x, float y, float width, float height);
// Projects a world point to viewport pixels; false when behind the camera.
bool project(const Camera& camera, const glm::vec3& p, float width, float height, float& x,
             float& y);

}  // namespace grotto::editor
