// WorldDriver, the sim-bridge's world logic without DDS: what a Perception
// holds, how actions land on the world, and, above all, that a robot driven
// through the bridge's loop and the DDS codec moves exactly as in the
// in-process runner (lib/sim/swarm_sim.cc), bit for bit.
#include "sim-bridge/world_driver.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>

#include "mission/mission.h"
#include "mission/mission_tree.h"
#include "robot/robot.h"
#include "sim/swarm_sim.h"
#include "tests/support/limit_malloc.h"
#include "tests/support/must.h"

namespace swarmproof::bridge {
namespace {

WorldSetup TwoTasks(size_t robots = 2) {
  WorldSetup s;
  s.robots = robots;
  s.seed = 5;
  s.tasks = {{"red", {0, 0}}, {"green", {4, 4}}};
  return s;
}

dds::MotionCommand Action(WorldAction a, std::string colour = "", Position point = {}) {
  dds::MotionCommand c;
  c.action = a;
  c.colour = std::move(colour);
  c.point = point;
  return c;
}

TEST(WorldDriverTest, RefusesBadSetups) {
  WorldSetup none;
  none.robots = 0;
  EXPECT_FALSE(WorldDriver::Create(none).ok());
  WorldSetup both = TwoTasks();
  both.colours = {"blue"};
  EXPECT_FALSE(WorldDriver::Create(both).ok());
  WorldSetup on_target = TwoTasks();
  on_target.tasks.push_back({"blue", {2, 2}});
  EXPECT_FALSE(WorldDriver::Create(on_target).ok());
}

TEST(WorldDriverTest, PerceptionCarriesTheSenseAndTheHands) {
  WorldDriver d = Must(WorldDriver::Create(TwoTasks()));
  ASSERT_TRUE(d.SetPose(0, {0.25, 0.25, 0.5}).ok());
  dds::PerceptionReport p = d.Perceive(0);
  EXPECT_EQ(p.robot, 1u);
  EXPECT_EQ(p.tick, 0u);
  EXPECT_EQ(p.time_ms, 0u);
  EXPECT_EQ(p.sense.perception.pose, (world::Pose{0.25, 0.25, 0.5}));
  EXPECT_EQ(p.sense.perception.cell, (world::Cell{0, 0}));
  EXPECT_FALSE(p.sense.perception.in_target);
  ASSERT_FALSE(p.sense.perception.tasks.empty());
  EXPECT_EQ(p.sense.perception.tasks[0].colour, "red");
  EXPECT_FALSE(p.sense.carrying);
  EXPECT_FALSE(p.sense.stopped);
  EXPECT_EQ(p.sense.target_centre, Eigen::Vector2d(1.25, 1.25));
  EXPECT_EQ(p.sense.cell_size_m, 0.5);

  d.SetAllMotionsToZero();
  d.Step();
  d.Step();
  p = d.Perceive(1);
  EXPECT_EQ(p.robot, 2u);
  EXPECT_EQ(p.tick, 2u);
  EXPECT_EQ(p.time_ms, 200u);
}

TEST(WorldDriverTest, TakeAndReleaseAsTheInProcessRunner) {
  WorldDriver d = Must(WorldDriver::Create(TwoTasks()));
  ASSERT_TRUE(d.SetPose(0, {1.0, 1.0, 0}).ok());
  EXPECT_FALSE(d.ApplyAction(0, Action(WorldAction::kTake, "red")).ok()) << "not in red's cell";
  EXPECT_FALSE(d.Perceive(0).sense.carrying);
  ASSERT_TRUE(d.SetPose(0, {0.25, 0.25, 0}).ok());
  ASSERT_TRUE(d.ApplyAction(0, Action(WorldAction::kTake, "red")).ok());
  EXPECT_EQ(d.Perceive(0).sense.carrying, "red");
  EXPECT_FALSE(d.ApplyAction(0, Action(WorldAction::kRelease)).ok()) << "not at the target";
  ASSERT_TRUE(d.SetPose(0, {1.25, 1.25, 0}).ok());
  d.SetAllMotionsToZero();
  d.Step();
  ASSERT_TRUE(d.ApplyAction(0, Action(WorldAction::kRelease)).ok());
  EXPECT_FALSE(d.Perceive(0).sense.carrying);
  ASSERT_EQ(d.world().deliveries().size(), 1u);
  EXPECT_EQ(d.world().deliveries()[0].tick, 1u);
  EXPECT_EQ(d.world().deliveries()[0].colour, "red");
  // Drop empties the hands and records nothing.
  ASSERT_TRUE(d.SetPose(1, {2.25, 2.25, 0}).ok());
  ASSERT_TRUE(d.ApplyAction(1, Action(WorldAction::kTake, "green")).ok());
  ASSERT_TRUE(d.ApplyAction(1, Action(WorldAction::kDrop)).ok());
  EXPECT_FALSE(d.world().carried(1));
  EXPECT_EQ(d.world().deliveries().size(), 1u);
  EXPECT_TRUE(d.ApplyAction(1, Action(WorldAction::kNone)).ok());
}

TEST(WorldDriverTest, StopSnapsToThePointWithinTheRunnersToleranceAndIsRecordedOnce) {
  WorldDriver d = Must(WorldDriver::Create(TwoTasks()));
  ASSERT_TRUE(d.SetPose(0, {0.78, 0.76, 1.0}).ok());
  EXPECT_FALSE(d.ApplyAction(0, Action(WorldAction::kStop, "", {0.75, 0.75 + kStopToleranceM + 0.02})).ok());
  EXPECT_TRUE(d.stops().empty());
  ASSERT_TRUE(d.ApplyAction(0, Action(WorldAction::kStop, "", {0.75, 0.75})).ok());
  EXPECT_TRUE(d.world().stopped(0));
  EXPECT_EQ(d.world().pose(0), (world::Pose{0.75, 0.75, 1.0}));
  ASSERT_TRUE(d.ApplyAction(0, Action(WorldAction::kStop, "", {0.75, 0.75})).ok());
  ASSERT_EQ(d.stops().size(), 1u);
  EXPECT_EQ(d.stops()[0].robot, 1u);
  EXPECT_EQ(d.stops()[0].x, 0.75);
  EXPECT_EQ(d.stops()[0].y, 0.75);
  EXPECT_EQ(d.stopped_count(), 1u);
  EXPECT_TRUE(d.Perceive(0).sense.stopped);
  // A stopped robot ignores its motion.
  d.SetMotion(0, 0.15, 1.0);
  d.Step();
  EXPECT_EQ(d.world().pose(0), (world::Pose{0.75, 0.75, 1.0}));
}

TEST(WorldDriverTest, HiddenRobotsAreNoObstacles) {
  WorldDriver d = Must(WorldDriver::Create(TwoTasks()));
  ASSERT_TRUE(d.SetPose(0, {1.0, 2.0, 0}).ok());
  ASSERT_TRUE(d.SetPose(1, {1.1, 2.0, 0}).ok());
  auto robots_seen = [&] {
    size_t n = 0;
    for (const auto& o : d.Perceive(0).sense.perception.obstacles) n += o.kind == world::ObstacleKind::kRobot ? 1 : 0;
    return n;
  };
  EXPECT_EQ(robots_seen(), 1u);
  d.SetVisible(1, false);
  EXPECT_EQ(robots_seen(), 0u);
  d.SetVisible(1, true);
  EXPECT_EQ(robots_seen(), 1u);
}

TEST(WorldDriverTest, SamplesTrajectoriesWithTheWorldsClock) {
  WorldDriver d = Must(WorldDriver::Create(TwoTasks()));
  d.SampleTrajectories();
  d.SetMotion(0, 0.1, 0);
  d.Step();
  d.SampleTrajectories();
  ASSERT_EQ(d.trajectories().size(), 2u);
  ASSERT_EQ(d.trajectories()[0].size(), 2u);
  EXPECT_EQ(d.trajectories()[0][0].t_ms, 0u);
  EXPECT_EQ(d.trajectories()[0][1].t_ms, 100u);
  EXPECT_EQ(d.trajectories()[0][1].x, d.world().pose(0).x);
  d.SampleTrajectories();  // same instant: nothing new
  EXPECT_EQ(d.trajectories()[0].size(), 2u);
  // A hidden robot (tracker mode, not seen yet) has no pose to record.
  d.SetVisible(1, false);
  d.Step();
  d.SampleTrajectories();
  EXPECT_EQ(d.trajectories()[0].size(), 3u);
  EXPECT_EQ(d.trajectories()[1].size(), 2u);
}

// ---- The bridge's loop against the in-process runner

Mission Foraging(size_t n) { return PaperForagingMission(n); }

Mission Maze() {
  auto m = ParseMission(R"J({"maze": {"matrix": ["1 1 * 1 1", "1 0 0 0 1", "1 0 1 1 1", "1 0 0 0 1", "1 1 @ 1 1"],
    "order": [[0,0],[1,0],[3,0],[4,0],[0,1],[4,1],[0,2],[2,2],[3,2],[4,2],[0,3],[4,3],[0,4],[1,4],[3,4],[4,4]]}})J");
  EXPECT_TRUE(m.ok()) << m.error();
  return *m;
}

