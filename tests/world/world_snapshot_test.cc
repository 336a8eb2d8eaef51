#include "world/world_snapshot.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <vector>

#include "crypto/hasher.h"
#include "util/rng.h"

namespace swarmproof::world {
namespace {

const std::vector<TaskPlacement> kTasks = {{"red", {0, 0}}, {"green", {4, 1}}, {"blue", {1, 3}}, {"cyan", {3, 4}}};

World MakeWorld(uint64_t seed, size_t robots = 14, const WorldConfig& config = {},
                std::vector<TaskPlacement> tasks = kTasks) {
  auto w = World::CreateWithTasks(config, robots, std::move(tasks), seed);
  if (!w.ok()) ADD_FAILURE() << w.error();
  return std::move(w).value();
}

// One tick of a busy swarm, a pure function of the world and the tick: each
// robot heads for the nearest task it can take (or, carrying, the target),
// with noise and commands beyond the e-puck's limits, takes and releases when
// it can, robot 1 drops what it carries now and then, and the last two robots
// stop for good at ticks 40 and 100. Crowded enough for jams.
void Tick(World& w) {
  const uint64_t t = w.tick();
  const size_t n = w.robot_count();
  std::vector<MotionCommand> commands(n);
  for (size_t i = 0; i < n; ++i) {
    Rng noise(t * 1000003 + i);
    const Pose p = w.pose(i);
    Eigen::Vector2d goal = w.arena().CellCentre(w.arena().target());
    if (!w.carried_task(i)) {
      double best = std::numeric_limits<double>::infinity();
      for (const Task& task : w.tasks()) {
        const double d = (task.centre - p.position()).norm();
        if (!task.consumed() && d < best) {
          best = d;
          goal = task.centre;
        }
      }
    }
    const double error = WrapAngle(std::atan2(goal.y() - p.y, goal.x() - p.x) - p.theta);
    commands[i] = {noise.UniformReal(0.05, 0.25), 3.0 * error + noise.UniformReal(-4, 4)};
    const Cell here = w.arena().CellOf(p.x, p.y);
    if (const auto carried = w.carried_task(i)) {
      if (w.arena().IsTarget(here)) (void)w.Release(i);
      if (i == 1 && t % 90 == 0) w.DropCarried(i);
    } else {
      for (const Task& task : w.tasks()) {
        if (task.cell == here) (void)w.Take(i, task.colour);
      }
    }
    if ((i == n - 1 && t == 40) || (i == n - 2 && t == 100)) {
      ASSERT_TRUE(w.StopAt(i, p.x, p.y, 0.05).ok());
    }
  }
  w.Step(commands);
}

void RunTicks(World& w, uint64_t ticks) {
  for (uint64_t k = 0; k < ticks; ++k) Tick(w);
}

std::vector<uint8_t> Rechecksum(std::vector<uint8_t> b) {
  Hasher sha(HashAlgorithm::kSha256);
  const size_t n = b.size() - 32;
  sha.Hash({std::span<const uint8_t>(b.data(), n)}, b.data() + n);
  return b;
}

// Where the 8 bytes of `v` first occur in `b`.
size_t Find(const std::vector<uint8_t>& b, double v) {
  uint8_t pattern[8];
  const uint64_t bits = std::bit_cast<uint64_t>(v);
  for (int i = 0; i < 8; ++i) pattern[i] = static_cast<uint8_t>(bits >> (8 * i));
  for (size_t at = 0; at + 8 <= b.size(); ++at) {
    if (std::memcmp(b.data() + at, pattern, 8) == 0) return at;
  }
  ADD_FAILURE() << "pattern not found";
  return 0;
}

void PutDouble(std::vector<uint8_t>& b, size_t at, double v) {
  const uint64_t bits = std::bit_cast<uint64_t>(v);
  for (int i = 0; i < 8; ++i) b[at + i] = static_cast<uint8_t>(bits >> (8 * i));
}

void ExpectSameSenses(const World& a, const World& b) {
  for (size_t i = 0; i < a.robot_count(); ++i) {
    const Perception pa = a.Sense(i), pb = b.Sense(i);
    ASSERT_EQ(std::memcmp(&pa.pose, &pb.pose, sizeof(Pose)), 0) << "robot " << i;
    ASSERT_EQ(pa.obstacles.size(), pb.obstacles.size()) << "robot " << i;
    for (size_t k = 0; k < pa.obstacles.size(); ++k) {
      EXPECT_EQ(pa.obstacles[k].robot, pb.obstacles[k].robot);
      EXPECT_EQ(std::bit_cast<uint64_t>(pa.obstacles[k].distance_m), std::bit_cast<uint64_t>(pb.obstacles[k].distance_m));
      EXPECT_EQ(std::bit_cast<uint64_t>(pa.obstacles[k].bearing_rad), std::bit_cast<uint64_t>(pb.obstacles[k].bearing_rad));
    }
    ASSERT_EQ(pa.tasks.size(), pb.tasks.size()) << "robot " << i;
    for (size_t k = 0; k < pa.tasks.size(); ++k) EXPECT_EQ(pa.tasks[k].colour, pb.tasks[k].colour);
    EXPECT_EQ(a.carried(i), b.carried(i));
    EXPECT_EQ(a.stopped(i), b.stopped(i));
    EXPECT_EQ(a.unacknowledged(i).has_value(), b.unacknowledged(i).has_value());
    if (a.unacknowledged(i) && b.unacknowledged(i)) {
      EXPECT_EQ(a.unacknowledged(i)->task, b.unacknowledged(i)->task);
      EXPECT_EQ(a.unacknowledged(i)->tick, b.unacknowledged(i)->tick);
    }
  }
}

TEST(WorldSnapshotTest, SteppedRestoredAndSteppedOnEqualsSteppedStraightThroughBitForBit) {
  // Two resumes in a row: at tick 60 (takes, a delivery and a stop done,
  // three deliveries and a stop to come) and at tick 200 (every task
  // delivered, the swarm jammed in the target: blocked moves).
  constexpr uint64_t kFirst = 60, kSecond = 200, kEnd = 560;
  World straight = MakeWorld(7);
  RunTicks(straight, kEnd);

  World first = MakeWorld(7);
  RunTicks(first, kFirst);
  const std::vector<uint8_t> snapshot = EncodeWorldSnapshot(first);
  EXPECT_GE(first.takes().size(), 2u);
  EXPECT_EQ(first.deliveries().size(), 1u);
  EXPECT_TRUE(first.stopped(13));
  EXPECT_FALSE(first.stopped(12));

  // Another seed places robots elsewhere: the restore overwrites all of it.
  World second = MakeWorld(99);
  ASSERT_NE(EncodeWorldSnapshot(second), snapshot);
  Status s = RestoreWorldSnapshot(snapshot, &second);
  ASSERT_TRUE(s.ok()) << s.error();
  EXPECT_EQ(EncodeWorldSnapshot(second), snapshot);
  ExpectSameSenses(first, second);
  RunTicks(second, kSecond - kFirst);
  EXPECT_EQ(second.deliveries().size(), 4u);
  EXPECT_GT(second.blocked_moves(), 0u);

  World third = MakeWorld(100);
  s = RestoreWorldSnapshot(EncodeWorldSnapshot(second), &third);
  ASSERT_TRUE(s.ok()) << s.error();
  RunTicks(third, kEnd - kSecond);

  EXPECT_EQ(third.tick(), kEnd);
  EXPECT_EQ(EncodeWorldSnapshot(third), EncodeWorldSnapshot(straight));
  ExpectSameSenses(straight, third);
  ASSERT_EQ(third.deliveries().size(), straight.deliveries().size());
  for (size_t k = 0; k < straight.deliveries().size(); ++k) {
    EXPECT_EQ(third.deliveries()[k].colour, straight.deliveries()[k].colour);
    EXPECT_EQ(third.deliveries()[k].tick, straight.deliveries()[k].tick);
    EXPECT_EQ(third.deliveries()[k].robot, straight.deliveries()[k].robot);
  }
  ASSERT_EQ(third.takes().size(), straight.takes().size());
  EXPECT_GT(straight.takes().size(), first.takes().size());
  for (size_t t = 0; t < straight.tasks().size(); ++t) {
    EXPECT_EQ(third.tasks()[t].delivered_tick, straight.tasks()[t].delivered_tick);
  }
  EXPECT_EQ(third.blocked_moves(), straight.blocked_moves());
  // A stopped robot stays stopped across the restores; one stops after.
  EXPECT_EQ(third.pose(13), first.pose(13));
  EXPECT_TRUE(third.stopped(12));
}

TEST(WorldSnapshotTest, EveryTruncationAndEveryBitFlipIsRefusedAndChangesNothing) {
  World w = MakeWorld(3, 4);
  RunTicks(w, 120);
  const std::vector<uint8_t> good = EncodeWorldSnapshot(w);
  World target = MakeWorld(5, 4);
  const std::vector<uint8_t> before = EncodeWorldSnapshot(target);
  for (size_t n = 0; n < good.size(); ++n) {
    const Status s = RestoreWorldSnapshot(std::span<const uint8_t>(good.data(), n), &target);
    ASSERT_FALSE(s.ok()) << "a snapshot cut at " << n << " of " << good.size() << " bytes was accepted";
    EXPECT_EQ(s.code(), ErrorCode::kCorruption) << n << ": " << s.error();
  }
  std::vector<uint8_t> bad = good;
  for (size_t at = 0; at < bad.size(); ++at) {
    for (int bit = 0; bit < 8; ++bit) {
      bad[at] ^= static_cast<uint8_t>(1u << bit);
      const Status s = RestoreWorldSnapshot(bad, &target);
      ASSERT_FALSE(s.ok()) << "byte " << at << " bit " << bit;
      EXPECT_EQ(s.code(), ErrorCode::kCorruption) << "byte " << at << " bit " << bit << ": " << s.error();
      bad[at] ^= static_cast<uint8_t>(1u << bit);
    }
  }
  EXPECT_EQ(EncodeWorldSnapshot(target), before) << "refused snapshots changed nothing";
  // The reasons a log line would give.
  std::vector<uint8_t> cut(good.begin(), good.end() - 1);
  EXPECT_NE(RestoreWorldSnapshot(cut, &target).error().find("checksum"), std::string::npos);
  EXPECT_NE(RestoreWorldSnapshot(std::vector<uint8_t>(5, 0), &target).error().find("not a world snapshot"),
            std::string::npos);
  EXPECT_TRUE(RestoreWorldSnapshot(good, &target).ok());
}

TEST(WorldSnapshotTest, ContentsThatBreakTheWorldsInvariantsAreRefusedEvenWithAValidChecksum) {
  World w = MakeWorld(3, 3);
  ASSERT_TRUE(w.SetPose(0, {0.25, 0.25, 0.5}).ok());  // inside the red task's cell
  ASSERT_TRUE(w.SetPose(1, {1.2345678901, 2.0, 0.25}).ok());
  ASSERT_TRUE(w.Take(0, "red").ok());
  w.Step(std::vector<MotionCommand>(3));
  const std::vector<uint8_t> good = EncodeWorldSnapshot(w);
  const size_t x1 = Find(good, 1.2345678901);
  World target = MakeWorld(4, 3);
  const std::vector<uint8_t> before = EncodeWorldSnapshot(target);
  auto refused = [&](std::vector<uint8_t> b, const std::string& reason) {
    const Status s = RestoreWorldSnapshot(Rechecksum(std::move(b)), &target);
    ASSERT_FALSE(s.ok()) << reason;
    EXPECT_NE(s.error().find(reason), std::string::npos) << s.error();
    EXPECT_EQ(s.code(), ErrorCode::kCorruption) << reason;
  };
  {
    auto b = good;
    PutDouble(b, x1, 2.49);  // the radius is 0.035: into the right wall
    refused(b, "into a wall");
  }
  {
    auto b = good;
    PutDouble(b, x1 + 8, std::numeric_limits<double>::quiet_NaN());
    refused(b, "not finite");
  }
  {
    auto b = good;
    PutDouble(b, x1 + 16, 4.0);
    refused(b, "heading");
  }
  {
    auto b = good;
    b[x1 + 24] = 2;
    refused(b, "stopped flag");
  }
  {
    auto b = good;
    b[x1 + 25] = 9;  // robot 1's carried task: there are 4
    refused(b, "carries a task that does not exist");
  }
  {
    auto b = good;
    b[8] = 3;
    refused(b, "version 3 is not supported");
  }
  {
    auto b = good;
    b.insert(b.end() - 32, 0);
    refused(b, "trailing bytes");
  }
  {
    // The take's robot index (robot 0 took at tick 0): the take list is the
    // last-but-one list, (tick, robot, task) = (0, 0, 0), then 0 deliveries
    // and the 3 robots' unacknowledged deliveries, 12 bytes each.
    auto b = good;
    const size_t deliveries_count = b.size() - 32 - 3 * 12 - 8;
    const size_t take_robot = deliveries_count - 16;
    b[take_robot] = 3;
    refused(b, "takes 0 names no robot");
  }
  EXPECT_EQ(EncodeWorldSnapshot(target), before);
  EXPECT_TRUE(RestoreWorldSnapshot(good, &target).ok());
  EXPECT_EQ(target.carried(0), "red");
}

// A world where robot 0 delivered red at tick 1 and has not acknowledged it.
World WorldOwingAnAcknowledgement(uint64_t seed) {
  World w = MakeWorld(seed, 3);
  EXPECT_TRUE(w.SetPose(0, {0.25, 0.25, 0.5}).ok());
  EXPECT_TRUE(w.Take(0, "red").ok());
  w.Step(std::vector<MotionCommand>(3));
  EXPECT_TRUE(w.SetPose(0, {1.25, 1.25, 0.5}).ok());
  EXPECT_TRUE(w.Release(0).ok());
  w.Step(std::vector<MotionCommand>(3));
  return w;
}

TEST(WorldSnapshotTest, AnUnacknowledgedDeliveryIsRestoredAndOneNotMadeByItsRobotIsRefused) {
  World w = WorldOwingAnAcknowledgement(3);
  const std::vector<uint8_t> good = EncodeWorldSnapshot(w);
  World target = MakeWorld(4, 3);
  ASSERT_TRUE(RestoreWorldSnapshot(good, &target).ok());
  ASSERT_TRUE(target.unacknowledged(0).has_value());
  EXPECT_EQ(target.unacknowledged(0)->task, 0u);
  EXPECT_EQ(target.unacknowledged(0)->tick, 1u);
  EXPECT_FALSE(target.unacknowledged(1).has_value());
  EXPECT_TRUE(target.AcknowledgeDelivery(0));

  // The per-robot list is last: robot 0's (task 0, tick 1), then robots 1
  // and 2's (-1, 0). Robot 1 owing robot 0's delivery is refused, as is
  // robot 0 owing it at another tick.
  const size_t list = good.size() - 32 - 3 * 12;
  World fresh = MakeWorld(4, 3);
  const std::vector<uint8_t> before = EncodeWorldSnapshot(fresh);
  for (const auto& [at, value] : std::vector<std::pair<size_t, uint8_t>>{{list + 12, 0}, {list + 4, 2}}) {
    auto b = good;
    if (at == list + 12) std::fill(b.begin() + static_cast<std::ptrdiff_t>(at), b.begin() + static_cast<std::ptrdiff_t>(at + 4), 0);
    b[at] = value;
    if (at == list + 12) b[list + 16] = 1;  // tick 1
    const Status s = RestoreWorldSnapshot(Rechecksum(b), &fresh);
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.error().find("owes an acknowledgement of a delivery it did not make"), std::string::npos) << s.error();
  }
  EXPECT_EQ(EncodeWorldSnapshot(fresh), before);
}

TEST(WorldSnapshotTest, AVersionOneSnapshotIsReadWithNoAcknowledgementOwed) {
  World w = WorldOwingAnAcknowledgement(3);
  // Version 1: the same bytes without the per-robot list.
  std::vector<uint8_t> v1 = EncodeWorldSnapshot(w);
  v1.erase(v1.end() - 32 - 3 * 12, v1.end() - 32);
  v1[8] = 1;
  World target = MakeWorld(4, 3);
  const Status s = RestoreWorldSnapshot(Rechecksum(v1), &target);
  ASSERT_TRUE(s.ok()) << s.error();
  EXPECT_EQ(target.deliveries().size(), 1u);
  EXPECT_EQ(target.pose(0).x, 1.25);
  for (size_t i = 0; i < 3; ++i) EXPECT_FALSE(target.unacknowledged(i).has_value());
}

TEST(WorldSnapshotTest, ASnapshotOfAnotherWorldIsRefusedWithTheDifference) {
  World w = MakeWorld(1, 5);
  RunTicks(w, 10);
  const std::vector<uint8_t> snapshot = EncodeWorldSnapshot(w);
  World fewer = MakeWorld(1, 4);
  EXPECT_NE(RestoreWorldSnapshot(snapshot, &fewer).error().find("robot count is 5, this world's 4"), std::string::npos);
  // Sound bytes of a world that is not this one: not corruption.
  EXPECT_EQ(RestoreWorldSnapshot(snapshot, &fewer).code(), ErrorCode::kMismatch);
  WorldConfig fast;
  fast.tick_ms = 50;
  World other_tick = MakeWorld(1, 5, fast);
  EXPECT_NE(RestoreWorldSnapshot(snapshot, &other_tick).error().find("tick (ms) is 100, this world's 50"),
            std::string::npos);
  World other_tasks = MakeWorld(1, 5, {}, {{"red", {0, 0}}, {"green", {4, 1}}, {"blue", {1, 3}}, {"cyan", {4, 4}}});
  EXPECT_NE(RestoreWorldSnapshot(snapshot, &other_tasks).error().find("cyan at (3,4) where this world has cyan at (4,4)"),
            std::string::npos);
  EXPECT_EQ(RestoreWorldSnapshot(snapshot, &other_tasks).code(), ErrorCode::kMismatch);
  // A longer time cap is no other world: a resumed run may go on for longer.
  WorldConfig longer;
  longer.time_cap_s = 9000;
  World longer_run = MakeWorld(2, 5, longer);
  const Status s = RestoreWorldSnapshot(snapshot, &longer_run);
  ASSERT_TRUE(s.ok()) << s.error();
  EXPECT_EQ(longer_run.tick(), 10u);
}

}  // namespace
}  // namespace swarmproof::world
