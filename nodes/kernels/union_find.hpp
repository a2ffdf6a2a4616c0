// Disjoint sets over 0..n-1 (union by smaller root, path halving): the connected pieces of a mesh,
// of its weld groups, of overlapping boxes. Deterministic: a set's root is its smallest element,
// whatever the order of the unions.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

namespace grotto::kernels {

class UnionFind {
 public:
  explicit UnionFind(std::size_t n) : parent_(n) {
    for (std::size_t i = 0; i < n; ++i) parent_[i] = static_cast<std::uint32_t>(i);
  }

  std::uint32_t find(std::uint32_t x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }

  // Joins the sets of a and b; the joined set's root is the smaller of the two roots.
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (b < a) std::swap(a, b);
    parent_[b] = a;
  }

  std::size_t size() const { return parent_.size(); }

 private:
  std::vector<std::uint32_t> parent_;
};

}  // namespace grotto::kernels
