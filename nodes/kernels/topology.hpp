// Mesh topology on plain index arrays: items grouped by key in compressed rows (CSR), and the
// directed-edge table of a triangle mesh with its manifold check. Shared by Noise (weld groups'
// members), Boolean (cancellation lookups, the surface checks of its inputs and output).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace grotto::kernels {

// Items 0..n-1 grouped into buckets by key, each bucket in item order (compressed rows).
struct Buckets {
  std::vector<std::uint32_t> offsets;  // bucket b holds items[offsets[b], offsets[b + 1])
  std::vector<std::uint32_t> items;

  std::size_t bucket_count() const { return offsets.empty() ? 0 : offsets.size() - 1; }
  const std::uint32_t* begin(std::size_t b) const { return items.data() + offsets[b]; }
  const std::uint32_t* end(std::size_t b) const { return items.data() + offsets[b + 1]; }
};

// Puts item i (0 <= i < item_count) into bucket key(i), which must be < bucket_count. A counting
// sort: two passes over the items, linear in items plus buckets.
template <class Key>
Buckets bucket_by(std::size_t bucket_count, std::size_t item_count, Key key) {
  Buckets b;
  b.offsets.assign(bucket_count + 1, 0);
  for (std::size_t i = 0; i < item_count; ++i) ++b.offsets[static_cast<std::size_t>(key(i)) + 1];
  for (std::size_t k = 0; k < bucket_count; ++k) b.offsets[k + 1] += b.offsets[k];
  b.items.resize(item_count);
  std::vector<std::uint32_t> cursor(b.offsets.begin(), b.offsets.end() - 1);
  for (std::size_t i = 0; i < item_count; ++i)
    b.items[cursor[static_cast<std::size_t>(key(i))]++] = static_cast<std::uint32_t>(i);
  return b;
}

using Triangle = std::array<std::uint32_t, 3>;  // vertex ids, counter-clockwise from the front

// Directed edges of triangles on vertex ids 0..vertex_count-1, grouped by their start vertex,
// with each edge's twin (the reverse edge) once the mesh is known to be closed and
// edge-manifold. Corner c = 3 t + k stands for the edge from corner k to corner k + 1 of t.
struct EdgeTable {
  Buckets by_start;  // per vertex: the corners whose edge starts there
  std::vector<std::uint32_t> twin;  // per corner: the corner of the reverse edge
};

// A problem with triangles on shared vertex ids, or "" when they form a closed, consistently
// oriented 2-manifold: every directed edge once and its reverse once, one umbrella of
// triangles per vertex. Linear time. Fills `table` (twins valid only on success).
std::string manifold_problem(const std::vector<Triangle>& triangles, std::uint32_t vertex_count,
                             EdgeTable& table);

}  // namespace grotto::kernels
