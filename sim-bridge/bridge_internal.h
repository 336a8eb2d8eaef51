// What the sim-bridge's files share of Bridge's insides (bridge.cc, the
// loops in bridge_lockstep.cc and bridge_realtime.cc, the checkpoints in
// bridge_checkpoint.cc): one robot as the bridge sees it, and the loops'
// constants. Not for use outside sim-bridge/.
#ifndef SWARMPROOF_SIM_BRIDGE_BRIDGE_INTERNAL_H_
#define SWARMPROOF_SIM_BRIDGE_BRIDGE_INTERNAL_H_

#include <chrono>
#include <optional>
#include <vector>

#include "platform/dds/codec.h"
#include "platform/dds/entities.h"
#include "sim-bridge/bridge.h"
#include "util/rate_limit.h"

namespace swarmproof::bridge {

// The longest the loop blocks without looking at the stop flag.
inline constexpr std::chrono::milliseconds kMaxBlock(100);
// How many samples one drain takes from a reader; the wait set wakes again
// if more are left.
inline constexpr size_t kTakeBatch = 16;

inline dds::MotionCommand ZeroCommand(RobotId robot, uint64_t tick) {
  dds::MotionCommand c;
  c.robot = robot;
  c.tick = tick;
  return c;
}

// One robot as the bridge sees it.
struct Bridge::Link {
  RobotId id = 0;
  size_t index = 0;
  std::optional<dds::Writer<swarmproof_wire_Perception>> perception;
  std::optional<dds::Reader<swarmproof_wire_MotionCommand>> commands;
  // Whether it answers, and which of its commands count, is answers_'s.
  // Lockstep: the answer to the tick being served (the one answers_ counted).
  std::optional<dds::MotionCommand> answer;
  // Realtime and tracker: the command with the highest tick so far (its
  // motion is used every tick), the actions not applied yet (arrival order),
  // and whether the robot was heard since the last tick.
  std::optional<dds::MotionCommand> latest;
  std::vector<dds::MotionCommand> pending;
  std::optional<uint64_t> last_action_tick;
  bool heard_since_tick = false;
  // Reused for this robot's every Perception: Perceive then allocates
  // nothing in steady state (one per robot, not one for all, so that the
  // colour a robot carries keeps its buffer from tick to tick).
  dds::PerceptionReport scratch;
  RobotCounters counters;
  RateLimiter refusal_log;
  RateLimiter action_log;
  RateLimiter publish_log;
};

}  // namespace swarmproof::bridge

#endif  // SWARMPROOF_SIM_BRIDGE_BRIDGE_INTERNAL_H_
