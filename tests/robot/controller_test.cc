#include "robot/controller.h"

#include <gtest/gtest.h>

#include "robot/robot.h"

namespace swarmproof {
namespace {

// A robot holding a two-operation mission, driven by hand-made senses: every
// transition of the paper's FSMs (S4, Fig. S2), one at a time.
struct Fixture {
  explicit Fixture(MissionKind kind) {
    Mission m;
    m.kind = kind;
    if (kind == MissionKind::kForaging) {
      m.operations = {{"green", "carry to target", std::nullopt}, {"blue", "carry to target", std::nullopt}};
    } else {
      m.operations = {{"(0,0)", "stop", std::nullopt}, {"(4,0)", "stop", std::nullopt}};
    }
    tree = std::make_shared<const MissionTree>(MissionTree::Encode(m));
    RobotConfig rc;
    rc.id = 1;
    rc.actions = {"carry to target", "stop"};
    rc.controller = kind;
    rc.seed = 5;
    robot.emplace(rc);
    robot->SetMission(tree);
    Hasher h(HashAlgorithm::kSha256);
    for (const auto& op : m.operations) evidence.push_back(HashOperation(h, op));
    controller.emplace(kind, ControllerConfig{}, 5);
  }
  Sense At(double x, double y) const {
    Sense s;
    s.perception.pose = {x, y, 0};
    s.perception.cell = {static_cast<int>(x / 0.5), static_cast<int>(y / 0.5)};
    s.perception.in_target = s.perception.cell == world::Cell{2, 2};
    return s;
  }
  static void See(Sense* s, const std::string& colour, int cx, int cy) {
    world::VisibleTask t;
    t.colour = colour;
    t.cell = {cx, cy};
    t.centre = {(cx + 0.5) * 0.5, (cy + 0.5) * 0.5};
    s->perception.tasks.push_back(t);
  }
  // As Robot::Step drives its controller: a delivery it did not see
  // performed first, then the step, then what the step completed.
  Control Step(const Sense& s) {
    if (auto delivered = controller->Delivered(s, *robot)) {
      EXPECT_TRUE(robot->Perform(*delivered).ok());
    }
    Control c = controller->Step(now += 100, s, *robot);
    if (c.completed) {
      EXPECT_TRUE(robot->Perform(*c.completed).ok());
    }
    return c;
  }
  // A peer's proof of operation k, applied as SyncEngine would after
  // verifying it (the protocol itself is tested in tests/sync/).
  void LearnFromPeer(uint64_t k) {
    TreeHasher th(tree->scheme(), tree->algorithm());
    ASSERT_TRUE(const_cast<MissionState&>(robot->state()).Complete(th, evidence[k], Origin::kLearned, 9).ok());
  }

