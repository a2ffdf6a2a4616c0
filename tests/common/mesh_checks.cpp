#include "tests/common/mesh_checks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "nodes/kernels/math.hpp"
#include "nodes/kernels/weld.hpp"

namespace grotto::tests {
namespace {

using kernels::is_finite;

std::string describe(const glm::vec3& v) {
  std::ostringstream out;
  out << "(" << v.x << ", " << v.y << ", " << v.z << ")";
  return out.str();
}

std::uint64_t edge_key(std::uint32_t from, std::uint32_t to) {
  return (std::uint64_t{from} << 32) | to;
}

}  // namespace

::testing::AssertionResult is_well_formed(const kernels::Mesh& mesh) {
  const std::size_t n = mesh.vertex_count();
  if (mesh.indices.size() % 3 != 0) {
    return ::testing::AssertionFailure()
           << mesh.indices.size() << " indices is not a whole number of triangles";
  }
  for (std::size_t i = 0; i < mesh.indices.size(); ++i) {
    if (mesh.indices[i] >= n) {
      return ::testing::AssertionFailure() << "index " << i << " is " << mesh.indices[i]
                                           << " but the mesh has " << n << " vertices";
    }
  }
  if (!mesh.normals.empty() && mesh.normals.size() != n) {
    return ::testing::AssertionFailure()
           << mesh.normals.size() << " normals for " << n << " vertices";
  }
  if (!mesh.uvs.empty() && mesh.uvs.size() != n) {
    return ::testing::AssertionFailure() << mesh.uvs.size() << " uvs for " << n << " vertices";
  }
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult is_closed_manifold(const kernels::Mesh& mesh) {
  if (auto formed = is_well_formed(mesh); !formed) return formed;
  if (mesh.triangle_count() == 0) return ::testing::AssertionFailure() << "the mesh is empty";
  const kernels::Weld weld = kernels::weld_identical_positions(mesh.positions);

  std::vector<std::uint64_t> edges;
  edges.reserve(mesh.indices.size());
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    std::uint32_t w[3];
    for (int k = 0; k < 3; ++k) w[k] = weld.group[mesh.indices[3 * t + k]];
    if (w[0] == w[1] || w[1] == w[2] || w[0] == w[2]) {
      return ::testing::AssertionFailure()
             << "triangle " << t << " has two corners at one position after welding";
    }
    for (int k = 0; k < 3; ++k) edges.push_back(edge_key(w[k], w[(k + 1) % 3]));
  }
  std::sort(edges.begin(), edges.end());
  const auto where = [&](std::uint32_t from, std::uint32_t to) {
    std::size_t vertex = 0;
    while (weld.group[vertex] != from) ++vertex;
    std::ostringstream out;
    out << "the edge from welded vertex " << from << " at " << describe(mesh.positions[vertex])
        << " to welded vertex " << to;
    return out.str();
  };
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const auto from = static_cast<std::uint32_t>(edges[e] >> 32);
    const auto to = static_cast<std::uint32_t>(edges[e]);
    if (e + 1 < edges.size() && edges[e + 1] == edges[e]) {
      return ::testing::AssertionFailure()
             << where(from, to) << " is used twice in the same direction: inconsistent "
             << "orientation or a non-manifold edge";
    }
    if (!std::binary_search(edges.begin(), edges.end(), edge_key(to, from))) {
      return ::testing::AssertionFailure()
             << where(from, to) << " has no opposite half-edge: a hole or a flipped face";
    }
  }
  return ::testing::AssertionSuccess() << edges.size() / 2 << " edges, each used twice";
}

::testing::AssertionResult all_finite(const kernels::Mesh& mesh) {
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    if (!is_finite(mesh.positions[v])) {
      return ::testing::AssertionFailure()
             << "position " << v << " is " << describe(mesh.positions[v]);
    }
  }
  for (std::size_t v = 0; v < mesh.normals.size(); ++v) {
    if (!is_finite(mesh.normals[v])) {
      return ::testing::AssertionFailure() << "normal " << v << " is " << describe(mesh.normals[v]);
    }
  }
  for (std::size_t v = 0; v < mesh.uvs.size(); ++v) {
    if (!std::isfinite(mesh.uvs[v].x) || !std::isfinite(mesh.uvs[v].y)) {
      return ::testing::AssertionFailure() << "uv " << v << " is not finite";
    }
  }
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult normals_are_unit(const kernels::Mesh& mesh, double tolerance) {
  if (mesh.normals.size() != mesh.positions.size()) {
    return ::testing::AssertionFailure()
           << mesh.normals.size() << " normals for " << mesh.positions.size() << " vertices";
  }
  for (std::size_t v = 0; v < mesh.normals.size(); ++v) {
    const double len = glm::length(glm::dvec3(mesh.normals[v]));
    if (!(std::abs(len - 1.0) <= tolerance)) {
      return ::testing::AssertionFailure()
             << "normal " << v << " " << describe(mesh.normals[v]) << " has length " << len;
    }
  }
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult has_degenerate_triangles(const kernels::Mesh& mesh,
                                                    double relative_area) {
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const glm::dvec3 a(mesh.positions[mesh.indices[3 * t]]);
    const glm::dvec3 b(mesh.positions[mesh.indices[3 * t + 1]]);
    const glm::dvec3 c(mesh.positions[mesh.indices[3 * t + 2]]);
    const double area = 0.5 * glm::length(glm::cross(b - a, c - a));
    const double longest = std::max({glm::length(b - a), glm::length(c - b), glm::length(a - c)});
    if (a == b || b == c || a == c || area <= relative_area * longest * longest) {
      return ::testing::AssertionSuccess()
             << "triangle " << t << " at " << describe(glm::vec3(a)) << " has area " << area
             << " for a longest edge of " << longest;
    }
  }
  return ::testing::AssertionFailure() << "no degenerate triangle among " << mesh.triangle_count();
}

double signed_volume(const kernels::Mesh& mesh) {
  double six_volume = 0.0;
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const glm::dvec3 a(mesh.positions[mesh.indices[3 * t]]);
    const glm::dvec3 b(mesh.positions[mesh.indices[3 * t + 1]]);
    const glm::dvec3 c(mesh.positions[mesh.indices[3 * t + 2]]);
    six_volume += glm::dot(a, glm::cross(b, c));
  }
  return six_volume / 6.0;
}

Bounds bounds(const kernels::Mesh& mesh) {
  if (mesh.positions.empty()) return Bounds{};
  Bounds b{glm::dvec3(mesh.positions[0]), glm::dvec3(mesh.positions[0])};
  for (const glm::vec3& p : mesh.positions) {
    b.min = glm::min(b.min, glm::dvec3(p));
    b.max = glm::max(b.max, glm::dvec3(p));
  }
  return b;
}

}  // namespace grotto::tests
