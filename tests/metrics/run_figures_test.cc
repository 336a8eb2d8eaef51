#include "metrics/run_figures.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace swarmproof {
namespace {

RobotFigures Robot(uint64_t performed, uint64_t accepted = 0, uint64_t proof_bytes_sent = 0) {
  RobotFigures r;
  r.operations_performed = performed;
  r.proofs_accepted = accepted;
  r.proof_bytes_sent = proof_bytes_sent;
  return r;
}

RobotFigures NotCounted(RobotFigures r) {
  r.counted = false;
  return r;
}

RunFacts Facts(uint64_t n, uint64_t robots) {
  RunFacts f;
  f.n = n;
  f.hash_bytes = 32;
  f.robots = robots;
  return f;
}

TEST(RunFiguresTest, TotalsAreTheCountedRobotsButWireBytesAreEveryRobots) {
  std::vector<RobotFigures> robots = {Robot(3, 5), NotCounted(Robot(9, 7)), Robot(1, 1)};
  robots[0].proofs_sent = 2;
  robots[0].wire_bytes_sent = 100;
  robots[0].suspensions = 1;
  robots[1].proofs_sent = 7;
  robots[1].wire_bytes_sent = 40;
  robots[2].proofs_sent = 4;
  robots[2].wire_bytes_sent = 10;
  robots[2].samples_refused = 2;
  const RobotFigures t = RunTotals(robots);
  EXPECT_EQ(t.operations_performed, 4u);
  EXPECT_EQ(t.proofs_sent, 6u);
  EXPECT_EQ(t.proofs_accepted, 6u);
  EXPECT_EQ(t.wire_bytes_sent, 150u);
  EXPECT_EQ(t.suspensions, 1u);
  EXPECT_EQ(t.samples_refused, 2u);
}

TEST(RunFiguresTest, TheFinishIsTheEarliestReportBeforeTheTimeCap) {
  EXPECT_FALSE(FinishFromReports(std::vector<uint64_t>{0, 0}, 1000));
  const auto f = FinishFromReports(std::vector<uint64_t>{0, 700, 500, 500}, 1000);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->ms, 500u);
  EXPECT_EQ(f->performer, 2u);  // the first of a tie
  EXPECT_FALSE(FinishFromReports(std::vector<uint64_t>{1000, 1200}, 1000));  // at the cap is too late
}

TEST(RunFiguresTest, AcIsAtTheFinishWhenKnownElseAtTheEnd) {
  // n = 4: P_l = log2 4 + 2 = 4 hashes of 32 bytes.
  const std::vector<RobotFigures> robots = {Robot(3, 2, 90), Robot(1, 3, 60)};
  RunFacts facts = Facts(4, 2);
  RunFigures f = ComputeRunFigures(robots, facts);
  EXPECT_FALSE(f.finished);
  EXPECT_EQ(f.proof_bytes, 128u);
  EXPECT_EQ(f.ac_end_bytes, 5u * 128);
  EXPECT_EQ(f.ac_bytes, f.ac_end_bytes);
  EXPECT_EQ(f.ac_ul_bytes, 1u * 4 * 128);
  EXPECT_EQ(f.ac_sent_bytes, 150u);

  facts.accepted_by_finish = 1;  // without F_t, not read
  EXPECT_FALSE(ComputeRunFigures(robots, facts).accepted_at_finish);

  facts.finish_ms = 2500;
  facts.proof_bytes_by_finish = 70;
  f = ComputeRunFigures(robots, facts);
  EXPECT_TRUE(f.finished);
  EXPECT_EQ(f.finish_ms, 2500u);
  EXPECT_EQ(f.accepted_at_finish, 1u);
  EXPECT_EQ(f.ac_bytes, 128u);
  EXPECT_EQ(f.ac_sent_bytes, 70u);

  facts.accepted_by_finish.reset();  // a report without every time: AC over the whole run
  f = ComputeRunFigures(robots, facts);
  EXPECT_EQ(f.ac_bytes, f.ac_end_bytes);
  EXPECT_EQ(f.proof_bytes_at_finish, 70u);
}

TEST(RunFiguresTest, EquitabilityOverTheCountedRobotsAndOverThePerformers) {
  const std::vector<RobotFigures> robots = {Robot(2), Robot(2), Robot(0), NotCounted(Robot(0))};
  const RunFigures f = ComputeRunFigures(robots, Facts(4, 4));
  EXPECT_DOUBLE_EQ(f.equitability, ShannonEquitability(std::vector<uint64_t>{2, 2, 0}));
  EXPECT_DOUBLE_EQ(f.equitability_performers, 1.0);
  const std::vector<RobotFigures> one = {Robot(4)};
  EXPECT_TRUE(std::isnan(ComputeRunFigures(one, Facts(4, 1)).equitability));
}

}  // namespace
}  // namespace swarmproof
