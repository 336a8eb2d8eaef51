// Missions updated mid-run in the in-process runner: an append keeps every
// robot's progress, an edit exactly the carried prefix, and no operation is
// performed twice.
#include <gtest/gtest.h>

#include <algorithm>

#include "mission/mission_update.h"
#include "sim/swarm_sim.h"

namespace swarmproof {
namespace {

std::shared_ptr<const MissionTree> Encode(const Mission& m) { return std::make_shared<const MissionTree>(MissionTree::Encode(m)); }

Mission Maze(size_t walls) {
  auto m = ParseMission(R"J({"maze": {"matrix": ["1 1 * 1 1", "1 0 0 0 1", "1 0 1 1 1", "1 0 0 0 1", "1 1 @ 1 1"],
    "order": [[0,0],[1,0],[3,0],[4,0],[0,1],[4,1],[0,2],[2,2],[3,2],[4,2],[0,3],[4,3],[0,4],[1,4],[3,4],[4,4]]}})J");
  EXPECT_TRUE(m.ok()) << m.error();
  return MazePrefix(*m, walls);
}

Mission ForagingOf(const std::vector<std::string>& colours) {
  std::string json = R"({"foraging": {"colours": [)";
  for (size_t i = 0; i < colours.size(); ++i) json += (i ? ",\"" : "\"") + colours[i] + "\"";
  auto m = ParseMission(json + "]}}");
  EXPECT_TRUE(m.ok()) << m.error();
  return *m;
}

struct Outcome {
  SwarmSimResult with_update;
  SwarmSimResult whole;  // the new mission pushed whole at t = 0
  MissionUpdate update;
};

Outcome RunWithUpdate(const Mission& before, const Mission& after, size_t robots, uint64_t seed, uint64_t at_ms,
            std::optional<uint64_t> carry = std::nullopt) {
  const auto t0 = Encode(before), t1 = Encode(after);
  auto u = MakeUpdate(*t0, *t1, 1, carry);
  EXPECT_TRUE(u.ok()) << u.error();
  SwarmSimConfig c;
  c.robots = robots;
  c.seed = seed;
  c.update = SwarmSimConfig::Update{at_ms, after, t1, u->carried};
  auto r = RunSwarm(before, t0, c);
  EXPECT_TRUE(r.ok()) << r.error();
  c.update.reset();
  auto whole = RunSwarm(after, t1, c);
  EXPECT_TRUE(whole.ok()) << whole.error();
  return {*r, *whole, *u};
}

void ExpectCompletedWithNothingRedone(const SwarmSimResult& r, uint64_t n) {
  EXPECT_TRUE(r.update_applied);
  ASSERT_TRUE(r.finished);
  EXPECT_TRUE(r.synced);
  for (uint64_t i : r.final_index) EXPECT_EQ(i, n);
  EXPECT_EQ(r.redone_after_update, 0u);
  EXPECT_EQ(r.false_accepted, 0u);
  EXPECT_EQ(r.proofs_rejected, 0u);
  uint64_t performed = 0;
  for (uint64_t k : r.performed) performed += k;
  EXPECT_EQ(performed, n) << "every operation performed exactly once, across the update";
}

TEST(SwarmSimUpdateTest, ForagingExtendedFromFourToEightColoursAtSixtySeconds) {
  const Outcome o = RunWithUpdate(PaperForagingMission(4), PaperForagingMission(8), 4, 11, 60000);
  EXPECT_EQ(o.update.kind, UpdateKind::kAppend);
  ExpectCompletedWithNothingRedone(o.with_update, 8);
  EXPECT_GT(o.with_update.held_at_update, 0u) << "some progress made before the update, and kept";
  EXPECT_GE(o.with_update.finish_ms, 60000u);
  ASSERT_TRUE(o.whole.finished);
}

// Pushed once the first version is done: the robots, idle at i = 4, saw the
// new colours while their mission had nothing left, and must look at them
// again once the same index names another operation.
TEST(SwarmSimUpdateTest, ForagingExtendedAfterTheFirstVersionIsDone) {
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const Outcome o = RunWithUpdate(PaperForagingMission(4), PaperForagingMission(8), 4, seed, 400000);
    EXPECT_EQ(o.with_update.held_at_update, 4u) << seed;
    ExpectCompletedWithNothingRedone(o.with_update, 8);
    EXPECT_GT(o.with_update.finish_ms, 400000u) << seed;
  }
}

TEST(SwarmSimUpdateTest, MazeExtendedByWalls) {
  const Outcome o = RunWithUpdate(Maze(10), Maze(16), 16, 3, 60000);
  EXPECT_EQ(o.update.kind, UpdateKind::kAppend);
  EXPECT_EQ(o.update.carried, 10u);
  ExpectCompletedWithNothingRedone(o.with_update, 16);
  EXPECT_GT(o.with_update.held_at_update, 0u);
}

TEST(SwarmSimUpdateTest, AReorderingKeepsItsPrefix) {
  const std::vector<std::string> colours = PaperForagingMission(8).colours;
  std::vector<std::string> reordered = colours;
  std::swap(reordered[6], reordered[7]);
  const Outcome o = RunWithUpdate(ForagingOf(colours), ForagingOf(reordered), 4, 5, 20000);
  EXPECT_EQ(o.update.kind, UpdateKind::kEdit);
  EXPECT_EQ(o.update.carried, 6u);
  ASSERT_LE(o.with_update.held_at_update, 6u) << "the edit came before the swapped operations were done";
  ExpectCompletedWithNothingRedone(o.with_update, 8);
}

// Today's behaviour for comparison: the new version as a new mission, with
// nothing carried over. Robots start again at operation 0, whose task the
// world has consumed: the mission cannot finish.
TEST(SwarmSimUpdateTest, WithoutCarryingAnythingTheSwarmRedoesOrStalls) {
  const auto t0 = Encode(PaperForagingMission(4)), t1 = Encode(PaperForagingMission(8));
  SwarmSimConfig c;
  c.robots = 4;
  c.seed = 11;
  c.world.time_cap_s = 200;
  c.update = SwarmSimConfig::Update{60000, PaperForagingMission(8), t1, 0};
  auto r = RunSwarm(PaperForagingMission(4), t0, c);
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_GT(r->held_at_update, 0u);
  EXPECT_FALSE(r->finished);
}

}  // namespace
}  // namespace swarmproof
