#include "metrics/accepted_by_finish.h"

#include <gtest/gtest.h>

#include <vector>

namespace swarmproof {
namespace {

TEST(AcceptedByFinishTest, CountsWhatWasAcceptedBeforeTheFinish) {
  const std::vector<AcceptedProofs> robots = {
      {3, {100, 200, 900}},  // the performer, robot 0
      {2, {300, 1500}},
      {0, {}},
  };
  EXPECT_EQ(ProofsAcceptedByFinish(robots, 0, 1000), 4u);  // 100, 200, 900 and 300
  EXPECT_EQ(ProofsAcceptedByFinish(robots, 0, 1600), 5u);
  EXPECT_EQ(ProofsAcceptedByFinish(robots, 0, 100), 1u);  // the performer's own, at F_t
  EXPECT_EQ(ProofsAcceptedByFinish(robots, 1, 100), 0u);
  EXPECT_EQ(ProofsAcceptedByFinish(robots, 0, 0), 0u);
}

TEST(AcceptedByFinishTest, AtTheFinishOnlyThePerformersOwnCount) {
  // Robot 1 performed the last operation at 500, having accepted a proof in
  // that very step; robot 0 accepted one at 500 too, in parallel (or between
  // ticks, stamped 500): it is not counted.
  const std::vector<AcceptedProofs> robots = {{2, {400, 500}}, {2, {200, 500}}};
  EXPECT_EQ(ProofsAcceptedByFinish(robots, 1, 500), 3u);
  EXPECT_EQ(ProofsAcceptedByFinish(robots, 0, 500), 3u);
  EXPECT_EQ(ProofsAcceptedByFinish(robots, 1, 501), 4u);
}

TEST(AcceptedByFinishTest, TimesInAnyOrderAreCountedByValue) {
  // A restarted bridge's clock goes back: the robot's times do too.
  const std::vector<AcceptedProofs> robots = {{4, {800, 900, 300, 400}}};
  EXPECT_EQ(ProofsAcceptedByFinish(robots, 0, 850), 3u);  // all but the 900
  EXPECT_EQ(ProofsAcceptedByFinish(robots, 0, 900), 4u);  // the performer's own, at F_t
  const std::vector<AcceptedProofs> two = {{0, {}}, {4, {800, 900, 300, 400}}};
  EXPECT_EQ(ProofsAcceptedByFinish(two, 0, 900), 3u);     // another robot's, at F_t
}

TEST(AcceptedByFinishTest, AnIncompleteReportGivesNoCount) {
  // Past the wire's bound a robot reports only its first times.
  std::vector<AcceptedProofs> robots = {{1, {100}}, {3, {100, 200}}};
  EXPECT_FALSE(ProofsAcceptedByFinish(robots, 0, 1000).has_value());
  // Nor one with more times than proofs.
  robots[1] = {1, {100, 200}};
  EXPECT_FALSE(ProofsAcceptedByFinish(robots, 0, 1000).has_value());
  robots[1] = {2, {100, 200}};
  EXPECT_EQ(ProofsAcceptedByFinish(robots, 0, 1000), 3u);
}

}  // namespace
}  // namespace swarmproof
