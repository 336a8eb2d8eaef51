// Each setting of a world profile, in the in-process swarm: the bus's range
// and loss, and the authors' controller.
#include <gtest/gtest.h>

#include <cmath>

#include "robot/robot.h"
#include "sim/swarm_sim.h"

namespace swarmproof {
namespace {

Result<SwarmSimResult> RunForaging(const SwarmSimConfig& c, size_t n = 4, const TickObserver& observer = nullptr) {
  const Mission m = PaperForagingMission(n);
  auto tree = std::make_shared<const MissionTree>(MissionTree::Encode(m));
  return RunSwarm(m, tree, c, observer);
}

TEST(ProfileSettingsTest, LossOfEveryMessageIsNearItsRate) {
  SwarmSimConfig c;
  c.robots = 8;
  c.seed = 11;
  c.drop_probability = 0.85;
  c.sync.comm_range_m = 10;  // everyone hears everyone: many deliveries
  c.world.time_cap_s = 300;
  auto r = RunForaging(c);
  ASSERT_TRUE(r.ok()) << r.error();
  ASSERT_GT(r->deliveries_in_range, 10000u);
  EXPECT_EQ(r->lossy_deliveries, r->deliveries_in_range);
  const double rate = static_cast<double>(r->messages_dropped) / static_cast<double>(r->lossy_deliveries);
  EXPECT_NEAR(rate, 0.85, 0.01);
}

TEST(ProfileSettingsTest, BeaconOnlyLossSparesQueriesAndProofs) {
  SwarmSimConfig c;
  c.robots = 8;
  c.seed = 12;
  c.drop_probability = 0.85;
  c.drop_beacons_only = true;
  c.sync.comm_range_m = 10;
  c.sync.beacon_period_ms = 100;
  c.world.time_cap_s = 300;
  auto r = RunForaging(c);
  ASSERT_TRUE(r.ok()) << r.error();
  ASSERT_GT(r->lossy_deliveries, 20000u);
  EXPECT_LT(r->lossy_deliveries, r->deliveries_in_range) << "queries and proofs were tried";
  const double rate = static_cast<double>(r->messages_dropped) / static_cast<double>(r->lossy_deliveries);
  EXPECT_NEAR(rate, 0.85, 0.01);
  EXPECT_TRUE(r->finished);
  // Every proof sent reaches every robot in range: each robot accepts each
  // operation once, from a reply to it or one it overheard.
  EXPECT_TRUE(r->synced);
  EXPECT_EQ(r->proofs_accepted, 7u * 4u) << "each robot accepted each operation it did not perform once";
  EXPECT_EQ(r->proofs_rejected, 0u) << "no proof lost or refused on the way in range";
  EXPECT_GE(r->proofs_sent + r->overheard_accepted, r->proofs_accepted);
}

// Two robots on a start circle of radius d / 2 stand d apart; with C_range
// 0.7 m the first beacon reaches the other at 0.65 m and not at 0.75 m.
uint64_t HeardAfterOneTick(double d) {
  SwarmSimConfig c;
  c.robots = 2;
  c.seed = 3;
  c.sync.comm_range_m = 0.7;
  c.world.start_circle_radius_m = d / 2;
  uint64_t heard = 0;
  int ticks = 0;
  auto r = RunForaging(c, 2, [&](const world::World&, const std::vector<Robot>& robots) {
    if (++ticks == 2) heard = robots[0].counters().messages_received + robots[1].counters().messages_received;
  });
  EXPECT_TRUE(r.ok());
  return heard;
}

TEST(ProfileSettingsTest, RangeCutsAtSevenTenthsOfAMetre) {
  EXPECT_EQ(HeardAfterOneTick(0.65), 2u);
  EXPECT_EQ(HeardAfterOneTick(0.75), 0u);
}

TEST(ProfileSettingsTest, AuthorsControllerFinishesForaging) {
  SwarmSimConfig c;
  c.robots = 8;
  c.seed = 5;
  c.control.wander = WanderModel::kRandomTwist;
  c.control.avoid = AvoidModel::kBackOff;
  c.control.turn_radps = 0.30;
  c.control.approach_mps = 0.15;
  c.world.time_cap_s = 21000;
  auto r = RunForaging(c, 2);
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_TRUE(r->finished);
}

}  // namespace
}  // namespace swarmproof
