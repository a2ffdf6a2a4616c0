#include "nodes/kernels/overlap.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <limits>
#include <optional>

#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include "nodes/kernels/embree.hpp"

namespace grotto::kernels {
namespace {

struct Geometry {
  const std::vector<Box3>* boxes;
  const std::vector<std::uint32_t>* ids;  // primitive -> box index; null: the identity
};

void bounds(const RTCBoundsFunctionArguments* args) {
  const auto* g = static_cast<const Geometry*>(args->geometryUserPtr);
  const std::uint32_t i = g->ids ? (*g->ids)[args->primID] : args->primID;
  const Box3& b = (*g->boxes)[i];
  *args->bounds_o = RTCBounds{b.lo.x, b.lo.y, b.lo.z, 0.0f, b.hi.x, b.hi.y, b.hi.z, 0.0f};
}

// A scene of user boxes; false when Embree fails.
bool build(const Geometry& g, std::size_t count, embree::Scene& out) {
  out = embree::new_scene();
  if (!out) return false;
  rtcSetSceneBuildQuality(out.get(), RTC_BUILD_QUALITY_LOW);
  RTCGeometry geometry = rtcNewGeometry(embree::device(), RTC_GEOMETRY_TYPE_USER);
  if (!geometry) return false;
  rtcSetGeometryUserPrimitiveCount(geometry, static_cast<unsigned>(count));
  rtcSetGeometryUserData(geometry, const_cast<Geometry*>(&g));
  rtcSetGeometryBoundsFunction(geometry, bounds, nullptr);
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(out.get(), geometry);
  rtcReleaseGeometry(geometry);
  rtcCommitScene(out.get());
  return rtcGetDeviceError(embree::device()) == RTC_ERROR_NONE;
}

// Pairs in batches: each collision callback or pair-loop task fills one and passes it on when
// full.
class PairBuffer {
 public:
  explicit PairBuffer(const PairBatch& batch) : batch_(batch) {}
  ~PairBuffer() { flush(); }
  // Adds the pair when `is_kept`, without a branch on it: the slot is written either way and
  // only counted when kept. Passes the batch on while four slots are still free (add_lanes).
  void add_if(bool is_kept, std::uint32_t s, std::uint32_t t) {
    pairs_[count_] = BoxPair{s, t};
    count_ += is_kept ? 1 : 0;
    if (count_ + 4 > kSize) flush();
  }
  // Adds (s, t[lane] & mask) for the lanes set in `lanes` (4 bits), in lane order, without a
  // branch on them: four slots are written and only the kept ones counted.
  void add_lanes(std::uint32_t s, const std::uint32_t* t, unsigned lanes, std::uint32_t mask) {
    static constexpr std::uint8_t kOrder[16][4] = {
        {0, 0, 0, 0}, {0, 0, 0, 0}, {1, 0, 0, 0}, {0, 1, 0, 0}, {2, 0, 0, 0}, {0, 2, 0, 0},
        {1, 2, 0, 0}, {0, 1, 2, 0}, {3, 0, 0, 0}, {0, 3, 0, 0}, {1, 3, 0, 0}, {0, 1, 3, 0},
        {2, 3, 0, 0}, {0, 2, 3, 0}, {1, 2, 3, 0}, {0, 1, 2, 3}};
    static constexpr std::uint8_t kCount[16] = {0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4};
    const std::uint8_t* order = kOrder[lanes];
    for (int j = 0; j < 4; ++j) pairs_[count_ + j] = BoxPair{s, t[order[j]] & mask};
    count_ += kCount[lanes];  // std::popcount is a library call without -mpopcnt
    if (count_ + 4 > kSize) flush();
  }

