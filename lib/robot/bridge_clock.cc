#include "robot/bridge_clock.h"

namespace swarmproof {

BridgeClock::Taken BridgeClock::Take(std::span<const uint64_t> times_ms, uint64_t wall_ms) {
  Taken out;
  for (size_t i = 0; i < times_ms.size(); ++i) {
    const uint64_t t = times_ms[i];
    // Within a batch each Perception is compared with the clock as it was
    // before the batch (or as a restart in it set it): the clock moves to
    // the newest (last arrived) accepted time only at the end.
    if (following_ && t < now_ms_) {
      const uint64_t silence_ms = wall_ms - last_accepted_wall_ms_;
      // The count of earlier ones in a row only grows while the bridge is
      // not silent: after a silence the first earlier one is followed.
      if (silence_ms < kRestartSilenceMs && ++behind_in_a_row_ < kRestartPerceptions) continue;
      out.restarts.push_back({i, now_ms_, t, silence_ms});
      now_ms_ = t;
    }
    if (following_ && t > now_ms_ &&
        t - now_ms_ > kAheadSlackMs + kMaxSpeedup * (wall_ms - last_accepted_wall_ms_)) {
      out.ahead.push_back(i);
      continue;
    }
    behind_in_a_row_ = 0;
    out.accepted.push_back(i);
  }
  if (out.accepted.empty()) return out;
  last_accepted_wall_ms_ = wall_ms;
  if (!following_) {
    following_ = true;
    out.first = true;
  }
  out.newest = out.accepted.back();
  now_ms_ = times_ms[*out.newest];
  return out;
}

}  // namespace swarmproof
