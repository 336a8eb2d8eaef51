#include "robot/bridge_clock.h"

#include <gtest/gtest.h>

#include <vector>

namespace swarmproof {
namespace {

using Times = std::vector<uint64_t>;
using Indices = std::vector<size_t>;

constexpr uint64_t kSilence = BridgeClock::kRestartSilenceMs;
constexpr uint32_t kInARow = BridgeClock::kRestartPerceptions;

// A clock that has followed one bridge to `bridge_ms`, at wall time `wall_ms`.
BridgeClock FollowingAt(uint64_t bridge_ms, uint64_t wall_ms) {
  BridgeClock c;
  const BridgeClock::Taken t = c.Take(Times{bridge_ms}, wall_ms);
  EXPECT_TRUE(t.first);
  return c;
}

TEST(BridgeClockTest, RunsOnTheWallClockUntilTheFirstPerception) {
  BridgeClock c;
  EXPECT_FALSE(c.following_bridge());
  EXPECT_EQ(c.Now(1234), 1234u);
  const BridgeClock::Taken nothing = c.Take(Times{}, 1300);
  EXPECT_TRUE(nothing.accepted.empty());
  EXPECT_FALSE(nothing.newest);
  EXPECT_FALSE(nothing.first);
  EXPECT_FALSE(c.following_bridge());
  EXPECT_EQ(c.Now(1400), 1400u);
}

TEST(BridgeClockTest, TheFirstPerceptionSwitchesToTheBridgesClockEvenBehindTheWall) {
  BridgeClock c;
  const BridgeClock::Taken t = c.Take(Times{0}, 5000);
  EXPECT_TRUE(t.first);
  EXPECT_EQ(t.accepted, Indices{0});
  EXPECT_EQ(t.newest, 0u);
  EXPECT_TRUE(t.restarts.empty());
  EXPECT_TRUE(c.following_bridge());
  // From now on the wall time is ignored.
  EXPECT_EQ(c.Now(5000), 0u);
  EXPECT_EQ(c.Now(9000), 0u);
  // Only once.
  EXPECT_FALSE(c.Take(Times{100}, 5100).first);
}

TEST(BridgeClockTest, InOrderPerceptionsAreFollowedAndAnEqualTimeIsNotAStray) {
  BridgeClock c = FollowingAt(0, 10);
  for (uint64_t t = 100; t <= 500; t += 100) {
    const BridgeClock::Taken k = c.Take(Times{t}, 10 + t);
    EXPECT_EQ(k.accepted, Indices{0});
    EXPECT_EQ(c.Now(0), t);
  }
  // A repeat of the current tick (a bridge re-sending) is not earlier.
  const BridgeClock::Taken again = c.Take(Times{500}, 520);
  EXPECT_EQ(again.accepted, Indices{0});
  EXPECT_TRUE(again.restarts.empty());
  EXPECT_EQ(c.Now(0), 500u);
}

TEST(BridgeClockTest, AnEarlierTimeSoonAfterIsAStrayAndDoesNotMoveTheClock) {
  BridgeClock c = FollowingAt(1000, 0);
  const BridgeClock::Taken k = c.Take(Times{900}, kSilence - 1);
  EXPECT_TRUE(k.accepted.empty());
  EXPECT_FALSE(k.newest);
  EXPECT_TRUE(k.restarts.empty());
  EXPECT_EQ(c.Now(kSilence - 1), 1000u);
  // The bridge carries on: in order again, and the stray count starts over,
  // so two more strays are still strays.
  EXPECT_EQ(c.Take(Times{1100}, kSilence).accepted, Indices{0});
  for (uint32_t k2 = 1; k2 < kInARow; ++k2) EXPECT_TRUE(c.Take(Times{200}, kSilence + k2).accepted.empty());
  EXPECT_EQ(c.Now(0), 1100u);
}

TEST(BridgeClockTest, AnEarlierTimeAfterASilenceIsARestartedBridgeAndIsFollowed) {
  BridgeClock c = FollowingAt(3000, 100);
  // Just short of the silence: a stray (and a stray does not count as heard).
  EXPECT_TRUE(c.Take(Times{500}, 100 + kSilence - 1).accepted.empty());
  const BridgeClock::Taken k = c.Take(Times{600}, 100 + kSilence);
  EXPECT_EQ(k.accepted, Indices{0});
  ASSERT_EQ(k.restarts.size(), 1u);
  EXPECT_EQ(k.restarts[0].index, 0u);
  EXPECT_EQ(k.restarts[0].from_ms, 3000u);
  EXPECT_EQ(k.restarts[0].to_ms, 600u);
  EXPECT_EQ(k.restarts[0].silence_ms, kSilence);
  EXPECT_FALSE(k.first);
  EXPECT_EQ(c.Now(0), 600u);
  // The restarted bridge is the clock now: its next tick is in order.
  const BridgeClock::Taken next = c.Take(Times{700}, 100 + kSilence + 10);
  EXPECT_EQ(next.accepted, Indices{0});
  EXPECT_TRUE(next.restarts.empty());
  EXPECT_EQ(c.Now(0), 700u);
}

TEST(BridgeClockTest, TheKthEarlierPerceptionInARowIsARestartedBridgeWithoutASilence) {
  BridgeClock c = FollowingAt(5000, 0);
  uint64_t wall = 0;
  for (uint32_t k = 1; k < kInARow; ++k) {
    const BridgeClock::Taken t = c.Take(Times{100 * k}, wall += 10);
    EXPECT_TRUE(t.accepted.empty()) << "earlier Perception " << k << " of " << kInARow;
    EXPECT_EQ(c.Now(0), 5000u);
  }
  const BridgeClock::Taken t = c.Take(Times{100 * kInARow}, wall += 10);
  EXPECT_EQ(t.accepted, Indices{0});
  ASSERT_EQ(t.restarts.size(), 1u);
  EXPECT_EQ(t.restarts[0].from_ms, 5000u);
  EXPECT_EQ(t.restarts[0].to_ms, 100u * kInARow);
  EXPECT_EQ(t.restarts[0].silence_ms, wall);  // since the last accepted, at wall 0
  EXPECT_EQ(c.Now(0), 100u * kInARow);
}

TEST(BridgeClockTest, SeveralPerceptionsInOneIterationStepOnTheLastAccepted) {
  BridgeClock c = FollowingAt(1000, 0);
  // Behind the bridge: three ticks at once, the newest last.
  const BridgeClock::Taken k = c.Take(Times{1100, 1200, 1300}, 50);
  EXPECT_EQ(k.accepted, (Indices{0, 1, 2}));
  EXPECT_EQ(k.newest, 2u);
  EXPECT_EQ(c.Now(0), 1300u);
  // Strays mixed in are dropped; each is compared with the clock as the
  // batch found it, so 1350 is accepted after 1400 and, arriving last, is
  // the one stepped on.
  const BridgeClock::Taken mixed = c.Take(Times{900, 1400, 800, 1350}, 60);
  EXPECT_EQ(mixed.accepted, (Indices{1, 3}));
  EXPECT_EQ(mixed.newest, 3u);
  EXPECT_TRUE(mixed.restarts.empty());
  EXPECT_EQ(c.Now(0), 1350u);
}

TEST(BridgeClockTest, EarlierPerceptionsInOneBatchCountTowardsARestart) {
  BridgeClock c = FollowingAt(5000, 0);
  // kInARow earlier times in one batch: the last of them is a restart, and
  // what follows it in the batch is compared with the restarted clock.
  Times batch;
  for (uint32_t k = 1; k <= kInARow; ++k) batch.push_back(100 * k);
  batch.push_back(50);                     // earlier than the restarted clock: a stray again
  batch.push_back(100 * kInARow + 100);    // in order with it
  const BridgeClock::Taken t = c.Take(batch, 10);
  EXPECT_EQ(t.accepted, (Indices{kInARow - 1, kInARow + 1}));
  ASSERT_EQ(t.restarts.size(), 1u);
  EXPECT_EQ(t.restarts[0].index, kInARow - 1);
  EXPECT_EQ(t.newest, kInARow + 1);
  EXPECT_EQ(c.Now(0), 100u * kInARow + 100);
}

TEST(BridgeClockTest, TheFirstBatchIsAcceptedWhole) {
  // Before the bridge's clock is followed there is nothing to be earlier than.
  BridgeClock c;
  const BridgeClock::Taken t = c.Take(Times{700, 300, 500}, 1000);
  EXPECT_TRUE(t.first);
  EXPECT_EQ(t.accepted, (Indices{0, 1, 2}));
  EXPECT_EQ(t.newest, 2u);
  EXPECT_EQ(c.Now(0), 500u);
}

// A clock stamped far ahead (a faulty or compromised bridge) is refused; the
// bound grows with the wall time since the last accepted Perception, so a
// fast-forwarding bridge and a robot that stalled a while are still followed.
TEST(BridgeClockTest, AClockFarAheadIsRefusedWithinTheSpeedBound) {
  BridgeClock c = FollowingAt(10'000, 1000);
  const uint64_t slack = BridgeClock::kAheadSlackMs;
  BridgeClock::Taken far = c.Take(Times{10'000 + slack + 1}, 1000);
  EXPECT_EQ(far.ahead, Indices{0});
  EXPECT_TRUE(far.accepted.empty());
  EXPECT_EQ(c.Now(1000), 10'000u);
  BridgeClock::Taken ok = c.Take(Times{10'000 + slack}, 1000);
  EXPECT_EQ(ok.accepted, Indices{0});
  // One wall second later the bridge may be up to kMaxSpeedup seconds ahead.
  const uint64_t now = 10'000 + slack;
  BridgeClock::Taken fast = c.Take(Times{now + slack + BridgeClock::kMaxSpeedup * 1000}, 2000);
  EXPECT_EQ(fast.accepted, Indices{0});
  BridgeClock::Taken year = c.Take(Times{uint64_t{365} * 86'400'000}, 2100);
  EXPECT_EQ(year.ahead, Indices{0});
}

}  // namespace
}  // namespace swarmproof
