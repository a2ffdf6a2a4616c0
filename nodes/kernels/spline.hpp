// Cubic Hermite spline (paper §3.1, eq. (1)-(2)) and its sampling into oriented samples.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include <glm/vec3.hpp>

#include "nodes/kernels/result.hpp"
#include "nodes/kernels/types.hpp"

namespace grotto::kernels {

// The four cubic Hermite basis functions of eq. (2) at t in [0, 1].
struct HermiteBasis {
  double h00 = 0, h10 = 0, h01 = 0, h11 = 0;
};
HermiteBasis hermite_basis(double t);

// Eq. (1): P(t) = h00 P0 + h10 T0 + h01 P1 + h11 T1, and its derivative dP/dt.
glm::dvec3 hermite_point(const glm::dvec3& p0, const glm::dvec3& t0, const glm::dvec3& p1,
                         const glm::dvec3& t1, double t);
glm::dvec3 hermite_derivative(const glm::dvec3& p0, const glm::dvec3& t0, const glm::dvec3& p1,
                              const glm::dvec3& t1, double t);

struct ControlPoint {
  glm::dvec3 position{0.0};            // world position, cm
  std::optional<glm::dvec3> tangent;   // explicit tangent (cm per unit t); derived when absent
  double radius_scale = 1.0;           // local radius multiplier, > 0
};

enum class TangentMode {
  // Uniform Catmull-Rom: T_i = (P_{i+1} - P_{i-1}) / 2; one-sided P_1 - P_0 at the ends.
  kCatmullRom,
  // Chord-length finite difference: the average of the two adjacent chord directions per unit
  // length, scaled by each segment's own chord, so uneven spacing does not overshoot.
  kFiniteDifference,
};

// The Hermite tangents of one segment (T0 at its start, T1 at its end), cm per unit t.
struct SegmentTangents {
  glm::dvec3 start{0.0};
  glm::dvec3 end{0.0};
};

// Tangents for each of the points.size()-1 segments. Explicit tangents are used as given on both
// segments that meet at that point; missing ones are derived with `mode`.
// Precondition: points.size() >= 2, consecutive points distinct.
std::vector<SegmentTangents> segment_tangents(const std::vector<ControlPoint>& points,
                                              TangentMode mode);

struct SplineParams {
  std::vector<ControlPoint> points;  // >= 2; consecutive points must not coincide
  TangentMode tangent_mode = TangentMode::kCatmullRom;
  int subdivisions = 16;             // samples per segment, >= 1 (paper Table 2: 16)
  glm::dvec3 up{0.0, 1.0, 0.0};      // world up; the first frame's normal is the component of
                                     // -up orthogonal to the first tangent (profile seam on the floor)
  std::size_t max_sample_count = 1u << 22;  // refuse (kTooLarge) above this many samples
};

// Samples the spline at `subdivisions` evenly spaced t per segment plus the final point, giving
// (points-1)*subdivisions+1 samples. Frames are rotation-minimising (double reflection, Wang et
// al. 2008): no twist or flip through loops or vertical stretches. Radius scale is interpolated
// with the h01 smoothstep between control points. Arc length is the cumulative chord length.
// Errors: kInvalidInput naming "points", "points[i].position", "points[i].tangent",
// "points[i].radius_scale", "subdivisions" or "up" (zero or not finite), or
// "points[i].position" when the curve turns back on itself before point i (a cusp: a swept
// tube would turn inside out there); kTooLarge naming
// "subdivisions".
KernelResult<Curve> sample_spline(const SplineParams& params);

// The validation sample_spline runs first, without sampling: the first problem, or nullopt.
// Lets a node check its params when a graph is loaded, before anything is evaluated.
std::optional<KernelError> check_spline_params(const SplineParams& params);

}  // namespace grotto::kernels
