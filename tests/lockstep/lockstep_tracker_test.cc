#include "lockstep/lockstep_tracker.h"

#include <gtest/gtest.h>

#include <vector>

namespace swarmproof {
namespace {

using Verdict = LockstepTracker::Verdict;
using Robots = std::vector<size_t>;

constexpr uint64_t kTimeoutMs = 2000;
const Robots kAll3 = {0, 1, 2};

// Robot r's id is r + 1.
RobotId Id(size_t r) { return static_cast<RobotId>(r + 1); }

TEST(LockstepTrackerTest, EveryRobotStartsAnsweringAndATickWaitsForAllOfThem) {
  LockstepTracker t(3, kTimeoutMs);
  EXPECT_EQ(t.robots(), 3u);
  for (size_t r = 0; r < 3; ++r) EXPECT_TRUE(t.answering(r));
  t.Begin(0, kAll3, 1000);
  EXPECT_TRUE(t.Waiting());
  EXPECT_EQ(t.deadline_ms(), 1000 + kTimeoutMs);
  for (size_t r = 0; r < 3; ++r) {
    EXPECT_TRUE(t.Waiting()) << "robot " << r << " not in yet";
    const LockstepTracker::Taken k = t.Take(r, Id(r), 0);
    EXPECT_EQ(k.verdict, Verdict::kAnswer);
    EXPECT_FALSE(k.came_back);
    EXPECT_TRUE(t.answered(r));
  }
  EXPECT_FALSE(t.Waiting());
  EXPECT_EQ(t.answered_count(), 3u);
}

TEST(LockstepTrackerTest, OnlyTheFirstAnswerToATickCountsAndEarlierTicksAreStale) {
  LockstepTracker t(2, kTimeoutMs);
  t.Begin(7, Robots{0, 1}, 0);
  EXPECT_EQ(t.Take(0, Id(0), 6).verdict, Verdict::kStale);  // last tick's, late
  EXPECT_FALSE(t.answered(0));
  EXPECT_EQ(t.Take(0, Id(0), 7).verdict, Verdict::kAnswer);
  EXPECT_EQ(t.Take(0, Id(0), 7).verdict, Verdict::kStale);  // a repeat
  EXPECT_EQ(t.Take(0, Id(0), 0).verdict, Verdict::kStale);
  EXPECT_EQ(t.answered_count(), 1u);
  EXPECT_TRUE(t.Waiting());  // robot 1
}

TEST(LockstepTrackerTest, ACommandForALaterTickIsAheadAndChangesNothing) {
  LockstepTracker t(1, kTimeoutMs);
  t.Begin(3, Robots{0}, 0);
  const LockstepTracker::Taken k = t.Take(0, Id(0), 4);
  EXPECT_EQ(k.verdict, Verdict::kAhead);
  EXPECT_FALSE(t.answered(0));
  EXPECT_TRUE(t.Waiting());
  // Nor does it bring a silent robot back.
  t.MarkSilent(0);
  EXPECT_EQ(t.Take(0, Id(0), 4).verdict, Verdict::kAhead);
  EXPECT_FALSE(t.answering(0));
}

TEST(LockstepTrackerTest, ACommandSignedWithAnotherRobotsIdIsForeignAndChangesNothing) {
  LockstepTracker t(2, kTimeoutMs);
  t.Begin(5, Robots{0, 1}, 0);
  // Robot 2's id in robot 1's partition, for the right tick.
  const LockstepTracker::Taken k = t.Take(0, Id(1), 5);
  EXPECT_EQ(k.verdict, Verdict::kForeign);
  EXPECT_FALSE(t.answered(0));
  EXPECT_FALSE(t.answered(1));
  // An id of no robot at all.
  EXPECT_EQ(t.Take(1, 0, 5).verdict, Verdict::kForeign);
  EXPECT_EQ(t.Take(1, 99, 5).verdict, Verdict::kForeign);
  t.MarkSilent(1);
  EXPECT_EQ(t.Take(1, Id(0), 5).verdict, Verdict::kForeign);
  EXPECT_FALSE(t.answering(1));
  // Foreign is checked before ahead.
  EXPECT_EQ(t.Take(0, Id(1), 6).verdict, Verdict::kForeign);
}

TEST(LockstepTrackerTest, ARobotThatMissesTheDeadlineIsNoLongerWaitedFor) {
  LockstepTracker t(3, kTimeoutMs);
  t.Begin(10, kAll3, 500);
  EXPECT_EQ(t.Take(0, Id(0), 10).verdict, Verdict::kAnswer);
  EXPECT_EQ(t.Take(2, Id(2), 10).verdict, Verdict::kAnswer);
  EXPECT_TRUE(t.Waiting());
  EXPECT_FALSE(t.PastDeadline(500 + kTimeoutMs - 1));
  EXPECT_TRUE(t.PastDeadline(500 + kTimeoutMs));
  EXPECT_EQ(t.Expire(), Robots{1});
  EXPECT_FALSE(t.answering(1));
  EXPECT_FALSE(t.Waiting());
  // The next tick does not wait for it at all.
  t.Begin(11, kAll3, 3000);
  t.Take(0, Id(0), 11);
  t.Take(2, Id(2), 11);
  EXPECT_FALSE(t.Waiting());
  EXPECT_TRUE(t.Expire().empty());  // nothing to expire: marked once only
  EXPECT_EQ(t.answered_count(), 2u);
}

TEST(LockstepTrackerTest, ASilentRobotComesBackWithAnyCommandAndItsCurrentAnswerCounts) {
  LockstepTracker t(2, kTimeoutMs);
  t.MarkSilent(1);  // never matched at start-up
  t.Begin(20, Robots{0, 1}, 0);
  t.Take(0, Id(0), 20);
  EXPECT_FALSE(t.Waiting());
  // A stale command brings it back; it is waited for from then on, and its
  // answer to the current tick, when it comes, counts.
  const LockstepTracker::Taken back = t.Take(1, Id(1), 12);
  EXPECT_EQ(back.verdict, Verdict::kStale);
  EXPECT_TRUE(back.came_back);
  EXPECT_TRUE(t.answering(1));
  EXPECT_TRUE(t.Waiting());
  const LockstepTracker::Taken now = t.Take(1, Id(1), 20);
  EXPECT_EQ(now.verdict, Verdict::kAnswer);
  EXPECT_FALSE(now.came_back);  // only once
  EXPECT_FALSE(t.Waiting());
}

TEST(LockstepTrackerTest, ARobotThatFellSilentAndAnswersTheCurrentTickComesBackWithThatAnswer) {
  LockstepTracker t(1, 100);
  t.Begin(1, Robots{0}, 0);
  ASSERT_TRUE(t.PastDeadline(100));
  EXPECT_EQ(t.Expire(), Robots{0});
  t.Begin(2, Robots{0}, 200);
  EXPECT_FALSE(t.Waiting());  // not waited for
  const LockstepTracker::Taken k = t.Take(0, Id(0), 2);
  EXPECT_EQ(k.verdict, Verdict::kAnswer);
  EXPECT_TRUE(k.came_back);
  EXPECT_TRUE(t.answered(0));
  // And it can miss a deadline again, and be marked again.
  t.Begin(3, Robots{0}, 400);
  EXPECT_TRUE(t.Waiting());
  ASSERT_TRUE(t.PastDeadline(500));
  EXPECT_EQ(t.Expire(), Robots{0});
}

TEST(LockstepTrackerTest, SequentialGroupsKeepTheAnswersOfRobotsServedEarlierInTheTick) {
  LockstepTracker t(2, kTimeoutMs);
  t.Begin(4, Robots{0}, 0);
  EXPECT_TRUE(t.Waiting());
  EXPECT_EQ(t.Take(0, Id(0), 4).verdict, Verdict::kAnswer);
  EXPECT_FALSE(t.Waiting());  // robot 1 is not in this group
  t.Begin(4, Robots{1}, 10);
  EXPECT_TRUE(t.answered(0));                                 // kept
  EXPECT_EQ(t.Take(0, Id(0), 4).verdict, Verdict::kStale);    // a repeat from robot 0
  EXPECT_TRUE(t.Waiting());
  EXPECT_EQ(t.Take(1, Id(1), 4).verdict, Verdict::kAnswer);
  EXPECT_EQ(t.answered_count(), 2u);
  // Robot 0's group's deadline is gone: only robot 1's counts.
  EXPECT_FALSE(t.PastDeadline(kTimeoutMs));
  EXPECT_TRUE(t.PastDeadline(10 + kTimeoutMs));
  // The next tick forgets both, group by group.
  t.Begin(5, Robots{0}, 20);
  EXPECT_FALSE(t.answered(0));
  EXPECT_TRUE(t.answered(1));
}

TEST(LockstepTrackerTest, ExpireMarksOnlyTheGroupsRobots) {
  LockstepTracker t(3, 50);
  t.Begin(0, Robots{1}, 0);
  ASSERT_TRUE(t.PastDeadline(50));
  EXPECT_EQ(t.Expire(), Robots{1});
  EXPECT_TRUE(t.answering(0));
  EXPECT_TRUE(t.answering(2));
}

TEST(LockstepTrackerTest, RealTimeScreensCommandsAgainstTheWorldsTickAndCountsThemAsHeard) {
  LockstepTracker t(2, 1000);
  t.HeardAll(100);
  EXPECT_EQ(t.TakeHeard(0, Id(0), 5, 5, 200).verdict, Verdict::kAnswer);
  EXPECT_EQ(t.TakeHeard(0, Id(0), 2, 5, 200).verdict, Verdict::kAnswer);  // old motion is the bridge's to judge
  EXPECT_EQ(t.TakeHeard(0, Id(0), 6, 5, 900).verdict, Verdict::kAhead);
  EXPECT_EQ(t.TakeHeard(0, Id(1), 5, 5, 900).verdict, Verdict::kForeign);
  // Silent for the timeout exactly is not yet too long.
  EXPECT_TRUE(t.ExpireSilent(1100).empty());
  EXPECT_EQ(t.ExpireSilent(1101), Robots{1});  // robot 1: heard at 100 only
  EXPECT_EQ(t.ExpireSilent(1101), Robots{});   // marked once
  // Neither ahead nor foreign counts as heard: robot 0 was last heard at 200.
  EXPECT_TRUE(t.ExpireSilent(1200).empty());
  EXPECT_EQ(t.ExpireSilent(1201), Robots{0});
  EXPECT_FALSE(t.answering(0));
  EXPECT_FALSE(t.answering(1));
}

TEST(LockstepTrackerTest, RealTimeBringsASilentRobotBackWhenHeardAgain) {
  LockstepTracker t(1, 1000);
  t.HeardAll(0);
  EXPECT_EQ(t.ExpireSilent(1001), Robots{0});
  const LockstepTracker::Taken k = t.TakeHeard(0, Id(0), 3, 40, 5000);
  EXPECT_EQ(k.verdict, Verdict::kAnswer);
  EXPECT_TRUE(k.came_back);
  EXPECT_TRUE(t.answering(0));
  EXPECT_TRUE(t.ExpireSilent(6000).empty());  // heard at 5000
  EXPECT_EQ(t.ExpireSilent(6001), Robots{0});
}

TEST(LockstepTrackerTest, RealTimeSilenceIsNotMeasuredBackwards) {
  LockstepTracker t(1, 10);
  t.HeardAll(5000);
  EXPECT_TRUE(t.ExpireSilent(0).empty());
  EXPECT_TRUE(t.answering(0));
}

}  // namespace
}  // namespace swarmproof
