#include "view/replay_clock.h"

#include <gtest/gtest.h>

#include <cmath>

namespace swarmproof::view {
namespace {

TEST(ReplayClockTest, PlaysPausesSeeksAndStopsAtTheEnd) {
  ReplayClock c(10000);
  EXPECT_EQ(c.Position(500), 0u);  // paused at the start
  c.Play(1000);
  EXPECT_EQ(c.Position(3000), 2000u);
  c.SetSpeed(4, 3000);
  EXPECT_EQ(c.Position(4000), 6000u);
  c.Pause(4000);
  EXPECT_EQ(c.Position(9000), 6000u);
  c.Seek(1000, 9000);
  EXPECT_EQ(c.Position(9500), 1000u);
  c.Play(10000);
  EXPECT_EQ(c.Position(20000), 10000u);  // never past the end
  EXPECT_FALSE(c.playing(20000));
  c.Play(20000);  // at the end: again from the start
  EXPECT_EQ(c.Position(20000), 0u);
  c.Seek(999999, 20000);
  EXPECT_EQ(c.Position(20000), 10000u);
}

TEST(ReplayClockTest, SpeedIsBoundedAndNaNIgnored) {
  ReplayClock c(1000000);
  c.SetSpeed(1e9, 0);
  EXPECT_EQ(c.speed(), kMaxReplaySpeed);
  c.SetSpeed(0, 0);
  EXPECT_EQ(c.speed(), kMinReplaySpeed);
  c.SetSpeed(std::nan(""), 0);
  EXPECT_EQ(c.speed(), kMinReplaySpeed);
}

}  // namespace
}  // namespace swarmproof::view
