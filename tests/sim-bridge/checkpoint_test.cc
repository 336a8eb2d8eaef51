// The sim-bridge's checkpoint in memory: the file format round-trips and
// refuses every truncation and bit flip (as kCorruption), and
// WorldDriver::Restore puts a driver back exactly where the checkpointed one
// was, refusing memory that does not fit the world. The checkpoint file on
// the fault-injecting file system: a missing file is no checkpoint, an
// unreadable one an I/O error, and a power loss at any step of writing one
// leaves the previous checkpoint or the new one, whole.
#include "sim-bridge/checkpoint.h"

#include <gtest/gtest.h>

#include "crypto/hasher.h"
#include "platform/file_io.h"
#include "tests/support/crash_sweep.h"
#include "tests/support/fault_injecting_file_system.h"
#include "world/world_snapshot.h"

namespace swarmproof::bridge {
namespace {

WorldSetup TestSetup(size_t robots = 3) {
  WorldSetup s;
  s.robots = robots;
  s.seed = 11;
  s.tasks = {{"red", {0, 0}}, {"green", {4, 4}}};
  return s;
}

// A driver that has done some of everything: moved, taken, stopped, sampled.
WorldDriver Busy() {
  WorldDriver d = std::move(WorldDriver::Create(TestSetup())).value();
  EXPECT_TRUE(d.SetPose(0, {0.25, 0.25, 0.0}).ok());
  dds::MotionCommand take;
  take.robot = 1;
  take.action = WorldAction::kTake;
  take.colour = "red";
  EXPECT_TRUE(d.ApplyAction(0, take).ok());
  for (int t = 0; t < 30; ++t) {
    if (t % 5 == 0) d.SampleTrajectories();
    d.SetMotion(0, 0.1, 0.3);
    d.SetMotion(1, 0.12, -0.2);
    d.SetMotion(2, 0.05, 0.0);
    if (t == 12) {
      const world::Pose p = d.world().pose(2);
      dds::MotionCommand stop;
      stop.robot = 3;
      stop.action = WorldAction::kStop;
      stop.point = {p.x, p.y};
      EXPECT_TRUE(d.ApplyAction(2, stop).ok());
    }
    d.Step();
  }
  d.SetVisible(1, false);
  return d;
}

Checkpoint Of(const WorldDriver& d) {
  Checkpoint c;
  c.world = world::EncodeWorldSnapshot(d.world());
  c.driver = d.memory();
  c.robots.resize(d.robots());
  c.robots[1].answers = 29;
  c.robots[2].timeouts = 3;
  c.robots[2].comebacks = 2;
  c.tracker.lines_bad = 7;
  c.tracker.forward_errors = 1;
  c.resumed_at_ticks = {10, 20};
  return c;
}

TEST(CheckpointTest, RoundTripsAndRestoresTheDriverExactly) {
  const WorldDriver busy = Busy();
  const std::vector<uint8_t> bytes = EncodeCheckpoint(Of(busy));
  Result<Checkpoint> back = DecodeCheckpoint(bytes);
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_EQ(EncodeCheckpoint(*back), bytes);
  EXPECT_EQ(back->robots[1].answers, 29u);
  EXPECT_EQ(back->robots[2].comebacks, 2u);
  EXPECT_EQ(back->tracker.lines_bad, 7u);
  EXPECT_EQ(back->resumed_at_ticks, (std::vector<uint64_t>{10, 20}));

  WorldDriver fresh = std::move(WorldDriver::Create(TestSetup())).value();
  const Status s = fresh.Restore(back->world, back->driver);
  ASSERT_TRUE(s.ok()) << s.error();
  EXPECT_EQ(world::EncodeWorldSnapshot(fresh.world()), world::EncodeWorldSnapshot(busy.world()));
  ASSERT_EQ(fresh.stops().size(), 1u);
  EXPECT_EQ(fresh.stops()[0].robot, 3u);
  EXPECT_EQ(fresh.stops()[0].tick, 12u);
  EXPECT_EQ(fresh.stopped_count(), 1u);
  EXPECT_EQ(fresh.world().carried(0), "red");
  ASSERT_EQ(fresh.trajectories()[0].size(), 6u);
  EXPECT_EQ(fresh.trajectories()[0][5].t_ms, 2500u);
  EXPECT_EQ(fresh.trajectories()[0][5].x, busy.trajectories()[0][5].x);
  // Robot 2 is hidden: robot 1 next to it does not see it.
  EXPECT_EQ(fresh.memory().visible, (std::vector<uint8_t>{1, 0, 1}));
  // Sampling again at the checkpoint's last sample time adds nothing.
  WorldDriver a = std::move(WorldDriver::Create(TestSetup())).value();
  ASSERT_TRUE(a.Restore(back->world, back->driver).ok());
  a.SampleTrajectories();
  EXPECT_EQ(a.trajectories()[0].size(), 7u) << "tick 30 was not sampled before";
  a.SampleTrajectories();
  EXPECT_EQ(a.trajectories()[0].size(), 7u);

  // Stepping on from the restored driver is stepping on from the original.
  WorldDriver original = Busy();
  for (int t = 0; t < 20; ++t) {
    for (WorldDriver* d : {&original, &fresh}) {
      d->SetMotion(0, -0.1, 1.0);
      d->SetMotion(1, 0.15, 0.0);
      d->Step();
    }
  }
  EXPECT_EQ(world::EncodeWorldSnapshot(fresh.world()), world::EncodeWorldSnapshot(original.world()));
}

TEST(CheckpointTest, EveryTruncationAndBitFlipIsRefused) {
  const std::vector<uint8_t> good = EncodeCheckpoint(Of(Busy()));
  for (size_t n = 0; n < good.size(); ++n) {
    ASSERT_TRUE(DecodeCheckpoint(std::span<const uint8_t>(good.data(), n)).Is(ErrorCode::kCorruption)) << "cut at " << n;
  }
  std::vector<uint8_t> bad = good;
  for (size_t at = 0; at < bad.size(); ++at) {
    for (int bit = 0; bit < 8; ++bit) {
      bad[at] ^= static_cast<uint8_t>(1u << bit);
      ASSERT_TRUE(DecodeCheckpoint(bad).Is(ErrorCode::kCorruption)) << "byte " << at << " bit " << bit;
      bad[at] ^= static_cast<uint8_t>(1u << bit);
    }
  }
  const std::vector<uint8_t> cut(good.begin(), good.end() - 3);
  EXPECT_NE(DecodeCheckpoint(cut).error().find("checksum does not match: truncated or corrupt"), std::string::npos);
  EXPECT_NE(DecodeCheckpoint(std::vector<uint8_t>(40, 'x')).error().find("not a sim-bridge checkpoint"),
            std::string::npos);
}

TEST(CheckpointTest, MemoryThatDoesNotFitTheWorldIsRefusedAndChangesNothing) {
  const WorldDriver busy = Busy();
  const Checkpoint c = Of(busy);
  WorldDriver d = std::move(WorldDriver::Create(TestSetup())).value();
  const std::vector<uint8_t> before = world::EncodeWorldSnapshot(d.world());
  auto refused = [&](DriverMemory m, const std::string& why) {
    const Status s = d.Restore(c.world, std::move(m));
    ASSERT_FALSE(s.ok()) << why;
    EXPECT_NE(s.error().find(why), std::string::npos) << s.error();
  };
  {
    DriverMemory m = c.driver;
    m.trajectories.pop_back();
    refused(m, "robots' trajectories for a 3-robot world");
  }
  {
    DriverMemory m = c.driver;
    m.stops[0].robot = 2;  // robot 2 is not stopped
    refused(m, "stops do not match the world's stopped robots");
  }
  {
    DriverMemory m = c.driver;
    m.stops.push_back(m.stops[0]);
    refused(m, "stops do not match");
  }
  {
    DriverMemory m = c.driver;
    m.stops[0].robot = 9;
    refused(m, "robot 9, which does not exist");
  }
  {
    DriverMemory m = c.driver;
    m.trajectories[1].back().t_ms = 999999;
    refused(m, "trajectory of robot 2 is out of time order");
  }
  {
    DriverMemory m = c.driver;
    m.sampled_at_ms = 999999;
    refused(m, "last sample is after the world's time");
  }
  // A world snapshot of another world: the world's own refusal.
  WorldSetup other = TestSetup(4);
  WorldDriver bigger = std::move(WorldDriver::Create(other)).value();
  EXPECT_NE(bigger.Restore(c.world, c.driver).error().find("robot count is 3, this world's 4"), std::string::npos);
  EXPECT_EQ(world::EncodeWorldSnapshot(d.world()), before);
  EXPECT_TRUE(d.stops().empty());
  EXPECT_TRUE(d.Restore(c.world, c.driver).ok());
}

TEST(CheckpointFileTest, NoneIsNulloptAndUnreadableIsAnIoError) {
  test_support::FaultInjectingFileSystem fs;
  auto none = ReadCheckpointFile(fs, "c.ckpt");
  ASSERT_TRUE(none.ok()) << none.error();
  EXPECT_FALSE(none->has_value());
  ASSERT_TRUE(WriteCheckpointFile(fs, "c.ckpt", Of(Busy())).ok());
  auto back = ReadCheckpointFile(fs, "c.ckpt");
  ASSERT_TRUE(back.ok() && back->has_value());
  EXPECT_EQ(EncodeCheckpoint(**back), EncodeCheckpoint(Of(Busy())));
  fs.FailReadsOf("c.ckpt");
  EXPECT_EQ(ReadCheckpointFile(fs, "c.ckpt").code(), ErrorCode::kIoError);
  const std::vector<uint8_t> whole = EncodeCheckpoint(Of(Busy()));
  ASSERT_TRUE(WriteFileAtomic(fs, "cut.ckpt", std::span<const uint8_t>(whole.data(), whole.size() / 2)).ok());
  auto cut = ReadCheckpointFile(fs, "cut.ckpt");
  EXPECT_EQ(cut.code(), ErrorCode::kCorruption);
  EXPECT_EQ(cut.error(), "checkpoint checksum does not match: truncated or corrupt");
}

TEST(CheckpointFileTest, APowerLossAtAnyStepOfWritingLeavesTheOldOrTheNewCheckpoint) {
  const Checkpoint old_c = Of(Busy());
  Checkpoint new_c = Of(Busy());
  new_c.resumed_at_ticks.push_back(30);
  new_c.robots[0].answers = 31;
  const std::vector<uint8_t> old_bytes = EncodeCheckpoint(old_c), new_bytes = EncodeCheckpoint(new_c);
  auto counts = test_support::SweepCrashes(
      [&](test_support::FaultInjectingFileSystem& fs) {
        ASSERT_TRUE(fs.CreateDir("run").ok());
        ASSERT_TRUE(WriteCheckpointFile(fs, "run/c.ckpt", old_c).ok());
      },
      [&](test_support::FaultInjectingFileSystem& fs) { return WriteCheckpointFile(fs, "run/c.ckpt", new_c); },
      [&](test_support::FaultInjectingFileSystem& fs, const test_support::CrashPoint& at) {
        // What `sim-bridge --resume` reads.
        auto read = ReadCheckpointFile(fs, "run/c.ckpt");
        ASSERT_TRUE(read.ok()) << "refused: " << read.error() << ": " << at.Describe();
        ASSERT_TRUE(read->has_value()) << "no checkpoint at all: " << at.Describe();
        const std::vector<uint8_t> got = EncodeCheckpoint(**read);
        if (at.write_succeeded) {
          EXPECT_EQ(got, new_bytes) << "a checkpoint written OK was lost: " << at.Describe();
        } else {
          EXPECT_TRUE(got == old_bytes || got == new_bytes) << at.Describe();
        }
      });
  EXPECT_EQ(counts.steps, 5u);
}

}  // namespace
}  // namespace swarmproof::bridge
