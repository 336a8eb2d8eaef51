#include "world/world.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <set>
#include <utility>
#include <vector>

#include "tests/support/limit_malloc.h"

namespace swarmproof::world {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kR = 0.035;       // e-puck radius
constexpr double kWallHi = 2.465;  // 2.5 - radius: the largest x or y a centre can reach
// The closest two robots may be after a Step: touching, less the contact slop.
const double kMinGap = 2 * kR - WorldConfig{}.collision_slop_m;

World MakeWorld(size_t robots, std::vector<TaskPlacement> tasks = {}, const WorldConfig& config = {}) {
  auto w = World::CreateWithTasks(config, robots, std::move(tasks), 1);
  if (!w.ok()) ADD_FAILURE() << w.error();
  return std::move(w).value();
}

void Place(World& w, size_t robot, Pose p) {
  const Status s = w.SetPose(robot, p);
  ASSERT_TRUE(s.ok()) << s.error();
}

std::vector<MotionCommand> Same(size_t n, MotionCommand c) { return std::vector<MotionCommand>(n, c); }

double MinPairDistance(const World& w) {
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < w.robot_count(); ++i) {
    for (size_t j = i + 1; j < w.robot_count(); ++j) best = std::min(best, w.Distance(i, j));
  }
  return best;
}

bool InsideWalls(const Pose& p) { return p.x >= kR && p.x <= kWallHi && p.y >= kR && p.y <= kWallHi; }

// ---------------------------------------------------------------- kinematics

TEST(WorldKinematicsTest, StraightLineAtTopSpeedForTenSecondsMovesOnePointFiveMetres) {
  World w = MakeWorld(1);
  Place(w, 0, {0.5, 1.25, 0.0});
  for (int i = 0; i < 100; ++i) w.Step(Same(1, {0.15, 0.0}));
  EXPECT_EQ(w.tick(), 100u);
  EXPECT_EQ(w.time_ms(), 10000u);
  EXPECT_EQ(w.time_s(), 10.0);
  EXPECT_NEAR(w.pose(0).x, 2.0, 1e-12);
  EXPECT_EQ(w.pose(0).y, 1.25);
}

TEST(WorldKinematicsTest, PureRotationStaysInPlace) {
  World w = MakeWorld(1);
  Place(w, 0, {1.0, 1.0, 0.0});
  for (int i = 0; i < 10; ++i) w.Step(Same(1, {0.0, 1.0}));
  EXPECT_EQ(w.pose(0).x, 1.0);
  EXPECT_EQ(w.pose(0).y, 1.0);
  EXPECT_NEAR(w.pose(0).theta, 1.0, 1e-12);
}

TEST(WorldKinematicsTest, CommandsAreClampedToTheEpucksLimits) {
  World w = MakeWorld(3);
  Place(w, 0, {0.5, 0.5, 0.0});
  Place(w, 1, {1.5, 1.5, 0.0});
  Place(w, 2, {2.0, 0.5, 0.0});
  w.Step(std::vector<MotionCommand>{{10.0, 0.0}, {0.0, 100.0}, {-10.0, 0.0}});
  EXPECT_NEAR(w.pose(0).x, 0.5 + 0.015, 1e-15);                  // 0.15 m/s for 0.1 s
  EXPECT_NEAR(w.pose(1).theta, 2 * 0.15 / 0.053 * 0.1, 1e-15);  // top turn rate for 0.1 s
  EXPECT_NEAR(w.pose(2).x, 2.0 - 0.015, 1e-15);                  // reverse, clamped the same
}

TEST(WorldKinematicsTest, ArcIntegrationMatchesTheClosedForm) {
  World w = MakeWorld(1);
  Place(w, 0, {1.25, 1.0, 0.0});
  const double v = 0.15, om = 0.5, r = v / om;  // a 0.3 m circle, centred at (1.25, 1.3)
  for (int i = 0; i < 73; ++i) w.Step(Same(1, {v, om}));
  const double t = 7.3;
  EXPECT_NEAR(w.pose(0).x, 1.25 + r * std::sin(om * t), 1e-12);
  EXPECT_NEAR(w.pose(0).y, 1.0 + r * (1 - std::cos(om * t)), 1e-12);
  EXPECT_NEAR(w.pose(0).theta, WrapAngle(om * t), 1e-12);  // 3.65 rad, wrapped
  EXPECT_NEAR(std::hypot(w.pose(0).x - 1.25, w.pose(0).y - 1.3), r, 1e-12);
}

TEST(WorldKinematicsTest, NonFiniteCommandsLeaveTheRobotWhereItIs) {
  World w = MakeWorld(1);
  Place(w, 0, {1.0, 1.0, 0.5});
  w.Step(Same(1, {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}));
  EXPECT_EQ(w.pose(0), (Pose{1.0, 1.0, 0.5}));
}

TEST(WorldKinematicsTest, TimeCapIsReachedAfterTheConfiguredTime) {
  WorldConfig c;
  c.time_cap_s = 1;
  World w = MakeWorld(1, {}, c);
  for (int i = 0; i < 9; ++i) w.Step(Same(1, {}));
  EXPECT_FALSE(w.reached_time_cap());
  w.Step(Same(1, {}));
  EXPECT_TRUE(w.reached_time_cap());
  EXPECT_FALSE(MakeWorld(1).reached_time_cap());
}

// ---------------------------------------------------------------- walls

