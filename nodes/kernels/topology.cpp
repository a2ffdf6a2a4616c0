#include "nodes/kernels/topology.hpp"

namespace grotto::kernels {

std::string manifold_problem(const std::vector<Triangle>& triangles, std::uint32_t vertex_count,
                             EdgeTable& table) {
  const std::string not_manifold =
      "it is not a consistently oriented 2-manifold (an edge is shared by more than two "
      "triangles, or two triangles disagree on their winding)";
  const std::size_t n = 3 * triangles.size();
  table.by_start =
      bucket_by(vertex_count, n, [&](std::size_t c) { return triangles[c / 3][c % 3]; });
  const std::vector<std::uint32_t>& offsets = table.by_start.offsets;
  const std::vector<std::uint32_t>& corners = table.by_start.items;
  auto head = [&](std::uint32_t c) { return triangles[c / 3][(c % 3 + 1) % 3]; };
  table.twin.assign(n, 0);
  for (std::uint32_t u = 0; u < vertex_count; ++u) {
    for (std::uint32_t i = offsets[u]; i < offsets[u + 1]; ++i) {
      const std::uint32_t c = corners[i];
      const std::uint32_t v = head(c);
      for (std::uint32_t j = i + 1; j < offsets[u + 1]; ++j)
        if (head(corners[j]) == v) return not_manifold;
      bool has_twin = false;
      for (std::uint32_t j = offsets[v]; j < offsets[v + 1]; ++j) {
        if (head(corners[j]) == u) {
          table.twin[c] = corners[j];
          has_twin = true;
          break;
        }
      }
      if (!has_twin) return "it is open (it has border edges)";
    }
  }
  // Around a vertex: from corner c (edge a -> b), the twin b -> a is the corner at b in the
  // next triangle, whose following corner is at a again.
  std::vector<bool> is_visited(n, false);
  std::vector<std::uint8_t> umbrellas(vertex_count, 0);
  for (std::size_t c = 0; c < n; ++c) {
    if (is_visited[c]) continue;
    if (++umbrellas[triangles[c / 3][c % 3]] > 1) {
      return "it is not a 2-manifold (two sheets of triangles meet at one vertex)";
    }
    for (std::size_t x = c; !is_visited[x];) {
      is_visited[x] = true;
      const std::uint32_t t = table.twin[x];
      x = 3 * (t / 3) + (t % 3 + 1) % 3;
    }
  }
  return "";
}

}  // namespace grotto::kernels
