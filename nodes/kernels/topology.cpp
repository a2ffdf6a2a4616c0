#include "nodes/kernels/topology.hpp"

#include <algorithm>
#include <atomic>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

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
  // Each edge's head, in the buckets' order: the searches below then read one short run of
  // memory per vertex instead of a triangle per corner.
  std::vector<std::uint32_t> heads(n);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const auto& r) {
    for (std::size_t i = r.begin(); i < r.end(); ++i) {
      const std::uint32_t c = corners[i];
      heads[i] = triangles[c / 3][(c % 3 + 1) % 3];
    }
  });
  table.twin.assign(n, 0);
  // Vertices in parallel ranges. The problem reported is the one a pass in vertex order meets
  // first: each vertex's problem is found in corner order, and the lowest such vertex wins
  // (kept as 2 * vertex + kind, kind 0 a repeated edge, 1 a border edge).
  constexpr std::uint64_t kNone = ~std::uint64_t{0};
  std::atomic<std::uint64_t> first_problem{kNone};
  tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, vertex_count), [&](const auto& r) {
    for (std::uint32_t u = r.begin(); u < r.end(); ++u) {
      if (2 * std::uint64_t{u} > first_problem.load(std::memory_order_relaxed)) return;
      std::uint64_t problem = kNone;
      for (std::uint32_t i = offsets[u]; i < offsets[u + 1] && problem == kNone; ++i) {
        const std::uint32_t c = corners[i];
        const std::uint32_t v = heads[i];
        for (std::uint32_t j = i + 1; j < offsets[u + 1]; ++j)
          if (heads[j] == v) problem = 2 * std::uint64_t{u};
        if (problem != kNone) break;
        bool has_twin = false;
        for (std::uint32_t j = offsets[v]; j < offsets[v + 1]; ++j) {
          if (heads[j] == u) {
            table.twin[c] = corners[j];
            has_twin = true;
            break;
          }
        }
        if (!has_twin) problem = 2 * std::uint64_t{u} + 1;
      }
      if (problem == kNone) continue;
      std::uint64_t seen = first_problem.load(std::memory_order_relaxed);
      while (problem < seen && !first_problem.compare_exchange_weak(seen, problem)) {
      }
      return;
    }
  });
  if (first_problem != kNone)
    return (first_problem & 1) == 0 ? not_manifold : "it is open (it has border edges)";
  // Around a vertex: from corner c (edge a -> b), the twin b -> a is the corner at b in the
  // next triangle, whose following corner is at a again. So each cycle stays at one vertex, and
  // a vertex is one umbrella when its corners form one cycle (checked per vertex, in parallel).
  std::vector<std::uint8_t> is_visited(n, 0);
  std::atomic<bool> has_two_sheets{false};
  tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, vertex_count), [&](const auto& r) {
    for (std::uint32_t u = r.begin(); u < r.end(); ++u) {
      int umbrellas = 0;
      for (std::uint32_t i = offsets[u]; i < offsets[u + 1]; ++i) {
        const std::uint32_t c = corners[i];
        if (is_visited[c]) continue;
        if (++umbrellas > 1) {
          has_two_sheets.store(true, std::memory_order_relaxed);
          return;
        }
        for (std::size_t x = c; !is_visited[x];) {
          is_visited[x] = 1;
          const std::uint32_t t = table.twin[x];
          x = 3 * (t / 3) + (t % 3 + 1) % 3;
        }
      }
    }
  });
  if (has_two_sheets) return "it is not a 2-manifold (two sheets of triangles meet at one vertex)";
  return "";
}

}  // namespace grotto::kernels
