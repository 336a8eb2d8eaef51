// The proofs accepted by F_t, which the paper's AC counts (AC at F_t =
// proofs accepted by then x P_l |H|, metrics/communication.h), from what
// each robot reports of its acceptances: how many, and at which of its times.
// Over DDS (swarmctl run) those times are the bridge's clock, so the count is
// exact, with no log or wall clock involved.
//
// The rule: a proof counts if it was accepted before F_t, or at F_t by the
// robot that performed the last operation (in the very step in which it
// finished, it may have accepted the proof that let it). A proof another
// robot accepted at F_t itself does not count: the robots act in parallel
// within a tick, so none of it is "by F_t" in an order one could tell, and
// what is accepted between ticks is stamped with the last tick's time, i.e.
// F_t, although it came after. (The in-process runner, which steps the
// robots one after another, counts those of robots stepped before the
// performer; the difference is at most the acceptances of one tick.) Once the
// performer holds all n operations it accepts nothing more, so none of its
// acceptances is later than F_t.
//
// A report that does not hold every acceptance's time (a robot past the
// wire's bound of times) or holds more times than acceptances cannot give
// the exact count: then there is none, and the caller says so.
#ifndef SWARMPROOF_METRICS_ACCEPTED_BY_FINISH_H_
#define SWARMPROOF_METRICS_ACCEPTED_BY_FINISH_H_

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace swarmproof {

// One robot's report of the proofs it accepted.
struct AcceptedProofs {
  uint64_t total = 0;             // proofs it accepted
  std::vector<uint64_t> times_ms;  // the robot's time of each; complete when times_ms.size() == total
};

// The proofs accepted by F_t = `finish_ms`, performed by robots[performer];
// nullopt when a report is not complete.
// REQUIRES: performer < robots.size()
inline std::optional<uint64_t> ProofsAcceptedByFinish(std::span<const AcceptedProofs> robots, size_t performer,
                                                      uint64_t finish_ms) {
  uint64_t by_finish = 0;
  for (size_t r = 0; r < robots.size(); ++r) {
    if (robots[r].times_ms.size() != robots[r].total) return std::nullopt;
    for (uint64_t t : robots[r].times_ms) {
      by_finish += t < finish_ms || (r == performer && t == finish_ms) ? 1 : 0;
    }
  }
  return by_finish;
}

// One robot's report of the proofs it sent: how many, and the time and
// proof bytes (evidence and path) of each.
struct SentProofs {
  uint64_t total = 0;
  std::vector<uint64_t> times_ms;
  std::vector<uint32_t> bytes;  // as many as times_ms
};

// AC_sent at F_t: the proof bytes sent before `finish_ms` (a proof sent at
// F_t itself came too late to count); nullopt when a report is not complete.
inline std::optional<uint64_t> ProofBytesSentByFinish(std::span<const SentProofs> robots, uint64_t finish_ms) {
  uint64_t bytes = 0;
  for (const SentProofs& r : robots) {
    if (r.times_ms.size() != r.total || r.bytes.size() != r.times_ms.size()) return std::nullopt;
    for (size_t i = 0; i < r.times_ms.size(); ++i) bytes += r.times_ms[i] < finish_ms ? r.bytes[i] : 0;
  }
  return bytes;
}

}  // namespace swarmproof

#endif  // SWARMPROOF_METRICS_ACCEPTED_BY_FINISH_H_
