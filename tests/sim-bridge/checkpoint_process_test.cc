// The real sim-bridge binary killed with SIGKILL mid-run and started again
// with --resume, the test process playing robots whose commands are a pure
// function of the tick and what they sense: the resumed run ends in the very
// world (trajectories, stops, ticks) of a run that never died. Plus the
// refusals at start: no checkpoint, a corrupt one, one of another world.
// DDS domains: a block of this binary's own (tests/support/test_domain.h).
#include <gtest/gtest.h>

#include <cmath>

#include "bridge_test_util.h"
#include "tests/support/test_domain.h"

namespace swarmproof::bridge::testing {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;

constexpr uint64_t kTicks = 300;
constexpr milliseconds kMatchTimeout(20000);

std::vector<std::string> BridgeArgs(uint32_t domain, const TempDir& dir, const std::string& record) {
  return {"--domain", std::to_string(domain), "--robots", "2", "--seed", "5", "--tasks", "red@0,0",
          "--max-ticks", std::to_string(kTicks), "--answer-timeout-ms", "10000", "--wait-robots-ms", "20000",
          "--record", dir / record, "--record-every", "5", "--checkpoint", dir / "world.ckpt", "--checkpoint-every",
          "25"};
}

// What robot `robot` does on perceiving `p`: a wavy path, and robot 1
// stops for good where it is at tick 60, robot 2 at tick 170.
dds::MotionCommand Play(RobotId robot, const dds::PerceptionReport& p) {
  dds::MotionCommand c = RobotPlayers::Forward(robot, p.tick, 0.12, 1.5 * std::sin(p.tick / 9.0 + robot));
  if ((robot == 1 && p.tick == 60) || (robot == 2 && p.tick == 170)) {
    c.action = WorldAction::kStop;
    c.point = {p.sense.perception.pose.x, p.sense.perception.pose.y};
  }
  return c;
}

// Plays both robots until the bridge exits, or until `until` says stop (it
// sees every Perception first). Returns the highest tick perceived.
template <typename Until>
uint64_t PlayWhile(RobotPlayers& players, BridgeProcess& bridge, Until until) {
  uint64_t highest = 0;
  const auto deadline = Clock::now() + 60s;
  while (bridge.Running() && Clock::now() < deadline) {
    for (RobotId r : {RobotId{1}, RobotId{2}}) {
      for (const dds::PerceptionReport& p : players.Take(r)) {
        highest = std::max(highest, p.tick);
        if (until(p)) return highest;
        players.Answer(Play(r, p));
      }
    }
    std::this_thread::sleep_for(100us);
  }
  return highest;
}

TEST(SimBridgeCheckpointTest, KilledAndResumedEndsInTheWorldOfARunThatNeverDied) {
  constexpr uint32_t kDomain = TestDomain(1);
  TempDir dir("checkpoint-resume");
  RobotPlayers players(kDomain, 2);

  // Straight through.
  json straight;
  {
    BridgeProcess bridge(BridgeArgs(kDomain, dir, "straight.json"), dir / "straight.log");
    ASSERT_TRUE(players.WaitMatched(kMatchTimeout)) << bridge.Log();
    PlayWhile(players, bridge, [](const dds::PerceptionReport&) { return false; });
    ASSERT_EQ(bridge.WaitExit(10s), 0) << bridge.Log();
    straight = ReadRecord(dir / "straight.json");
  }
  std::filesystem::remove(dir / "world.ckpt");
  // Killed at tick 137, between checkpoints (125 and 150) and after robot
  // 1's stop, then resumed; the robots carry on answering.
  uint64_t seen_before_kill = 0;
  {
    BridgeProcess bridge(BridgeArgs(kDomain, dir, "killed.json"), dir / "first.log");
    seen_before_kill = PlayWhile(players, bridge, [](const dds::PerceptionReport& p) { return p.tick >= 137; });
    ASSERT_EQ(seen_before_kill, 137u) << bridge.Log();
    bridge.Signal(SIGKILL);
    EXPECT_EQ(bridge.WaitExit(10s), std::nullopt) << "killed, not exited";
    EXPECT_NE(bridge.Log().find("robot 1 stopped at"), std::string::npos);
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "killed.json")) << "SIGKILL leaves no record";
  std::vector<std::string> args = BridgeArgs(kDomain, dir, "resumed.json");
  args.push_back("--resume");
  BridgeProcess bridge(args, dir / "resumed.log");
  PlayWhile(players, bridge, [](const dds::PerceptionReport&) { return false; });
  ASSERT_EQ(bridge.WaitExit(10s), 0) << bridge.Log();
  const std::string log = bridge.Log();
  EXPECT_NE(log.find("resumed from checkpoint " + (dir / "world.ckpt") + " at tick 125 (12.5 s simulated)"),
            std::string::npos)
      << log;
  const json resumed = ReadRecord(dir / "resumed.json");

