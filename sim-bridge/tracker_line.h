// The motion tracker's wire format, both ways, as pure functions (no I/O, no
// state) so that they can be unit-tested and fuzzed.
//
// docs/tracker-protocol.md is the specification; this is a summary.
//
// Poses in (one JSON object per line, paper S2's tracker at 10 Hz):
//   {"version": 1, "robot": 1, "x": 0.3, "y": 0.4, "theta": 1.57, "t": 1234}
// version: the protocol version, the integer kTrackerProtocolVersion; a line
// without it is taken as version 1 (the format had no version field before
// version 1 was named, and old traces are worth replaying), any other value
// is refused, since a later version may change what the members mean.
// robot: an integer id >= 1; x, y: metres in arena coordinates; theta:
// radians from +x, counter-clockwise (any finite value; the world wraps it);
// t: the tracker's timestamp in ms (finite, >= 0), used to drop reordered
// datagrams. Other members are ignored (trackers add quality fields).
//
// Commands out (one JSON object per line, keys in this order):
//   {"version":1,"robot":1,"tick":7,"v":0.1,"omega":0.0,"action":"none","colour":"","x":0.0,"y":0.0}
// action is one of none, take, release, drop, stop.
//
// Invariants: ParseTrackerLine never throws, never reads past `line`, and
// returns a pose only with finite x, y, theta, t and robot >= 1; with bounds,
// also robot <= bounds.robots and a centre at least the robot radius from
// every wall (exactly World::SetPose's condition, so a pose that parses
// always sets). Lines longer than kMaxTrackerLineBytes are refused unread,
// which also bounds JSON nesting depth.
#ifndef SWARMPROOF_SIM_BRIDGE_TRACKER_LINE_H_
#define SWARMPROOF_SIM_BRIDGE_TRACKER_LINE_H_

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "platform/dds/codec.h"
#include "util/result.h"

namespace swarmproof::bridge {

inline constexpr size_t kMaxTrackerLineBytes = 1024;
// The version this code reads and writes.
inline constexpr int kTrackerProtocolVersion = 1;

struct TrackerPose {
  RobotId robot = 0;
  double x = 0;
  double y = 0;
  double theta = 0;
  double t_ms = 0;
  // False for a line without "version" (read as version 1).
  bool versioned = false;
};

// What a pose must also satisfy to be usable in a given world.
struct TrackerBounds {
  size_t robots = 0;     // ids 1..robots
  double side_m = 0;     // arena side
  double radius_m = 0;   // robot radius: the centre stays this far from walls
};

// Syntax and values only: JSON object, the five members, integer robot >= 1,
// finite numbers, t >= 0, "version" absent or kTrackerProtocolVersion. Leading/trailing whitespace (including "\r") is
// allowed. The error is one line saying why.
Result<TrackerPose> ParseTrackerLine(std::string_view line);
// The same, plus the robot id and the wall checks against `bounds`.
Result<TrackerPose> ParseTrackerLine(std::string_view line, const TrackerBounds& bounds);

// The lines of a datagram (split at '\n'), without empty or all-whitespace
// ones. A tracker may pack several poses into one datagram.
std::vector<std::string_view> SplitLines(std::string_view datagram);

// "none", "take", "release", "drop", "stop".
std::string_view ActionName(WorldAction action);

// One command as a JSON line, with the trailing '\n'. Invalid UTF-8 in the
// colour (which the codec refuses anyway) is replaced, never thrown on.
std::string FormatCommandLine(const dds::MotionCommand& command);

}  // namespace swarmproof::bridge

#endif  // SWARMPROOF_SIM_BRIDGE_TRACKER_LINE_H_
