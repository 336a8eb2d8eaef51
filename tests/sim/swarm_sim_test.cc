#include "sim/swarm_sim.h"

#include <gtest/gtest.h>

#include <cmath>

#include "metrics/communication.h"

namespace swarmproof {
namespace {

Mission Foraging(size_t n) { return PaperForagingMission(n); }

Mission Maze() {
  auto m = ParseMission(R"J({"maze": {"matrix": ["1 1 * 1 1", "1 0 0 0 1", "1 0 1 1 1", "1 0 0 0 1", "1 1 @ 1 1"],
    "order": [[0,0],[1,0],[3,0],[4,0],[0,1],[4,1],[0,2],[2,2],[3,2],[4,2],[0,3],[4,3],[0,4],[1,4],[3,4],[4,4]]}})J");
  EXPECT_TRUE(m.ok()) << m.error();
  return *m;
}

SwarmSimResult RunOnce(const Mission& m, size_t robots, uint64_t seed) {
  SwarmSimConfig c;
  c.robots = robots;
  c.seed = seed;
  auto tree = std::make_shared<const MissionTree>(MissionTree::Encode(m));
  auto r = RunSwarm(m, tree, c);
  EXPECT_TRUE(r.ok()) << r.error();
  return *r;
}

TEST(SwarmSimTest, ForagingFourWithFourRobotsCompletesAndSyncs) {
  const Mission m = Foraging(4);
  const SwarmSimResult r = RunOnce(m, 4, 7);
  ASSERT_TRUE(r.finished);
  EXPECT_GT(r.finish_ms, 0u);
  EXPECT_TRUE(r.synced);
  for (uint64_t i : r.final_index) EXPECT_EQ(i, 4u);
  uint64_t performed = 0;
  for (uint64_t k : r.performed) performed += k;
  EXPECT_EQ(performed, 4u) << "each operation performed exactly once";
  // Synced: each robot accepted each operation it did not perform once.
  EXPECT_EQ(r.proofs_accepted, 3u * 4u);
  EXPECT_EQ(r.paper_bytes, PaperAcUpperLimit(4, 4, 32));
  EXPECT_LE(r.ac_at_finish, r.paper_bytes);
  // A proof is accepted from a reply sent to the robot, or overheard.
  EXPECT_GE(r.proofs_sent, r.proofs_accepted - r.overheard_accepted);
  EXPECT_LT(r.proofs_sent, r.proofs_accepted) << "overheard replies saved some";
  EXPECT_EQ(r.honest_suspended, 0u);
  EXPECT_EQ(r.proofs_rejected, 0u);
}

TEST(SwarmSimTest, MazeWithSixteenRobotsGivesEvenness) {
  const Mission m = Maze();
  const SwarmSimResult r = RunOnce(m, 16, 3);
  ASSERT_TRUE(r.finished);
  ASSERT_TRUE(r.synced);
  // A robot stops for good after one wall: 16 walls, 16 robots, one each.
  for (uint64_t k : r.performed) EXPECT_EQ(k, 1u);
  EXPECT_NEAR(r.equitability, 1.0, 1e-12);
  EXPECT_LE(r.ac_at_finish, PaperAcUpperLimit(16, 16, 32));
  EXPECT_EQ(r.paper_bytes, PaperAcUpperLimit(16, 16, 32));
  EXPECT_GT(r.ac_at_finish, 0u);
  for (uint64_t i : r.final_index) EXPECT_EQ(i, 16u);
}

TEST(SwarmSimTest, SameSeedSameRunOtherSeedOtherRun) {
  const Mission m = Foraging(3);
  const SwarmSimResult a = RunOnce(m, 3, 11), b = RunOnce(m, 3, 11), c = RunOnce(m, 3, 12);
  EXPECT_EQ(a.finish_ms, b.finish_ms);
  EXPECT_EQ(a.paper_bytes, b.paper_bytes);
  EXPECT_EQ(a.wire_bytes, b.wire_bytes);
  EXPECT_EQ(a.performed, b.performed);
  EXPECT_NE(a.finish_ms, c.finish_ms);
}

TEST(SwarmSimTest, OneRobotDoesEverything) {
  const SwarmSimResult r = RunOnce(Foraging(2), 1, 5);
  ASSERT_TRUE(r.finished);
  EXPECT_EQ(r.performed[0], 2u);
  EXPECT_EQ(r.paper_bytes, 0u);
  EXPECT_TRUE(std::isnan(r.equitability));
}

TEST(SwarmSimTest, LossyBusStillCompletes) {
  SwarmSimConfig c;
  c.robots = 6;
  c.seed = 9;
  c.drop_probability = 0.3;
  c.delay_probability = 0.3;
  const Mission m = Foraging(4);
  auto r = RunSwarm(m, std::make_shared<const MissionTree>(MissionTree::Encode(m)), c);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r->finished);
  EXPECT_TRUE(r->synced);
  EXPECT_GT(r->messages_dropped, 0u);
}

