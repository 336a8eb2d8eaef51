// The authors' wander and avoidance (a world profile's controller.wander =
// random-twist, controller.avoid = back-off), driven by hand-made senses on
// a robot without a mission (which only wanders).
#include <gtest/gtest.h>

#include "robot/controller.h"
#include "robot/robot.h"

namespace swarmproof {
namespace {

ControllerConfig Authors() {
  ControllerConfig c;
  c.wander = WanderModel::kRandomTwist;
  c.avoid = AvoidModel::kBackOff;
  c.turn_radps = 0.30;
  return c;
}

struct Walker {
  explicit Walker(ControllerConfig config) : controller(MissionKind::kForaging, config, 9), robot(Config()) {}
  static RobotConfig Config() {
    RobotConfig rc;
    rc.id = 1;
    rc.actions = {"carry to target"};
    return rc;
  }
  Control Step(const Sense& s) { return controller.Step(now += 100, s, robot); }
  Controller controller;
  Robot robot;
  uint64_t now = 0;
};

Sense Open() {
  Sense s;
  s.perception.pose = {0.6, 0.6, 0};
  return s;
}

Sense Obstacle(double bearing) {
  Sense s = Open();
  world::Obstacle o;
  o.kind = world::ObstacleKind::kWall;
  o.distance_m = 0.05;
  o.bearing_rad = bearing;
  s.perception.obstacles.push_back(o);
  return s;
}

TEST(ControllerModelsTest, RandomTwistDrawsForwardAndTurnEveryStep) {
  Walker w(Authors());
  double v_sum = 0, v_min = 1, v_max = -1, w_min = 1, w_max = -1;
  const int steps = 20000;
  for (int i = 0; i < steps; ++i) {
    const Control c = w.Step(Open());
    v_sum += c.motion.v;
    v_min = std::min(v_min, c.motion.v);
    v_max = std::max(v_max, c.motion.v);
    w_min = std::min(w_min, c.motion.omega);
    w_max = std::max(w_max, c.motion.omega);
  }
  // forward 0.15 x U, turning 0.30 x (U - 0.5)
  EXPECT_GE(v_min, 0.0);
  EXPECT_LT(v_max, 0.15);
  EXPECT_NEAR(v_sum / steps, 0.075, 0.002);
  EXPECT_GE(w_min, -0.15);
  EXPECT_LT(w_max, 0.15);
  EXPECT_LT(w_min, -0.14);
  EXPECT_GT(w_max, 0.14);
}

TEST(ControllerModelsTest, ConstantForwardWhenNotUniform) {
  ControllerConfig c = Authors();
  c.twist_forward_uniform = false;
  Walker w(c);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(w.Step(Open()).motion.v, 0.15);
}

TEST(ControllerModelsTest, BackOffReversesFromAnObstacleAheadAndTurnsTowardsOneAside) {
  Walker ahead(Authors());
  EXPECT_EQ(ahead.Step(Obstacle(0.2)).motion.v, -0.15);
  Walker left(Authors());
  const Control c = left.Step(Obstacle(1.2));
  EXPECT_EQ(c.motion.v, 0);
  EXPECT_EQ(c.motion.omega, 0.30);
  Walker right(Authors());
  EXPECT_EQ(right.Step(Obstacle(-1.2)).motion.omega, -0.30);
  Walker behind(Authors());
  EXPECT_EQ(behind.Step(Obstacle(3.0)).motion.omega, 0.30) << "any bearing starts a back-off";
}

TEST(ControllerModelsTest, BackOffLastsOneToTwoAndAHalfSecondsThenWanders) {
  for (int trial = 0; trial < 20; ++trial) {
    ControllerConfig c = Authors();
    Walker w(c);
    (void)w.Step(Obstacle(0));
    int backing = 1;
    // Clear of obstacles: it turns on the spot until the back-off ends.
    while (true) {
      const Control s = w.Step(Open());
      if (!(s.motion.v == 0 && s.motion.omega == 0.30)) break;
      ++backing;
      ASSERT_LE(backing, 26);
    }
    EXPECT_GE(backing, 11) << "at least 1 s (their randint(10, 25) steps)";
    EXPECT_LE(backing, 26);
  }
}

TEST(ControllerModelsTest, DefaultsAreOurRunAndTurn) {
  const ControllerConfig c;
  EXPECT_EQ(c.wander, WanderModel::kRunAndTurn);
  EXPECT_EQ(c.avoid, AvoidModel::kTurnAway);
  EXPECT_TRUE(ValidateControllerConfig(c).ok());
  ControllerConfig bad = Authors();
  bad.back_off_min_ms = 3000;
  EXPECT_EQ(ValidateControllerConfig(bad).error(), "back-off length: min above max");
}

}  // namespace
}  // namespace swarmproof
