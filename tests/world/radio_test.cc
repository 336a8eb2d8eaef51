#include "world/radio.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "util/rng.h"

namespace swarmproof::world {
namespace {

// The fast form gives hypot's answer exactly, at and around the bound too,
// where the squared distance rounds either way.
TEST(RadioTest, OutOfRangeIsHypotsAnswerExactly) {
  Rng rng(7);
  int near_bound = 0;
  for (int i = 0; i < 200000; ++i) {
    const double range = 0.05 + rng.UniformDouble() * 3;
    const double angle = rng.UniformDouble() * 6.283185307179586;
    // Half the draws within a few ulps of the bound.
    double d = rng.UniformDouble() * 2 * range;
    if (i % 2 == 0) {
      d = range;
      for (int k = static_cast<int>(rng.UniformDouble() * 8); k > 0; --k) d = std::nextafter(d, i % 4 ? 0.0 : 10.0);
      ++near_bound;
    }
    const double dx = d * std::cos(angle), dy = d * std::sin(angle);
    ASSERT_EQ(OutOfRange(dx, dy, range), std::hypot(dx, dy) > range) << dx << " " << dy << " " << range;
  }
  EXPECT_EQ(near_bound, 100000);
}

TEST(RadioTest, TheBoundIsHeardAndTheSenderAtZeroToo) {
  EXPECT_FALSE(OutOfRange(3, 4, 5)) << "exactly C_range away is in range";
  EXPECT_TRUE(OutOfRange(3, std::nextafter(4.0, 5.0), 5));
  EXPECT_FALSE(OutOfRange(0, 0, 0));
  EXPECT_TRUE(OutOfRange(0, 1e-300, 0));
  EXPECT_FALSE(OutOfRange(1e9, 0, std::numeric_limits<double>::infinity()));
}

TEST(RadioTest, EveryMessageIsLossyOrBeaconsOnly) {
  EXPECT_TRUE(Lossy(true, false));
  EXPECT_TRUE(Lossy(false, false));
  EXPECT_TRUE(Lossy(true, true));
  EXPECT_FALSE(Lossy(false, true));
}

}  // namespace
}  // namespace swarmproof::world