TEST(WorldWallTest, DrivingIntoAWallStopsAtOneRadius) {
  World w = MakeWorld(1);
  Place(w, 0, {1.25, 1.25, 0.0});
  for (int i = 0; i < 200; ++i) {  // 3 m of driving, 1.215 m of room
    w.Step(Same(1, {0.15, 0.0}));
    ASSERT_LE(w.pose(0).x, kWallHi);
  }
  EXPECT_EQ(w.pose(0).x, kWallHi);
  EXPECT_EQ(w.pose(0).y, 1.25);
  EXPECT_EQ(w.pose(0).theta, 0.0);  // walls stop a robot; they do not turn it
  // And it senses the wall it is pressed against, at zero gap, straight ahead.
  const Perception p = w.Sense(0);
  ASSERT_EQ(p.obstacles.size(), 1u);
  EXPECT_EQ(p.obstacles[0].kind, ObstacleKind::kWall);
  EXPECT_EQ(p.obstacles[0].distance_m, 0.0);
  EXPECT_EQ(p.obstacles[0].bearing_rad, 0.0);
}

TEST(WorldWallTest, DrivingIntoACornerStopsAtOneRadiusFromBoth) {
  World w = MakeWorld(1);
  Place(w, 0, {0.6, 0.4, -3 * kPi / 4});  // heading down-left
  for (int i = 0; i < 100; ++i) w.Step(Same(1, {0.15, 0.0}));
  EXPECT_EQ(w.pose(0).x, kR);
  EXPECT_EQ(w.pose(0).y, kR);
}

TEST(WorldWallTest, SetPoseRefusesPosesInsideAWallOrNotFinite) {
  World w = MakeWorld(1);
  Place(w, 0, {1.0, 1.0, 0.0});
  EXPECT_FALSE(w.SetPose(0, {0.03, 1.0, 0.0}).ok());
  EXPECT_FALSE(w.SetPose(0, {1.0, 2.47, 0.0}).ok());
  EXPECT_FALSE(w.SetPose(0, {1.0, 1.0, std::numeric_limits<double>::quiet_NaN()}).ok());
  EXPECT_FALSE(w.SetPose(1, {1.0, 1.0, 0.0}).ok());  // no such robot
  EXPECT_EQ(w.pose(0), (Pose{1.0, 1.0, 0.0}));       // failures changed nothing
  ASSERT_TRUE(w.SetPose(0, {kR, kWallHi, 2 * kPi + 0.5}).ok());  // touching is fine
  EXPECT_NEAR(w.pose(0).theta, 0.5, 1e-15);                      // heading wrapped
}

// ---------------------------------------------------------------- robot-robot contacts

TEST(WorldCollisionTest, HeadOnRobotsNeverOverlapAndPushEvenly) {
  World w = MakeWorld(2);
  Place(w, 0, {1.0, 1.25, 0.0});
  Place(w, 1, {1.5, 1.25, kPi});
  for (int i = 0; i < 100; ++i) {
    w.Step(Same(2, {0.15, 0.0}));
    ASSERT_GE(w.Distance(0, 1), kMinGap) << "tick " << w.tick();
  }
  EXPECT_NEAR(w.Distance(0, 1), 2 * kR, 1e-9);           // pressed together
  EXPECT_NEAR(w.pose(0).x + w.pose(1).x, 2.5, 1e-12);    // symmetric about x = 1.25
  EXPECT_NEAR(w.pose(0).y, 1.25, 1e-12);
  EXPECT_NEAR(w.pose(1).y, 1.25, 1e-12);
}

TEST(WorldCollisionTest, AStoppedRobotIsNotPushedAndIgnoresItsCommands) {
  World w = MakeWorld(2);
  Place(w, 0, {1.0, 1.25, 0.0});
  Place(w, 1, {1.5, 1.25, kPi / 2});
  w.Stop(1);
  w.Stop(1);  // idempotent
  EXPECT_TRUE(w.stopped(1));
  EXPECT_FALSE(w.stopped(0));
  const Pose still = w.pose(1);
  for (int i = 0; i < 100; ++i) {
    w.Step(Same(2, {0.15, 0.0}));  // robot 1 is told to drive too
    ASSERT_EQ(w.pose(1), still);
    ASSERT_GE(w.Distance(0, 1), kMinGap);
  }
  EXPECT_NEAR(w.pose(0).x, 1.5 - 2 * kR, 1e-9);  // the mobile one took all the push
}

TEST(WorldCollisionTest, ARobotSlidesAlongAStoppedRobotItHitsObliquely) {
  World w = MakeWorld(2);
  Place(w, 0, {1.0, 1.24, 0.0});  // 1 cm below the line of centres
  Place(w, 1, {1.5, 1.25, 0.0});
  w.Stop(1);
  for (int i = 0; i < 100; ++i) w.Step(Same(2, {0.15, 0.0}));
  EXPECT_GE(w.Distance(0, 1), kMinGap);
  EXPECT_LT(w.pose(0).y, 1.24);  // deflected downwards, away from the obstacle
  EXPECT_EQ(w.pose(1), (Pose{1.5, 1.25, 0.0}));
}

TEST(WorldCollisionTest, CoincidentRobotsAreSeparated) {
  World w = MakeWorld(2);
  Place(w, 0, {1.0, 1.0, 0.0});
  Place(w, 1, {1.0, 1.0, 0.0});
  w.Step(Same(2, {}));
  EXPECT_NEAR(w.Distance(0, 1), 2 * kR, 1e-12);
}