struct Trace {
  std::vector<world::Pose> poses;  // after each Step
  std::vector<world::TaskEvent> deliveries;
  std::vector<uint8_t> stopped;
};

// One robot, so no peer messages: what remains is exactly the world loop.
// Runs RunSwarm, then the same robot (same config and seed) through
// WorldDriver with every Perception and MotionCommand encoded and decoded
// as on the wire, and compares every pose.
void ExpectSameAsInProcess(const Mission& mission, uint64_t seed, uint64_t time_cap_s, Trace* trace) {
  auto tree = std::make_shared<const MissionTree>(MissionTree::Encode(mission));
  SwarmSimConfig config;
  config.robots = 1;
  config.seed = seed;
  config.world.time_cap_s = time_cap_s;
  Trace& expected = *trace;
  auto result = RunSwarm(mission, tree, config, [&](const world::World& w, const std::vector<Robot>&) {
    expected.poses.push_back(w.pose(0));
    expected.deliveries = w.deliveries();
    expected.stopped.push_back(w.stopped(0) ? 1 : 0);
  });
  ASSERT_TRUE(result.ok()) << result.error();
  ASSERT_FALSE(expected.poses.empty());

  WorldSetup setup;
  setup.config = config.world;
  setup.robots = 1;
  setup.seed = seed;
  if (mission.kind == MissionKind::kForaging) setup.colours = mission.colours;
  WorldDriver driver = Must(WorldDriver::Create(setup));
  // The robot as RunSwarm (and swarmd) makes it.
  RobotConfig rc;
  rc.id = 1;
  for (const Operation& op : mission.operations) {
    if (std::find(rc.actions.begin(), rc.actions.end(), op.action) == rc.actions.end()) rc.actions.push_back(op.action);
  }
  rc.sync = config.sync;
  rc.controller = mission.kind;
  rc.control = config.control;
  rc.seed = seed * 1000003 + 0;
  Robot robot(rc);
  robot.SetMission(tree);

  for (size_t tick = 0; tick < expected.poses.size(); ++tick) {
    const dds::PerceptionReport sent = driver.Perceive(0);
    auto wire = dds::Encode(sent);
    ASSERT_TRUE(wire.ok()) << wire.error();
    const dds::PerceptionReport got = Must(dds::Decode(wire->sample()));
    RobotInput in;
    in.now_ms = got.time_ms;
    in.position = {got.sense.perception.pose.x, got.sense.perception.pose.y};
    in.sense = &got.sense;
    RobotOutput out;
    robot.Step(in, &out);
    dds::MotionCommand answer{1,
                              got.tick,
                              out.control.motion.v,
                              out.control.motion.omega,
                              out.control.action,
                              out.control.colour,
                              {out.control.point.x(), out.control.point.y()}};
    auto command_wire = dds::Encode(answer);
    ASSERT_TRUE(command_wire.ok()) << command_wire.error();
    const dds::MotionCommand command = Must(dds::Decode(command_wire->sample()));
    (void)driver.ApplyAction(0, command);
    driver.SetMotion(0, command.v, command.omega);
    driver.Step();
    ASSERT_EQ(driver.world().pose(0), expected.poses[tick]) << "diverged at tick " << tick;
    ASSERT_EQ(driver.world().stopped(0) ? 1 : 0, expected.stopped[tick]) << "at tick " << tick;
  }
  ASSERT_EQ(driver.world().deliveries().size(), expected.deliveries.size());
  for (size_t k = 0; k < expected.deliveries.size(); ++k) {
    EXPECT_EQ(driver.world().deliveries()[k].tick, expected.deliveries[k].tick);
    EXPECT_EQ(driver.world().deliveries()[k].colour, expected.deliveries[k].colour);
  }
}