// Tampered robots: the honest ones still finish and sync, and accept nothing
// false, whatever the attack.
SwarmSimResult RunTampered(const Mission& m, size_t robots, size_t k, AdversaryMode mode, uint64_t seed) {
  SwarmSimConfig c;
  c.robots = robots;
  c.seed = seed;
  c.tampered = LastRobotsTampered(robots, k, mode);
  auto r = RunSwarm(m, std::make_shared<const MissionTree>(MissionTree::Encode(m)), c);
  EXPECT_TRUE(r.ok()) << r.error();
  return *r;
}

TEST(SwarmSimTest, TamperedRobotsChangeNothingTheHonestOnesAccept) {
  const Mission m = Foraging(4);
  for (AdversaryMode mode : AllAdversaryModes()) {
    SCOPED_TRACE(std::string(AdversaryModeName(mode)));
    const SwarmSimResult r = RunTampered(m, 8, 3, mode, 21);
    EXPECT_TRUE(r.finished);
    EXPECT_TRUE(r.synced);
    EXPECT_EQ(r.false_accepted, 0u);
    uint64_t performed = 0;
    for (size_t i = 0; i < r.performed.size(); ++i) {
      if (r.tampered[i]) {
        EXPECT_EQ(r.performed[i], 0u) << "a tampered robot performs nothing";
      } else {
        EXPECT_EQ(r.final_index[i], 4u);
        performed += r.performed[i];
      }
    }
    EXPECT_EQ(performed, 4u) << "honest robots did the whole mission";
    EXPECT_GT(r.adversary_messages, 0u);
    if (mode != AdversaryMode::kHighClaim) {
      uint64_t forged = 0;
      for (Rejection why : {Rejection::kInvalidProof, Rejection::kOutOfOrder, Rejection::kDuplicate,
                            Rejection::kUnsolicited, Rejection::kOversized, Rejection::kRateLimited,
                            Rejection::kForeignMission}) {
        forged += r.rejected[static_cast<size_t>(why)];
      }
      EXPECT_GT(forged, 0u) << "the attack reached honest robots";
    }
  }
}

TEST(SwarmSimTest, TamperedRunsAreDeterministic) {
  const Mission m = Foraging(4);
  const SwarmSimResult a = RunTampered(m, 6, 2, AdversaryMode::kMixed, 4);
  const SwarmSimResult b = RunTampered(m, 6, 2, AdversaryMode::kMixed, 4);
  EXPECT_EQ(a.finish_ms, b.finish_ms);
  EXPECT_EQ(a.wire_bytes, b.wire_bytes);
  EXPECT_EQ(a.rejected, b.rejected);
  EXPECT_EQ(a.adversary_wire_bytes, b.adversary_wire_bytes);
  EXPECT_EQ(a.false_accepted, 0u);
}

TEST(SwarmSimTest, NoTamperedRobotMeansTheSameRun) {
  const Mission m = Foraging(4);
  const SwarmSimResult a = RunOnce(m, 5, 8), b = RunTampered(m, 5, 0, AdversaryMode::kMixed, 8);
  EXPECT_EQ(a.finish_ms, b.finish_ms);
  EXPECT_EQ(a.synced_ms, b.synced_ms);
  EXPECT_EQ(a.wire_bytes, b.wire_bytes);
  EXPECT_EQ(a.performed, b.performed);
  EXPECT_EQ(a.false_accepted, 0u);
}

TEST(SwarmSimTest, TamperedMazeStillBuilds) {
  const SwarmSimResult r = RunTampered(Maze(), 20, 4, AdversaryMode::kMixed, 3);
  EXPECT_TRUE(r.finished);
  EXPECT_TRUE(r.synced);
  EXPECT_EQ(r.false_accepted, 0u);
}

TEST(SwarmSimTest, IdleRobotsNeverPerformAndAreLeftOut) {
  const Mission m = Foraging(4);
  SwarmSimConfig c;
  c.robots = 6;
  c.seed = 2;
  c.idle = {4, 5};
  auto r = RunSwarm(m, std::make_shared<const MissionTree>(MissionTree::Encode(m)), c);
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_TRUE(r->finished);
  EXPECT_TRUE(r->synced);
  EXPECT_EQ(r->performed[4] + r->performed[5], 0u);
  EXPECT_TRUE(r->tampered[4] && r->tampered[5] && !r->tampered[0]);
  EXPECT_EQ(r->adversary_messages, 0u);
  EXPECT_EQ(r->proofs_accepted, 3u * 4u) << "the four honest workers' exchanges only";
}

TEST(SwarmSimTest, TamperingEveryRobotIsRefused) {
  const Mission m = Foraging(2);
  SwarmSimConfig c;
  c.robots = 2;
  c.tampered = LastRobotsTampered(2, 2, AdversaryMode::kFlood);
  EXPECT_FALSE(RunSwarm(m, std::make_shared<const MissionTree>(MissionTree::Encode(m)), c).ok());
  c.tampered = {{5, AdversaryMode::kFlood}};
  EXPECT_FALSE(RunSwarm(m, std::make_shared<const MissionTree>(MissionTree::Encode(m)), c).ok());
}

}  // namespace
}  // namespace swarmproof
