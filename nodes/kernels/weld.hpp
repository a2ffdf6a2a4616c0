// Grouping of vertices that share a position exactly (UV seams, hard creases).
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

namespace grotto::kernels {

struct Weld {
  std::vector<std::uint32_t> group;  // per vertex: its group id, ids assigned in first-seen order
  std::uint32_t group_count = 0;     // number of distinct positions
};

// Groups vertices whose positions are bit-identical (+0 and -0 are treated as equal). Linear
// time (open-addressing hash), deterministic: ids depend only on vertex order.
Weld weld_identical_positions(const std::vector<glm::vec3>& positions);

}  // namespace grotto::kernels
