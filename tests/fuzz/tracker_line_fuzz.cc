// libFuzzer target: the motion tracker's pose lines (sim-bridge/tracker_line.h),
// the one place where bytes from the network reach the sim-bridge outside
// DDS, and the command lines it sends back. The input is parsed as one line,
// with and without bounds, and as a datagram split into lines; its first
// bytes also make a command for FormatCommandLine. Invariants: nothing
// crashes or throws; every refusal is one line; a pose only with finite
// values, robot >= 1 and t >= 0, and with bounds a known robot clear of the
// walls; no split line is empty or holds a newline; a command line is one
// line that starts with the command's robot and tick, in the documented
// key order. (No JSON parser here: the harness should not double the fuzz
// build's longest compile.)
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "fuzz_check.h"
#include "sim-bridge/tracker_line.h"

namespace swarmproof::fuzz {
namespace {

using bridge::TrackerBounds;
using bridge::TrackerPose;

void CheckPose(std::string_view line, const TrackerBounds* bounds) {
  Result<TrackerPose> pose = bounds ? bridge::ParseTrackerLine(line, *bounds) : bridge::ParseTrackerLine(line);
  if (!pose.ok()) return CheckRefusal(pose.error());
  FUZZ_CHECK(std::isfinite(pose->x) && std::isfinite(pose->y) && std::isfinite(pose->theta) &&
                 std::isfinite(pose->t_ms) && pose->t_ms >= 0 && pose->robot >= 1,
             "a pose with a bad value");
  if (!bounds) return;
  FUZZ_CHECK(pose->robot <= bounds->robots && pose->x >= bounds->radius_m &&
                 pose->x <= bounds->side_m - bounds->radius_m && pose->y >= bounds->radius_m &&
                 pose->y <= bounds->side_m - bounds->radius_m,
             "a pose outside the bounds");
}

void CheckCommandLine(std::string_view input) {
  dds::MotionCommand c;
  uint64_t words[4] = {};
  std::memcpy(words, input.data(), std::min(input.size(), sizeof words));
  c.robot = static_cast<RobotId>(words[0]);
  c.tick = words[1];
  std::memcpy(&c.v, &words[2], sizeof c.v);  // any double, NaN included
  std::memcpy(&c.omega, &words[3], sizeof c.omega);
  c.action = static_cast<WorldAction>(words[0] >> 32);
  if (input.size() > sizeof words) c.colour = std::string(input.substr(sizeof words, 40));
  const std::string line = bridge::FormatCommandLine(c);
  FUZZ_CHECK(!line.empty() && line.back() == '\n' && line.find('\n') == line.size() - 1, "not one line: " + line);
  const std::string start = "{\"version\":" + std::to_string(bridge::kTrackerProtocolVersion) + ",\"robot\":" +
                            std::to_string(c.robot) + ",\"tick\":" + std::to_string(c.tick) + ",";
  FUZZ_CHECK(line.compare(0, start.size(), start) == 0 && line.compare(line.size() - 2, 2, "}\n") == 0,
             "the command line is not its command: " + line);
}

void Run(std::string_view input) {
  const TrackerBounds bounds{8, 2.5, 0.035};
  CheckPose(input, nullptr);
  CheckPose(input, &bounds);
  for (std::string_view line : bridge::SplitLines(input)) {
    FUZZ_CHECK(!line.empty() && line.find('\n') == std::string_view::npos, "a bad split line");
    CheckPose(line, &bounds);
  }
  CheckCommandLine(input);
}

}  // namespace
}  // namespace swarmproof::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  swarmproof::fuzz::Run(std::string_view(reinterpret_cast<const char*>(data), size));
  return 0;
}
