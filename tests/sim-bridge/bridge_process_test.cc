// The real sim-bridge binary over real DDS on loopback, with the test
// process playing the robots (no swarmd): lockstep ticks, a robot that stops
// answering and comes back, sequential lockstep, real time, clean stops on
// signals, the record file, and tracker mode fed over UDP. Each test has its
// own DDS domain id (tests/support/test_domain.h) so that ctest can run them in parallel; every
// wait is bounded.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "bridge_test_util.h"
#include "sim-bridge/udp.h"
#include "tests/support/test_domain.h"

namespace swarmproof::bridge::testing {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;

constexpr milliseconds kMatchTimeout(20000);

template <typename Pred>
bool Until(Pred pred, milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  while (Clock::now() < deadline) {
    if (pred()) return true;
    std::this_thread::sleep_for(milliseconds(2));
  }
  return pred();
}

double Ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

void ExpectTrajectories(const json& record, size_t robots, size_t points_each) {
  ASSERT_TRUE(record["trajectories"].is_array());
  ASSERT_EQ(record["trajectories"].size(), robots);
  for (size_t i = 0; i < robots; ++i) {
    const json& t = record["trajectories"][i];
    EXPECT_EQ(t["robot"], i + 1);
    ASSERT_TRUE(t["points"].is_array());
    if (points_each > 0) {
      EXPECT_EQ(t["points"].size(), points_each);
    }
    for (const json& p : t["points"]) {
      ASSERT_TRUE(p.is_array() && p.size() == 3) << p.dump();
      EXPECT_TRUE(p[0].is_number_unsigned() && p[1].is_number() && p[2].is_number()) << p.dump();
    }
  }
}

TEST(SimBridgeProcessTest, LockstepAdvancesAndASilentRobotStallsItOnlyOnce) {
  constexpr uint32_t kDomain = TestDomain(1);
  constexpr int kTimeoutMs = 500;
  TempDir dir("lockstep");
  RobotPlayers players(kDomain, 2);
  BridgeProcess bridge({"--domain", std::to_string(kDomain), "--robots", "2", "--seed", "3", "--colours", "red",
                        "--max-ticks", "300", "--answer-timeout-ms", std::to_string(kTimeoutMs), "--wait-robots-ms",
                        "20000", "--record", dir / "record.json", "--record-every", "5"},
                       dir / "bridge.log");
  ASSERT_TRUE(players.WaitMatched(kMatchTimeout)) << bridge.Log();

  // Robot 1 always answers, driving forward in a wide circle; robot 2
  // answers ticks [0, 100), is silent for [100, 200), then answers again.
  std::map<uint64_t, Clock::time_point> arrived1;
  std::map<uint64_t, dds::PerceptionReport> seen2;
  std::vector<dds::WorldStatusReport> statuses;
  const auto deadline = Clock::now() + 60s;
  while (bridge.Running() && Clock::now() < deadline) {
    for (const dds::PerceptionReport& p : players.Take(1)) {
      EXPECT_EQ(p.robot, 1u);
      EXPECT_EQ(p.time_ms, p.tick * 100);
      EXPECT_TRUE(arrived1.emplace(p.tick, Clock::now()).second) << "Perception(" << p.tick << ") twice";
      players.Answer(RobotPlayers::Forward(1, p.tick));
      if (p.tick == 5) {
        // Forged: robot 2's id in robot 1's partition. Refused, counted.
        players.AnswerIn(1, RobotPlayers::Forward(2, p.tick));
      }
    }
    for (dds::PerceptionReport& p : players.Take(2)) {
      EXPECT_EQ(p.robot, 2u);
      if (p.tick < 100 || p.tick >= 200) players.Answer(RobotPlayers::Forward(2, p.tick, 0.1, -0.5));
      seen2.emplace(p.tick, std::move(p));
    }
    for (const auto& s : players.TakeStatus()) statuses.push_back(s);
    std::this_thread::sleep_for(200us);
  }
  ASSERT_EQ(bridge.WaitExit(10s), 0) << bridge.Log();
  for (const auto& s : players.TakeStatus()) statuses.push_back(s);

  // Every tick exactly once, to both robots (the silent one too).
  ASSERT_EQ(arrived1.size(), 300u);
  EXPECT_EQ(arrived1.begin()->first, 0u);
  EXPECT_EQ(arrived1.rbegin()->first, 299u);
  ASSERT_EQ(seen2.size(), 300u);
  // Robot 2's silence costs one answer timeout, at tick 100, and no more.
  const double stall = Ms(arrived1[101] - arrived1[100]);
  EXPECT_GE(stall, kTimeoutMs - 50) << "the bridge waited for robot 2 at tick 100";
  EXPECT_LE(stall, kTimeoutMs + 2000);
  const double silent_stretch = Ms(arrived1[199] - arrived1[101]);
  EXPECT_LT(silent_stretch, 5000) << "98 ticks without robot 2 must not wait for it (would be 49 s)";
  // Without answers robot 2 stands still; once back, it moves again.
  EXPECT_EQ(seen2[101].sense.perception.pose, seen2[199].sense.perception.pose);
  EXPECT_NE(seen2[210].sense.perception.pose, seen2[299].sense.perception.pose);
  EXPECT_NE(seen2[0].sense.perception.pose, seen2[99].sense.perception.pose);

  // WorldStatus: every 10 ticks; one robot answering during the silence;
  // the end.
  ASSERT_FALSE(statuses.empty());
  bool one_answering = false;
  uint64_t last_tick = 0;
  for (const auto& s : statuses) {
    EXPECT_EQ(s.robots, 2u);
    if (s.tick > 110 && s.tick < 200 && s.robots_answering == 1) one_answering = true;
    last_tick = std::max(last_tick, s.tick);
  }
  EXPECT_TRUE(one_answering);
  EXPECT_EQ(last_tick, 300u);

  const json record = ReadRecord(dir / "record.json");
  EXPECT_EQ(record["format"], "swarmproof-sim-bridge-record/1");
  EXPECT_EQ(record["mode"], "lockstep");
  EXPECT_EQ(record["ticks"], 300);
  EXPECT_EQ(record["time_ms"], 30000);
  EXPECT_EQ(record["stopped_by"], "max_ticks");
  EXPECT_EQ(record["time_cap_reached"], false);
  EXPECT_EQ(record["seed"], 3);
  ASSERT_EQ(record["tasks"].size(), 1u);
  EXPECT_EQ(record["tasks"][0]["colour"], "red");
  const json& r1 = record["robots"][0];
  const json& r2 = record["robots"][1];
  EXPECT_EQ(r1["answers"], 300);
  EXPECT_EQ(r1["timeouts"], 0);
  EXPECT_EQ(r1["refused"], 1) << "the forged command";
  EXPECT_EQ(r2["timeouts"], 1);
  EXPECT_EQ(r2["comebacks"], 1);
  EXPECT_GE(r2["answers"].get<int>(), 199);
  // Samples at ticks 0, 5, ..., 295 and the end (300).
  ExpectTrajectories(record, 2, 61);
  EXPECT_EQ(record["trajectories"][0]["points"][60][0], 30000);
  EXPECT_EQ(record["trajectories"][0]["points"][1][0], 500);
  const std::string log = bridge.Log();
  EXPECT_NE(log.find("robot 2 stopped answering at tick 100"), std::string::npos) << log;
  EXPECT_NE(log.find("robot 2 answers again"), std::string::npos) << log;
}

TEST(SimBridgeProcessTest, SequentialLockstepSensesRobotTwoAfterRobotOnesAnswer) {
  constexpr uint32_t kDomain = TestDomain(2);
  TempDir dir("sequential");
  RobotPlayers players(kDomain, 2);
  BridgeProcess bridge({"--domain", std::to_string(kDomain), "--robots", "2", "--sequential", "--max-ticks", "40",
                        "--wait-robots-ms", "20000", "--record", dir / "record.json"},
                       dir / "bridge.log");
  ASSERT_TRUE(players.WaitMatched(kMatchTimeout)) << bridge.Log();
  // Robot 1 takes 15 ms to answer: in parallel mode robot 2's Perception(t)
  // would arrive meanwhile; in sequential mode only after the answer.
  std::set<uint64_t> answered1;
  std::map<uint64_t, Clock::time_point> pending1;
  size_t seen2 = 0;
  const auto deadline = Clock::now() + 60s;
  while (bridge.Running() && Clock::now() < deadline) {
    for (const auto& p : players.Take(1)) pending1.emplace(p.tick, Clock::now());
    for (auto it = pending1.begin(); it != pending1.end();) {
      if (Clock::now() - it->second < 15ms) {
        ++it;
        continue;
      }
      players.Answer(RobotPlayers::Forward(1, it->first));
      answered1.insert(it->first);
      it = pending1.erase(it);
    }
    for (const auto& p : players.Take(2)) {
      ++seen2;
      EXPECT_EQ(answered1.count(p.tick), 1u) << "robot 2 sensed tick " << p.tick << " before robot 1 answered it";
      players.Answer(RobotPlayers::Forward(2, p.tick));
    }
    std::this_thread::sleep_for(200us);
  }
  ASSERT_EQ(bridge.WaitExit(10s), 0) << bridge.Log();
  EXPECT_EQ(seen2, 40u);
  const json record = ReadRecord(dir / "record.json");
  EXPECT_EQ(record["sequential"], true);
  EXPECT_EQ(record["ticks"], 40);
  EXPECT_EQ(record["robots"][0]["answers"], 40);
  EXPECT_EQ(record["robots"][1]["answers"], 40);
}

// The radio (--radio-range): the beacon each robot puts in its command for
// tick t reaches, in the Perceptions of tick t + 1, exactly the other robots
// within range of it, unopened (each opens it with its own keyring), and
// never a beacon the commanding robot did not sign: one claiming another
// robot, one another robot signed, one altered after signing, one unsigned.
// A query reaches only the robot it asks, if in range; one naming another
// sender than the commanding robot reaches nobody.
TEST(SimBridgeProcessTest, TheRadioRelaysSignedBeaconsToTheRobotsInRangeOnly) {
  constexpr uint32_t kDomain = TestDomain(6);
  constexpr double kRange = 1.2;
  constexpr uint64_t kTicks = 30;
  constexpr size_t kRobots = 3;
  TempDir dir("radio");
  RobotPlayers players(kDomain, kRobots);
  BridgeProcess bridge({"--domain", std::to_string(kDomain), "--robots", std::to_string(kRobots), "--seed", "4",
                        "--max-ticks", std::to_string(kTicks), "--radio-range", "1.2", "--wait-robots-ms", "20000",
                        // Every tick must be answered for the sets below: on
                        // a loaded machine the default 2 s marked a robot
                        // silent (and its beacons of that tick unrelayed).
                        "--answer-timeout-ms", "60000", "--record", dir / "record.json"},
                       dir / "bridge.log");
  ASSERT_TRUE(players.WaitMatched(kMatchTimeout)) << bridge.Log();
  const std::set<uint64_t> forged = {5, 6, 7, 8};  // robot 1's ticks without an honest beacon
  std::map<RobotId, world::Pose> at;                // robots stand still: where each is throughout
  // heard[receiver][sender]: the beacon indexes (= the tick they answered).
  std::map<RobotId, std::map<RobotId, std::set<uint64_t>>> heard;
  std::map<RobotId, size_t> queries_heard;  // by receiver: robot 1's queries to robot 2
  size_t opened = 0;
  const auto deadline = Clock::now() + 60s;
  while (bridge.Running() && Clock::now() < deadline) {
    for (RobotId r = 1; r <= kRobots; ++r) {
      for (RobotPlayers::Heard& h : players.TakeHeard(r)) {
        const uint64_t t = h.perception.tick;
        at[r] = h.perception.sense.perception.pose;
        for (const dds::SealedQuery& q : h.radio.queries) {
          auto o = players.OpenQuery(r, q);
          ASSERT_TRUE(o.ok()) << "robot " << r << " was passed a query it cannot open: " << o.error();
          EXPECT_EQ(o->sender.id, 1u);
          EXPECT_EQ(o->message.start, 10u);
          ++queries_heard[r];
          ++opened;
        }
        for (const dds::SealedBeacon& b : h.radio.beacons) {
          auto o = players.OpenBeacon(r, b);
          ASSERT_TRUE(o.ok()) << "robot " << r << " was passed a beacon that does not open: " << o.error();
          ++opened;
          EXPECT_NE(o->sender.id, r) << "its own beacon came back";
          EXPECT_EQ(b.message.index + 1, t) << "a beacon of tick " << b.message.index << " heard at tick " << t;
          heard[r][o->sender.id].insert(b.message.index);
        }
        Beacon mine;
        mine.from = r;
        mine.root = Digest(std::vector<uint8_t>(32, 7));
        mine.index = t;
        mine.position = {at[r].x, at[r].y};
        dds::SealedBeacon beacon = players.SealBeaconAs(r, mine);
        if (r == 1 && t == 5) {
          mine.from = 2;  // robot 1 claiming to be robot 2
          beacon = players.SealBeaconAs(1, mine);
        } else if (r == 1 && t == 6) {
          mine.from = 2;  // robot 2's own, genuine, carried by robot 1
          beacon = players.SealBeaconAs(2, mine);
        } else if (r == 1 && t == 7) {
          beacon.message.index += 100;  // altered after signing
        } else if (r == 1 && t == 8) {
          beacon.seal.tag.clear();  // unsigned
        }
        dds::Radio radio;
        radio.beacons.push_back(beacon);
        if (r == 1 && t == 10) {
          ProofQuery q;
          q.from = 1;
          q.to = 2;
          q.root = mine.root;
          q.start = 10;
          q.count = 1;
          radio.queries.push_back(players.SealQueryAs(1, q));  // to robot 2 alone
          q.from = 3;  // claiming robot 3
          radio.queries.push_back(players.SealQueryAs(1, q));
        }
        players.AnswerWithRadio(RobotPlayers::Forward(r, t, 0, 0), radio);
      }
    }
    std::this_thread::sleep_for(200us);
  }
  ASSERT_EQ(bridge.WaitExit(10s), 0) << bridge.Log();
  ASSERT_EQ(at.size(), kRobots);

  size_t in_range = 0, out_of_range = 0;
  for (RobotId r = 1; r <= kRobots; ++r) {
    for (RobotId s = 1; s <= kRobots; ++s) {
      if (s == r) continue;
      std::set<uint64_t> expected;
      const double d = std::hypot(at[r].x - at[s].x, at[r].y - at[s].y);
      if (d <= kRange) {
        ++in_range;
        // Answers to ticks 0..kTicks-2 reach the next tick; the last has none.
        for (uint64_t t = 0; t + 1 < kTicks; ++t) {
          if (s != 1 || !forged.contains(t)) expected.insert(t);
        }
      } else {
        ++out_of_range;
      }
      EXPECT_EQ(heard[r][s], expected) << "robot " << r << " hearing robot " << s << " at " << d << " m";
    }
  }
  const bool two_hears_one = std::hypot(at[1].x - at[2].x, at[1].y - at[2].y) <= kRange;
  EXPECT_EQ(queries_heard[2], two_hears_one ? 1u : 0u);
  EXPECT_EQ(queries_heard[3], 0u) << "a query to robot 2 reached robot 3";
  // Seed 4 places some pairs within 1.2 m and some beyond: both are tested.
  EXPECT_GT(in_range, 0u);
  EXPECT_GT(out_of_range, 0u);
  const json record = ReadRecord(dir / "record.json");
  ASSERT_TRUE(record["radio"].is_object()) << record.dump();
  EXPECT_EQ(record["radio"]["range_m"], kRange);
  EXPECT_EQ(record["radio"]["taken"], kRobots * kTicks - forged.size() + 1);
  EXPECT_EQ(record["radio"]["refused"], forged.size() + 1);
  EXPECT_EQ(record["radio"]["delivered"], opened);
  EXPECT_EQ(record["radio"]["overflowed"], 0);
  EXPECT_NE(bridge.Log().find("command carried a message not relayed"), std::string::npos) << bridge.Log();
}

TEST(SimBridgeProcessTest, StopsAtOnceOnSigtermWhileWaitingAndWritesTheRecord) {
  constexpr uint32_t kDomain = TestDomain(3);
  TempDir dir("sigterm");
  RobotPlayers players(kDomain, 1);
  BridgeProcess bridge({"--domain", std::to_string(kDomain), "--robots", "1", "--answer-timeout-ms", "60000",
                        "--wait-robots-ms", "20000", "--record", dir / "record.json"},
                       dir / "bridge.log");
  ASSERT_TRUE(players.WaitMatched(kMatchTimeout)) << bridge.Log();
  // The robot never answers: the bridge waits (up to a minute) in tick 0.
  ASSERT_TRUE(Until([&] { return !players.Take(1).empty(); }, 10s)) << bridge.Log();
  const auto signalled = Clock::now();
  bridge.Signal(SIGTERM);
  ASSERT_EQ(bridge.WaitExit(5s), 0) << bridge.Log();
  EXPECT_LT(Ms(Clock::now() - signalled), 1500) << "the wait looks at the stop flag every 100 ms";
  const json record = ReadRecord(dir / "record.json");
  EXPECT_EQ(record["stopped_by"], "signal");
  EXPECT_EQ(record["ticks"], 0);
  ExpectTrajectories(record, 1, 1);
}

TEST(SimBridgeProcessTest, RealTimeTicksOnTheClockWithTheLatestCommand) {
  constexpr uint32_t kDomain = TestDomain(4);
  TempDir dir("realtime");
  RobotPlayers players(kDomain, 1);
  // x10: a tick every 10 ms. The robot answers ticks [0, 20) only; 300 ms
  // later (30 ticks) it counts as not answering and stands still.
  BridgeProcess bridge({"--domain", std::to_string(kDomain), "--robots", "1", "--speed", "10", "--answer-timeout-ms",
                        "300", "--wait-robots-ms", "20000", "--record", dir / "record.json", "--record-every", "1"},
                       dir / "bridge.log");
  ASSERT_TRUE(players.WaitMatched(kMatchTimeout)) << bridge.Log();
  // Real time: the readers keep the last 8 Perceptions, so a test loop that
  // is descheduled (parallel tests on 2 cores) may miss some: look at the
  // first tick seen from a given one on.
  std::map<uint64_t, dds::PerceptionReport> seen;
  std::map<uint64_t, Clock::time_point> arrived;
  int answers = 0;
  const auto deadline = Clock::now() + 30s;
  while (Clock::now() < deadline && (seen.empty() || seen.rbegin()->first < 120)) {
    for (auto& p : players.Take(1)) {
      if (p.tick < 20) {
        players.Answer(RobotPlayers::Forward(1, p.tick, 0.1, 0.5));
        ++answers;
      }
      arrived.emplace(p.tick, Clock::now());
      seen.emplace(p.tick, std::move(p));
    }
    std::this_thread::sleep_for(200us);
  }
  bridge.Signal(SIGINT);
  ASSERT_EQ(bridge.WaitExit(5s), 0) << bridge.Log();
  ASSERT_FALSE(seen.empty()) << bridge.Log();
  ASSERT_GE(seen.rbegin()->first, 120u) << bridge.Log();
  ASSERT_LT(seen.begin()->first, 10u) << bridge.Log();
  auto pose_from = [&](uint64_t tick) { return seen.lower_bound(tick)->second.sense.perception.pose; };
  // The clock, not the robot, sets the pace: 10 ms a tick.
  const auto first = arrived.begin();
  const auto last = arrived.lower_bound(120);
  const double per_tick = Ms(last->second - first->second) / static_cast<double>(last->first - first->first);
  EXPECT_GE(per_tick, 8.0);
  EXPECT_LE(per_tick, 50.0);
  EXPECT_GT(answers, 0);
  EXPECT_NE(pose_from(0), pose_from(25)) << "it moved while answering";
  EXPECT_NE(pose_from(20), pose_from(40)) << "the latest command holds until the answer timeout";
  EXPECT_EQ(pose_from(80), pose_from(120)) << "silent: it stands still";
  const json record = ReadRecord(dir / "record.json");
  EXPECT_EQ(record["mode"], "realtime");
  EXPECT_EQ(record["speed"], 10.0);
  EXPECT_EQ(record["stopped_by"], "signal");
  EXPECT_GE(record["ticks"].get<int>(), 120);
  EXPECT_EQ(record["robots"][0]["answers"], answers);
  EXPECT_EQ(record["robots"][0]["timeouts"], 1);
  ExpectTrajectories(record, 1, 0);
}

// Fixed UDP ports below 7400: every port from 7400 up belongs to some DDS
// domain (7400 + 250 x domain + ...), and an ephemeral port picked by the
// kernel can receive the RTPS discovery of a parallel test.
constexpr uint16_t kTrackerPort = 6915;
constexpr uint16_t kCommandPort = 6965;

std::string PoseLine(int robot, double x, double y, double theta, int t) {
  return json{{"robot", robot}, {"x", x}, {"y", y}, {"theta", theta}, {"t", t}}.dump();
}

TEST(SimBridgeProcessTest, TrackerModeUsesUdpPosesCountsGarbageAndForwardsCommands) {
  constexpr uint32_t kDomain = TestDomain(5);
  TempDir dir("tracker");
  RobotPlayers players(kDomain, 3);
  auto commands_in = Must(UdpSocket::Bind({"127.0.0.1", kCommandPort}));
  const uint16_t command_port = kCommandPort;
  const uint16_t tracker_port = kTrackerPort;
  BridgeProcess bridge({"--tracker", "--domain", std::to_string(kDomain), "--robots", "3", "--tasks", "red@0,0",
                        "--tracker-listen", "127.0.0.1:" + std::to_string(tracker_port), "--command-to",
                        "127.0.0.1:" + std::to_string(command_port), "--speed", "4", "--answer-timeout-ms", "3000",
                        "--wait-robots-ms", "20000", "--record", dir / "record.json", "--record-every", "4"},
                       dir / "bridge.log");
  ASSERT_TRUE(players.WaitMatched(kMatchTimeout)) << bridge.Log();
  auto tracker = Must(UdpSocket::SendingTo({"127.0.0.1", tracker_port}));

  // 15 bad lines, one datagram each...
  const std::vector<std::string> garbage = {
      "not json",
      "{}",
      R"({"robot": 1, "x": 0.3, "y": 0.4, "theta": 1.57})",
      R"({"robot": 7, "x": 0.3, "y": 0.4, "theta": 1.57, "t": 1})",
      R"({"robot": 1, "x": 0.01, "y": 0.4, "theta": 1.57, "t": 1})",
      R"({"robot": "1", "x": 0.3, "y": 0.4, "theta": 1.57, "t": 1})",
      R"({"robot": 1.5, "x": 0.3, "y": 0.4, "theta": 1.57, "t": 1})",
      "[1, 2, 3]",
      R"({"robot": 1, "x": 1e999, "y": 0.4, "theta": 1.57, "t": 1})",
      R"({"robot": 1, "x": NaN, "y": 0.4, "theta": 1.57, "t": 1})",
      R"({"robot": 1, "x": 0.3, "y": 0.4, "theta": 1.57, "t": 1, "pad": ")" + std::string(2000, 'p') + "\"}",
      "\xff\xfe\xfd",
      R"({"robot": -1, "x": 0.3, "y": 0.4, "theta": 1.57, "t": 1})",
      R"({"robot": 0, "x": 0.3, "y": 0.4, "theta": 1.57, "t": 1})",
      R"({"robot": 1, "x": 0.3, "y": 0.4, "theta": 1.57, "t": -5})",
  };
  for (const std::string& line : garbage) ASSERT_TRUE(tracker.Send(line + "\n").ok());
  // ... and one datagram of three lines: two good poses around a bad one.
  ASSERT_TRUE(tracker
                  .Send(PoseLine(1, 0.25, 0.25, 1.57, 1000) + "\n{\"robot\":\n" + PoseLine(2, 1.0, 2.0, 0.0, 1000) +
                        "\n")
                  .ok());
  // Reordered on the way: older than the pose held, so ignored.
  std::this_thread::sleep_for(100ms);
  ASSERT_TRUE(tracker.Send(PoseLine(1, 2.0, 2.0, 0.0, 500)).ok());

