// The broad phase behind Boolean's intersection tests: every overlapping pair of boxes must be
// reported, whichever route (grid or BVH) the boxes take.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <mutex>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "nodes/kernels/overlap.hpp"

namespace grotto::kernels {
namespace {

using Pair = std::pair<std::uint32_t, std::uint32_t>;

bool touch(const Box3& a, const Box3& b) {
  return a.lo.x <= b.hi.x && b.lo.x <= a.hi.x && a.lo.y <= b.hi.y && b.lo.y <= a.hi.y &&
         a.lo.z <= b.hi.z && b.lo.z <= a.hi.z;
}

// Every touching pair (s < t), by testing all of them.
std::set<Pair> brute_force(const std::vector<Box3>& boxes, const std::vector<std::uint32_t>* among) {
  std::vector<char> is_among(boxes.size(), among ? 0 : 1);
  if (among)
    for (std::uint32_t i : *among) is_among[i] = 1;
  std::set<Pair> out;
  for (std::uint32_t s = 0; s < boxes.size(); ++s)
    for (std::uint32_t t = s + 1; t < boxes.size(); ++t)
      if ((is_among[s] || is_among[t]) && touch(boxes[s], boxes[t])) out.emplace(s, t);
  return out;
}

// The touching pairs the broad phase reports (s < t), and how often each came.
std::set<Pair> reported(const std::vector<Box3>& boxes, const std::vector<std::uint32_t>* among,
                        std::size_t* repeats = nullptr) {
  std::mutex lock;
  std::vector<Pair> all;
  auto done = for_each_overlapping_pair(boxes, among, [&](const BoxPair* pairs, std::size_t n) {
    std::lock_guard<std::mutex> guard(lock);
    for (std::size_t k = 0; k < n; ++k) {
      const auto [s, t] = pairs[k];
      EXPECT_TRUE(touch(boxes[s], boxes[t])) << "boxes " << s << " and " << t << " do not touch";
      EXPECT_NE(s, t);
      all.emplace_back(std::min(s, t), std::max(s, t));
    }
  });
  EXPECT_TRUE(done.ok());
  std::set<Pair> out(all.begin(), all.end());
  if (repeats) *repeats = all.size() - out.size();
  return out;
}

// Every `step`-th index below `count`: a chosen subset (`among`, a preview's sample).
std::vector<std::uint32_t> every(std::size_t count, std::uint32_t step) {
  std::vector<std::uint32_t> out;
  for (std::uint32_t i = 0; i < count; i += step) out.push_back(i);
  return out;
}

// Small boxes scattered over a slab, like a tube's triangles: the grid route.
std::vector<Box3> small_boxes(std::size_t count, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> place(0.0f, 400.0f), size(5.0f, 30.0f);
  std::vector<Box3> boxes;
  for (std::size_t i = 0; i < count; ++i) {
    const glm::vec3 lo(place(rng), place(rng), 0.1f * place(rng));
    boxes.push_back(Box3{lo, lo + glm::vec3(size(rng), size(rng), size(rng))});
  }
  return boxes;
}

// A 12 x 12 x 3 lattice of unit cubes: neighbours touch along faces, edges and corners only,
// exactly on cell boundaries wherever the grid puts them.
std::vector<Box3> unit_cubes() {
  std::vector<Box3> boxes;
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 12; ++j)
      for (int k = 0; k < 3; ++k) {
        const glm::vec3 lo(static_cast<float>(i), static_cast<float>(j), static_cast<float>(k));
        boxes.push_back(Box3{lo, lo + glm::vec3(1.0f)});
      }
  return boxes;
}

TEST(Overlap, ReportsEveryTouchingPairOfSmallBoxes) {
  const auto boxes = small_boxes(3000, 1);
  const auto expected = brute_force(boxes, nullptr);
  ASSERT_GT(expected.size(), 1000u);
  std::size_t repeats = 0;
  EXPECT_EQ(reported(boxes, nullptr, &repeats), expected);
  EXPECT_EQ(repeats, 0u);  // the grid reports each pair in one cell only
}

// Each cell is swept along the axis on which the boxes are thinnest: walls facing each axis in
// turn (boxes flat on it, long on the others) give every pair once, whole and with `among`.
TEST(Overlap, BoxesThinOnAnyAxisArePairedAsOnX) {
  for (int thin = 0; thin < 3; ++thin) {
    std::vector<Box3> boxes = small_boxes(3000, 7 + static_cast<std::uint32_t>(thin));
    for (Box3& b : boxes) {
      b.hi[thin] = b.lo[thin] + 0.1f * (b.hi[thin] - b.lo[thin]);
      const int along = (thin + 1) % 3;
      b.hi[along] = b.lo[along] + 3.0f * (b.hi[along] - b.lo[along]);
    }
    const auto expected = brute_force(boxes, nullptr);
    ASSERT_GT(expected.size(), 1000u) << "thin on axis " << thin;
    std::size_t repeats = 0;
    EXPECT_EQ(reported(boxes, nullptr, &repeats), expected) << "thin on axis " << thin;
    EXPECT_EQ(repeats, 0u) << "thin on axis " << thin;
    const std::vector<std::uint32_t> among = every(boxes.size(), 29);
    EXPECT_EQ(reported(boxes, &among), brute_force(boxes, &among)) << "thin on axis " << thin;
  }
}

TEST(Overlap, ReportsPairsThatOnlyShareAFaceOrACorner) {
  const std::vector<Box3> boxes = unit_cubes();
  const auto expected = brute_force(boxes, nullptr);
  ASSERT_EQ(expected.size(), 3830u);  // neighbours along the 13 directions of a half-space
  EXPECT_EQ(reported(boxes, nullptr), expected);
}

TEST(Overlap, AmongLimitsPairsToTheChosenBoxes) {
  const auto boxes = small_boxes(3000, 2);
  const std::vector<std::uint32_t> among = every(boxes.size(), 37);
  const auto expected = brute_force(boxes, &among);
  ASSERT_GT(expected.size(), 50u);
  EXPECT_EQ(reported(boxes, &among), expected);
}

TEST(Overlap, AmongReportsEachPairOnceAlsoOnCellBoundaries) {
  // The unit cubes (pairs touching only on cell boundaries), with every fifth cube chosen: pairs
  // of two chosen cubes must come once, and cells no chosen cube enters must be skipped without
  // losing a pair.
  const std::vector<Box3> boxes = unit_cubes();
  const std::vector<std::uint32_t> among = every(boxes.size(), 5);
  const auto expected = brute_force(boxes, &among);
  ASSERT_GT(expected.size(), 900u);
  std::size_t repeats = 0;
  EXPECT_EQ(reported(boxes, &among, &repeats), expected);
  EXPECT_EQ(repeats, 0u);
}

TEST(Overlap, BoxesOfVeryDifferentSizesAreAllFound) {
  // A few boxes spanning the whole slab among thousands of small ones: too many cells per box
  // for the grid, so they take the BVH; the answer must not change.
  auto boxes = small_boxes(2000, 3);
  boxes.push_back(Box3{glm::vec3(-1000.0f), glm::vec3(5000.0f, 5000.0f, 60.0f)});
  boxes.push_back(Box3{glm::vec3(100.0f, 100.0f, 0.0f), glm::vec3(300.0f, 120.0f, 5.0f)});
  const auto expected = brute_force(boxes, nullptr);
  ASSERT_GT(expected.size(), 2000u);
  EXPECT_EQ(reported(boxes, nullptr), expected);
}

TEST(Overlap, ClustersFarApartArePairedWithinEach) {
  // Two clusters of small boxes 10 km apart on every axis: far more cells than entries, so the
  // grid sorts its entries by comparison instead of counting per cell; the answer must not
  // change, with and without `among`.
  auto boxes = small_boxes(1500, 5);
  const std::size_t half = boxes.size();
  for (std::size_t i = 0; i < half; ++i)
    boxes.push_back(Box3{boxes[i].lo + glm::vec3(1e6f), boxes[i].hi + glm::vec3(1e6f)});
  const auto expected = brute_force(boxes, nullptr);
  ASSERT_GT(expected.size(), 1000u);
  std::size_t repeats = 0;
  EXPECT_EQ(reported(boxes, nullptr, &repeats), expected);
  EXPECT_EQ(repeats, 0u);
  const std::vector<std::uint32_t> among = every(boxes.size(), 29);
  const auto expected_among = brute_force(boxes, &among);
  ASSERT_GT(expected_among.size(), 50u);
  EXPECT_EQ(reported(boxes, &among), expected_among);
}

TEST(Overlap, APreviewGetsItsSamplesPairsFirstAndCanStopTheFullPass) {
  // On the grid (small boxes) and on the BVH (one box spanning everything): the preview's pairs
  // are exactly those with a sampled box, they all come before any pair of the full pass, and
  // the full pass gives every pair when the preview lets it go on, none when it does not.
  auto spread = small_boxes(2000, 5);
  spread.push_back(Box3{glm::vec3(-1000.0f), glm::vec3(5000.0f, 5000.0f, 60.0f)});
  for (const auto& boxes : {small_boxes(3000, 4), spread}) {
    const std::vector<std::uint32_t> sample = every(boxes.size(), 41);
    const auto expected_sample = brute_force(boxes, &sample);
    ASSERT_GT(expected_sample.size(), 50u);
    for (bool is_going_on : {true, false}) {
      std::mutex lock;
      std::set<Pair> previewed, all;
      bool is_full_started = false, is_previewed_after_full = false;
      Preview preview;
      preview.sample = &sample;
      preview.batch = [&](const BoxPair* pairs, std::size_t n) {
        std::lock_guard<std::mutex> guard(lock);
        is_previewed_after_full = is_previewed_after_full || is_full_started;
        for (std::size_t k = 0; k < n; ++k)
          previewed.emplace(std::min(pairs[k].first, pairs[k].second),
                            std::max(pairs[k].first, pairs[k].second));
      };
      preview.go_on = [&] { return is_going_on; };
      auto done =
          for_each_overlapping_pair(boxes, preview, [&](const BoxPair* pairs, std::size_t n) {
            std::lock_guard<std::mutex> guard(lock);
            is_full_started = true;
            for (std::size_t k = 0; k < n; ++k)
              all.emplace(std::min(pairs[k].first, pairs[k].second),
                          std::max(pairs[k].first, pairs[k].second));
          });
      ASSERT_TRUE(done.ok());
      EXPECT_EQ(done.value(), is_going_on);
      EXPECT_EQ(previewed, expected_sample);
      EXPECT_FALSE(is_previewed_after_full);
      EXPECT_EQ(all, is_going_on ? brute_force(boxes, nullptr) : std::set<Pair>{});
    }
  }
}

TEST(Overlap, IdenticalAndFlatBoxesPairUp) {
  std::vector<Box3> boxes(40, Box3{glm::vec3(1.0f, 2.0f, 3.0f), glm::vec3(1.0f, 5.0f, 3.0f)});
  const auto expected = brute_force(boxes, nullptr);
  ASSERT_EQ(expected.size(), 40u * 39u / 2u);
  EXPECT_EQ(reported(boxes, nullptr), expected);
}

TEST(Overlap, NothingToPairReportsNothing) {
  EXPECT_TRUE(reported({}, nullptr).empty());
  const auto boxes = small_boxes(10, 4);
  const std::vector<std::uint32_t> none;
  EXPECT_TRUE(reported(boxes, &none).empty());
}

}  // namespace
}  // namespace grotto::kernels
