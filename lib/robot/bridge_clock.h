// BridgeClock: which clock a robot runs on, and which of the world's
// Perceptions it steps on. swarmd's policy, kept out of the daemon so that
// every branch can be tested with made-up times; the wall time is an input.
//
// Until the first Perception arrives the robot runs on the wall clock (it has
// no other). From then on it runs on the bridge's clock: the time of the
// newest Perception it stepped on. One bridge's Perceptions arrive in order,
// so one with an earlier time than the clock is either a stray (another
// bridge's, or a late duplicate) or comes from a restarted bridge (resumed
// from a checkpoint some ticks back, or fresh). It is taken for a restart,
// and followed, once kRestartSilenceMs of wall time have passed without an
// accepted Perception, or when it is the kRestartPerceptions-th earlier one
// in a row; until then it is dropped. Following a restart repeats some robot
// times, which the controllers and the sync engine tolerate, as at the switch
// from the wall clock.
//
// A Perception far ahead of the clock is refused too: the bridge's clock may
// run at most kMaxSpeedup times as fast as the wall clock since the last
// accepted Perception, plus kAheadSlackMs. Perceptions are authenticated
// (only the enrolled bridge can send them), so this bounds what a faulty or
// compromised bridge can do to a robot's clock, not an outsider (who cannot
// send a Perception at all).
//
// Of the Perceptions of one iteration only the newest accepted is stepped
// on: behind the bridge (real-time mode) older ticks no longer matter.
//
// Invariants: once following the bridge, Now() is the time of the last
// Perception stepped on; it goes back only at a restart, as described above.
//
// Thread-safety: none.
#ifndef SWARMPROOF_ROBOT_BRIDGE_CLOCK_H_
#define SWARMPROOF_ROBOT_BRIDGE_CLOCK_H_

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace swarmproof {

class BridgeClock {
 public:
  static constexpr uint64_t kRestartSilenceMs = 500;
  static constexpr uint32_t kRestartPerceptions = 3;
  static constexpr uint64_t kMaxSpeedup = 200;
  static constexpr uint64_t kAheadSlackMs = 5000;

  // A Perception earlier than the clock, taken for a restarted bridge.
  struct Restart {
    size_t index = 0;        // in the batch given to Take
    uint64_t from_ms = 0;    // the clock before
    uint64_t to_ms = 0;      // the Perception's time, the clock's from then on
    uint64_t silence_ms = 0;  // wall time since the last accepted Perception
  };

  // What Take made of one iteration's Perceptions.
  struct Taken {
    std::vector<size_t> accepted;  // indices into the batch, in order; the rest are strays
    std::optional<size_t> newest;  // the one to step on: accepted.back(), if any
    bool first = false;            // the first Perception ever: the bridge's clock from now on
    std::vector<Restart> restarts;
    std::vector<size_t> ahead;     // refused: too far ahead of the clock
  };

  // One iteration's Perceptions for this robot, given by their times in
  // arrival order, at wall time `wall_ms`. Afterwards Now() is the newest
  // accepted one's time (or as before, when none is accepted).
  // REQUIRES: wall_ms is not below the wall time of an earlier call.
  Taken Take(std::span<const uint64_t> times_ms, uint64_t wall_ms);

  // The robot's time at wall time `wall_ms`.
  uint64_t Now(uint64_t wall_ms) const { return following_ ? now_ms_ : wall_ms; }
  // Whether a Perception has arrived, so that time is the bridge's.
  bool following_bridge() const { return following_; }

 private:
  bool following_ = false;
  uint64_t now_ms_ = 0;                // the bridge's clock, once following_
  uint64_t last_accepted_wall_ms_ = 0;  // when a Perception was last accepted
  uint32_t behind_in_a_row_ = 0;        // strays since then
};

}  // namespace swarmproof

#endif  // SWARMPROOF_ROBOT_BRIDGE_CLOCK_H_