  std::optional<dds::PerceptionReport> latest1, latest2;
  size_t seen3 = 0;
  auto poll = [&] {
    for (auto& p : players.Take(1)) {
      // Robot 1 answers everything (standing still) so it never times out.
      players.Answer(RobotPlayers::Forward(1, p.tick, 0, 0));
      latest1 = std::move(p);
    }
    for (auto& p : players.Take(2)) latest2 = std::move(p);
    seen3 += players.Take(3).size();
  };
  auto answer1 = [&](WorldAction action, const std::string& colour) {
    dds::MotionCommand c = RobotPlayers::Forward(1, latest1->tick, 0.05, 0.0);
    c.action = action;
    c.colour = colour;
    players.Answer(c);
    return c;
  };
  // Robot 1's first Perception is where the tracker put it, with red in view.
  ASSERT_TRUE(Until([&] { poll(); return latest1.has_value(); }, 10s)) << bridge.Log();
  EXPECT_EQ(latest1->sense.perception.pose, (world::Pose{0.25, 0.25, 1.57}));
  ASSERT_FALSE(latest1->sense.perception.tasks.empty());
  EXPECT_EQ(latest1->sense.perception.tasks[0].colour, "red");
  EXPECT_FALSE(latest1->sense.carrying);
  ASSERT_TRUE(Until([&] { poll(); return latest2.has_value(); }, 5s));
  EXPECT_EQ(latest2->sense.perception.pose, (world::Pose{1.0, 2.0, 0.0}));