// Many robots driving hard (commands beyond the limits, held for a while so
// they pile into walls and each other), some stopped: the invariants hold
// after every tick.
TEST(WorldCollisionTest, CrowdNeverOverlapsNorLeavesTheArenaAndStoppedRobotsStayPut) {
  auto created = World::Create(WorldConfig{}, 64, PaperTaskColours(8), 99);
  ASSERT_TRUE(created.ok()) << created.error();
  World w = std::move(created).value();
  for (size_t i = 0; i < 10; ++i) w.Stop(i);
  const std::vector<Pose> stopped_at(w.poses().begin(), w.poses().begin() + 10);
  Rng ctl(5);
  std::vector<MotionCommand> cmds(64);
  for (int tick = 0; tick < 3000; ++tick) {
    if (tick % 40 == 0) {
      for (auto& c : cmds) c = {ctl.UniformReal(-0.1, 0.3), ctl.UniformReal(-8.0, 8.0)};
    }
    w.Step(cmds);
    for (size_t i = 0; i < 64; ++i) ASSERT_TRUE(InsideWalls(w.pose(i))) << "robot " << i << " tick " << tick;
    ASSERT_GE(MinPairDistance(w), kMinGap) << "tick " << tick;
    for (size_t i = 0; i < 10; ++i) ASSERT_EQ(w.pose(i), stopped_at[i]);
  }
  EXPECT_LT(w.blocked_moves(), 64u * 3000u / 1000u);  // the passes, not the fallback, did the work
}

TEST(WorldCollisionTest, ARobotWedgedBetweenAWallAndAStoppedRobotStopsAgainstBoth) {
  World w = MakeWorld(2);
  // A stopped robot 5 cm from the left wall leaves no room for a 7 cm robot
  // driving down along that wall.
  Place(w, 0, {kR + 0.05, 1.25, 0.0});
  w.Stop(0);
  Place(w, 1, {kR, 1.6, -kPi / 2});
  for (int i = 0; i < 100; ++i) {
    w.Step(Same(2, {0.15, 0.0}));
    ASSERT_GE(w.Distance(0, 1), kMinGap);
    ASSERT_TRUE(InsideWalls(w.pose(1)));
  }
  EXPECT_EQ(w.pose(1).x, kR);
  EXPECT_NEAR(w.pose(1).y, 1.25 + std::sqrt(0.07 * 0.07 - 0.05 * 0.05), 1e-6);  // resting on it
  EXPECT_EQ(w.pose(0), (Pose{kR + 0.05, 1.25, 0.0}));
}

TEST(WorldCollisionTest, WhenThePassesRunOutTheJammedMovesAreUndone) {
  WorldConfig c;
  c.collision_iterations = 1;  // far too few: forces the fallback
  auto created = World::Create(c, 64, {}, 3);
  ASSERT_TRUE(created.ok());
  World w = std::move(created).value();
  for (size_t i = 0; i < 8; ++i) w.Stop(i);
  Rng ctl(9);
  std::vector<MotionCommand> cmds(64);
  for (int tick = 0; tick < 2000; ++tick) {
    if (tick % 40 == 0) {
      for (auto& m : cmds) m = {ctl.UniformReal(-0.1, 0.3), ctl.UniformReal(-8.0, 8.0)};
    }
    w.Step(cmds);
    ASSERT_GE(MinPairDistance(w), kMinGap) << "tick " << tick;
  }
  EXPECT_GT(w.blocked_moves(), 0u);  // the fallback did run, and kept the invariant
}

TEST(WorldCollisionTest, OverlapsMadeBySetPoseBetweenStoppedRobotsStayAndStepStillEnds) {
  World w = MakeWorld(3);
  Place(w, 0, {1.0, 1.0, 0.0});
  Place(w, 1, {1.03, 1.0, 0.0});
  Place(w, 2, {1.015, 1.03, 0.0});  // all three overlapping
  w.Stop(0);
  w.Stop(1);
  w.Step(Same(3, {}));
  EXPECT_EQ(w.pose(0), (Pose{1.0, 1.0, 0.0}));  // stopped robots are never moved, even to fix this
  EXPECT_EQ(w.pose(1), (Pose{1.03, 1.0, 0.0}));
  EXPECT_NEAR(w.Distance(0, 1), 0.03, 1e-15);
}

// ---------------------------------------------------------------- sensing

TEST(WorldSensingTest, RobotsAreSensedWithinOrangeFromTheEdgeOnly) {
  World w = MakeWorld(2);
  Place(w, 0, {1.0, 1.0, 0.0});
  Place(w, 1, {1.0 + 2 * kR + 0.09, 1.0, 0.0});  // 9 cm gap, straight ahead
  Perception p = w.Sense(0);
  ASSERT_EQ(p.obstacles.size(), 1u);
  EXPECT_EQ(p.obstacles[0].kind, ObstacleKind::kRobot);
  EXPECT_EQ(p.obstacles[0].robot, 1u);
  EXPECT_NEAR(p.obstacles[0].distance_m, 0.09, 1e-12);
  EXPECT_NEAR(p.obstacles[0].bearing_rad, 0.0, 1e-12);
  // Symmetric: robot 1, facing away, senses robot 0 behind it at the same gap.
  p = w.Sense(1);
  ASSERT_EQ(p.obstacles.size(), 1u);
  EXPECT_NEAR(p.obstacles[0].distance_m, 0.09, 1e-12);
  EXPECT_NEAR(std::abs(p.obstacles[0].bearing_rad), kPi, 1e-12);

  Place(w, 1, {1.0 + 2 * kR + 0.11, 1.0, 0.0});  // 11 cm: out of range
  EXPECT_TRUE(w.Sense(0).obstacles.empty());

  Place(w, 1, {1.0, 1.0 + 2 * kR + 0.05, 0.0});  // to the left of a robot facing +x
  p = w.Sense(0);
  ASSERT_EQ(p.obstacles.size(), 1u);
  EXPECT_NEAR(p.obstacles[0].bearing_rad, kPi / 2, 1e-12);
  Place(w, 0, {1.0, 1.0, kPi / 2});  // now facing it
  EXPECT_NEAR(w.Sense(0).obstacles[0].bearing_rad, 0.0, 1e-12);
}

