#include "graph/hash.hpp"

namespace grotto::graph {
namespace {

std::uint64_t mix(std::uint64_t x) {  // splitmix64 finaliser
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ull;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebull;
  x ^= x >> 31;
  return x;
}

}  // namespace

std::string Hash128::hex() const {
  static const char* kDigits = "0123456789abcdef";
  std::string out(32, '0');
  for (int i = 0; i < 16; ++i) {
    out[15 - i] = kDigits[(hi >> (4 * i)) & 15];
    out[31 - i] = kDigits[(lo >> (4 * i)) & 15];
  }
  return out;
}

Hasher& Hasher::add(std::uint64_t value) {
  // Two lanes with different rotations and constants, so the 128 bits are not one hash twice.
  a_ = mix(a_ ^ value) + 0x632be59bd9b4e019ull;
  b_ = mix((b_ << 7 | b_ >> 57) + value * 0xff51afd7ed558ccdull);
  return *this;
}

Hasher& Hasher::add(std::string_view bytes) {
  add(static_cast<std::uint64_t>(bytes.size()));
  std::size_t i = 0;
  for (; i + 8 <= bytes.size(); i += 8) {
    std::uint64_t w = 0;
    for (int k = 0; k < 8; ++k) w |= static_cast<std::uint64_t>(static_cast<unsigned char>(bytes[i + k])) << (8 * k);
    add(w);
  }
  std::uint64_t tail = 0;
  for (int k = 0; i < bytes.size(); ++i, ++k)
    tail |= static_cast<std::uint64_t>(static_cast<unsigned char>(bytes[i])) << (8 * k);
  return add(tail);
}

Hasher& Hasher::add(const Hash128& value) { return add(value.hi).add(value.lo); }

Hash128 Hasher::digest() const { return Hash128{mix(a_ ^ (b_ >> 1)), mix(b_ + a_)}; }

}  // namespace grotto::graph