  // Take red: the world applies it, and the command goes out over UDP.
  const dds::MotionCommand take = answer1(WorldAction::kTake, "red");
  std::optional<json> forwarded;
  ASSERT_TRUE(Until(
      [&] {
        bool truncated = false;
        while (auto got = Must(commands_in.Receive(65536, &truncated))) {
          json j = json::parse(*got, nullptr, false);
          EXPECT_FALSE(j.is_discarded()) << *got;
          EXPECT_EQ(got->back(), '\n');
          if (!j.is_discarded() && j["robot"] == 1 && j["action"] == "take") forwarded = j;
        }
        return forwarded.has_value();
      },
      5s));
  EXPECT_EQ((*forwarded)["tick"], take.tick);
  EXPECT_EQ((*forwarded)["colour"], "red");
  EXPECT_EQ((*forwarded)["v"], 0.05);
  EXPECT_EQ((*forwarded)["omega"], 0.0);
  ASSERT_TRUE(Until([&] { poll(); return latest1->sense.carrying == std::optional<std::string>("red"); }, 5s));
  EXPECT_EQ(latest1->sense.perception.pose, (world::Pose{0.25, 0.25, 1.57})) << "the stale pose was ignored";

  // To the target, per the tracker, and release there.
  ASSERT_TRUE(tracker.Send(PoseLine(1, 1.25, 1.25, 0.0, 2000) + "\n").ok());
  ASSERT_TRUE(Until([&] { poll(); return latest1->sense.perception.pose == world::Pose{1.25, 1.25, 0.0}; }, 5s));
  EXPECT_TRUE(latest1->sense.perception.in_target);
  answer1(WorldAction::kRelease, "");
  ASSERT_TRUE(Until([&] { poll(); return !latest1->sense.carrying; }, 5s));
  poll();
  EXPECT_EQ(seen3, 0u) << "robot 3 has no pose from the tracker, so no Perception";