TEST(WorldSensingTest, WallsAreSensedWithinOrangeFromTheEdgeOnly) {
  World w = MakeWorld(1);
  Place(w, 0, {kR + 0.09, 1.0, 0.0});  // left wall 9 cm from the edge, behind
  Perception p = w.Sense(0);
  ASSERT_EQ(p.obstacles.size(), 1u);
  EXPECT_EQ(p.obstacles[0].kind, ObstacleKind::kWall);
  EXPECT_NEAR(p.obstacles[0].distance_m, 0.09, 1e-12);
  EXPECT_NEAR(std::abs(p.obstacles[0].bearing_rad), kPi, 1e-12);
  Place(w, 0, {kR + 0.11, 1.0, 0.0});
  EXPECT_TRUE(w.Sense(0).obstacles.empty());
  Place(w, 0, {1.0, kWallHi - 0.09, 0.0});  // top wall, to the left
  p = w.Sense(0);
  ASSERT_EQ(p.obstacles.size(), 1u);
  EXPECT_NEAR(p.obstacles[0].bearing_rad, kPi / 2, 1e-12);

  // In a corner: both walls, nearest first.
  Place(w, 0, {kR + 0.05, kR + 0.02, kPi / 2});
  p = w.Sense(0);
  ASSERT_EQ(p.obstacles.size(), 2u);
  EXPECT_NEAR(p.obstacles[0].distance_m, 0.02, 1e-12);            // bottom wall, behind
  EXPECT_NEAR(std::abs(p.obstacles[0].bearing_rad), kPi, 1e-12);
  EXPECT_NEAR(p.obstacles[1].distance_m, 0.05, 1e-12);            // left wall, to the left
  EXPECT_NEAR(p.obstacles[1].bearing_rad, kPi / 2, 1e-12);
}

TEST(WorldSensingTest, ObstaclesComeNearestFirstUpToTheConfiguredNumber) {
  WorldConfig c;
  c.max_sensed_obstacles = 3;
  World w = MakeWorld(6, {}, c);
  Place(w, 0, {1.25, 1.25, 0.0});
  const double gaps[] = {0.05, 0.01, 0.09, 0.03, 0.07};  // robots 1..5, 72 degrees apart
  for (size_t k = 0; k < 5; ++k) {
    const double a = 2 * kPi * static_cast<double>(k) / 5, d = 2 * kR + gaps[k];
    Place(w, k + 1, {1.25 + d * std::cos(a), 1.25 + d * std::sin(a), 0.0});
  }
  const Perception p = w.Sense(0);
  ASSERT_EQ(p.obstacles.size(), 3u);
  EXPECT_EQ(p.obstacles[0].robot, 2u);
  EXPECT_EQ(p.obstacles[1].robot, 4u);
  EXPECT_EQ(p.obstacles[2].robot, 1u);
  EXPECT_NEAR(p.obstacles[0].distance_m, 0.01, 1e-12);
  EXPECT_NEAR(p.obstacles[2].distance_m, 0.05, 1e-12);
  EXPECT_NEAR(p.obstacles[0].bearing_rad, 2 * kPi / 5, 1e-12);
}

TEST(WorldSensingTest, ATaskIsVisibleWithinVrangeOfItsCellCentre) {
  World w = MakeWorld(1, {{"green", {1, 1}}});
  Place(w, 0, {0.75 + 0.34, 0.75, 0.0});  // 34 cm east of the centre of cell (1, 1), in cell (2, 1)
  Perception p = w.Sense(0);
  ASSERT_EQ(p.tasks.size(), 1u);
  EXPECT_EQ(p.tasks[0].colour, "green");
  EXPECT_EQ(p.tasks[0].task, 0u);
  EXPECT_EQ(p.tasks[0].cell, (Cell{1, 1}));
  EXPECT_EQ(p.tasks[0].centre, Eigen::Vector2d(0.75, 0.75));
  EXPECT_NEAR(p.tasks[0].distance_m, 0.34, 1e-12);
  EXPECT_NEAR(std::abs(p.tasks[0].bearing_rad), kPi, 1e-12);  // behind
  Place(w, 0, {0.75 + 0.36, 0.75, 0.0});
  EXPECT_TRUE(w.Sense(0).tasks.empty());
  Place(w, 0, {0.75, 0.75 + 0.34, 0.0});  // north of it: the task is to the right
  p = w.Sense(0);
  ASSERT_EQ(p.tasks.size(), 1u);
  EXPECT_NEAR(p.tasks[0].bearing_rad, -kPi / 2, 1e-12);
}

TEST(WorldSensingTest, VisibleTasksComeNearestFirstAndReuseTheOutput) {
  World w = MakeWorld(1, {{"blue", {1, 1}}, {"red", {2, 1}}, {"cyan", {4, 4}}});
  Place(w, 0, {1.05, 0.75, 0.0});  // 0.30 m from (1, 1)'s centre, 0.20 m from (2, 1)'s
  Perception p;
  w.Sense(0, &p);
  ASSERT_EQ(p.tasks.size(), 2u);
  EXPECT_EQ(p.tasks[0].colour, "red");
  EXPECT_EQ(p.tasks[1].colour, "blue");
  // Sensing again into the same Perception replaces, not appends.
  Place(w, 0, {2.25, 2.25, 0.0});
  w.Sense(0, &p);
  ASSERT_EQ(p.tasks.size(), 1u);
  EXPECT_EQ(p.tasks[0].colour, "cyan");
  EXPECT_NEAR(p.tasks[0].distance_m, 0.0, 1e-15);
}

