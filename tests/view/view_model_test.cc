#include "view/view_model.h"

#include <gtest/gtest.h>

#include <string>

namespace swarmproof::view {
namespace {

RobotSample Sample(RobotNumber id, uint64_t t, double x, double y) {
  RobotSample s;
  s.robot = id;
  s.time_ms = t;
  s.x = x;
  s.y = y;
  s.size = 4;
  s.hash_bytes = 32;
  s.state = 1;
  return s;
}

TEST(NewExchangesTest, TakesOnlyWhatWasNotSeenAndStartsAgainAfterARestart) {
  RobotSample s = Sample(2, 1000, 0, 0);
  s.exchanges_total = 3;
  s.exchanges = {{1, 0, 500, true}, {1, 1, 600, false}, {3, 1, 900, true}};
  uint64_t seen = 0;
  auto first = NewExchanges(s, &seen);
  ASSERT_EQ(first.size(), 3u);
  EXPECT_EQ(first[1], (Exchange{1, 2, 1, 600, false}));
  EXPECT_EQ(seen, 3u);
  // The next status lists the last two again and one new one.
  s.exchanges_total = 4;
  s.exchanges = {{1, 1, 600, false}, {3, 1, 900, true}, {3, 2, 1100, true}};
  auto second = NewExchanges(s, &seen);
  ASSERT_EQ(second.size(), 1u);
  EXPECT_EQ(second[0].at_ms, 1100u);
  EXPECT_TRUE(NewExchanges(s, &seen).empty());
  // A restarted daemon counts from 1 again.
  s.exchanges_total = 1;
  s.exchanges = {{4, 0, 2000, true}};
  auto third = NewExchanges(s, &seen);
  ASSERT_EQ(third.size(), 1u);
  EXPECT_EQ(third[0].prover, 4u);
  // More listed than counted is a lie: nothing taken.
  s.exchanges_total = 0;
  seen = 0;
  EXPECT_TRUE(NewExchanges(s, &seen).empty());
}

TEST(ViewModelTest, ExchangesExpireOnTheSwarmsClock) {
  ViewModel m(ArenaInfo{}, ViewConfig{.exchange_lifetime_ms = 1000});
  m.AddExchange({1, 2, 0, 100, true});
  m.AddExchange({3, 2, 1, 900, false});
  EXPECT_EQ(m.exchanges().size(), 2u);
  m.Apply(WorldSample{11, 1101, 2, 0, false});  // 100 + 1000 < 1101: the first goes
  ASSERT_EQ(m.exchanges().size(), 1u);
  EXPECT_FALSE(m.exchanges().front().accepted);
  m.Apply(WorldSample{30, 3000, 2, 0, false});
  EXPECT_TRUE(m.exchanges().empty());
  // One that arrives late, out of order, is kept in time order.
  m.AddExchange({1, 2, 0, 2900, true});
  m.AddExchange({1, 3, 0, 2500, true});
  EXPECT_EQ(m.exchanges().front().at_ms, 2500u);
}

TEST(ViewModelTest, CountersFollowTheRobots) {
  ViewModel m{ArenaInfo{}};
  RobotSample a = Sample(1, 1000, 0.5, 0.5);
  a.performed = 3;
  a.accepted = 1;
  a.index = 4;
  a.finished_ms = 9000;
  a.messages_received = 100;
  RobotSample b = Sample(2, 1000, 1.0, 1.0);
  b.performed = 1;
  b.accepted = 3;
  b.index = 4;
  b.rejected = 2;
  b.messages_received = 0;
  m.Apply(a);
  m.Apply(b);
  auto c = m.counters();
  ASSERT_TRUE(c.finished_ms.has_value());
  EXPECT_EQ(*c.finished_ms, 9000u);
  EXPECT_EQ(c.proofs_accepted, 4u);
  EXPECT_EQ(c.proofs_rejected, 2u);
  EXPECT_EQ(c.ac_bytes, 4u * (2 + 2) * 32);  // n = 4: log2 4 + 2 hashes a proof
  EXPECT_EQ(c.robots_complete, 2u);
  ASSERT_TRUE(c.ie.has_value());
  EXPECT_GT(*c.ie, 0.0);
  EXPECT_LT(*c.ie, 1.0);
  // 200 more messages over 2 s of swarm time.
  a.time_ms = 3000;
  a.messages_received = 300;
  m.Apply(a);
  EXPECT_NEAR(m.counters().messages_per_s, 100.0, 1e-9);
}

TEST(ViewModelTest, TrailsKeepMovesAndFramesSendOnlyNewPoints) {
  ViewModel m(ArenaInfo{}, ViewConfig{.trail_points = 3, .trail_step_m = 0.01});
  m.Apply(Sample(1, 0, 0.0, 0.0));  // no time yet (before the bridge): not a point
  EXPECT_TRUE(m.robots().at(1).trail.empty());
  m.Apply(Sample(1, 50, 0.10, 0.10));
  m.Apply(Sample(1, 100, 0.105, 0.10));  // under a centimetre: not a point
  m.Apply(Sample(1, 200, 0.12, 0.10));
  EXPECT_EQ(m.robots().at(1).trail.size(), 2u);
  uint64_t cursor = 0;
  auto f = m.Frame(&cursor);
  EXPECT_EQ(f["trail"].size(), 2u);
  EXPECT_EQ(f["kind"], "frame");
  EXPECT_EQ(m.Frame(&cursor)["trail"].size(), 0u);
  m.Apply(Sample(1, 300, 0.20, 0.10));
  m.Apply(Sample(1, 400, 0.30, 0.10));
  auto g = m.Frame(&cursor);
  ASSERT_EQ(g["trail"].size(), 2u);
  EXPECT_EQ(g["trail"][0][1], 300);  // oldest first
  EXPECT_EQ(m.robots().at(1).trail.size(), 3u);  // bounded
  auto snap = m.Snapshot();
  EXPECT_EQ(snap["kind"], "snapshot");
  EXPECT_EQ(snap["trail"].size(), 3u);
  EXPECT_EQ(snap["robots"][0]["state"], "wander");
}

TEST(ViewModelTest, AStoppedMazeRobotIsAWallWhereItStands) {
  ArenaInfo arena;
  arena.maze = true;
  ViewModel m{arena};
  RobotSample s = Sample(5, 100, 1.26, 0.74);
  s.state = kStoppedState;
  m.Apply(s);
  auto snap = m.Snapshot();
  ASSERT_EQ(snap["built"].size(), 1u);
  EXPECT_EQ(snap["built"][0][0], 2);
  EXPECT_EQ(snap["built"][0][1], 1);
  EXPECT_EQ(snap["robots"][0]["state"], "stopped");
}

TEST(ViewModelTest, NoSecretReachesTheSnapshotWithoutTheMission) {
  ArenaInfo arena;
  arena.tasks = {{1, 1, ""}};
  ViewModel m{arena};
  m.Apply(Sample(1, 0, 0.1, 0.1));
  const std::string text = m.Snapshot().dump();
  EXPECT_EQ(text.find("green"), std::string::npos);
  EXPECT_NE(text.find("\"label\":\"\""), std::string::npos);
}

TEST(StateNameTest, NamesEveryControllerState) {
  EXPECT_EQ(StateName(0), "none");
  EXPECT_EQ(StateName(1), "wander");
  EXPECT_EQ(StateName(6), "stopped");
  EXPECT_EQ(StateName(99), "none");
}

}  // namespace
}  // namespace swarmproof::view
