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
//     Over its budget it says so ("busy, ask again after t"), once per
//     peer and t; it says when it holds nothing asked for; and it does not
//     prove the same operations again within answered_window_ms to an asker
//     that was in range of its first answer (it says "answered" instead).
//   - Every robot holds the whole tree, so a proof between robots is the
//     evidence alone: (h_s, h_a [, h_l]) whose leaf hash equals the
//     verifier's own leaf k (docs/security.md, "Evidence-only replies").
//     Paths travel only to a verifier that asks for them (want_paths: the
//     `paper` scheme, or a SyncConfig that says so), and a path that comes is
//     checked up to the root as well.
//   - A verifier asks a prover only while the prover will still be in range
//     when the answer comes back (by its beacon's place and age and how fast
//     robots move), and lets a first silence go.
//   - Replies travel where every robot in range hears them. A robot applies a
//     reply addressed to another when it is exactly its next operation and
//     checks against its tree (an overheard reply), within its own budget of
//     such checks; an overheard reply is never used to judge its sender.
//
// Nothing a peer says is trusted: a claimed index is only a hint (a peer whose
// claim yields no valid proof, or that sends invalid proofs or keeps sending
// proofs of operations not asked for, is not queried again for a while); an invalid,
// duplicate, out-of-order, unsolicited or oversized proof is dropped and
// counted, never applied. What a peer can make this robot spend is bounded:
// replies addressed to it are verified only for its own outstanding query,
// overheard ones only when they are its next operation and within a token
// bucket, queries are answered within token buckets, notices are bounded by
// those buckets too, a "retry after" is honoured up to max_retry_after_ms,
// the peer table has a fixed size.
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
  // The reply side's protocol; with all three off, the exchange is the
  // baseline one (full paths, only the asker applies a reply, silence over budget),
  // which `swarmctl experiment --protocol baseline` runs for comparison.
  bool want_paths = false;          // ask for inclusion paths even holding the tree
  bool apply_overheard = true;      // apply replies addressed to others
  bool notices = true;              // busy / answered / nothing notices, and dedup
  double overheard_per_second = 50; // checks of overheard replies; the burst equals it
  uint64_t answered_window_ms = 1000;   // no proof twice within it to the same neighbourhood
  uint64_t max_retry_after_ms = 5000;   // longest "ask again after" a verifier honours
  // A prover is asked only while it will still be in range when its answer
  // comes back: its beacon's distance, plus how far both robots may move
  // apart (each at its speed as last seen, at most max_speed_mps, the
  // e-puck's top speed) over the beacon's age and a round trip, within
  // comm_range_m. Answers lost at the edge of range are what made verifiers
  // give up on honest provers.
  double max_speed_mps = 0.15;
  uint64_t answer_round_trip_ms = 300;
};

// The baseline exchange (full paths, no overheard replies, no notices),
// for comparisons with the same seeds.
inline void UseBaselineProtocol(SyncConfig* c) {
  c->want_paths = true;
  c->apply_overheard = false;
  c->notices = false;
}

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
  uint64_t proof_bytes_sent = 0;  // evidence and paths actually sent (ProofBytes)
  uint64_t wire_bytes_sent = 0;   // every message, as encoded on the wire
  uint64_t notices_sent = 0;      // busy, answered and nothing notices
  uint64_t queries_deduplicated = 0;  // answered with "answered" instead of proofs again
  uint64_t overheard_accepted = 0;    // proofs accepted from replies addressed to another
  uint64_t proofs_redundant = 0;      // true proofs we asked for that overheard replies brought first
  uint64_t overheard_ignored = 0;     // overheard replies not our next operation, or over budget
  uint64_t retries_honoured = 0;      // notices that put a query off
  uint64_t suspensions = 0;           // peers this robot suspended
  std::array<uint64_t, kRejectionKinds> rejected{};  // every message, by reason
};

struct SyncEvent {
  enum class Kind { kLearned, kRejected, kQuerySent, kQueryAnswered, kPeerSuspended, kNotice };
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
  size_t peer_count() const { return peer_ids_.size(); }
  bool querying() const { return outstanding_.has_value(); }