TEST(WorldSensingTest, PerceptionReportsPoseCellAndTarget) {
  World w = MakeWorld(1);
  Place(w, 0, {1.25, 1.25, 0.3});
  Perception p = w.Sense(0);
  EXPECT_EQ(p.pose, (Pose{1.25, 1.25, 0.3}));
  EXPECT_EQ(p.cell, (Cell{2, 2}));
  EXPECT_TRUE(p.in_target);
  Place(w, 0, {1.0, 1.0, 0.0});  // the target's lower-left corner belongs to it
  EXPECT_TRUE(w.Sense(0).in_target);
  Place(w, 0, {0.999, 1.25, 0.0});
  p = w.Sense(0);
  EXPECT_EQ(p.cell, (Cell{1, 2}));
  EXPECT_FALSE(p.in_target);
  Place(w, 0, {0.3, 2.2, 0.0});
  p = w.Sense(0);
  EXPECT_EQ(p.cell, (Cell{0, 4}));
  EXPECT_FALSE(p.in_target);
}

TEST(WorldSensingTest, HelpersDistanceAndCellCentre) {
  World w = MakeWorld(2);
  Place(w, 0, {1.0, 1.0, 0.0});
  Place(w, 1, {1.3, 1.4, 0.0});
  EXPECT_NEAR(w.Distance(0, 1), 0.5, 1e-15);
  EXPECT_EQ(w.Distance(1, 1), 0.0);
  EXPECT_EQ(w.CellCentre(2, 2), Eigen::Vector2d(1.25, 1.25));
  EXPECT_EQ(w.CellCentre(0, 3), Eigen::Vector2d(0.25, 1.75));
}

// ---------------------------------------------------------------- tasks

TEST(WorldTaskTest, TakeOnlyInsideTheTasksCell) {
  World w = MakeWorld(2, {{"green", {0, 0}}, {"magenta", {4, 4}}});
  Place(w, 0, {0.6, 0.25, 0.0});  // cell (1, 0), but green is visible from here
  ASSERT_EQ(w.Sense(0).tasks.size(), 1u);
  EXPECT_FALSE(w.Take(0, "green").ok());
  EXPECT_FALSE(w.carried(0).has_value());
  EXPECT_TRUE(w.takes().empty());

  Place(w, 0, {0.45, 0.1, 0.0});  // inside (0, 0), near its corner
  const Status taken = w.Take(0, "green");
  ASSERT_TRUE(taken.ok()) << taken.error();
  EXPECT_EQ(w.carried(0), "green");
  EXPECT_EQ(w.carried_task(0), 0u);
  ASSERT_EQ(w.takes().size(), 1u);
  EXPECT_EQ(w.takes()[0].robot, 0u);
  EXPECT_EQ(w.takes()[0].colour, "green");
  EXPECT_EQ(w.takes()[0].tick, 0u);

  EXPECT_FALSE(w.Take(0, "green").ok());    // already carrying
  EXPECT_FALSE(w.Take(0, "magenta").ok());  // already carrying, and elsewhere
  EXPECT_FALSE(w.Take(1, "purple").ok());   // no such task
  EXPECT_FALSE(w.Take(2, "green").ok());    // no such robot
  EXPECT_EQ(w.takes().size(), 1u);
  EXPECT_FALSE(w.tasks()[0].consumed());  // taking is not consuming
}

TEST(WorldTaskTest, SeveralRobotsCanTakeTheSameColour) {
  World w = MakeWorld(3, {{"blue", {3, 1}}});
  Place(w, 0, {1.6, 0.6, 0.0});
  Place(w, 1, {1.75, 0.75, 0.0});
  Place(w, 2, {1.9, 0.9, 0.0});
  for (size_t i = 0; i < 3; ++i) ASSERT_TRUE(w.Take(i, "blue").ok()) << i;
  for (size_t i = 0; i < 3; ++i) EXPECT_EQ(w.carried(i), "blue");
  EXPECT_EQ(w.takes().size(), 3u);
  ASSERT_EQ(w.Sense(0).tasks.size(), 1u);  // and the cell still shows it
}

TEST(WorldTaskTest, ReleaseOnlyAtTheTargetConsumesTheTask) {
  World w = MakeWorld(3, {{"green", {0, 0}}, {"magenta", {4, 4}}});
  Place(w, 0, {0.25, 0.25, 0.0});
  Place(w, 1, {0.1, 0.4, 0.0});
  Place(w, 2, {0.4, 0.1, 0.0});
  ASSERT_TRUE(w.Take(0, "green").ok());
  ASSERT_TRUE(w.Take(1, "green").ok());
  EXPECT_FALSE(w.Release(0).ok());  // not at the target
  EXPECT_FALSE(w.Release(2).ok());  // carries nothing
  EXPECT_EQ(w.carried(0), "green");
  EXPECT_TRUE(w.deliveries().empty());

  for (int i = 0; i < 7; ++i) w.Step(Same(3, {}));
  Place(w, 0, {1.25, 1.25, 0.0});
  const Status delivered = w.Release(0);
  ASSERT_TRUE(delivered.ok()) << delivered.error();
  ASSERT_EQ(w.deliveries().size(), 1u);
  EXPECT_EQ(w.deliveries()[0].tick, 7u);
  EXPECT_EQ(w.deliveries()[0].robot, 0u);
  EXPECT_EQ(w.deliveries()[0].task, 0u);
  EXPECT_EQ(w.deliveries()[0].colour, "green");
  EXPECT_TRUE(w.tasks()[0].consumed());
  EXPECT_EQ(w.tasks()[0].delivered_tick, 7u);
  EXPECT_FALSE(w.tasks()[1].consumed());
  EXPECT_FALSE(w.carried(0).has_value());

  // Robot 1 still carries green but can no longer deliver it.
  Place(w, 1, {1.1, 1.4, 0.0});
  EXPECT_FALSE(w.Release(1).ok());
  EXPECT_EQ(w.carried(1), "green");
  EXPECT_EQ(w.deliveries().size(), 1u);
  w.DropCarried(1);
  EXPECT_FALSE(w.carried(1).has_value());
  w.DropCarried(1);  // dropping nothing is fine

  // The consumed cell shows nothing and cannot be taken from.
  Place(w, 2, {0.25, 0.25, 0.0});
  EXPECT_TRUE(w.Sense(2).tasks.empty());
  EXPECT_FALSE(w.Take(2, "green").ok());
}

