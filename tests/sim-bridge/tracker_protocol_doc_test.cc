// docs/tracker-protocol.md's examples against the bridge's own parser and
// formatter, read from the document itself so that the two cannot drift: the
// lines of its ```tracker-accepts block parse, those of ```tracker-refuses do
// not, and each line of ```bridge-sends is what FormatCommandLine writes for
// the command the line describes.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "sim-bridge/tracker_line.h"

namespace swarmproof::bridge {
namespace {

// The bridge's default world, which the document names.
const TrackerBounds kDefaultWorld{4, 2.5, 0.035};

// Every fenced block's lines, by the block's info string.
std::map<std::string, std::vector<std::string>> FencedBlocks(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  std::map<std::string, std::vector<std::string>> blocks;
  std::string line, open;
  bool inside = false;
  while (std::getline(in, line)) {
    if (line.rfind("```", 0) == 0) {
      inside = !inside;
      if (inside) open = line.substr(3);
      continue;
    }
    if (inside && !line.empty()) blocks[open].push_back(line);
  }
  EXPECT_FALSE(inside) << path << ": a fenced block is not closed";
  return blocks;
}

class TrackerProtocolDocTest : public ::testing::Test {
 protected:
  std::map<std::string, std::vector<std::string>> blocks_ =
      FencedBlocks(std::string(SWARMPROOF_SOURCE_DIR) + "/docs/tracker-protocol.md");
};

TEST_F(TrackerProtocolDocTest, AcceptedExamplesParse) {
  const auto& lines = blocks_["tracker-accepts"];
  ASSERT_GE(lines.size(), 3u);
  size_t unversioned = 0;
  for (const std::string& line : lines) {
    auto pose = ParseTrackerLine(line, kDefaultWorld);
    ASSERT_TRUE(pose.ok()) << line << ": " << pose.error();
    if (!pose->versioned) ++unversioned;
    // The document's values, not some other reading of them.
    const auto j = nlohmann::json::parse(line);
    EXPECT_EQ(pose->robot, j["robot"].get<uint32_t>()) << line;
    EXPECT_DOUBLE_EQ(pose->x, j["x"].get<double>()) << line;
    EXPECT_DOUBLE_EQ(pose->t_ms, j["t"].get<double>()) << line;
  }
  // The document shows the legacy line on purpose.
  EXPECT_EQ(unversioned, 1u);
}

TEST_F(TrackerProtocolDocTest, RefusedExamplesAreRefused) {
  const auto& lines = blocks_["tracker-refuses"];
  ASSERT_GE(lines.size(), 5u);
  for (const std::string& line : lines) {
    auto pose = ParseTrackerLine(line, kDefaultWorld);
    ASSERT_FALSE(pose.ok()) << line << " was accepted";
    EXPECT_FALSE(pose.error().empty()) << line;
  }
}

TEST_F(TrackerProtocolDocTest, CommandExamplesAreWhatTheBridgeWrites) {
  const auto& lines = blocks_["bridge-sends"];
  ASSERT_GE(lines.size(), 2u);
  const std::map<std::string, WorldAction> actions = {{"none", WorldAction::kNone},
                                                      {"take", WorldAction::kTake},
                                                      {"release", WorldAction::kRelease},
                                                      {"drop", WorldAction::kDrop},
                                                      {"stop", WorldAction::kStop}};
  for (const std::string& line : lines) {
    const auto j = nlohmann::json::parse(line);
    EXPECT_EQ(j["version"], kTrackerProtocolVersion) << line;
    dds::MotionCommand c;
    c.robot = j["robot"].get<RobotId>();
    c.tick = j["tick"].get<uint64_t>();
    c.v = j["v"].get<double>();
    c.omega = j["omega"].get<double>();
    c.action = actions.at(j["action"].get<std::string>());
    c.colour = j["colour"].get<std::string>();
    c.point = {j["x"].get<double>(), j["y"].get<double>()};
    EXPECT_EQ(FormatCommandLine(c), line + "\n");
  }
}

}  // namespace
}  // namespace swarmproof::bridge
