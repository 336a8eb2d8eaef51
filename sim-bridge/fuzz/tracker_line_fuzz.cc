// libFuzzer target for the tracker's pose lines, the one place where bytes
// from the network reach the sim-bridge outside DDS (whose samples the
// codec checks). Checks ParseTrackerLine's invariants (tracker_line.h) on
// every input: no crash, no throw, and a pose only with finite values inside
// the bounds. Also feeds the input through SplitLines as a datagram.
//
//   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang -DSWARMPROOF_BUILD_FUZZ=ON
//   cmake --build build-fuzz --target tracker_line_fuzz && build-fuzz/bin/tracker_line_fuzz -max_total_time=60
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "sim-bridge/tracker_line.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using swarmproof::bridge::ParseTrackerLine;
  using swarmproof::bridge::SplitLines;
  using swarmproof::bridge::TrackerBounds;
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const TrackerBounds bounds{8, 2.5, 0.035};
  auto check = [&](std::string_view line) {
    auto pose = ParseTrackerLine(line, bounds);
    if (!pose.ok()) return;
    const bool sane = std::isfinite(pose->x) && std::isfinite(pose->y) && std::isfinite(pose->theta) &&
                      std::isfinite(pose->t_ms) && pose->t_ms >= 0 && pose->robot >= 1 && pose->robot <= bounds.robots &&
                      pose->x >= bounds.radius_m && pose->x <= bounds.side_m - bounds.radius_m &&
                      pose->y >= bounds.radius_m && pose->y <= bounds.side_m - bounds.radius_m;
    if (!sane) std::abort();
  };
  check(input);
  for (std::string_view line : SplitLines(input)) check(line);
  return 0;
}