TEST(WorldTaskTest, ADeliveryStaysUnacknowledgedUntilItsRobotAcknowledgesIt) {
  World w = MakeWorld(3, {{"green", {0, 0}}, {"magenta", {4, 4}}});
  Place(w, 0, {0.25, 0.25, 0.0});
  Place(w, 1, {2.25, 2.25, 0.0});
  ASSERT_TRUE(w.Take(0, "green").ok());
  ASSERT_TRUE(w.Take(1, "magenta").ok());
  EXPECT_FALSE(w.unacknowledged(0).has_value());  // a take is no delivery
  EXPECT_FALSE(w.Release(1).ok());                // a refused release neither
  EXPECT_FALSE(w.unacknowledged(1).has_value());

  for (int i = 0; i < 3; ++i) w.Step(Same(3, {}));
  Place(w, 0, {1.25, 1.25, 0.0});
  ASSERT_TRUE(w.Release(0).ok());
  // Kept across Steps and drops, and for that robot only.
  for (int i = 0; i < 5; ++i) w.Step(Same(3, {}));
  w.DropCarried(0);
  ASSERT_TRUE(w.unacknowledged(0).has_value());
  EXPECT_EQ(w.unacknowledged(0)->task, 0u);
  EXPECT_EQ(w.unacknowledged(0)->tick, 3u);
  EXPECT_FALSE(w.unacknowledged(1).has_value());
  EXPECT_FALSE(w.unacknowledged(2).has_value());

  EXPECT_FALSE(w.AcknowledgeDelivery(1));  // nothing to acknowledge
  EXPECT_TRUE(w.AcknowledgeDelivery(0));
  EXPECT_FALSE(w.unacknowledged(0).has_value());
  EXPECT_FALSE(w.AcknowledgeDelivery(0));  // twice is harmless
  EXPECT_EQ(w.deliveries().size(), 1u);    // the record stays

  // The next delivery replaces one left unacknowledged.
  Place(w, 1, {1.25, 1.25, 0.0});
  ASSERT_TRUE(w.Release(1).ok());
  ASSERT_TRUE(w.unacknowledged(1).has_value());
  EXPECT_EQ(w.unacknowledged(1)->task, 1u);
  EXPECT_EQ(w.unacknowledged(1)->tick, 8u);
}

TEST(WorldTaskTest, AStoppedRobotCannotTake) {
  World w = MakeWorld(1, {{"lime", {4, 0}}});
  Place(w, 0, {2.25, 0.25, 0.0});
  w.Stop(0);
  EXPECT_FALSE(w.Take(0, "lime").ok());
  EXPECT_TRUE(w.takes().empty());
}

TEST(WorldTaskTest, PaperColoursAreTheS3SetInOrder) {
  EXPECT_EQ(PaperTaskColours(8), (std::vector<std::string>{"green", "magenta", "blue", "yellow", "red", "cyan",
                                                            "lime", "orange"}));
  EXPECT_EQ(PaperTaskColours(2), (std::vector<std::string>{"green", "magenta"}));
  EXPECT_TRUE(PaperTaskColours(0).empty());
}

// ---------------------------------------------------------------- creation and placement

TEST(WorldCreateTest, RefusesBadTasksRobotsAndConfigs) {
  const WorldConfig c;
  EXPECT_FALSE(World::Create(c, 4, {"red", "red"}, 1).ok());
  EXPECT_FALSE(World::Create(c, 4, {"red", ""}, 1).ok());
  std::vector<std::string> many;
  for (int i = 0; i < 25; ++i) many.push_back(std::to_string(i).append("c"));
  EXPECT_FALSE(World::Create(c, 4, many, 1).ok());  // 24 non-target cells
  many.pop_back();
  EXPECT_TRUE(World::Create(c, 4, many, 1).ok());
  EXPECT_FALSE(World::CreateWithTasks(c, 4, {{"red", {2, 2}}}, 1).ok());  // the target
  EXPECT_FALSE(World::CreateWithTasks(c, 4, {{"red", {5, 0}}}, 1).ok());  // off the grid
  EXPECT_FALSE(World::CreateWithTasks(c, 4, {{"red", {1, 0}}, {"blue", {1, 0}}}, 1).ok());
  WorldConfig tight = c;
  tight.placement_attempts = 50;
  EXPECT_FALSE(World::Create(tight, 2000, {}, 1).ok());  // 2000 e-pucks do not fit in 6.25 m^2
  WorldConfig bad = c;
  bad.tick_ms = 1000;
  EXPECT_FALSE(World::Create(bad, 1, {}, 1).ok());
  const auto empty = World::Create(c, 0, {}, 1);
  ASSERT_TRUE(empty.ok());
  EXPECT_EQ(empty->robot_count(), 0u);
}