TEST(WorldDriverTest, ForagingRobotMovesAsInTheInProcessRunner) {
  Trace trace;
  ExpectSameAsInProcess(Foraging(2), 11, 5100, &trace);
  EXPECT_EQ(trace.deliveries.size(), 2u) << "the comparison covers takes and releases";
}

TEST(WorldDriverTest, MazeRobotMovesAndStopsAsInTheInProcessRunner) {
  // One robot builds one wall cell and stops there for good; the run goes on
  // to the (short) time cap.
  Trace trace;
  ExpectSameAsInProcess(Maze(), 4, 600, &trace);
  ASSERT_FALSE(trace.stopped.empty());
  EXPECT_EQ(trace.stopped.back(), 1) << "the comparison covers a stop";
}

// world_driver.h: Perceive into a report kept for the robot allocates
// nothing in steady state, and into one report shared by all robots too with
// the paper's (small-string) colours. Asserted after a warm-up, for 16 robots
// driving circles, four of them carrying a task and one hidden.
enum class Reports { kOnePerRobot, kOneForAll };

size_t PerceiveAllocations(const std::vector<std::string>& colours, Reports reports, size_t* carried_seen) {
  WorldSetup setup;
  setup.robots = 16;
  setup.seed = 3;
  const world::Cell cells[] = {{0, 0}, {4, 4}, {0, 4}, {4, 0}};
  for (size_t k = 0; k < colours.size(); ++k) setup.tasks.push_back({colours[k], cells[k]});
  WorldDriver d = Must(WorldDriver::Create(setup));
  for (size_t k = 0; k < colours.size(); ++k) {
    const world::Cell c = cells[k];
    EXPECT_TRUE(d.SetPose(k, {0.5 * static_cast<double>(c.x) + 0.25, 0.5 * static_cast<double>(c.y) + 0.25, 0}).ok());
    EXPECT_TRUE(d.ApplyAction(k, Action(WorldAction::kTake, colours[k])).ok()) << colours[k];
  }
  d.SetVisible(15, false);
  for (size_t i = 0; i < d.robots(); ++i) d.SetMotion(i, 0.15, 0.4 * (static_cast<double>(i % 5) - 2.0));
  std::vector<dds::PerceptionReport> scratch(reports == Reports::kOnePerRobot ? d.robots() : 1);
  auto tick = [&] {
    for (size_t i = 0; i < d.robots(); ++i) {
      dds::PerceptionReport& r = scratch[reports == Reports::kOnePerRobot ? i : 0];
      d.Perceive(i, &r);
      if (r.sense.carrying) ++*carried_seen;
    }
    d.Step();
  };
  for (int t = 0; t < 200; ++t) tick();
  *carried_seen = 0;
  test_support::AllocationCounter counter;
  for (int t = 0; t < 2000; ++t) tick();
  return counter.allocations();
}

