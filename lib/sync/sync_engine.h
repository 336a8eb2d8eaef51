// SyncEngine: the paper's prover/verifier exchange (Fig. 1d) for one robot,
// as a pure step function. Messages received and the passing of time go in;
// messages to send and events (for logs and the controller) come out.
//
//   - Every robot beacons (root, i, position) periodically and when i changes.
//   - A robot that hears a peer in range, on its mission, claiming a higher i
//     becomes verifier: it queries that prover for operations [i, ...), one
//     query outstanding at a time, and applies each proof only after checking
//     it against its own tree, strictly in order.
//   - A robot answers queries addressed to it with proofs of the operations it
//     holds, performed or learned, within per-peer and total rate limits.
//
// Nothing a peer says is trusted: a claimed index is only a hint (a peer whose
// claim yields no valid proof, or that sends invalid proofs or keeps sending
// proofs of operations not asked for, is not queried again for a while); an invalid,
// duplicate, out-of-order, unsolicited or oversized proof is dropped and
// counted, never applied. What a peer can make this robot spend is bounded:
// replies are verified only for its own outstanding query, queries are
// answered within token buckets, the peer table has a fixed size.
//
// Time is whatever clock the caller runs on (simulated or wall), in ms; the
// engine never reads a clock. The clock may go back (a restarted simulator
// resumes from a checkpoint, or starts afresh): every timer then starts over,
// as after Reset(), so that no deadline, suspension or token bucket measured
// on the old clock holds the robot up on the new one. Thread-safety: none.
//
// Allocation: in steady state (nothing to ask any peer for, no query
// outstanding) Tick, given a SyncOutput that is reused (cleared, its capacity
// kept), allocates nothing: a beacon fits the capacity and its digest is
// inline. A tick that sends a query or suspends a peer also emits an event
// whose text may allocate. (tests/sync/sync_engine_test.cc asserts it.)
#ifndef SWARMPROOF_SYNC_SYNC_ENGINE_H_
#define SWARMPROOF_SYNC_SYNC_ENGINE_H_

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sync/mission_state.h"
#include "sync/messages.h"

namespace swarmproof {

struct SyncConfig {
  double comm_range_m = 1.0;        // C_range: farther senders are ignored
  uint64_t beacon_period_ms = 1000;
  uint64_t query_timeout_ms = 3000;
  uint32_t max_proofs_per_query = 8;
  double queries_per_second_per_peer = 5;  // refill rate; the burst equals it
  double queries_per_second_total = 40;
  uint64_t suspend_ms = 15000;      // how long a peer whose claim failed is ignored
  uint32_t max_out_of_order = 3;    // valid replies out of order in a row before a peer is suspended
  size_t max_peers = 256;           // peer table bound
};

enum class Rejection : uint8_t {
  kOutOfRange,      // sender beyond C_range
  kForeignMission,  // another root
  kInvalidProof,    // fails verification against our tree
  kDuplicate,       // an operation we already hold
  kOutOfOrder,      // not the next operation we need
  kUnsolicited,     // no outstanding query of ours asked for it
  kOversized,       // longer than any proof of our tree
  kRateLimited,     // a query beyond the prover's budget
};
inline constexpr size_t kRejectionKinds = 8;
std::string_view RejectionName(Rejection r);

struct SyncCounters {
  uint64_t messages_received = 0;  // from other robots, before any check
  uint64_t beacons_sent = 0;
  uint64_t queries_sent = 0;
  uint64_t queries_answered = 0;
  uint64_t proofs_sent = 0;
  uint64_t proofs_accepted = 0;
  uint64_t proofs_rejected = 0;   // replies dropped for any reason
  uint64_t paper_bytes_sent = 0;  // proofs sent x (log2 n_hat + 2) |H|
  uint64_t wire_bytes_sent = 0;   // every message, as encoded on the wire
  std::array<uint64_t, kRejectionKinds> rejected{};  // every message, by reason
};

struct SyncEvent {
  enum class Kind { kLearned, kRejected, kQuerySent, kQueryAnswered, kPeerSuspended };
  Kind kind;
  RobotId peer = 0;
  uint64_t index = 0;  // operation learned, or first operation asked/answered
  Rejection reason = Rejection::kInvalidProof;
  std::string detail;
};

struct SyncOutput {
  std::vector<PeerMessage> messages;
  std::vector<SyncEvent> events;
};

class SyncEngine {
 public:
  SyncEngine(RobotId self, SyncConfig config) : self_(self), config_(config) {}

  // Handles one received message. May complete operations of `state`.
  void Receive(const PeerMessage& message, uint64_t now_ms, const Position& here, MissionState& state,
               TreeHasher& hasher, SyncOutput* out);

  // Periodic work: beacons, query time-outs, new queries. Call every step.
  void Tick(uint64_t now_ms, const Position& here, const MissionState& state, SyncOutput* out);

  // Forgets peers and any outstanding query, e.g. when the mission changes.
  void Reset();

  const SyncCounters& counters() const { return counters_; }
  RobotId self() const { return self_; }
  size_t peer_count() const { return peers_.size(); }
  bool querying() const { return outstanding_.has_value(); }

 private:
  struct Peer {
    uint64_t claimed_index = 0;
    uint64_t heard_ms = 0;
    uint64_t suspended_until_ms = 0;
    double tokens = 0;
    uint64_t tokens_ms = 0;
    uint32_t out_of_order = 0;  // valid replies out of order since its last accepted proof
  };
  struct Outstanding {
    RobotId peer;
    uint32_t query_id;
    uint64_t end;  // one past the last operation asked for
    uint64_t deadline_ms;
    uint64_t delivered = 0;
  };

  void OnBeacon(const Beacon& b, uint64_t now_ms, const MissionState& state);
  void OnQuery(const ProofQuery& q, uint64_t now_ms, const Position& here, const MissionState& state, SyncOutput* out);
  void OnReply(const ProofReply& r, uint64_t now_ms, const Position& here, MissionState& state, TreeHasher& hasher,
               SyncOutput* out);
  void MaybeQuery(uint64_t now_ms, const Position& here, const MissionState& state, SyncOutput* out);
  void Reject(Rejection why, RobotId peer, uint64_t index, std::string detail, SyncOutput* out);
  void Suspend(RobotId peer, uint64_t now_ms, std::string why, SyncOutput* out);
  void Send(PeerMessage m, SyncOutput* out);
  Peer& PeerEntry(RobotId id, uint64_t now_ms);
  bool TakeToken(double* tokens, uint64_t* at_ms, double rate, uint64_t now_ms);
  void FollowClock(uint64_t now_ms);

  RobotId self_;
  SyncConfig config_;
  SyncCounters counters_;
  std::map<RobotId, Peer> peers_;
  std::optional<Outstanding> outstanding_;
  uint32_t next_query_id_ = 1;
  std::optional<uint64_t> last_beacon_ms_;
  uint64_t last_beacon_index_ = 0;
  double total_tokens_ = 0;
  uint64_t total_tokens_ms_ = 0;
  bool total_tokens_init_ = false;
  std::optional<uint64_t> clock_ms_;  // the latest time seen, to notice the clock going back
};

}  // namespace swarmproof

#endif  // SWARMPROOF_SYNC_SYNC_ENGINE_H_