TEST(WorldCreateTest, PlacementIsFreeOfOverlapsAndTasksAreOnDistinctNonTargetCells) {
  const WorldConfig c;
  const Arena arena(c.arena);
  std::set<int> cells_used;
  size_t robots_in_target = 0;
  for (uint64_t seed = 0; seed < 200; ++seed) {
    auto created = World::Create(c, 64, PaperTaskColours(8), seed);
    ASSERT_TRUE(created.ok()) << created.error();
    const World& w = *created;
    ASSERT_EQ(w.robot_count(), 64u);
    ASSERT_EQ(w.tasks().size(), 8u);
    std::set<int> cells;
    for (size_t t = 0; t < 8; ++t) {
      const Task& task = w.tasks()[t];
      EXPECT_EQ(task.colour, PaperTaskColours(8)[t]);
      EXPECT_FALSE(arena.IsTarget(task.cell));
      EXPECT_TRUE(arena.Contains(task.cell));
      EXPECT_EQ(task.centre, arena.CellCentre(task.cell));
      EXPECT_FALSE(task.consumed());
      cells.insert(arena.IndexOf(task.cell));
    }
    EXPECT_EQ(cells.size(), 8u) << "seed " << seed;
    cells_used.insert(cells.begin(), cells.end());
    for (size_t i = 0; i < 64; ++i) {
      const Pose p = w.pose(i);
      ASSERT_TRUE(InsideWalls(p)) << "seed " << seed;
      ASSERT_GE(p.theta, -kPi);
      ASSERT_LE(p.theta, kPi);
      if (arena.IsTarget(arena.CellOf(p.position()))) ++robots_in_target;
      EXPECT_FALSE(w.stopped(i));
      EXPECT_FALSE(w.carried(i).has_value());
    }
    ASSERT_GE(MinPairDistance(w), 2 * kR) << "seed " << seed;
  }
  EXPECT_EQ(cells_used.size(), 24u);  // every non-target cell gets a task under some seed
  EXPECT_GT(robots_in_target, 0u);    // uniform placement includes the target cell (1/25 of the area)
}

TEST(WorldCreateTest, PlaceOutsideTargetKeepsEveryRobotOutOfTheTargetCell) {
  WorldConfig c;
  c.place_outside_target = true;
  const Arena arena(c.arena);
  for (uint64_t seed = 0; seed < 50; ++seed) {
    auto created = World::Create(c, 64, {}, seed);
    ASSERT_TRUE(created.ok());
    for (const Pose& p : created->poses()) ASSERT_FALSE(arena.IsTarget(arena.CellOf(p.position())));
  }
}

// Placement uses only integer arithmetic and exact IEEE operations, so it is
// pinned to values computed independently (a Python transcription of the
// same draws): the same seed gives the same start on every platform.
TEST(WorldCreateTest, PlacementForASeedIsPinned) {
  auto created = World::Create(WorldConfig{}, 3, PaperTaskColours(8), 2024);
  ASSERT_TRUE(created.ok());
  const World& w = *created;
  const std::vector<Cell> expected_cells = {{3, 4}, {0, 2}, {2, 4}, {1, 2}, {2, 1}, {1, 1}, {3, 2}, {4, 4}};
  for (size_t t = 0; t < 8; ++t) EXPECT_EQ(w.tasks()[t].cell, expected_cells[t]) << t;
  EXPECT_EQ(w.pose(0), (Pose{0x1.63533124f2f78p+0, 0x1.43d5884933b86p-3, 0x1.626c76025a730p+0}));
  EXPECT_EQ(w.pose(1), (Pose{0x1.2648fe16a69bap+1, 0x1.16d101fdd5accp+1, -0x1.ae082b1371870p-1}));
  EXPECT_EQ(w.pose(2), (Pose{0x1.ea1527f9c7e17p+0, 0x1.fc633d4f3ccaap-2, -0x1.6fa8c96741b21p+1}));
}

// ---------------------------------------------------------------- determinism

// A wandering, foraging controller that exercises every mutating call, fed
// from its own seeded stream so two runs get the same commands.
void ControlAndStep(World& w, Rng& ctl, std::vector<MotionCommand>& cmds, Perception& p) {
  for (size_t i = 0; i < w.robot_count(); ++i) {
    w.Sense(i, &p);
    bool blocked = false;
    for (const Obstacle& o : p.obstacles) blocked = blocked || std::abs(o.bearing_rad) < kPi / 2;
    cmds[i] = blocked ? MotionCommand{0.0, 3.0} : MotionCommand{0.15, ctl.UniformReal(-1.5, 1.5)};
    if (!w.carried(i) && !p.tasks.empty()) (void)w.Take(i, p.tasks[0].colour);
    if (w.carried(i) && p.in_target) (void)w.Release(i);
    if (w.carried(i) && ctl.UniformInt(2000) == 0) w.DropCarried(i);
  }
  if (w.tick() == 5000) w.Stop(3);
  w.Step(cmds);
}

struct Simulation {
  explicit Simulation(uint64_t seed) : world(World::Create(WorldConfig{}, 16, PaperTaskColours(8), seed).value()) {}
  World world;
  Rng ctl{77};
  std::vector<MotionCommand> cmds = std::vector<MotionCommand>(16);
  Perception p;
  void Step() { ControlAndStep(world, ctl, cmds, p); }
};

bool SamePoses(const World& a, const World& b) {
  return a.robot_count() == b.robot_count() &&
         std::memcmp(a.poses().data(), b.poses().data(), a.robot_count() * sizeof(Pose)) == 0;
}

