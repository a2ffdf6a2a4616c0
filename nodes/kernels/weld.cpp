#include "nodes/kernels/weld.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cassert>
#include <limits>

namespace grotto::kernels {
namespace {

constexpr std::uint32_t kEmpty = std::numeric_limits<std::uint32_t>::max();
// Vertices are hashed a block ahead and their slots prefetched, so the table's cache misses
// overlap instead of stalling one after another. Insertion itself stays in vertex order.
constexpr std::size_t kBlock = 32;

struct Key {
  std::uint32_t x, y, z;
  bool operator==(const Key&) const = default;
};

std::uint32_t float_bits(float f) {
  const std::uint32_t bits = std::bit_cast<std::uint32_t>(f);
  return bits == 0x80000000u ? 0u : bits;  // -0 welds with +0
}

Key key_of(const glm::vec3& p) { return Key{float_bits(p.x), float_bits(p.y), float_bits(p.z)}; }

std::uint64_t hash_of(const Key& k) {
  std::uint64_t h = k.x * 0x9E3779B97F4A7C15ull;
  h = (h ^ k.y) * 0xC2B2AE3D27D4EB4Full;
  h = (h ^ k.z) * 0x165667B19E3779F9ull;
  return h ^ (h >> 29);
}

struct Slot {
  std::uint32_t tag;  // high hash bits, to skip most key comparisons
  std::uint32_t group;  // kEmpty when free
};

}  // namespace

Weld weld_identical_positions(const std::vector<glm::vec3>& positions) {
  const std::size_t n = positions.size();
  assert(n < kEmpty && "weld supports fewer than 2^32 - 1 vertices");
  Weld weld;
  weld.group.resize(n);
  if (n == 0) return weld;

  const std::size_t capacity = std::bit_ceil(std::max<std::size_t>(2 * n, 16));
  const std::size_t mask = capacity - 1;
  std::vector<Slot> table(capacity, Slot{0, kEmpty});
  std::vector<Key> group_keys;
  group_keys.reserve(n);

  std::array<std::uint64_t, kBlock> hashes;
  std::array<Key, kBlock> keys;
  for (std::size_t begin = 0; begin < n; begin += kBlock) {
    const std::size_t count = std::min(kBlock, n - begin);
    for (std::size_t b = 0; b < count; ++b) {
      keys[b] = key_of(positions[begin + b]);
      hashes[b] = hash_of(keys[b]);
      __builtin_prefetch(&table[hashes[b] & mask]);
    }
    for (std::size_t b = 0; b < count; ++b) {
      const auto tag = static_cast<std::uint32_t>(hashes[b] >> 32);
      std::size_t slot = hashes[b] & mask;
      while (true) {
        Slot& s = table[slot];
        if (s.group == kEmpty) {
          s = Slot{tag, weld.group_count};
          group_keys.push_back(keys[b]);
          weld.group[begin + b] = weld.group_count++;
          break;
        }
        if (s.tag == tag && group_keys[s.group] == keys[b]) {
          weld.group[begin + b] = s.group;
          break;
        }
        slot = (slot + 1) & mask;
      }
    }
  }
  return weld;
}

}  // namespace grotto::kernels