 private:
  struct Peer {
    uint64_t claimed_index = 0;
    uint64_t heard_ms = 0;
    uint64_t suspended_until_ms = 0;
    double tokens = 0;
    uint64_t tokens_ms = 0;
    uint32_t out_of_order = 0;  // valid replies out of order since its last accepted proof
    uint64_t retry_at_ms = 0;   // its last notice asked us to wait until then
    uint64_t busy_told_until_ms = 0;  // we told it "busy" until then: quiet until it passes
    Position heard_at;                // where its last beacon said it was
    double speed_mps = 1e9;           // between its last two beacons (unknown: above any top speed)
    uint64_t forgiven_ms = 0;         // when we last let a silence of its go (0: never)
    bool await_beacon = false;        // not asked again until heard again
  };
  // An operation this robot proved recently, and where it was then.
  struct RecentProof {
    uint64_t index = 0;
    uint64_t at_ms = 0;
    Position where;
    bool with_path = false;
  };
  static constexpr size_t kRecentProofs = 64;
  struct Outstanding {
    RobotId peer;
    uint32_t query_id;
    uint64_t end;  // one past the last operation asked for
    uint64_t deadline_ms;
    uint64_t delivered = 0;
    uint64_t start = 0;  // the first operation asked for
  };

  void OnBeacon(const Beacon& b, uint64_t now_ms, const MissionState& state);
  void OnQuery(const ProofQuery& q, uint64_t now_ms, const Position& here, const MissionState& state, SyncOutput* out);
  void OnReply(const ProofReply& r, uint64_t now_ms, const Position& here, MissionState& state, TreeHasher& hasher,
               SyncOutput* out);
  void OnNotice(const ProofReply& r, uint64_t now_ms, const MissionState& state, SyncOutput* out);
  void OnOverheard(const ProofReply& r, uint64_t now_ms, const Position& here, MissionState& state, TreeHasher& hasher,
                   SyncOutput* out);
  Status CheckProof(const ProofReply& r, const MissionState& state, TreeHasher& hasher) const;
  void SendNotice(const ProofQuery& q, ReplyKind kind, uint64_t retry_after_ms, const Position& here,
                  const MissionState& state, SyncOutput* out);
  bool RecentlyProvedTo(uint64_t start, uint64_t end, bool with_path, const Position& asker, uint64_t now_ms,
                        uint64_t* window_left_ms) const;
  bool WantPaths(const MissionState& state) const;
  bool StillInRangeForAnAnswer(const Peer& p, uint64_t now_ms, const Position& here) const;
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
  // The peers heard from, by id ascending (the order MaybeQuery visits them
  // in), their ids apart from their state so that a lookup reads the ids
  // alone: at 10,000 robots a std::map's nodes, spread over the heap, made
  // PeerEntry 11% of the in-process runner's time (docs/scale.md).
  // Invariant: peer_ids_ is strictly ascending, one state per id.
  std::vector<RobotId> peer_ids_;
  std::vector<Peer> peer_state_;
  // At least every peer's claimed_index (claims only lowered are left in):
  // a bound that lets MaybeQuery skip its loop when no one can be asked.
  uint64_t max_claimed_index_ = 0;
  std::optional<Outstanding> outstanding_;
  struct Satisfied {
    RobotId peer;
    uint32_t query_id;
  };
  std::optional<Satisfied> satisfied_;  // the last query overheard replies completed
  uint32_t next_query_id_ = 1;
  std::optional<uint64_t> last_beacon_ms_;
  uint64_t last_beacon_index_ = 0;
  double total_tokens_ = 0;
  uint64_t total_tokens_ms_ = 0;
  bool total_tokens_init_ = false;
  std::optional<uint64_t> clock_ms_;  // the latest time seen, to notice the clock going back
  std::optional<uint64_t> last_tick_ms_;
  Position last_here_;
  double speed_mps_ = 0.15;  // ours, between the last two ticks
  std::array<RecentProof, kRecentProofs> recent_{};  // a ring of the last proofs sent
  size_t recent_next_ = 0;
  size_t recent_count_ = 0;
  double overheard_tokens_ = 0;
  uint64_t overheard_tokens_ms_ = 0;
  bool overheard_tokens_init_ = false;
};

}  // namespace swarmproof

#endif  // SWARMPROOF_SYNC_SYNC_ENGINE_H_
