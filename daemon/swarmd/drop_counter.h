// DropCounter: what swarmd's parts refused at the trust boundary or could not
// decode, counted for RobotStatus (samples_refused) and logged: a few lines
// per window and kind of sample, each with the count so far, so that an
// outsider's flood of forgeries costs a bounded log (util/rate_limit.h).
//
// Owned by the Daemon; every part that takes samples counts into it.
#ifndef SWARMPROOF_DAEMON_SWARMD_DROP_COUNTER_H_
#define SWARMPROOF_DAEMON_SWARMD_DROP_COUNTER_H_

#include <cstdint>
#include <map>
#include <string>

#include "util/rate_limit.h"

namespace swarmproof {

class DropCounter {
 public:
  // `n` samples of `what` that did not decode; `why`, the last one's reason.
  void Garbled(uint64_t n, const std::string& what, const std::string& why, uint64_t wall_ms);
  // `n` samples of `what` refused by the trust boundary.
  void Refused(uint64_t n, const std::string& what, const std::string& why, uint64_t wall_ms);

  // A batch of the sealed codec's (dds::OpenedBatch, dds::ReplyBatch).
  template <typename Batch>
  void Count(const Batch& batch, const char* what, uint64_t wall_ms) {
    if (batch.garbled > 0) Garbled(batch.garbled, what, batch.last_garbled, wall_ms);
    if (batch.refused > 0) Refused(batch.refused, what, batch.last_refusal, wall_ms);
  }

  uint64_t garbled() const { return garbled_; }
  uint64_t refused() const { return refused_; }

 private:
  uint64_t garbled_ = 0;
  uint64_t refused_ = 0;
  // By kind of sample: one kind's flood does not silence another's first line.
  std::map<std::string, RateLimiter> garbled_logs_;
  RateLimiter refused_log_;
};

}  // namespace swarmproof

#endif  // SWARMPROOF_DAEMON_SWARMD_DROP_COUNTER_H_
