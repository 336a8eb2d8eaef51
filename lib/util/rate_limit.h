// RateLimiter: lets at most `burst` log lines through per window of
// `window_ms`, and counts the rest, so that a tracker spraying garbage or a
// robot sending nonsense every tick cannot flood the log (or slow the tick
// loop down with logging), nor an outsider's flood of forgeries a flood of
// a daemon's log lines or of its signed answers. Pure: the caller passes the
// time.
#ifndef SWARMPROOF_UTIL_RATE_LIMIT_H_
#define SWARMPROOF_UTIL_RATE_LIMIT_H_

#include <cstdint>

namespace swarmproof {

class RateLimiter {
 public:
  explicit RateLimiter(uint32_t burst = 5, uint64_t window_ms = 10000) : burst_(burst), window_ms_(window_ms) {}

  // True if a line may be logged at `now_ms` (monotonic). When a new window
  // opens, *suppressed_before (if given) receives how many lines the last
  // window swallowed, for a "... and N more" note; 0 otherwise.
  bool Allow(uint64_t now_ms, uint64_t* suppressed_before = nullptr) {
    if (suppressed_before != nullptr) *suppressed_before = 0;
    if (!started_ || now_ms - window_start_ms_ >= window_ms_) {
      if (suppressed_before != nullptr) *suppressed_before = suppressed_;
      started_ = true;
      window_start_ms_ = now_ms;
      used_ = 0;
      suppressed_ = 0;
    }
    if (used_ < burst_) {
      ++used_;
      return true;
    }
    ++suppressed_;
    return false;
  }

 private:
  uint32_t burst_;
  uint64_t window_ms_;
  bool started_ = false;
  uint64_t window_start_ms_ = 0;
  uint32_t used_ = 0;
  uint64_t suppressed_ = 0;
};

}  // namespace swarmproof

#endif  // SWARMPROOF_UTIL_RATE_LIMIT_H_
