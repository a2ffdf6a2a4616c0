// A 128-bit content hash for cache keys. Not cryptographic; stable across runs and platforms.
#pragma once

#include <compare>
#include <cstdint>
#include <string>
#include <string_view>

namespace grotto::graph {

struct Hash128 {
  std::uint64_t hi = 0, lo = 0;
  auto operator<=>(const Hash128&) const = default;
  std::string hex() const;  // 32 lowercase hex digits
};

class Hasher {
 public:
  Hasher& add(std::string_view bytes);  // length-prefixed, so "ab"+"c" != "a"+"bc"
  Hasher& add(std::uint64_t value);
  Hasher& add(const Hash128& value);
  Hash128 digest() const;

 private:
  std::uint64_t a_ = 0x9e3779b97f4a7c15ull;
  std::uint64_t b_ = 0xc2b2ae3d27d4eb4full;
};

}  // namespace grotto::graph
