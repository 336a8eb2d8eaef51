// A token mission is still a mission the swarm completes: the world shows
// each task's full reading (colour and token), the robots read it, and Check
// matches it against the tree.
#include <gtest/gtest.h>

#include <memory>

#include "sim/swarm_sim.h"

namespace swarmproof {
namespace {

TEST(TokenMissionSimTest, ForagingWithTokensCompletesInTheInProcessRunner) {
  auto m = ParseMission(R"J({"foraging": {"colours": ["green", "magenta", "blue", "yellow"],
      "tokens": ["x3Nf8WcI2lmdCWCL81kT0g", "Jq-7_pTfHq0vLb1yS5wKQA", "3cLUuqIKQ0YNcE-JsZPhWQ", "o4JZ6AedRZq1m_yx7uI3Pw"]}})J");
  ASSERT_TRUE(m.ok()) << m.error();
  auto tree = std::make_shared<const MissionTree>(MissionTree::Encode(*m));
  SwarmSimConfig c;
  c.robots = 6;
  c.seed = 11;
  bool labels_checked = false;
  auto r = RunSwarm(*m, tree, c, [&](const world::World& w, const std::vector<Robot>&) {
    if (labels_checked) return;
    ASSERT_EQ(w.tasks().size(), 4u);
    for (size_t k = 0; k < 4; ++k) EXPECT_EQ(w.tasks()[k].colour, m->operations[k].sensor);
    labels_checked = true;
  });
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_TRUE(labels_checked);
  ASSERT_TRUE(r->finished) << "the token mission did not finish within the time cap";
  EXPECT_TRUE(r->synced);
  for (uint64_t i : r->final_index) EXPECT_EQ(i, 4u);
  uint64_t performed = 0;
  for (uint64_t k : r->performed) performed += k;
  EXPECT_EQ(performed, 4u);
  EXPECT_EQ(r->proofs_rejected, 0u);
}

// The same mission with the tokens stripped from the tree (an operator who
// forgot them at the tasks, or a robot reading colours only) never matches:
// the tokens are really part of what the robots must sense.
TEST(TokenMissionSimTest, ColoursAloneDoNotCompleteATokenMission) {
  auto with_tokens = ParseMission(R"J({"foraging": {"colours": ["green", "magenta"],
      "tokens": ["x3Nf8WcI2lmdCWCL81kT0g", "Jq-7_pTfHq0vLb1yS5wKQA"]}})J");
  auto plain = ParseMission(R"J({"foraging": {"colours": ["green", "magenta"]}})J");
  ASSERT_TRUE(with_tokens.ok() && plain.ok());
  auto tree = std::make_shared<const MissionTree>(MissionTree::Encode(*with_tokens));
  SwarmSimConfig c;
  c.robots = 4;
  c.seed = 5;
  c.world.time_cap_s = 600;
  auto r = RunSwarm(*plain, tree, c);  // the world shows colours only
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_FALSE(r->finished);
  for (uint64_t i : r->final_index) EXPECT_EQ(i, 0u);
}

}  // namespace
}  // namespace swarmproof
