// LargeVector: buffers from 1 MiB up come from their own huge-page-aligned mapping, smaller ones
// from operator new; either way it is an ordinary vector (contents kept across growth, copies,
// moves and shrinking below the threshold).
#include <gtest/gtest.h>

#include <cstdint>
#include <numeric>

#include "gamer/mesh/large_vector.h"

using namespace gamer;

namespace {

bool huge_aligned(const void* p) { return reinterpret_cast<std::uintptr_t>(p) % kHugePageBytes == 0; }

}  // namespace

TEST(LargeVector, BigBuffersAreHugePageAlignedSmallOnesAreNot) {
  const LargeVector<std::uint32_t> big(kHugeBufferMin / sizeof(std::uint32_t), 7u);
  EXPECT_TRUE(huge_aligned(big.data()));
  EXPECT_EQ(big.back(), 7u);
  // A small buffer comes from operator new; it may be aligned by chance, but not all ten are.
  int aligned = 0;
  for (int i = 0; i < 10; ++i) {
    const LargeVector<std::uint32_t> small(kHugeBufferMin / sizeof(std::uint32_t) - 1, 1u);
    aligned += huge_aligned(small.data());
  }
  EXPECT_LT(aligned, 10);
}

TEST(LargeVector, ContentsSurviveGrowthAcrossTheThresholdCopiesAndShrinking) {
  LargeVector<std::uint64_t> v;
  const std::size_t n = 3 * kHugePageBytes / sizeof(std::uint64_t) + 12345;  // crosses 2 MiB while growing
  for (std::size_t i = 0; i < n; ++i) v.push_back(i * 2654435761u);
  ASSERT_EQ(v.size(), n);
  for (std::size_t i = 0; i < n; i += 997) ASSERT_EQ(v[i], i * 2654435761u);
  const LargeVector<std::uint64_t> copy = v;
  EXPECT_EQ(copy, v);
  EXPECT_TRUE(huge_aligned(copy.data()));
  LargeVector<std::uint64_t> moved = std::move(v);
  EXPECT_EQ(moved, copy);
  moved.resize(100);
  moved.shrink_to_fit();  // back to an operator-new buffer: the huge one is unmapped
  for (std::size_t i = 0; i < 100; ++i) ASSERT_EQ(moved[i], i * 2654435761u);
  std::iota(moved.begin(), moved.end(), std::uint64_t(0));
  EXPECT_EQ(std::accumulate(moved.begin(), moved.end(), std::uint64_t(0)), 4950u);
}
