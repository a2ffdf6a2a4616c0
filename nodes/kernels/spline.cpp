#include "nodes/kernels/spline.hpp"

#include "graph/format.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <new>
#include <string>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>

#include "nodes/kernels/frames.hpp"

namespace grotto::kernels {
namespace {

// Two consecutive control points closer than this fraction of their distance from the origin
// are treated as one: the segment between them would collapse once stored as float.
constexpr double kCoincidentRelative = 1e-6;
// Coordinates and tangents are bounded so that every Hermite sample fits a float (|P(t)| stays
// below |P0| + |P1| + (|T0| + |T1|) / 4) and squared lengths cannot overflow a double.
constexpr double kMaxCoordinate = 1e12;
// A derivative shorter than this fraction of its segment's chord is a cusp: its direction is
// rounding noise, so the sample tangent comes from the neighbouring samples instead.
constexpr double kCuspRelative = 1e-9;

std::string point_field(std::size_t i, const char* member) {
  return "points[" + std::to_string(i) + "]." + member;
}

bool is_bounded(const glm::dvec3& v) {
  for (int c = 0; c < 3; ++c) {
    if (!std::isfinite(v[c]) || std::abs(v[c]) > kMaxCoordinate) return false;
  }
  return true;
}

double max_abs(const glm::dvec3& v) {
  return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
}

bool are_coincident(const glm::dvec3& a, const glm::dvec3& b) {
  return max_abs(b - a) <= kCoincidentRelative * std::max(max_abs(a), max_abs(b)) ||
         glm::vec3(a) == glm::vec3(b);
}

}  // namespace

std::optional<KernelError> check_spline_params(const SplineParams& params) {
  const auto& points = params.points;
  if (points.size() < 2) {
    return invalid_input("points", "A spline needs at least 2 control points, got " +
                                       std::to_string(points.size()) + "; add more points.");
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    const ControlPoint& p = points[i];
    const std::string name = "points[" + std::to_string(i) + "]";
    if (!is_bounded(p.position)) {
      return invalid_input(point_field(i, "position"),
                           "Control " + name + " has a position that is not a finite number " +
                               "within +/-1e12 cm; enter a real position.");
    }
    if (i > 0 && are_coincident(points[i - 1].position, p.position)) {
      return invalid_input(point_field(i, "position"),
                           "Control points[" + std::to_string(i - 1) + "] and " + name +
                               " coincide; move one of them apart or delete one.");
    }
    if (p.tangent) {
      if (!is_bounded(*p.tangent)) {
        return invalid_input(point_field(i, "tangent"),
                             "The tangent of control " + name + " is not a finite vector " +
                                 "within +/-1e12 cm; enter a real tangent or remove it.");
      }
      if (max_abs(*p.tangent) == 0.0) {
        return invalid_input(point_field(i, "tangent"),
                             "The tangent of control " + name + " has zero length, which " +
                                 "gives the curve no direction there; lengthen it or remove " +
                                 "it to have it derived.");
      }
    }
    if (!std::isfinite(p.radius_scale) || !(p.radius_scale > 0.0)) {
      return invalid_input(point_field(i, "radius_scale"),
                           "The radius scale of control " + name + " is " +
                               graph::format_number(p.radius_scale) +
                               "; it must be a number above 0 (1 keeps the nominal radius).");
    }
  }
  if (params.subdivisions < 1) {
    return invalid_input("subdivisions", "Subdivisions is " + std::to_string(params.subdivisions) +
                                             "; use at least 1 sample per segment.");
  }
  if (!is_bounded(params.up) || max_abs(params.up) == 0.0) {
    return invalid_input("up",
                         "The up vector must be a finite, non-zero direction; use "
                         "(0, 1, 0) for Y-up.");
  }
  // (n - 1) * subdivisions + 1 > max  <=>  n - 1 > (max - 1) / subdivisions, without overflow.
  const std::size_t segment_count = points.size() - 1;
  const auto subdivisions = static_cast<std::size_t>(params.subdivisions);
  if (params.max_sample_count == 0 ||
      segment_count > (params.max_sample_count - 1) / subdivisions) {
    return too_large("subdivisions",
                     std::to_string(segment_count) + " segments x " + std::to_string(subdivisions) +
                         " subdivisions exceed the limit of " +
                         std::to_string(params.max_sample_count) +
                         " samples; lower the subdivisions or use fewer control points.");
  }
  return std::nullopt;
}

namespace {

// Per-point tangent for the modes that use one tangent on both sides of a point.
glm::dvec3 catmull_rom_tangent(const std::vector<ControlPoint>& points, std::size_t i) {
  const std::size_t last = points.size() - 1;
  if (i == 0) return points[1].position - points[0].position;
  if (i == last) return points[last].position - points[last - 1].position;
  return (points[i + 1].position - points[i - 1].position) * 0.5;
}

// Average of the adjacent unit chord directions: the arc-length derivative estimate, which each
// segment then scales by its own chord length to get a per-unit-t tangent.
glm::dvec3 unit_chord_average(const std::vector<ControlPoint>& points, std::size_t i) {
  const std::size_t last = points.size() - 1;
  glm::dvec3 sum(0.0);
  int count = 0;
  if (i > 0) {
    sum += glm::normalize(points[i].position - points[i - 1].position);
    ++count;
  }
  if (i < last) {
    sum += glm::normalize(points[i + 1].position - points[i].position);
    ++count;
  }
  return sum / static_cast<double>(count);
}

}  // namespace

HermiteBasis hermite_basis(double t) {
  const double t2 = t * t;
  const double t3 = t2 * t;
  return HermiteBasis{2 * t3 - 3 * t2 + 1, t3 - 2 * t2 + t, -2 * t3 + 3 * t2, t3 - t2};
}

glm::dvec3 hermite_point(const glm::dvec3& p0, const glm::dvec3& t0, const glm::dvec3& p1,
                         const glm::dvec3& t1, double t) {
  const HermiteBasis h = hermite_basis(t);
  return h.h00 * p0 + h.h10 * t0 + h.h01 * p1 + h.h11 * t1;
}

glm::dvec3 hermite_derivative(const glm::dvec3& p0, const glm::dvec3& t0, const glm::dvec3& p1,
                              const glm::dvec3& t1, double t) {
  const double t2 = t * t;
  const double d00 = 6 * t2 - 6 * t;
  const double d10 = 3 * t2 - 4 * t + 1;
  const double d01 = -6 * t2 + 6 * t;
  const double d11 = 3 * t2 - 2 * t;
  return d00 * p0 + d10 * t0 + d01 * p1 + d11 * t1;
}

std::vector<SegmentTangents> segment_tangents(const std::vector<ControlPoint>& points,
                                              TangentMode mode) {
  assert(points.size() >= 2 && "segment_tangents needs at least 2 points");
  const std::size_t segment_count = points.size() - 1;
  std::vector<SegmentTangents> out(segment_count);
  for (std::size_t k = 0; k < segment_count; ++k) {
    const double chord = glm::length(points[k + 1].position - points[k].position);
    const auto derived = [&](std::size_t i) {
      return mode == TangentMode::kCatmullRom ? catmull_rom_tangent(points, i)
                                              : unit_chord_average(points, i) * chord;
    };
    const ControlPoint& a = points[k];
    const ControlPoint& b = points[k + 1];
    out[k].start = a.tangent ? *a.tangent : derived(k);
    out[k].end = b.tangent ? *b.tangent : derived(k + 1);
  }
  return out;
}

namespace {

Curve sample_checked(const SplineParams& params) {
  const auto& points = params.points;
  const std::size_t segment_count = points.size() - 1;
  const auto subdivisions = static_cast<std::size_t>(params.subdivisions);
  const std::size_t sample_count = segment_count * subdivisions + 1;
  const std::vector<SegmentTangents> tangents = segment_tangents(points, params.tangent_mode);

  std::vector<glm::dvec3> positions(sample_count);
  std::vector<glm::dvec3> unit_tangents(sample_count);  // the raw derivative until normalised
  Curve curve;
  curve.scales.resize(sample_count);
  for (std::size_t i = 0; i < sample_count; ++i) {
    // The final sample is t = 1 of the last segment; all others are t = s / subdivisions.
    const std::size_t k = std::min(i / subdivisions, segment_count - 1);
    const double t = static_cast<double>(i - k * subdivisions) / static_cast<double>(subdivisions);
    const ControlPoint& a = points[k];
    const ControlPoint& b = points[k + 1];
    const SegmentTangents& tk = tangents[k];
    positions[i] = hermite_point(a.position, tk.start, b.position, tk.end, t);
    unit_tangents[i] = hermite_derivative(a.position, tk.start, b.position, tk.end, t);
    const HermiteBasis h = hermite_basis(t);
    curve.scales[i] = static_cast<float>(h.h00 * a.radius_scale + h.h01 * b.radius_scale);
  }

  for (std::size_t i = 0; i < sample_count; ++i) {
    const std::size_t k = std::min(i / subdivisions, segment_count - 1);
    const glm::dvec3 segment_chord = points[k + 1].position - points[k].position;
    const double chord_length = glm::length(segment_chord);
    glm::dvec3 direction = unit_tangents[i];
    if (glm::length(direction) <= kCuspRelative * chord_length) {
      direction = positions[std::min(i + 1, sample_count - 1)] - positions[i > 0 ? i - 1 : 0];
      if (glm::length(direction) <= kCuspRelative * chord_length) direction = segment_chord;
    }
    unit_tangents[i] = glm::normalize(direction);
  }

  curve.rotations = rotation_minimising_frames(positions, unit_tangents, -params.up);
  curve.positions.resize(sample_count);
  curve.arc_lengths.resize(sample_count);
  double arc_length = 0.0;
  for (std::size_t i = 0; i < sample_count; ++i) {
    if (i > 0) arc_length += glm::length(positions[i] - positions[i - 1]);
    curve.positions[i] = glm::vec3(positions[i]);
    curve.arc_lengths[i] = static_cast<float>(arc_length);
  }
  return curve;
}

// A curve that runs backwards between two samples (its direction at either end points away from
// the next sample) has a cusp there: a tube swept along it would turn inside out. Tangents far
// longer than their segment (a neighbour moved far away) or pointing back cause it.
std::optional<KernelError> find_cusp(const Curve& c, const SplineParams& params) {
  const auto subdivisions = static_cast<std::size_t>(params.subdivisions);
  const std::size_t segment_count = params.points.size() - 1;
  for (std::size_t i = 0; i + 1 < c.positions.size(); ++i) {
    const glm::dvec3 step = glm::dvec3(c.positions[i + 1]) - glm::dvec3(c.positions[i]);
    const glm::dvec3 a = glm::mat3_cast(glm::dquat(c.rotations[i]))[2];
    const glm::dvec3 b = glm::mat3_cast(glm::dquat(c.rotations[i + 1]))[2];
    if (glm::dot(step, a) > 0 && glm::dot(step, b) > 0) continue;
    const std::size_t k = std::min(i / subdivisions, segment_count - 1);
    return invalid_input(point_field(k + 1, "position"),
                         "The curve between control points " + std::to_string(k) + " and " +
                             std::to_string(k + 1) +
                             " turns back on itself (a cusp): the tangents there are much "
                             "longer than the distance between the points, or point backwards. "
                             "Move point " +
                             std::to_string(k + 1) +
                             " or its neighbours so the spacing is more even, or shorten their "
                             "tangents.");
  }
  return std::nullopt;
}

}  // namespace

KernelResult<Curve> sample_spline(const SplineParams& params) {
  if (auto error = check_spline_params(params)) return *error;
  try {
    Curve curve = sample_checked(params);
    if (auto error = find_cusp(curve, params)) return *error;
    return curve;
  } catch (const std::bad_alloc&) {
    return too_large("subdivisions",
                     "Not enough memory for the samples; lower the "
                     "subdivisions or use fewer control points.");
  }
}

}  // namespace grotto::kernels
