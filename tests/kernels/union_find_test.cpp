#include "nodes/kernels/union_find.hpp"

#include <gtest/gtest.h>

using grotto::kernels::UnionFind;

TEST(UnionFind, JoinsTransitivelyAndKeepsOthersApart) {
  UnionFind sets(6);
  sets.unite(4, 2);
  sets.unite(2, 5);
  sets.unite(0, 1);
  EXPECT_EQ(sets.find(5), sets.find(4));
  EXPECT_EQ(sets.find(0), sets.find(1));
  EXPECT_NE(sets.find(0), sets.find(2));
  EXPECT_EQ(sets.find(3), 3u);  // never joined
}

TEST(UnionFind, TheRootIsTheSmallestElementWhateverTheOrder) {
  UnionFind forward(5), backward(5);
  for (std::uint32_t i = 0; i + 1 < 5; ++i) forward.unite(i, i + 1);
  for (std::uint32_t i = 4; i > 0; --i) backward.unite(i, i - 1);
  for (std::uint32_t i = 0; i < 5; ++i) {
    EXPECT_EQ(forward.find(i), 0u);
    EXPECT_EQ(backward.find(i), 0u);
  }
}
