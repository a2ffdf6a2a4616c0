#include "graph/memory.hpp"

#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include <sys/mman.h>
#include <unistd.h>

using grotto::graph::huge_page_environment;

namespace {

// A null-terminated environment block, as main()'s envp.
struct Env {
  explicit Env(std::vector<std::string> e) : entries(std::move(e)) {
    for (auto& s : entries) pointers.push_back(s.data());
    pointers.push_back(nullptr);
  }
  const char* const* get() const { return pointers.data(); }
  std::vector<std::string> entries;
  std::vector<char*> pointers;
};

const std::string kAdded = "glibc.malloc.hugetlb=1:glibc.malloc.top_pad=33554432";

}  // namespace

TEST(HugePageRestart, AddsTheTunablesAndKeepsEveryOtherVariableInOrder) {
  const Env env({"HOME=/root", "PATH=/usr/bin", "GROTTO_HUGE_PAGES=1"});
  EXPECT_EQ(huge_page_environment(env.get()),
            (std::vector<std::string>{"HOME=/root", "PATH=/usr/bin", "GROTTO_HUGE_PAGES=1",
                                      "GLIBC_TUNABLES=" + kAdded}));
}

TEST(HugePageRestart, AppendsToTunablesTheUserSetAndKeepsTheirPad) {
  const Env other({"GLIBC_TUNABLES=glibc.malloc.arena_max=2", "A=b"});
  EXPECT_EQ(huge_page_environment(other.get()),
            (std::vector<std::string>{"GLIBC_TUNABLES=glibc.malloc.arena_max=2:" + kAdded, "A=b"}));
  const Env pad({"GLIBC_TUNABLES=glibc.malloc.top_pad=4096"});
  EXPECT_EQ(huge_page_environment(pad.get()),
            (std::vector<std::string>{"GLIBC_TUNABLES=glibc.malloc.top_pad=4096:"
                                      "glibc.malloc.hugetlb=1"}));
  const Env empty({"GLIBC_TUNABLES="});
  EXPECT_EQ(huge_page_environment(empty.get()),
            (std::vector<std::string>{"GLIBC_TUNABLES=" + kAdded}));
}

TEST(HugePageRestart, NoRestartWhenOptedOutOrTheTunableIsAlreadySet) {
  // Already set: by the restart itself (so it happens once) or by the user, who then chooses.
  EXPECT_TRUE(huge_page_environment(Env({"A=b", "GROTTO_HUGE_PAGES=0"}).get()).empty());
  EXPECT_TRUE(huge_page_environment(Env({"GLIBC_TUNABLES=" + kAdded}).get()).empty());
  EXPECT_TRUE(huge_page_environment(Env({"GLIBC_TUNABLES=glibc.malloc.hugetlb=0"}).get()).empty());
  // Only the exact name counts: a variable that merely starts like it is passed on.
  EXPECT_EQ(huge_page_environment(Env({"GLIBC_TUNABLES_X=1"}).get()),
            (std::vector<std::string>{"GLIBC_TUNABLES_X=1", "GLIBC_TUNABLES=" + kAdded}));
}

#if defined(__GLIBC__)
// With the default pad (128 KB) the heap grows by about what is asked; a heap that grows a few
// hundred KB at a time stays in 4 KB pages even with huge pages on.
TEST(KeptMemory, TheHeapGrowsAtLeast32MbAtATime) {
  grotto::graph::keep_freed_memory_for_reuse();
  std::vector<void*> blocks;
  const char* before = static_cast<char*>(::sbrk(0));
  const char* after = before;
  while (after == before && blocks.size() < 200) {  // 1 MB blocks until the heap must grow
    blocks.push_back(std::malloc(1 << 20));
    after = static_cast<char*>(::sbrk(0));
  }
  for (void* b : blocks) std::free(b);
  ASSERT_NE(after, before) << "200 MB of 1 MB blocks did not grow the heap";
  EXPECT_GE(after - before, std::ptrdiff_t{32} << 20);
}
#endif

#if defined(__GLIBC__)
// Only the 2 MB-aligned pages inside the heap can be huge pages; a heap starting anywhere else
// leaves up to 2 MB of 4 KB pages at its start (350 of an N = 8 cave's page faults).
TEST(HugePageHeap, TheBreakMovesToA2MbBoundaryAndMallocGoesOnFromThere) {
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  grotto::graph::align_heap_to_huge_pages();
  const auto at = reinterpret_cast<std::uintptr_t>(::sbrk(0));
  EXPECT_EQ(at % kHuge, 0u);
  grotto::graph::align_heap_to_huge_pages();  // already aligned: nothing moves
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(::sbrk(0)), at);
  // malloc, whose heap now ends below the break, grows on from the new break.
  std::vector<char*> blocks;
  for (int i = 0; i < 64; ++i) {
    blocks.push_back(static_cast<char*>(std::malloc(1 << 20)));
    ASSERT_NE(blocks.back(), nullptr);
    blocks.back()[0] = blocks.back()[(1 << 20) - 1] = static_cast<char>(i);
  }
  for (int i = 0; i < 64; ++i) {
    EXPECT_EQ(blocks[i][0], static_cast<char>(i));
    std::free(blocks[i]);
  }
}
#endif

#if defined(__GLIBC__) && defined(MADV_POPULATE_WRITE)
// What the CLI's TBB worker does for the evaluation ahead (cli/main.cpp): it faults in a stretch
// of the heap before the main thread writes it, and the main thread may already be using it.
TEST(HugePageHeap, PrefaultingFaultsInTheHeapWhereItReachesAndKeepsWhatIsThere) {
  constexpr std::size_t kHuge = grotto::graph::kHugePageBytes;
  constexpr std::size_t kBlock = 6 << 20;  // under the 32 MB mmap threshold: from the heap
  grotto::graph::keep_freed_memory_for_reuse();
  grotto::graph::align_heap_to_huge_pages();
  char* const start = static_cast<char*>(::sbrk(0));
  EXPECT_FALSE(grotto::graph::prefault_heap(std::size_t{1} << 40, 4096)) << "past the break";
  // Blocks until one lies above the heap's start (earlier tests' freed memory comes first).
  std::vector<char*> blocks;
  while (blocks.size() < 100 && (blocks.empty() || blocks.back() < start))
    blocks.push_back(static_cast<char*>(std::malloc(kBlock)));
  ASSERT_GE(blocks.back(), start) << "100 blocks of 6 MB did not reach the new break";
  char* const block = blocks.back();
  const std::size_t offset = (static_cast<std::size_t>(block - start) + kHuge - 1) / kHuge * kHuge;
  char* const stretch = start + offset;  // a 2 MB-aligned stretch inside the block
  ASSERT_LE(stretch + kHuge, block + kBlock);
  const std::size_t pages = kHuge / static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
  auto resident = [&] {
    std::vector<unsigned char> in(pages);
    EXPECT_EQ(::mincore(stretch, kHuge, in.data()), 0);
    std::size_t n = 0;
    for (unsigned char c : in) n += c & 1;
    return n;
  };
  ASSERT_LT(resident(), pages) << "nothing left to fault in";
  stretch[100] = 'g';  // in use while it is faulted in
  EXPECT_TRUE(grotto::graph::prefault_heap(offset, kHuge));
  EXPECT_EQ(resident(), pages);
  EXPECT_EQ(stretch[100], 'g');
  EXPECT_EQ(stretch[kHuge - 1], 0) << "fresh memory reads as zeros";
  for (char* b : blocks) std::free(b);
}
#endif