 private:
  void flush() {
    if (count_ > 0) batch_(pairs_, count_);
    count_ = 0;
  }
  static constexpr std::size_t kSize = 256;
  const PairBatch& batch_;
  BoxPair pairs_[kSize];
  std::size_t count_ = 0;
};

struct Query {
  const std::vector<Box3>* boxes;
  const Geometry* first;
  const PairBatch* batch;
};

void collide(void* user, RTCCollision* collisions, unsigned count) {
  const auto* q = static_cast<const Query*>(user);
  PairBuffer out(*q->batch);
  for (unsigned k = 0; k < count; ++k) {
    const std::uint32_t s = q->first->ids ? (*q->first->ids)[collisions[k].primID0] : collisions[k].primID0;
    const std::uint32_t t = collisions[k].primID1;
    out.add_if(s != t && boxes_touch((*q->boxes)[s], (*q->boxes)[t]), s, t);
  }
}

KernelResult<bool> embree_pairs(const std::vector<Box3>& boxes,
                                const std::vector<std::uint32_t>* among, const PairBatch& batch) {
  if (boxes.empty() || (among && among->empty())) return true;
  if (!embree::device()) {
    return KernelError{KernelErrc::kFailed, "", embree::error_text()};
  }
  const Geometry all{&boxes, nullptr};
  embree::Scene all_scene;
  if (!build(all, boxes.size(), all_scene)) {
    return KernelError{KernelErrc::kFailed, "", "Embree could not build a box hierarchy."};
  }
  embree::Scene first_scene;
  const Geometry first{&boxes, among};
  if (among && !build(first, among->size(), first_scene)) {
    return KernelError{KernelErrc::kFailed, "", "Embree could not build a box hierarchy."};
  }
  const Query q{&boxes, among ? &first : &all, &batch};
  rtcCollide(among ? first_scene.get() : all_scene.get(), all_scene.get(), collide,
             const_cast<Query*>(&q));
  if (rtcGetDeviceError(embree::device()) != RTC_ERROR_NONE) {
    return KernelError{KernelErrc::kFailed, "", "Embree could not intersect the box hierarchies."};
  }
  return true;
}

// ---- Uniform grid ------------------------------------------------------------------------
// A swept cave's triangles are all about the same size, so a grid whose cells are about one
// box wide puts each box in 1 to 8 cells and each cell holds a handful of boxes: candidate
// pairs come from shared cells, each reported only in the cell that holds the low corner of
// the two boxes' intersection, so exactly once. Building it is a counting sort by cell (a
// comparison sort when the cells are far more than the entries), several times cheaper than a
// BVH. Boxes of very different sizes, or spread over more cells than the keys
// hold, go to the BVH instead.

// A box in one cell; in a cell, entries run by the box's low end on the grid's sweep axis, so
// the pair loop sweeps along it and stops at the first box that starts past the current one's
// end. `tag` holds the box index
// in its low kBoxBits bits; above them, whether the box is in `among` (kAmong), and one bit per
// axis: whether the box's low corner lies in this cell's slab on that axis. A pair is reported
// only in the cell of its overlap's low corner; as the cell index is monotone in the
// coordinate, that cell's index on an axis is the larger of the two boxes' low indices, so it
// is this cell's exactly when one of the two boxes has its low corner in this cell's slab: the
// OR of the two tags' axis bits is all three.
constexpr int kBoxBits = 28;
constexpr std::uint32_t kBoxMask = (std::uint32_t{1} << kBoxBits) - 1;
constexpr std::uint32_t kAmong = std::uint32_t{1} << kBoxBits;
constexpr std::uint32_t kAllAxes = 7u << (kBoxBits + 1);
// An entry: the box's low end on the sweep axis and its tag as one integer, ordered as the pair
// is (and -0 before +0): the float's bits made monotone (negative values flipped whole, others
// with the sign bit set) above the tag. So sorting a cell sorts plain integers.
using Entry = std::uint64_t;
Entry make_entry(float lo, std::uint32_t tag) {
  const std::uint32_t bits = std::bit_cast<std::uint32_t>(lo);
  const std::uint32_t key = (bits & 0x80000000u) ? ~bits : (bits | 0x80000000u);
  return (static_cast<std::uint64_t>(key) << 32) | tag;
}
std::uint32_t tag_of(Entry e) { return static_cast<std::uint32_t>(e); }
std::uint32_t box_of(Entry e) { return tag_of(e) & kBoxMask; }
// An entry with its cell's key, for the comparison sort (when the keys are too many to count).
struct KeyedEntry {
  std::uint64_t cell;
  Entry entry;
  bool operator<(const KeyedEntry& o) const {
    return cell != o.cell ? cell < o.cell : entry < o.entry;
  }
};

constexpr int kAxisBits = 21;
constexpr std::int64_t kAxisCells = std::int64_t{1} << kAxisBits;
constexpr std::uint64_t kMaxCellsPerBox = 4096;
constexpr std::uint64_t kMaxChecksPerBox = 256;  // mean pair checks per box before the BVH
constexpr float kCellScale = 2.0f;  // cell edge over the median box extent
constexpr int kMaxBitmapBits = 26;  // keys up to 2^26: `among`'s cells as a bitmap (8 MB at most)

struct Grid {
  glm::vec3 origin{0.0f};
  float inverse_size = 1.0f;
  // Bits of the key per axis: just enough for the largest cell index on that axis, so that the
  // keys are dense (lexicographic in the cell's indices, as a wider key would be) and a count
  // per key can be kept when they are few (grid_pairs' counting sort).
  int bits[3] = {kAxisBits, kAxisBits, kAxisBits};
  // The axis each cell is swept along: the one on which the boxes are thinnest (the sum of a
  // sample's extents). A wall's triangles are long along the tube and thin across the wall, so
  // along x alone a cell of a wall facing x compares each box with most others in it.
  int sweep_axis = 0;
  int key_bits() const { return bits[0] + bits[1] + bits[2]; }
  std::int64_t index(float x, int axis) const {
    return static_cast<std::int64_t>(std::floor((x - origin[axis]) * inverse_size));
  }
  std::uint64_t key(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return (static_cast<std::uint64_t>(i) << (bits[1] + bits[2])) |
           (static_cast<std::uint64_t>(j) << bits[2]) | static_cast<std::uint64_t>(k);
  }
  // The box's cell range per axis, inclusive.
  void range(const Box3& b, std::int64_t lo[3], std::int64_t hi[3]) const {
    for (int a = 0; a < 3; ++a) {
      lo[a] = index(b.lo[a], a);
      hi[a] = index(b.hi[a], a);
    }
  }
  std::uint64_t count(const Box3& b) const {
    std::int64_t lo[3], hi[3];
    range(b, lo, hi);
    return static_cast<std::uint64_t>(hi[0] - lo[0] + 1) *
           static_cast<std::uint64_t>(hi[1] - lo[1] + 1) *
           static_cast<std::uint64_t>(hi[2] - lo[2] + 1);
  }
  // Calls f(cell key, axes) for each cell the box enters; axes: on which axes the cell holds
  // the box's low corner, as an entry's tag's bits.
  template <typename F>
  void for_each_cell_with_axes(const Box3& b, F&& f) const {
    std::int64_t lo[3], hi[3];
    range(b, lo, hi);
    for_each_cell_with_axes(lo, hi, f);
  }
  template <typename F>
  void for_each_cell_with_axes(const std::int64_t lo[3], const std::int64_t hi[3], F&& f) const {
    for (std::int64_t i = lo[0]; i <= hi[0]; ++i)
      for (std::int64_t j = lo[1]; j <= hi[1]; ++j)
        for (std::int64_t k = lo[2]; k <= hi[2]; ++k) {
          const std::uint32_t axes =
              (i == lo[0] ? 1u : 0u) | (j == lo[1] ? 2u : 0u) | (k == lo[2] ? 4u : 0u);
          f(key(i, j, k), axes << (kBoxBits + 1));
        }
  }
  template <typename F>
  void for_each_cell(const Box3& b, F&& f) const {
    for_each_cell_with_axes(b, [&](std::uint64_t c, std::uint32_t) { f(c); });
  }
};

// The grid for these boxes, or nothing when they do not suit one (non-finite, a spread past
// the keys, or so many cells per box that the BVH is cheaper).
std::optional<Grid> make_grid(const std::vector<Box3>& boxes) {
  Grid g;
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(std::numeric_limits<float>::lowest());
  std::vector<float> extents;
  glm::dvec3 sum(0.0);
  const std::size_t stride = std::max<std::size_t>(1, boxes.size() / 4096);
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const Box3& b = boxes[i];
    for (int a = 0; a < 3; ++a) {
      if (!std::isfinite(b.lo[a]) || !std::isfinite(b.hi[a]) || b.lo[a] > b.hi[a])
        return std::nullopt;
    }
    lo = glm::min(lo, b.lo);
    hi = glm::max(hi, b.hi);
    if (i % stride == 0) {
      extents.push_back(std::max({b.hi.x - b.lo.x, b.hi.y - b.lo.y, b.hi.z - b.lo.z}));
      sum += glm::dvec3(b.hi - b.lo);
    }
  }
  auto middle = extents.begin() + static_cast<std::ptrdiff_t>(extents.size() / 2);
  std::nth_element(extents.begin(), middle, extents.end());
  const float spread = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
  // About one typical box per cell; never more cells along an axis than the key holds.
  const float size = std::max({kCellScale * *middle, spread / static_cast<float>(kAxisCells / 2), 1e-6f});
  g.origin = lo;
  g.inverse_size = 1.0f / size;
  g.sweep_axis = sum.x <= sum.y && sum.x <= sum.z ? 0 : sum.y <= sum.z ? 1 : 2;
  for (int a = 0; a < 3; ++a) {
    const std::int64_t last = g.index(hi[a], a);  // every box's indices lie in [0, last]
    if (last >= kAxisCells) return std::nullopt;
    g.bits[a] = static_cast<int>(std::bit_width(static_cast<std::uint64_t>(std::max<std::int64_t>(last, 0))));
  }
  return g;
}

// The grid route; nothing when the boxes do not suit a grid.
std::optional<KernelResult<bool>> grid_pairs(const std::vector<Box3>& boxes,
                                             const std::vector<std::uint32_t>* among,
                                             const PairBatch& batch,
                                             const Preview* preview = nullptr) {
  if (boxes.size() > kBoxMask) return std::nullopt;  // past what an entry's tag holds
  const auto grid = make_grid(boxes);
  if (!grid) return std::nullopt;
  const std::size_t n = boxes.size();
  std::vector<char> is_among;
  // A preview's sample (never with `among`) is tagged as `among` boxes would be; the full sweep
  // ignores the tag.
  std::vector<char> is_sampled;
  if (preview && !among) {
    is_sampled.assign(n, 0);
    for (std::uint32_t i : *preview->sample) is_sampled[i] = 1;
  }
  // The cells an `among` box touches: a bit per key when the keys are few enough (`wanted`);
  // otherwise sorted and unique, with a bit per hashed key set for each, so that a clear bit
  // proves a cell is not among them without the binary search.
  std::vector<std::uint64_t> wanted;
  std::vector<std::uint64_t> among_cells;
  std::vector<std::uint64_t> among_filter;
  int filter_bits = 0;
  auto filter_slot = [&](std::uint64_t c) {
    return (c * 0x9E3779B97F4A7C15ull) >> (64 - filter_bits);
  };
  if (among) {
    is_among.assign(n, 0);
    for (std::uint32_t i : *among) is_among[i] = 1;
    for (std::uint32_t i : *among) {
      if (grid->count(boxes[i]) > kMaxCellsPerBox) return std::nullopt;
      grid->for_each_cell(boxes[i], [&](std::uint64_t c) { among_cells.push_back(c); });
    }
    if (grid->key_bits() <= kMaxBitmapBits) {
      wanted.assign(((std::size_t{1} << grid->key_bits()) + 63) / 64, 0);
      for (std::uint64_t c : among_cells) wanted[c / 64] |= std::uint64_t{1} << (c % 64);
    } else {
      tbb::parallel_sort(among_cells.begin(), among_cells.end());
      among_cells.erase(std::unique(among_cells.begin(), among_cells.end()), among_cells.end());
      filter_bits = std::clamp<int>(std::bit_width(8 * among_cells.size()), 10, 24);
      among_filter.assign((std::size_t{1} << filter_bits) / 64, 0);
      for (std::uint64_t c : among_cells) {
        const std::uint64_t h = filter_slot(c);
        among_filter[h / 64] |= std::uint64_t{1} << (h % 64);
      }
    }
  }
  // With `among`, a box enters only the cells an `among` box touches.
  auto is_wanted = [&](std::uint64_t c) {
    if (!among) return true;
    if (!wanted.empty()) return (wanted[c / 64] >> (c % 64) & 1) != 0;
    const std::uint64_t h = filter_slot(c);
    return (among_filter[h / 64] >> (h % 64) & 1) != 0 &&
           std::binary_search(among_cells.begin(), among_cells.end(), c);
  };
  // Each box's cell range (indices under 2^kAxisBits), computed once: the passes below
  // enumerate its cells up to three times.
  struct Cells {
    std::int32_t lo[3], hi[3];
  };
  std::vector<Cells> cells_of(n);
  auto for_each_cell_of = [&](std::size_t i, auto&& f) {
    const Cells& k = cells_of[i];
    const std::int64_t lo[3] = {k.lo[0], k.lo[1], k.lo[2]}, hi[3] = {k.hi[0], k.hi[1], k.hi[2]};
    grid->for_each_cell_with_axes(lo, hi, f);
  };
  std::vector<std::uint32_t> offsets(n + 1, 0);
  std::atomic<bool> is_too_spread{false};
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const auto& r) {
    for (std::size_t i = r.begin(); i < r.end(); ++i) {
      std::int64_t lo[3], hi[3];
      grid->range(boxes[i], lo, hi);
      Cells& k = cells_of[i];
      for (int a = 0; a < 3; ++a) {
        k.lo[a] = static_cast<std::int32_t>(lo[a]);
        k.hi[a] = static_cast<std::int32_t>(hi[a]);
      }
      const std::uint64_t cells = static_cast<std::uint64_t>(hi[0] - lo[0] + 1) *
                                  static_cast<std::uint64_t>(hi[1] - lo[1] + 1) *
                                  static_cast<std::uint64_t>(hi[2] - lo[2] + 1);
      if (cells > kMaxCellsPerBox) {
        is_too_spread.store(true, std::memory_order_relaxed);
        return;
      }
      if (!among) {
        offsets[i + 1] = static_cast<std::uint32_t>(cells);
        continue;
      }
      std::uint32_t count = 0;
      for_each_cell_of(i, [&](std::uint64_t c, std::uint32_t) { count += is_wanted(c) ? 1 : 0; });
      offsets[i + 1] = count;
    }
  });
  if (is_too_spread) return std::nullopt;
  std::uint64_t total = 0;
  for (std::size_t i = 0; i < n; ++i) {
    total += offsets[i + 1];
    if (total > 16 * std::uint64_t{n} + 65536) return std::nullopt;  // sizes too varied
    offsets[i + 1] = static_cast<std::uint32_t>(total);
  }
  // Few enough keys for a count per key (a swept cave's, 2^10 to 2^24 of them; the counts take
  // at most twice the entries' memory, or 4 MB, which a few chosen boxes in a large cave need):
  // a counting sort puts each entry in its cell's place at once, and only the short runs within
  // cells are sorted. Otherwise one comparison sort of all entries. Both give the same order.
  const bool is_counted =
      grid->key_bits() < 40 && (std::uint64_t{1} << grid->key_bits()) <= 8 * total + (1u << 20);
  // Crowding: the pairs in a cell grow with the square of its boxes. Places where walls are
  // packed tight (tiny triangles folded onto each other) would make the pair loop quadratic;
  // they go to the BVH, which is output-sensitive, without the full sort. The counting sort
  // knows each cell's boxes before placing any (below); otherwise it is estimated from every
  // 16th box, whose pair count times 16^2 estimates the whole.
  if (!among && n > 65536 && !is_counted) {
    std::vector<std::uint64_t> cells;
    for (std::size_t i = 0; i < n; i += 16)
      grid->for_each_cell(boxes[i], [&](std::uint64_t c) { cells.push_back(c); });
    tbb::parallel_sort(cells.begin(), cells.end());
    std::uint64_t sampled = 0;
    for (std::size_t i = 0, j = 0; i < cells.size(); i = j) {
      while (j < cells.size() && cells[j] == cells[i]) ++j;
      sampled += (j - i) * (j - i - 1) / 2;
    }
    if (256 * sampled > kMaxChecksPerBox * std::uint64_t{n}) return std::nullopt;
  }
  // The entries in (cell, lo, tag) order, and the first entry of each cell, then the end.
  std::vector<Entry> entries(total);
  std::vector<std::uint32_t> runs;
  auto entry = [&](std::size_t i, std::uint32_t axes) {
    const std::uint32_t chosen =
        (among && is_among[i]) || (!is_sampled.empty() && is_sampled[i]) ? kAmong : 0;
    return make_entry(boxes[i].lo[grid->sweep_axis], static_cast<std::uint32_t>(i) | axes | chosen);
  };
  if (is_counted) {
    std::vector<std::uint32_t> cursor((std::size_t{1} << grid->key_bits()) + 1, 0);
    // Serial: the atomic increments a parallel pass would need cost more than they save.
    // Boxes that enter no wanted cell (most, with a small `among`) are skipped.
    for (std::size_t i = 0; i < n; ++i)
      if (offsets[i + 1] > offsets[i])
        for_each_cell_of(i, [&](std::uint64_t c, std::uint32_t) {
          if (is_wanted(c)) ++cursor[c + 1];
        });
    if (!among) {  // the crowding, exactly
      std::uint64_t pairs = 0;
      for (const std::uint32_t k : cursor) pairs += std::uint64_t{k} * (k - (k > 0 ? 1 : 0)) / 2;
      if (pairs > kMaxChecksPerBox * std::uint64_t{n} + (std::uint64_t{1} << 20))
        return std::nullopt;
    }
    for (std::size_t c = 1; c < cursor.size(); ++c) cursor[c] += cursor[c - 1];
    for (std::size_t c = 0; c + 1 < cursor.size(); ++c)
      if (cursor[c + 1] > cursor[c]) runs.push_back(cursor[c]);
    runs.push_back(static_cast<std::uint32_t>(total));
    for (std::size_t i = 0; i < n; ++i)
      if (offsets[i + 1] > offsets[i])
        for_each_cell_of(i, [&](std::uint64_t c, std::uint32_t axes) {
          if (is_wanted(c)) entries[cursor[c]++] = entry(i, axes);
        });
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, runs.size() - 1), [&](const auto& r) {
      for (std::size_t k = r.begin(); k < r.end(); ++k)
        std::sort(entries.begin() + runs[k], entries.begin() + runs[k + 1]);  // one cell
    });
  } else {
    std::vector<KeyedEntry> keyed(total);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const auto& r) {
      for (std::size_t i = r.begin(); i < r.end(); ++i) {
        std::uint32_t at = offsets[i];
        for_each_cell_of(i, [&](std::uint64_t c, std::uint32_t axes) {
          if (is_wanted(c)) keyed[at++] = KeyedEntry{c, entry(i, axes)};
        });
      }
    });
    tbb::parallel_sort(keyed.begin(), keyed.end());
    for (std::uint32_t e = 0; e < keyed.size(); ++e) {
      if (e == 0 || keyed[e].cell != keyed[e - 1].cell) runs.push_back(e);
      entries[e] = keyed[e].entry;
    }
    runs.push_back(static_cast<std::uint32_t>(keyed.size()));
  }
  // The pair loop's cost: all pairs in a cell, or with `among` each chosen box against its cell.
  // Crowded cells (tiny triangles under a coarse grid, the large fans of temporary caps) would
  // make it quadratic; the BVH is output-sensitive, so they go there instead.
  std::uint64_t checks = 0;
  for (std::size_t k = 0; k + 1 < runs.size(); ++k) {
    const std::uint64_t length = runs[k + 1] - runs[k];
    if (!among) {
      checks += length * (length - 1) / 2;
      continue;
    }
    std::uint64_t chosen = 0;
    for (std::uint32_t x = runs[k]; x < runs[k + 1]; ++x) chosen += is_among[box_of(entries[x])];
    checks += chosen * length;
  }
  if (checks > kMaxChecksPerBox * std::uint64_t{n} + (std::uint64_t{1} << 20)) return std::nullopt;
  // Each pair in a cell once (x before y), swept along the sweep axis, reported only in the
  // cell of the overlap's low corner, which both boxes enter (tag_of). A later entry starts
  // at or after x's low end on that axis, so only the other two remain to be compared.
  // Each cell's entries are copied, with their boxes, into short arrays (one per coordinate)
  // before its sweep: the sweep then reads memory in order instead of a box per candidate pair,
  // and compares four candidates at once (SSE2). (A looping N = 8 cave, swept along y instead of
  // x: 416 k candidates for its 116 k pairs, not 594 k.)
  constexpr std::size_t kLanes = 4;
  struct Run {
    // x: the sweep axis; y, z: the other two. Padded past `size` with kLanes entries that
    // start at +infinity, so a block of four never reads past the end and the padding never
    // passes.
    std::vector<float> lo_x, hi_x, lo_y, hi_y, lo_z, hi_z;
    std::vector<std::uint32_t> tag;
    std::size_t size = 0;
    void resize(std::size_t n) {
      size = n;
      for (auto* v : {&lo_x, &hi_x, &lo_y, &hi_y, &lo_z, &hi_z}) {
        v->resize(n + kLanes);
        std::fill(v->begin() + static_cast<std::ptrdiff_t>(n), v->end(),
                  std::numeric_limits<float>::infinity());
      }
      tag.resize(n + kLanes);
    }
  };
  const Entry* const cell = entries.data();
  const Box3* const box = boxes.data();
  const int sa = grid->sweep_axis, su = sa == 0 ? 1 : 0, sv = sa == 2 ? 1 : 2;
  auto fill = [&](Run& run, std::uint32_t begin, std::uint32_t end) {
    run.resize(end - begin);
    for (std::uint32_t i = begin; i < end; ++i) {
      const Box3& b = box[box_of(cell[i])];
      const std::size_t k = i - begin;
      run.lo_x[k] = b.lo[sa];
      run.hi_x[k] = b.hi[sa];
      run.lo_y[k] = b.lo[su];
      run.hi_y[k] = b.hi[su];
      run.lo_z[k] = b.lo[sv];
      run.hi_z[k] = b.hi[sv];
      run.tag[k] = tag_of(cell[i]);
    }
  };
  // Entries x and y of the run as a candidate pair (x's range on the sweep axis reaches y's).
  auto offer = [](PairBuffer& out, const Run& run, std::size_t x, std::size_t y) {
    const bool is_pair = ((run.tag[x] | run.tag[y]) & kAllAxes) == kAllAxes;
    const bool is_touching = (run.lo_y[x] <= run.hi_y[y]) & (run.lo_y[y] <= run.hi_y[x]) &
                             (run.lo_z[x] <= run.hi_z[y]) & (run.lo_z[y] <= run.hi_z[x]);
    out.add_if(is_pair & is_touching, run.tag[x] & kBoxMask, run.tag[y] & kBoxMask);
  };
  // Every y after x in the sweep, for the x that `is_first` picks.
  auto sweep_after = [&](PairBuffer& out, const Run& run, auto&& is_first) {
    const std::size_t end = run.size;
    for (std::size_t x = 0; x < end; ++x) {
      if (!is_first(run.tag[x])) continue;
#if defined(__SSE2__)
      const __m128 hi_x = _mm_set1_ps(run.hi_x[x]);
      const __m128 lo_y = _mm_set1_ps(run.lo_y[x]), hi_y = _mm_set1_ps(run.hi_y[x]);
      const __m128 lo_z = _mm_set1_ps(run.lo_z[x]), hi_z = _mm_set1_ps(run.hi_z[x]);
      const __m128i tag = _mm_set1_epi32(static_cast<int>(run.tag[x]));
      const __m128i axes = _mm_set1_epi32(static_cast<int>(kAllAxes));
      const std::uint32_t first = run.tag[x] & kBoxMask;
      for (std::size_t y = x + 1; y < end; y += kLanes) {
        // The entries still within x's range are a prefix of the block (sorted by low end).
        const int within = _mm_movemask_ps(_mm_cmple_ps(_mm_loadu_ps(&run.lo_x[y]), hi_x));
        if (within == 0) break;
        const __m128 touching =
            _mm_and_ps(_mm_and_ps(_mm_cmple_ps(lo_y, _mm_loadu_ps(&run.hi_y[y])),
                                  _mm_cmple_ps(_mm_loadu_ps(&run.lo_y[y]), hi_y)),
                       _mm_and_ps(_mm_cmple_ps(lo_z, _mm_loadu_ps(&run.hi_z[y])),
                                  _mm_cmple_ps(_mm_loadu_ps(&run.lo_z[y]), hi_z)));
        const __m128i other = _mm_loadu_si128(reinterpret_cast<const __m128i*>(&run.tag[y]));
        const __m128i here = _mm_cmpeq_epi32(_mm_and_si128(_mm_or_si128(other, tag), axes), axes);
        out.add_lanes(first, &run.tag[y],
                      static_cast<unsigned>(
                          within & _mm_movemask_ps(_mm_and_ps(touching, _mm_castsi128_ps(here)))),
                      kBoxMask);
        if (within != 0xF) break;
      }
#else
      for (std::size_t y = x + 1; y < end && run.lo_x[y] <= run.hi_x[x]; ++y) offer(out, run, x, y);
#endif
    }
  };
  // All pairs of each cell, or (`is_among_sweep`) those with a tagged box, to `to`.
  auto sweep = [&](const PairBatch& to, bool is_among_sweep) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, runs.size() - 1), [&](const auto& r) {
      PairBuffer out(to);
      Run run;
      std::vector<std::uint32_t> chosen;  // with `among`: the cell's entries of chosen boxes
      for (std::size_t k = r.begin(); k < r.end(); ++k) {
        const std::uint32_t begin = runs[k], end = runs[k + 1];
        if (is_among_sweep && std::none_of(cell + begin, cell + end,
                                           [](Entry e) { return (tag_of(e) & kAmong) != 0; }))
          continue;
        fill(run, begin, end);
        if (!is_among_sweep) {
          sweep_after(out, run, [](std::uint32_t) { return true; });
          continue;
        }
        // A pair with a chosen box is swept from whichever of the two comes first: from a
        // chosen box, against every later entry; from another box, against the later chosen
        // ones only. So the sweep costs the chosen boxes' pairs plus one pass over the cell.
        sweep_after(out, run, [](std::uint32_t tag) { return (tag & kAmong) != 0; });
        chosen.clear();
        for (std::uint32_t x = 0; x < run.size; ++x)
          if (run.tag[x] & kAmong) chosen.push_back(x);
        std::size_t next = 0;  // the first chosen entry after x
        for (std::uint32_t x = 0; x < run.size && next < chosen.size(); ++x) {
          while (next < chosen.size() && chosen[next] <= x) ++next;
          if (run.tag[x] & kAmong) continue;
          for (std::size_t c = next; c < chosen.size() && run.lo_x[chosen[c]] <= run.hi_x[x]; ++c)
            offer(out, run, x, chosen[c]);
        }
      }
    });
  };
  if (!is_sampled.empty()) {
    sweep(preview->batch, true);
    if (!preview->go_on()) return KernelResult<bool>(false);
  }
  sweep(batch, among != nullptr);
  return KernelResult<bool>(true);
}

}  // namespace

KernelResult<bool> for_each_overlapping_pair(const std::vector<Box3>& boxes,
                                             const std::vector<std::uint32_t>* among,
                                             const PairBatch& batch) {
  if (boxes.empty() || (among && among->empty())) return true;
  if (auto done = grid_pairs(boxes, among, batch)) return std::move(*done);
  return embree_pairs(boxes, among, batch);
}

KernelResult<bool> for_each_overlapping_pair(const std::vector<Box3>& boxes, const Preview& preview,
                                             const PairBatch& batch) {
  if (boxes.empty()) return true;
  if (preview.sample->empty()) {
    if (!preview.go_on()) return false;
    return for_each_overlapping_pair(boxes, nullptr, batch);
  }
  if (auto done = grid_pairs(boxes, nullptr, batch, &preview)) return std::move(*done);
  auto looked = embree_pairs(boxes, preview.sample, preview.batch);
  if (!looked.ok()) return looked;
  if (!preview.go_on()) return false;
  return embree_pairs(boxes, nullptr, batch);
}

}  // namespace grotto::kernels
