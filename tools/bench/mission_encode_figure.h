// The figure for large missions in swarmproof_bench: how long `swarmctl
// mission encode` takes for a mission file of 10^6 operations against the
// work it cannot avoid, reading the JSON and hashing every operation, both
// measured in the same run. The goal is under 3x: encoding is linear in the
// mission's size, with the strict parse, the checks and the tree on top.
#ifndef SWARMPROOF_TOOLS_BENCH_MISSION_ENCODE_FIGURE_H_
#define SWARMPROOF_TOOLS_BENCH_MISSION_ENCODE_FIGURE_H_

#include <cstdint>

namespace swarmproof::bench {

inline constexpr uint64_t kLargeMissionOperations = 1000000;
inline constexpr double kGoalEncodeRatio = 3.0;

// Measures and prints the figure (best of a few passes each, interleaved);
// returns encode time / (parse + hash) time.
double PrintMissionEncodeFigure(uint64_t operations = kLargeMissionOperations);

}  // namespace swarmproof::bench

#endif  // SWARMPROOF_TOOLS_BENCH_MISSION_ENCODE_FIGURE_H_
