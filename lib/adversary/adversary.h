// Adversary: a tampered robot, as a step function around an ordinary Robot,
// for testing and measuring what the protocol withstands. It exists so that
// every security claim of the sync protocol (lib/sync/sync_engine.h) is tested
// against real forgeries coming from a robot that sits in the swarm like any
// other: in the in-process runner (lib/sim) and as a `swarmd --adversary`
// process over DDS.
//
// A tampered robot is made attractive to verifiers: its beacons claim every
// operation of the mission, and it beacons every burst_period_ms (ten times
// as often as honest robots), so honest robots in range hear it first and
// query it first. It
// never performs an operation (its Robot has no actions and its sensor
// readings are dropped), so honest robots must still do the whole mission. It
// may hold what it legitimately learned: its Robot queries peers and checks
// their proofs like any robot, and it keeps every valid proof it overhears.
// Everything else it sends is chosen by its mode:
//
//   high-claim        claims n and answers no query
//   random-hashes     answers with random evidence and random paths
//   other-index       a valid proof of another operation than the one asked
//   index-changed     a valid proof with its index set to the one asked
//   size-changed      a valid proof with its tree size altered
//   interior-as-leaf  the two children of an interior node passed off as
//                     (h_s, h_a) of a leaf, with the node's own upper path
//   foreign-mission   a valid proof from another mission's tree, under this
//                     mission's root and under its own
//   replay            old proofs it holds or overheard: as duplicates in
//                     answer to queries, re-sent to peers that did not ask,
//                     and overheard replies replayed verbatim
//   flood             queries and unsolicited proofs far beyond rate limits
//   oversized         paths longer than any proof of the tree, up to the
//                     wire bound kMaxPathLength
//   mixed             all of the above in turn: the k-th query it receives is
//                     answered by the k-th mode of the cycle, and the
//                     unprompted sending (replay, flood) follows the cycle in
//                     time, one mode per `mixed_period_ms`
//
// Where a mode needs a valid proof and the adversary holds or has seen none
// of the right kind, it uses the tree's true path with random evidence: the
// forgery it can always build from the hashes every robot holds.
//
// Deterministic: all randomness comes from its own seeded Rng, so the same
// seed and inputs give the same messages. No I/O, no clock.
// Thread-safety: none.
#ifndef SWARMPROOF_ADVERSARY_ADVERSARY_H_
#define SWARMPROOF_ADVERSARY_ADVERSARY_H_

#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "robot/robot.h"
#include "util/rng.h"

namespace swarmproof {

enum class AdversaryMode : uint8_t {
  kHighClaim,
  kRandomHashes,
  kOtherIndex,
  kIndexChanged,
  kSizeChanged,
  kInteriorAsLeaf,
  kForeignMission,
  kReplay,
  kFlood,
  kOversized,
  kMixed,
};

// Every mode, in the order above; kMixed last.
std::span<const AdversaryMode> AllAdversaryModes();
// "high-claim", "random-hashes", ... as the command lines spell them.
std::string_view AdversaryModeName(AdversaryMode mode);
std::optional<AdversaryMode> ParseAdversaryMode(std::string_view name);

struct AdversaryConfig {
  AdversaryMode mode = AdversaryMode::kMixed;
  uint64_t seed = 0;
  // Unprompted sending (its beacons, flood, replay) comes in bursts, at most
  // one per burst_period_ms of the robot's clock however often it is stepped.
  uint64_t burst_period_ms = 100;
  uint32_t flood_per_burst = 16;    // flood: queries, and as many unsolicited proofs
  uint32_t replay_per_burst = 2;    // replay: old proofs re-sent
  uint64_t mixed_period_ms = 1000;  // mixed: how long each unprompted mode lasts
};

// What the adversary sent on top of its Robot's own (honest) traffic.
struct AdversaryCounters {
  uint64_t queries_received = 0;  // queries addressed to it
  uint64_t beacons_inflated = 0;  // its Robot's beacons, rewritten to claim n
  uint64_t beacons_sent = 0;      // its own beacons claiming n, one per burst
  uint64_t forged_sent = 0;       // replies that are not the true proof asked for
  uint64_t replayed_sent = 0;     // old proofs re-sent
  uint64_t flood_sent = 0;        // flood queries and proofs
  uint64_t proofs_overheard = 0;  // valid proofs it kept for later
  uint64_t wire_bytes_sent = 0;   // of everything above, as on the wire
};

class Adversary {
 public:
  explicit Adversary(AdversaryConfig config);

  // The configuration a tampered robot's Robot runs with: `config` without
  // actions, so that its controller (if any) only wanders and it can never
  // perform an operation.
  static RobotConfig TamperedRobotConfig(RobotConfig config);

  // One step of the tampered robot: its Robot steps on `in` minus the queries
  // addressed to it and minus its sensor readings; then its beacons are
  // inflated and its own forgeries added to `out`.
  // REQUIRES: robot.config().actions is empty (TamperedRobotConfig).
  void Step(Robot& robot, const RobotInput& in, RobotOutput* out);

  AdversaryMode mode() const { return config_.mode; }
  // The mode whose unprompted sending runs at `now_ms` (mode() unless mixed).
  AdversaryMode UnpromptedMode(uint64_t now_ms) const;
  const AdversaryCounters& counters() const { return counters_; }

 private:
  // The mission the material below belongs to.
  void Adopt(const std::shared_ptr<const MissionTree>& tree);
  void Overhear(const ProofReply& r);
  void Answer(const ProofQuery& q, AdversaryMode mode, const MissionState& state, const Position& here,
              SyncOutput* out);
  void SendUnprompted(AdversaryMode mode, const MissionState& state, const Position& here, SyncOutput* out);
  void Emit(PeerMessage m, uint64_t* counter, SyncOutput* out);

  // Forgery material.
  Digest RandomDigest();
  OperationHashes RandomEvidence();
  // A valid proof of operation k if it holds or has seen one.
  std::optional<OperationProof> TrueProof(const MissionState& state, uint64_t k) const;
  // TrueProof(k), or the tree's true path of k with random evidence.
  OperationProof BestProof(const MissionState& state, uint64_t k);
  // Indices of the valid proofs it holds or has seen.
  std::vector<uint64_t> KnownIndices(const MissionState& state) const;
  // An interior node's children as evidence, with the node's upper path.
  std::vector<OperationProof> InteriorAsLeaf(const MissionState& state, uint64_t asked);
  const MissionTree& ForeignTree(const MissionState& state);
  RobotId SomePeer(RobotId fallback);

  AdversaryConfig config_;
  world::Rng rng_;
  RobotId own_id_ = 0;
  AdversaryCounters counters_;
  uint64_t queries_answered_ = 0;  // for mixed's per-query cycle
  std::optional<uint64_t> last_burst_ms_;
  std::shared_ptr<const MissionTree> tree_;
  std::optional<TreeHasher> hasher_;
  std::map<uint64_t, OperationProof> seen_;  // valid proofs overheard, by index
  std::deque<ProofReply> overheard_;         // recent valid replies, verbatim
  std::vector<RobotId> peers_;               // robots heard, for unsolicited sends
  std::optional<MissionTree> foreign_;       // another mission of the same size
  std::vector<OperationHashes> foreign_evidence_;
};

}  // namespace swarmproof

#endif  // SWARMPROOF_ADVERSARY_ADVERSARY_H_