  std::shared_ptr<const MissionTree> tree;
  std::optional<Robot> robot;
  std::optional<Controller> controller;
  std::vector<OperationHashes> evidence;
  uint64_t now = 0;
};

TEST(ForagingControllerTest, WanderIgnoresTasksThatAreNotTheWorkingOperation) {
  Fixture f(MissionKind::kForaging);
  Sense s = f.At(1.0, 0.4);
  Fixture::See(&s, "blue", 1, 0);  // operation 1, but the robot works on 0
  Control c = f.Step(s);
  EXPECT_EQ(f.controller->state(), Controller::State::kWander);
  EXPECT_EQ(c.action, WorldAction::kNone);
  EXPECT_GT(c.motion.v + std::abs(c.motion.omega), 0) << "wandering moves";
}

TEST(ForagingControllerTest, CheckHandleReleaseCompletes) {
  Fixture f(MissionKind::kForaging);
  Sense s = f.At(0.6, 0.25);
  Fixture::See(&s, "green", 0, 0);
  f.Step(s);
  EXPECT_EQ(f.controller->state(), Controller::State::kGoToTask);  // Check passed
  Sense in_cell = f.At(0.26, 0.25);
  Fixture::See(&in_cell, "green", 0, 0);
  Control c = f.Step(in_cell);
  EXPECT_EQ(c.action, WorldAction::kTake);
  EXPECT_EQ(c.colour, "green");
  Sense carrying = f.At(0.26, 0.25);
  carrying.carrying = "green";
  f.Step(carrying);
  EXPECT_EQ(f.controller->state(), Controller::State::kCarry);
  Sense at_target = f.At(1.25, 1.25);
  at_target.carrying = "green";
  c = f.Step(at_target);
  EXPECT_EQ(c.action, WorldAction::kRelease);
  EXPECT_EQ(f.robot->state().index(), 0u) << "not done until the world shows the delivery";
  f.Step(f.At(1.25, 1.25));  // hands empty: delivered
  EXPECT_EQ(f.controller->state(), Controller::State::kWander);
  EXPECT_EQ(f.robot->state().index(), 1u);
  EXPECT_EQ(f.robot->state().performed(), 1u);
}

TEST(ForagingControllerTest, AProofReceivedWhileCarryingAbandonsTheAttempt) {
  Fixture f(MissionKind::kForaging);
  Sense s = f.At(0.26, 0.25);
  Fixture::See(&s, "green", 0, 0);
  f.Step(s);
  Sense carrying = f.At(0.6, 0.6);
  carrying.carrying = "green";
  f.Step(carrying);
  ASSERT_EQ(f.controller->state(), Controller::State::kCarry);
  f.LearnFromPeer(0);  // another robot delivered green first and proved it
  Control c = f.Step(carrying);
  EXPECT_EQ(c.action, WorldAction::kDrop);
  EXPECT_EQ(f.controller->state(), Controller::State::kWander);
  EXPECT_EQ(f.robot->state().performed(), 0u);
}

TEST(ForagingControllerTest, ARefusedReleaseIsRetriedAndNeverCompletes) {
  Fixture f(MissionKind::kForaging);
  Sense s = f.At(0.26, 0.25);
  Fixture::See(&s, "green", 0, 0);
  f.Step(s);
  Sense at_target = f.At(1.25, 1.25);
  at_target.carrying = "green";
  f.Step(at_target);  // GoToTask sees the colour in hand: Carry
  f.Step(at_target);  // Release
  ASSERT_EQ(f.controller->state(), Controller::State::kReleasing);
  Control c = f.Step(at_target);  // still carrying: the world refused
  EXPECT_EQ(c.action, WorldAction::kRelease);
  EXPECT_EQ(f.robot->state().index(), 0u);
}

// Takes green and carries it to the target, up to the release command.
void CarryGreenToTheTarget(Fixture& f) {
  Sense s = f.At(0.26, 0.25);
  Fixture::See(&s, "green", 0, 0);
  f.Step(s);
  Sense at_target = f.At(1.25, 1.25);
  at_target.carrying = "green";
  f.Step(at_target);  // kGoToTask sees it carried: kCarry
  ASSERT_EQ(f.Step(at_target).action, WorldAction::kRelease);
  ASSERT_EQ(f.controller->state(), Controller::State::kReleasing);
}

Sense Delivered(const Fixture& f, const std::string& colour) {
  Sense s = f.At(1.25, 1.25);
  s.delivered = colour;
  return s;
}

TEST(ForagingControllerTest, TheReleasingRobotPerformsWithItsEvidenceAndAcknowledges) {
  Fixture f(MissionKind::kForaging);
  CarryGreenToTheTarget(f);
  Control c = f.Step(Delivered(f, "green"));
  EXPECT_TRUE(c.acknowledge);
  EXPECT_EQ(f.controller->state(), Controller::State::kWander);
  EXPECT_EQ(f.robot->state().index(), 1u);
  EXPECT_EQ(f.robot->state().performed(), 1u);
  // Told again (the acknowledgement not read yet): only acknowledged again.
  c = f.Step(Delivered(f, "green"));
  EXPECT_TRUE(c.acknowledge);
  EXPECT_EQ(f.robot->state().index(), 1u);
  EXPECT_EQ(f.robot->state().performed(), 1u);
  EXPECT_FALSE(f.Step(f.At(1.25, 1.25)).acknowledge) << "nothing to acknowledge";
}

TEST(ForagingControllerTest, AFreshControllerToldOfADeliveryPerformsTheOperationAndAcknowledges) {
  Fixture f(MissionKind::kForaging);
  CarryGreenToTheTarget(f);
  // The process died after sending the release: a new controller, in
  // Wander with no evidence, and the state as it was on disk.
  f.controller.emplace(MissionKind::kForaging, ControllerConfig{}, 5);
  ASSERT_EQ(f.robot->state().index(), 0u);
  Control c = f.Step(Delivered(f, "green"));
  EXPECT_TRUE(c.acknowledge);
  EXPECT_EQ(f.controller->state(), Controller::State::kWander);
  EXPECT_EQ(f.robot->state().index(), 1u);
  EXPECT_EQ(f.robot->state().performed(), 1u);
  EXPECT_EQ(f.robot->state().records()[0].evidence, f.evidence[0]);
}

TEST(ForagingControllerTest, AFreshControllerWhoseStateHoldsTheDeliveryOnlyAcknowledges) {
  Fixture f(MissionKind::kForaging);
  CarryGreenToTheTarget(f);
  f.Step(Delivered(f, "green"));  // performed and persisted; the process died before the command left
  ASSERT_EQ(f.robot->state().performed(), 1u);
  f.controller.emplace(MissionKind::kForaging, ControllerConfig{}, 5);
  Control c = f.Step(Delivered(f, "green"));
  EXPECT_TRUE(c.acknowledge);
  EXPECT_EQ(f.robot->state().index(), 1u);
  EXPECT_EQ(f.robot->state().performed(), 1u);
}

TEST(ForagingControllerTest, ADeliveryThatIsNotTheWorkingOperationIsAcknowledgedWithoutPerforming) {
  Fixture f(MissionKind::kForaging);
  Control c = f.Step(Delivered(f, "blue"));  // operation 1; the robot works on 0
  EXPECT_TRUE(c.acknowledge);
  EXPECT_EQ(f.robot->state().index(), 0u);
  EXPECT_EQ(f.robot->state().performed(), 0u);
  c = f.Step(Delivered(f, "purple"));  // no operation at all
  EXPECT_TRUE(c.acknowledge);
  EXPECT_EQ(f.robot->state().performed(), 0u);
}

TEST(ForagingControllerTest, ARestartedRobotStepReportsTheRecoveredOperationAsPerformedAndChanged) {
  // Through Robot::Step (its own, fresh controller): what swarmd persists,
  // logs and acknowledges.
  Fixture f(MissionKind::kForaging);
  const Sense s = Delivered(f, "green");
  RobotInput in;
  in.now_ms = 100;
  in.position = {1.25, 1.25};
  in.sense = &s;
  RobotOutput out;
  f.robot->Step(in, &out);
  EXPECT_TRUE(out.control.acknowledge);
  EXPECT_TRUE(out.state_changed);
  ASSERT_EQ(out.performed.size(), 1u);
  EXPECT_EQ(out.performed[0], 0u);
  EXPECT_EQ(f.robot->state().index(), 1u);
}

TEST(MazeControllerTest, CheckStopCompletesAndNeverMovesAgain) {
  Fixture f(MissionKind::kMaze);
  f.Step(f.At(2.3, 0.3));  // cell (4,0) is operation 1, not 0
  EXPECT_EQ(f.controller->state(), Controller::State::kWander);
  f.Step(f.At(0.3, 0.3));  // cell (0,0): operation 0
  EXPECT_EQ(f.controller->state(), Controller::State::kGoToCentre);
  Control c = f.Step(f.At(0.251, 0.25));
  EXPECT_EQ(c.action, WorldAction::kStop);
  EXPECT_DOUBLE_EQ(c.point.x(), 0.25);
  EXPECT_DOUBLE_EQ(c.point.y(), 0.25);
  EXPECT_EQ(f.robot->state().index(), 0u);
  Sense stopped = f.At(0.25, 0.25);
  stopped.stopped = true;
  f.Step(stopped);
  EXPECT_EQ(f.controller->state(), Controller::State::kStopped);
  EXPECT_EQ(f.robot->state().index(), 1u);
  for (int i = 0; i < 50; ++i) {
    c = f.Step(f.At(2.3, 0.3));  // even in operation 1's cell
    EXPECT_EQ(c.motion.v, 0);
    EXPECT_EQ(c.motion.omega, 0);
    EXPECT_EQ(c.action, WorldAction::kNone);
  }
  EXPECT_EQ(f.robot->state().index(), 1u);
}

TEST(MazeControllerTest, AProofThatTheCellIsFilledSendsTheRobotWandering) {
  Fixture f(MissionKind::kMaze);
  f.Step(f.At(0.4, 0.4));
  ASSERT_EQ(f.controller->state(), Controller::State::kGoToCentre);
  f.LearnFromPeer(0);
  f.Step(f.At(0.35, 0.35));
  EXPECT_EQ(f.controller->state(), Controller::State::kWander);
  EXPECT_EQ(f.robot->state().performed(), 0u);
}

TEST(ControllerTest, WanderTurnsAwayFromAnObstacleAhead) {
  Fixture f(MissionKind::kMaze);
  Sense s = f.At(1.0, 1.0);
  world::Obstacle o;
  o.distance_m = 0.05;
  o.bearing_rad = 0.2;  // ahead, slightly left
  s.perception.obstacles.push_back(o);
  Control c = f.Step(s);
  EXPECT_EQ(c.motion.v, 0);
  EXPECT_LT(c.motion.omega, 0) << "turns right, away from it";
  o.bearing_rad = 2.5;  // behind: no longer in the way
  s.perception.obstacles.clear();
  s.perception.obstacles.push_back(o);
  c = f.Step(s);
  EXPECT_GT(c.motion.v, 0);
}

TEST(CheckSwarmCanCompleteTest, AMazeNeedsARobotPerWall) {
  Mission maze;
  maze.kind = MissionKind::kMaze;
  for (int k = 0; k < 16; ++k) maze.operations.push_back({"(" + std::to_string(k) + ",0)", "stop", std::nullopt});
  EXPECT_TRUE(CheckSwarmCanComplete(maze, 16).ok());
  EXPECT_TRUE(CheckSwarmCanComplete(maze, 28).ok());
  const Status small = CheckSwarmCanComplete(maze, 15);
  ASSERT_FALSE(small.ok());
  EXPECT_EQ(small.error(),
            "a maze of 16 walls needs at least 16 robots (each robot stops at the one wall it builds); got 15");
  EXPECT_FALSE(CheckSwarmCanComplete(maze, 0).ok());

  // A foraging robot performs any number of operations: one is enough.
  Mission foraging;
  foraging.kind = MissionKind::kForaging;
  for (int k = 0; k < 8; ++k) foraging.operations.push_back({"c" + std::to_string(k), "carry to target", std::nullopt});
  EXPECT_TRUE(CheckSwarmCanComplete(foraging, 1).ok());
  EXPECT_FALSE(CheckSwarmCanComplete(foraging, 0).ok());
}

}  // namespace
}  // namespace swarmproof