  EXPECT_EQ(resumed["resumed_at_ticks"], json::array({125}));
  EXPECT_EQ(straight["resumed_at_ticks"], json::array());
  EXPECT_EQ(resumed["ticks"], kTicks);
  EXPECT_EQ(resumed["time_ms"], straight["time_ms"]);
  ASSERT_EQ(straight["stops"].size(), 2u);
  EXPECT_EQ(resumed["stops"], straight["stops"]) << "robot 1's stop before the crash is kept";
  // Bit for bit: the record prints doubles so that they read back exactly.
  EXPECT_EQ(resumed["trajectories"].dump(), straight["trajectories"].dump());
  EXPECT_EQ(resumed["trajectories"][0]["points"].size(), kTicks / 5 + 1);
  // The counters carry on from the checkpoint's: the answers to ticks
  // 125..136 the killed bridge took died with it, so every tick counts once.
  EXPECT_EQ(resumed["robots"][0]["answers"], kTicks);
}

TEST(SimBridgeCheckpointTest, ResumeRefusesAMissingCorruptOrForeignCheckpointAndOrFreshStartsOver) {
  constexpr uint32_t kDomain = TestDomain(2);
  TempDir dir("checkpoint-refusals");
  auto args = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = {"--domain", std::to_string(kDomain), "--robots", "2", "--tasks", "red@0,0",
                                  "--max-ticks", "40", "--wait-robots-ms", "50", "--checkpoint", dir / "c.ckpt"};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  {
    BridgeProcess b(args({"--resume"}), dir / "missing.log");
    EXPECT_EQ(b.WaitExit(20s), 2);
    EXPECT_NE(b.Log().find("cannot resume: no checkpoint at " + (dir / "c.ckpt")), std::string::npos) << b.Log();
  }
  {
    BridgeProcess b(args({}), dir / "first.log");  // writes c.ckpt at tick 40
    ASSERT_EQ(b.WaitExit(20s), 0) << b.Log();
  }
  std::string bytes = ReadFile(dir / "c.ckpt");
  ASSERT_GT(bytes.size(), 100u);
  {
    std::vector<std::string> a = args({"--resume"});
    a[3] = "3";  // three robots
    BridgeProcess b(a, dir / "foreign.log");
    EXPECT_EQ(b.WaitExit(20s), 2);
    EXPECT_NE(b.Log().find("it is of 2 robots, this bridge has 3"), std::string::npos) << b.Log();
  }
  {
    std::vector<std::string> a = args({"--resume"});
    a[5] = "red@1,0";
    BridgeProcess b(a, dir / "moved-task.log");
    EXPECT_EQ(b.WaitExit(20s), 2);
    EXPECT_NE(b.Log().find("it has task red at (0,0) where this world has red at (1,0)"), std::string::npos)
        << b.Log();
  }
  {
    std::ofstream(dir / "c.ckpt", std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() / 2);
    BridgeProcess b(args({"--resume"}), dir / "corrupt.log");
    EXPECT_EQ(b.WaitExit(20s), 2);
    EXPECT_NE(b.Log().find("cannot resume from " + (dir / "c.ckpt") +
                           ": checkpoint checksum does not match: truncated or corrupt"),
              std::string::npos)
        << b.Log();
  }
  {
    BridgeProcess b(args({"--resume-or-fresh", "--record", dir / "fresh.json"}), dir / "or-fresh.log");
    ASSERT_EQ(b.WaitExit(20s), 0) << b.Log();
    EXPECT_NE(b.Log().find("moved aside to " + (dir / "c.ckpt") + ".corrupt; starting fresh"), std::string::npos)
        << b.Log();
    EXPECT_TRUE(std::filesystem::exists(dir / "c.ckpt.corrupt"));
    EXPECT_EQ(ReadRecord(dir / "fresh.json")["resumed_at_ticks"], json::array());
  }
  {
    // And the sound checkpoint the fresh run left: resumed, at tick 40.
    std::vector<std::string> a = args({"--resume-or-fresh", "--record", dir / "again.json"});
    a[7] = "90";
    BridgeProcess b(a, dir / "again.log");
    ASSERT_EQ(b.WaitExit(20s), 0) << b.Log();
    const json r = ReadRecord(dir / "again.json");
    EXPECT_EQ(r["resumed_at_ticks"], json::array({40}));
    EXPECT_EQ(r["ticks"], 90);
  }
}

}  // namespace
}  // namespace swarmproof::bridge::testing