  bridge.Signal(SIGTERM);
  ASSERT_EQ(bridge.WaitExit(5s), 0) << bridge.Log();
  const json record = ReadRecord(dir / "record.json");
  EXPECT_EQ(record["mode"], "tracker");
  EXPECT_EQ(record["tracker_lines_bad"], 16) << bridge.Log();
  EXPECT_EQ(record["tracker_lines_ok"], 4);
  EXPECT_EQ(record["tracker_lines_stale"], 1);
  EXPECT_GE(record["commands_forwarded"].get<int>(), 2);
  ASSERT_EQ(record["takes"].size(), 1u);
  ASSERT_EQ(record["deliveries"].size(), 1u);
  EXPECT_EQ(record["deliveries"][0]["robot"], 1);
  EXPECT_EQ(record["deliveries"][0]["colour"], "red");
  EXPECT_FALSE(record["tasks"][0]["delivered_tick"].is_null());
  ExpectTrajectories(record, 3, 0);
  const json& last = record["trajectories"][0]["points"].back();
  EXPECT_EQ(last[1], 1.25);
  EXPECT_EQ(last[2], 1.25);
  EXPECT_NE(bridge.Log().find("tracker line refused"), std::string::npos);
}

}  // namespace
}  // namespace swarmproof::bridge::testing
