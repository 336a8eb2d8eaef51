// TrackerLink: the bridge's side of a motion tracker (sim-bridge --tracker,
// docs/tracker-protocol.md): poses come in as JSON lines over UDP and are
// put into the world each tick (no kinematics), and every MotionCommand goes
// out as a JSON line over UDP to the robots' motor driver.
//
// Until the tracker reports a robot its world pose is a random placement,
// which no robot must see: it is hidden until its first pose. A pose older
// than the one held (reordered on the way) is counted and dropped.
//
// Owns: the two UDP sockets, each robot's newest pose, the counters, its log
// limiters.
// May touch: the world driver it is handed (poses and visibility).
#ifndef SWARMPROOF_SIM_BRIDGE_TRACKER_LINK_H_
#define SWARMPROOF_SIM_BRIDGE_TRACKER_LINK_H_

#include <cstdint>
#include <optional>
#include <vector>

#include "platform/dds/codec.h"
#include "sim-bridge/tracker_line.h"
#include "sim-bridge/udp.h"
#include "sim-bridge/world_driver.h"
#include "util/rate_limit.h"
#include "util/result.h"

namespace swarmproof::bridge {

struct TrackerCounters {
  uint64_t lines_ok = 0;
  uint64_t lines_bad = 0;
  uint64_t lines_stale = 0;  // well formed, but older than the pose held (counted in lines_ok too)
  uint64_t datagrams = 0;
  uint64_t commands_forwarded = 0;
  uint64_t forward_errors = 0;
};

class TrackerLink {
 public:
  // Binds `listen` and sends to `command_to`; hides every robot of `driver`
  // until the tracker reports it. `domain`: the DDS domain, whose UDP ports
  // a tracker must not share (warned). REQUIRES: `driver` outlives the link.
  static Result<TrackerLink> Open(const HostPort& listen, const HostPort& command_to, uint32_t domain,
                                  WorldDriver* driver);

  // Reads what the tracker sent (at most a bounded number of datagrams, so
  // that a flood cannot starve the tick loop) and puts each robot's newest
  // pose into the world. `now_ms`: the log limiters' time.
  void Drain(uint64_t now_ms);
  // Sends `command` to the motor driver.
  void Forward(const dds::MotionCommand& command, uint64_t now_ms);

  // Whether the tracker has reported robot number `index` (a robot it has
  // not seen has no pose to report).
  bool seen(size_t index) const { return poses_[index].has_value(); }
  void LogStart() const;
  const TrackerCounters& counters() const { return counters_; }
  // A checkpoint's counters, on resuming.
  void RestoreCounters(const TrackerCounters& c) { counters_ = c; }

 private:
  TrackerLink(UdpSocket listen, UdpSocket send, HostPort listen_at, HostPort command_to, WorldDriver* driver);

  UdpSocket listen_;
  UdpSocket send_;
  HostPort listen_at_;
  HostPort command_to_;
  WorldDriver* driver_;
  std::vector<std::optional<TrackerPose>> poses_;  // by robot index
  TrackerCounters counters_;
  RateLimiter bad_log_;
  RateLimiter forward_log_;
  // Whether the first pose line without "version" has been logged (once:
  // an old tracker sends nothing else).
  bool unversioned_logged_ = false;
};

}  // namespace swarmproof::bridge

#endif  // SWARMPROOF_SIM_BRIDGE_TRACKER_LINK_H_