// Token missions' colours: "green#" and a 22-character token, beyond the
// small-string buffer.
const std::vector<std::string> kLongColours = {"green#Q2hlY2tpbmcgdGhlIGNsYWlt", "magenta#VGhlIHNlY29uZCB0b2tlbg",
                                               "blue#QSB0aGlyZCB0b2tlbiBoZXJl", "yellow#QW5kIGEgZm91cnRoIG9uZQ"};
const std::vector<std::string> kPaperColours = {"green", "magenta", "blue", "yellow"};

TEST(WorldDriverAllocationTest, TheCounterCountsInThisBinary) {
  EXPECT_EQ(test_support::CountedAllocationsOfOnePushBack(), 1u);
}

TEST(WorldDriverAllocationTest, PerceiveIntoAReportPerRobotAllocatesNothing) {
  size_t carried = 0;
  EXPECT_EQ(PerceiveAllocations(kPaperColours, Reports::kOnePerRobot, &carried), 0u);
  EXPECT_EQ(carried, 4u * 2000u);
}

// Long colours: the colour carried keeps its buffer (it cost one allocation
// per Perceive of a carrier, 8,000 here, before SenseOf assigned it in
// place); what remains is a visible-task slot of a report holding a long
// colour for the first time, once per slot at most.
TEST(WorldDriverAllocationTest, PerceiveIntoAReportPerRobotAllocatesOnlyToGrowASlotWithLongColours) {
  size_t carried = 0;
  EXPECT_LE(PerceiveAllocations(kLongColours, Reports::kOnePerRobot, &carried), 16 * world::kVisibleTaskCapacity);
  EXPECT_EQ(carried, 4u * 2000u);
}

TEST(WorldDriverAllocationTest, PerceiveIntoOneReportForAllAllocatesNothingWithThePapersColours) {
  size_t carried = 0;
  EXPECT_EQ(PerceiveAllocations(kPaperColours, Reports::kOneForAll, &carried), 0u);
  EXPECT_EQ(carried, 4u * 2000u);
}

}  // namespace
}  // namespace swarmproof::bridge
