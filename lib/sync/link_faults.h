// LinkFaults: faults injected into the messages one robot sends to its peers,
// so that a swarm can be shown to finish its mission over a link that loses
// and delays messages (DDS on a LAN only loses packets, which its reliable
// protocol then hides as delay; this puts delay and loss where the robot's
// protocol sees them).
//
// Each submitted message is either dropped, with probability
// drop_probability, or held back for a delay drawn from an exponential
// distribution of mean mean_delay_ms, cut at max_delay_ms (a long radio fade
// is rare but unbounded in nature; the cut keeps a test's worst case known).
// Held messages come out in the order they went in: a message whose own delay
// would let it overtake an earlier one waits for it. DDS's reliable writers
// never reorder a stream, and reordering is not the fault modelled here.
//
// Pure and deterministic: time is the caller's (milliseconds on any clock
// that does not go backwards), randomness comes from an Rng seeded with
// `seed`, so the same seed and the same calls give the same drops and the
// same release times.
//
// Invariants: every queued message is released at a time in
// [submitted, submitted + max_delay_ms]; releases are in submission order;
// a message is counted exactly once as dropped or, when taken, released.
//
// Thread-safety: none; one owner.
#ifndef SWARMPROOF_SYNC_LINK_FAULTS_H_
#define SWARMPROOF_SYNC_LINK_FAULTS_H_

#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include "sync/messages.h"
#include "util/result.h"
#include "util/rng.h"

namespace swarmproof {

struct LinkFaultConfig {
  double mean_delay_ms = 0;     // 0: no delay
  double max_delay_ms = 0;      // REQUIRES: >= mean_delay_ms
  double drop_probability = 0;  // in [0, 1]
  uint64_t seed = 1;

  bool any() const { return mean_delay_ms > 0 || drop_probability > 0; }
};

// Refuses negative or non-finite values, a drop probability above 1 and a
// bound below the mean, with a one-line reason.
Status CheckLinkFaultConfig(const LinkFaultConfig& config);

class LinkFaults {
 public:
  struct Counters {
    uint64_t submitted = 0;
    uint64_t dropped = 0;
    uint64_t released = 0;
    uint64_t total_delay_ms = 0;  // over released messages: release - submission
    uint64_t max_delay_ms = 0;    // the longest of those
  };

  // REQUIRES: CheckLinkFaultConfig(config).ok()
  explicit LinkFaults(const LinkFaultConfig& config);

  // `m`, sent at now_ms, is dropped or queued. A now_ms earlier than a
  // previous call's is taken as that earlier call's time.
  void Submit(PeerMessage m, uint64_t now_ms);

  // Removes and returns, in submission order, the queued messages due at or
  // before now_ms.
  std::vector<PeerMessage> TakeDue(uint64_t now_ms);

  // When the next queued message falls due; nullopt when none is queued.
  std::optional<uint64_t> NextDueMs() const;

  size_t queued() const { return queue_.size(); }
  const Counters& counters() const { return counters_; }
  const LinkFaultConfig& config() const { return config_; }

 private:
  struct Held {
    uint64_t submitted_ms;
    uint64_t due_ms;
    PeerMessage message;
  };

  uint64_t DrawDelayMs();

  LinkFaultConfig config_;
  world::Rng rng_;
  std::deque<Held> queue_;  // due_ms non-decreasing front to back
  uint64_t last_now_ms_ = 0;
  uint64_t last_due_ms_ = 0;
  Counters counters_;
};

}  // namespace swarmproof

#endif  // SWARMPROOF_SYNC_LINK_FAULTS_H_
