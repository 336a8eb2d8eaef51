#include "view/view_record.h"

#include <gtest/gtest.h>

#include <cmath>

namespace swarmproof::view {
namespace {

// A small made-up run: three robots walking, exchanging proofs, finishing.
struct MadeUpRun {
  std::vector<std::variant<RobotSample, WorldSample>> samples;
};

MadeUpRun MakeRun() {
  MadeUpRun run;
  uint64_t totals[4] = {0, 0, 0, 0};
  std::vector<StatusExchange> listed[4];
  for (uint64_t t = 0; t <= 20000; t += 100) {
    run.samples.push_back(WorldSample{t / 100, t, 3, 0, false});
    for (RobotNumber r = 1; r <= 3; ++r) {
      RobotSample s;
      s.robot = r;
      s.time_ms = t;
      // Slow walks: a few millimetres and a few hundredths of a radian a status.
      s.x = 0.5 + 0.1 * std::cos(0.0001 * static_cast<double>(t) * r);
      s.y = 0.5 + 0.1 * std::sin(0.0001 * static_cast<double>(t));
      s.theta = 0.0001 * static_cast<double>(t);
      s.size = 5;
      s.index = std::min<uint64_t>(5, t / (3000 + 500 * r));
      s.state = 1;
      s.hash_bytes = 32;
      s.messages_received = t / 10 * r;
      s.performed = r == 1 ? s.index : 0;
      s.accepted = r == 1 ? 0 : s.index;
      if (r != 1 && t % (3000 + 500 * r) == 0 && t > 0 && s.index <= 5) {
        ++totals[r];
        listed[r].push_back({1, s.index - 1, t, true});
        if (listed[r].size() > 16) listed[r].erase(listed[r].begin());
      }
      s.exchanges_total = totals[r];
      s.exchanges = listed[r];
      if (r == 1 && s.index == 5) s.finished_ms = 5 * 3500;
      run.samples.push_back(s);
    }
  }
  return run;
}

TEST(ViewRecordTest, AReplayToTheEndReachesTheLiveState) {
  const MadeUpRun run = MakeRun();
  ArenaInfo arena;
  arena.tasks = {{0, 1, "green"}};
  arena.labels = {"green: carry"};
  ViewModel live{arena};
  Recorder recorder{arena};
  for (const auto& s : run.samples) {
    std::visit([&](const auto& x) { live.Apply(x); recorder.Add(x); }, s);
  }
  const nlohmann::json record = recorder.ToJson();
  // Compact: far fewer robot rows than statuses, every exchange kept, no label.
  EXPECT_LT(recorder.robot_rows(), run.samples.size() / 2);
  EXPECT_EQ(record["exchanges"].size(), 9u);  // robot 2: 5, robot 3: 4
  EXPECT_EQ(record.dump().find("green"), std::string::npos);
  // Through text, as run.json is.
  auto timeline = ReadTimeline(nlohmann::json::parse(record.dump()));
  ASSERT_TRUE(timeline.ok()) << timeline.error();
  ViewModel replay{timeline->arena};
  FoldTimeline(*timeline, timeline->end_ms(), &replay);
  EXPECT_EQ(replay.Summary(), live.Summary());
  EXPECT_EQ(replay.now_ms(), live.now_ms());
  // Halfway, only what happened by then.
  ViewModel half{timeline->arena};
  FoldTimeline(*timeline, 10000, &half);
  EXPECT_EQ(half.now_ms(), 10000u);
  EXPECT_LT(half.counters().proofs_accepted, live.counters().proofs_accepted);
}

TEST(ViewRecordTest, RefusesMalformedRecordsNamingThePart) {
  EXPECT_FALSE(ReadTimeline(nlohmann::json()).ok());
  Recorder r{ArenaInfo{}};
  nlohmann::json good = r.ToJson();
  EXPECT_TRUE(ReadTimeline(good).ok());
  auto bad = good;
  bad["format"] = "something-else/9";
  EXPECT_FALSE(ReadTimeline(bad).ok());
  bad = good;
  bad["robots"] = {{1, 2, 3}};
  auto e = ReadTimeline(bad);
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.error().find("robots"), std::string::npos);
  bad = good;
  bad["exchanges"] = {{1, 2, 3, 4, 7}};
  EXPECT_FALSE(ReadTimeline(bad).ok());
  bad = good;
  bad["world"] = {{-1, 0, 0, 0, 0}};
  EXPECT_FALSE(ReadTimeline(bad).ok());
  bad = good;
  bad["arena"]["cells"] = 0;
  EXPECT_FALSE(ReadTimeline(bad).ok());
  bad = good;
  bad.erase("arena");
  EXPECT_FALSE(ReadTimeline(bad).ok());
}

}  // namespace
}  // namespace swarmproof::view
