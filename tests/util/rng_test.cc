#include "util/rng.h"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>

namespace swarmproof::world {
namespace {

// Reference outputs computed independently (a Python transcription of the
// published xoshiro256** and SplitMix64 code): pins the stream, so a seed
// means the same run on every platform and after every refactoring.
TEST(RngTest, MatchesReferenceStream) {
  uint64_t sm = 0;
  EXPECT_EQ(SplitMix64(sm), 0xe220a8397b1dcdafULL);  // SplitMix64's published first output for seed 0

  Rng zero(0);
  EXPECT_EQ(zero.Next(), 0x99ec5f36cb75f2b4ULL);
  EXPECT_EQ(zero.Next(), 0xbf6e1f784956452aULL);
  EXPECT_EQ(zero.Next(), 0x1a5f849d4933e6e0ULL);
  EXPECT_EQ(zero.Next(), 0x6aa594f1262d2d2cULL);

  Rng r42(42);
  EXPECT_EQ(r42.Next(), 0x15780b2e0c2ec716ULL);
  EXPECT_EQ(r42.Next(), 0x6104d9866d113a7eULL);
}

TEST(RngTest, UniformDoubleIsTheTop53BitsScaled) {
  Rng a(42);
  EXPECT_EQ(a.UniformDouble(), 0.08386297105988216);  // (0x15780b2e0c2ec716 >> 11) * 2^-53
  Rng b(7);
  for (int i = 0; i < 100000; ++i) {
    const double u = b.UniformDouble();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
  }
}

TEST(RngTest, UniformRealStaysInRangeAndSpreads) {
  Rng r(3);
  double lo = 1e9, hi = -1e9, sum = 0;
  constexpr int kN = 100000;
  for (int i = 0; i < kN; ++i) {
    const double v = r.UniformReal(-2.0, 3.0);
    ASSERT_GE(v, -2.0);
    ASSERT_LE(v, 3.0);
    lo = std::min(lo, v);
    hi = std::max(hi, v);
    sum += v;
  }
  EXPECT_LT(lo, -1.99);
  EXPECT_GT(hi, 2.99);
  EXPECT_NEAR(sum / kN, 0.5, 0.02);  // mean of U[-2, 3]; sd of the mean ~0.005
}

TEST(RngTest, UniformIntCoversEveryValueEvenly) {
  Rng r(11);
  std::array<int, 7> counts{};
  constexpr int kN = 70000;
  for (int i = 0; i < kN; ++i) {
    const uint64_t v = r.UniformInt(7);
    ASSERT_LT(v, 7u);
    ++counts[v];
  }
  for (int c : counts) EXPECT_NEAR(c, kN / 7, 400);  // sd ~ 92
  EXPECT_EQ(r.UniformInt(1), 0u);
  // A bound just above 2^63 rejects almost half the outputs: must still terminate and stay below.
  const uint64_t big = (1ULL << 63) + 12345;
  for (int i = 0; i < 100; ++i) ASSERT_LT(r.UniformInt(big), big);
}

TEST(RngTest, SeedsGiveDifferentStreamsAndCopiesFork) {
  Rng a(1), b(2);
  EXPECT_NE(a.Next(), b.Next());
  Rng c(5);
  c.Next();
  Rng d = c;
  EXPECT_EQ(c.Next(), d.Next());
}

}  // namespace
}  // namespace swarmproof::world
