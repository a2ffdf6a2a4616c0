// Boolean, last stage (docs/boolean.md, "Output"): the result mesh from what CGAL carved (as
// corners with interpolated normals and UVs) and the solid triangles copied unchanged, checked
// as a consumer reads it (float32, bit-identical positions welded), small fragments removed, in
// a canonical order. Plain arrays and EPICK's predicates only: Surface_mesh stays in
// boolean.cpp. Internal to the Boolean kernel (nodes/kernels/boolean.hpp is its interface).
#pragma once

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <CGAL/Bbox_3.h>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "nodes/kernels/boolean.hpp"
#include "nodes/kernels/boolean/checks.hpp"
#include "nodes/kernels/result.hpp"
#include "nodes/kernels/types.hpp"

namespace grotto::kernels::boolean_stages {

struct Attributes {
  glm::vec3 normal{0.0f};
  glm::vec2 uv{0.0f};
};

// Barycentric interpolation of the input triangle's attributes at p (projected on its plane).
// At a corner of the triangle: that vertex's own attributes, bit for bit. The normal is negated
// when `is_reversed`; without normals (or where they cancel) it is the face normal.
Attributes interpolate(const Mesh& m, std::size_t triangle, const Point& p, bool is_reversed);

// An output corner as bits: position xyz, normal xyz, uv (-0 stored as +0), so that equal
// corners compare equal and sort the same on every run.
using Corner = std::array<std::uint32_t, 8>;
using CornerTriangle = std::array<Corner, 3>;
Corner make_corner(const glm::vec3& p, const Attributes& a);
// A position's bits (as a Corner's first three).
std::array<std::uint32_t, 3> position_bits(const glm::vec3& p);

// Ids for keys of N bit words (corners, positions), each key keeping the id it was first given:
// an open-addressing table of (hash tag, entry) slots over flat arrays of the keys and ids in
// the order they came (no allocation per key, as a node-based map makes). Grows as needed;
// `expected` only sizes it.
template <std::size_t N>
class BitsIndex {
 public:
  using Key = std::array<std::uint32_t, N>;
  explicit BitsIndex(std::size_t expected) {
    keys_.reserve(expected);
    ids_.reserve(expected);
    slots_.assign(std::bit_ceil(2 * expected + 16), Slot{0, kEmpty});
  }

  // The id `key` has, and false; or, when it has none, `id`, now its id, and true.
  std::pair<std::uint32_t, bool> try_emplace(const Key& key, std::uint32_t id) {
    if (2 * (keys_.size() + 1) > slots_.size()) grow();
    const std::uint64_t h = hash(key);
    const auto tag = static_cast<std::uint32_t>(h >> 32);
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t slot = h & mask;; slot = (slot + 1) & mask) {
      Slot& s = slots_[slot];
      if (s.entry == kEmpty) {
        s = Slot{tag, static_cast<std::uint32_t>(keys_.size())};
        keys_.push_back(key);
        ids_.push_back(id);
        return {id, true};
      }
      if (s.tag == tag && keys_[s.entry] == key) return {ids_[s.entry], false};
    }
  }

  // Whether `key` has an id.
  bool contains(const Key& key) const {
    const std::uint64_t h = hash(key);
    const auto tag = static_cast<std::uint32_t>(h >> 32);
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t slot = h & mask;; slot = (slot + 1) & mask) {
      const Slot& s = slots_[slot];
      if (s.entry == kEmpty) return false;
      if (s.tag == tag && keys_[s.entry] == key) return true;
    }
  }

 private:
  static constexpr std::uint32_t kEmpty = ~std::uint32_t{0};
  struct Slot {
    std::uint32_t tag;  // high hash bits, to skip most key comparisons
    std::uint32_t entry;  // index into keys_ and ids_; kEmpty when free
  };
  static std::uint64_t hash(const Key& key) {
    std::uint64_t h = 0x9e3779b97f4a7c15ull;
    for (std::uint32_t x : key) h = (h ^ x) * 0x100000001b3ull;
    return h ^ (h >> 29);
  }
  void grow() {
    slots_.assign(2 * slots_.size(), Slot{0, kEmpty});
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t e = 0; e < keys_.size(); ++e) {
      const std::uint64_t h = hash(keys_[e]);
      std::size_t slot = h & mask;
      while (slots_[slot].entry != kEmpty) slot = (slot + 1) & mask;
      slots_[slot] = Slot{static_cast<std::uint32_t>(h >> 32), static_cast<std::uint32_t>(e)};
    }
  }
  std::vector<Slot> slots_;
  std::vector<Key> keys_;  // in the order they came
  std::vector<std::uint32_t> ids_;  // per key
};

// What the output is made of: triangles CGAL made, as corners, and solid triangles copied as
// they are (by index).
struct Pieces {
  std::vector<CornerTriangle> carved;
  // Per carved triangle, whether it may meet another triangle of the output (it is not an input
  // triangle unchanged, or it is one that meets another): only those are tested against the
  // others. Empty: every carved triangle is.
  std::vector<char> is_changed;
  std::vector<std::uint32_t> copied;
  std::vector<std::uint32_t> seam;  // weld groups where carved and copied triangles meet
  // Where each carved cluster's triangles end in `carved`, when every cluster was found free of
  // intersecting and flat faces after its own rounding, on these float positions (carve): pairs
  // within one cluster need no test then. Empty: none is known to be.
  std::vector<std::uint32_t> cluster_ends;
};

// "(x, y, z) cm": the centre of a bounding box, rounded to whole cm, for messages.
std::string centre_text(const CGAL::Bbox_3& box);

// The float32 mesh as a consumer sees it (bit-identical positions welded) is checked to be a
// closed 2-manifold, and around the carved triangles (the copied ones are input triangles,
// already checked; of the carved ones, those Pieces::is_changed names; with
// Pieces::cluster_ends and clusters whose boxes stay apart, only against the copied ones) free
// of intersections and flat triangles created by rounding (when params.check_rounding). Then
// connected pieces (triangles sharing an edge) below min_fragment are removed, carved triangles are
// put in a canonical order (each rotated to its smallest corner, then sorted: CGAL's face order can
// change from run to run for the same geometry) ahead of the copied ones in input order, and
// vertices are numbered by first use. Adds its time to stats.timings.finish_ms. Errors: kFailed,
// with the place of the problem.
KernelResult<BooleanResult> finish(Pieces pieces, const Mesh& solid, const Combined& c,
                                   bool has_uvs, const BooleanParams& params, BooleanStats stats);

}  // namespace grotto::kernels::boolean_stages