TEST(WorldDeterminismTest, SameSeedAndCommandsGiveTheSameRunBitForBit) {
  Simulation a(7), b(7);
  const std::vector<Pose> start(a.world.poses().begin(), a.world.poses().end());
  ASSERT_TRUE(SamePoses(a.world, b.world));
  for (int tick = 0; tick < 10000; ++tick) {
    a.Step();
    b.Step();
    ASSERT_TRUE(SamePoses(a.world, b.world)) << "diverged at tick " << tick;
  }
  EXPECT_EQ(a.world.tick(), 10000u);
  ASSERT_EQ(a.world.takes().size(), b.world.takes().size());
  EXPECT_GT(a.world.takes().size(), 0u);  // the run did exercise the task calls
  for (size_t k = 0; k < a.world.takes().size(); ++k) {
    EXPECT_EQ(a.world.takes()[k].tick, b.world.takes()[k].tick);
    EXPECT_EQ(a.world.takes()[k].robot, b.world.takes()[k].robot);
  }
  ASSERT_EQ(a.world.deliveries().size(), b.world.deliveries().size());
  for (size_t k = 0; k < a.world.deliveries().size(); ++k) {
    EXPECT_EQ(a.world.deliveries()[k].tick, b.world.deliveries()[k].tick);
    EXPECT_EQ(a.world.deliveries()[k].colour, b.world.deliveries()[k].colour);
  }
  // And the robots did move: equality is not the trivial kind.
  EXPECT_NE(std::memcmp(start.data(), a.world.poses().data(), start.size() * sizeof(Pose)), 0);
}

TEST(WorldDeterminismTest, ADifferentSeedGivesADifferentRun) {
  Simulation a(7), c(8);
  EXPECT_FALSE(SamePoses(a.world, c.world));
  bool tasks_differ = false;
  for (size_t t = 0; t < 8; ++t) tasks_differ = tasks_differ || !(a.world.tasks()[t].cell == c.world.tasks()[t].cell);
  EXPECT_TRUE(tasks_differ);
  for (int tick = 0; tick < 1000; ++tick) {
    a.Step();
    c.Step();
  }
  EXPECT_FALSE(SamePoses(a.world, c.world));
}

}  // namespace
}  // namespace swarmproof::world

namespace swarmproof::world {
namespace {

// Two robots within tolerance of one cell centre, on either side of it: only
// the first may stop there.
TEST(WorldStopAtTest, OnlyOneRobotStopsAtAPoint) {
  auto created = World::Create(WorldConfig{}, 2, {}, 1);
  ASSERT_TRUE(created.ok()) << created.error();
  World w = std::move(created).value();
  ASSERT_TRUE(w.SetPose(0, Pose{1.21, 0.75, 0}).ok());
  ASSERT_TRUE(w.SetPose(1, Pose{1.29, 0.75, 0}).ok());
  EXPECT_FALSE(w.StopAt(0, 1.25, 0.75, 0.01).ok()) << "farther than the tolerance";
  EXPECT_FALSE(w.stopped(0));
  ASSERT_TRUE(w.SetPose(1, Pose{1.75, 0.75, 0}).ok());
  ASSERT_TRUE(w.StopAt(0, 1.25, 0.75, 0.05).ok());
  EXPECT_TRUE(w.stopped(0));
  EXPECT_EQ(w.pose(0).x, 1.25);
  ASSERT_TRUE(w.SetPose(1, Pose{1.29, 0.75, 0}).ok());
  EXPECT_FALSE(w.StopAt(1, 1.25, 0.75, 0.05).ok()) << "the point is taken";
  EXPECT_FALSE(w.stopped(1));
}

// ---------------------------------------------------------------- allocation
// world.h: "Step is O(R^2) with no allocation; Sense(robot, out) ... reusing
// `out`, allocates nothing". Asserted after a warm-up, over a long run of the
// paper's 16 robots driving circles of different radii, so that walls,
// robots and tasks are all sensed.

std::vector<MotionCommand> Circles(size_t robots) {
  std::vector<MotionCommand> m(robots);
  for (size_t i = 0; i < robots; ++i) m[i] = {0.15, 0.4 * (static_cast<double>(i % 5) - 2.0)};
  return m;
}

World PaperForagingWorld() {
  const std::vector<std::string> colours = {"green", "magenta", "blue", "yellow", "red", "cyan", "lime", "orange"};
  auto w = World::Create(WorldConfig{}, 16, colours, 7);
  if (!w.ok()) ADD_FAILURE() << w.error();
  return std::move(w).value();
}

TEST(WorldAllocationTest, TheCounterCountsInThisBinary) {
  EXPECT_EQ(test_support::CountedAllocationsOfOnePushBack(), 1u);
}

TEST(WorldAllocationTest, StepAndSenseIntoReusedPerceptionsAllocateNothing) {
  World w = PaperForagingWorld();
  const std::vector<MotionCommand> motions = Circles(w.robot_count());
  std::vector<Perception> seen(w.robot_count());  // one per robot, as the in-process runner keeps them
  Perception shared;                              // and one for all, as the bridge does
  auto tick = [&] {
    w.Step(motions);
    for (size_t i = 0; i < w.robot_count(); ++i) {
      w.Sense(i, &seen[i]);
      w.Sense(i, &shared);
    }
  };
  for (int t = 0; t < 200; ++t) tick();
  size_t obstacles = 0, robots = 0, tasks = 0;
  size_t allocations = 0;
  {
    test_support::AllocationCounter counter;
    for (int t = 0; t < 3000; ++t) {
      tick();
      for (const Perception& p : seen) {
        obstacles += p.obstacles.size();
        tasks += p.tasks.size();
        for (const Obstacle& o : p.obstacles) robots += o.kind == ObstacleKind::kRobot ? 1 : 0;
      }
    }
    allocations = counter.allocations();
  }
  EXPECT_EQ(allocations, 0u);
  // The run went through every branch of Sense.
  EXPECT_GT(robots, 0u);
  EXPECT_GT(obstacles, robots);
  EXPECT_GT(tasks, 0u);
}

}  // namespace
}  // namespace swarmproof::world
