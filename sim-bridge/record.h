// The run record the sim-bridge writes at exit (--record FILE), as JSON:
//
//   format           "swarmproof-sim-bridge-record/1"
//   mode             "lockstep" | "realtime" | "tracker"; sequential, speed
//   config           the world's parameters and the bridge's options
//   seed, ticks, time_ms, time_cap_reached, stopped_by ("time_cap",
//                    "max_ticks" or "signal"), wall_s (of this process)
//   robots_matched_s the wall time this process waited for the robots to
//                    match (discovery) before the world's first tick;
//   world_wall_s     the wall time from then to the record (0 for both
//                    when it stopped before the wait ended)
//   resumed_at_ticks [tick, ...]: where this run carried on from a
//                    checkpoint (--resume), oldest first; [] for none
//   tasks            [{colour, cell: [x, y], delivered_tick (or null)}]
//   takes,
//   deliveries       [{tick, time_ms, robot, colour}]
//   stops            [{tick, robot, x, y}]   (where it stopped, exactly)
//   robots           [{robot, answers, stale, ahead, refused, timeouts,
//                      comebacks, action_failures, carrying, stopped}]
//   tracker_lines_ok, tracker_lines_bad, tracker_lines_stale,
//   tracker_datagrams, commands_forwarded   (0 outside tracker mode)
//   radio            {range_m, taken, refused, delivered, overflowed}: the
//                    beacons relayed (RadioCounters); null without --radio-range
//   trajectories     [{robot, points: [[t_ms, x, y], ...]}], in robot order,
//                    sampled every record_every ticks and at the end
//
// Robots are ids 1..N everywhere. swarmctl's run picture
// (tools/swarmctl/run_picture.cc) reads tasks, stops and trajectories.
#ifndef SWARMPROOF_SIM_BRIDGE_RECORD_H_
#define SWARMPROOF_SIM_BRIDGE_RECORD_H_

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim-bridge/bridge.h"
#include "sim-bridge/world_driver.h"

namespace swarmproof::bridge {

inline constexpr const char* kRecordFormat = "swarmproof-sim-bridge-record/1";

struct RecordFacts {
  const BridgeOptions* options = nullptr;
  const WorldDriver* driver = nullptr;
  std::vector<RobotCounters> robots;  // by index
  TrackerCounters tracker;
  RadioCounters radio;
  std::string stopped_by;
  double wall_s = 0;
  double robots_matched_s = 0;
  double world_wall_s = 0;
  std::vector<uint64_t> resumed_at_ticks;
};

// REQUIRES: facts.options, facts.driver non-null; robots.size() == driver's
nlohmann::ordered_json BuildRecord(const RecordFacts& facts);

}  // namespace swarmproof::bridge

#endif  // SWARMPROOF_SIM_BRIDGE_RECORD_H_
