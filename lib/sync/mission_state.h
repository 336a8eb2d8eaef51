// MissionState: how far one robot has got with its mission. It holds the
// robot's copy of the tree, the working operation index i, and for every
// completed operation the evidence (h_s, h_a [, h_l]) and where it came from:
// performed by this robot, or learned from a peer's proof.
//
// Invariants: operations [0, i) are complete and i <= n; the evidence of each
// completed operation k hashes to leaf k of the tree. Nothing enters the state
// without passing that check, so a state can always prove what it holds.
//
// Thread-safety: none; one robot, one thread.
#ifndef SWARMPROOF_SYNC_MISSION_STATE_H_
#define SWARMPROOF_SYNC_MISSION_STATE_H_

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "mission/mission_tree.h"
#include "sync/messages.h"
#include "util/result.h"

namespace swarmproof {

// The numeric values are stored in state files: never reuse one.
enum class Origin : uint8_t {
  kPerformed = 1,  // this robot sensed and acted
  kLearned = 2,    // a peer proved it
};

struct OperationRecord {
  OperationHashes evidence;
  Origin origin = Origin::kPerformed;
  RobotId from = 0;  // the robot that performed it, or the peer that proved it
};

class MissionState {
 public:
  // REQUIRES: tree != nullptr
  explicit MissionState(std::shared_ptr<const MissionTree> tree) : tree_(std::move(tree)) {}

  const MissionTree& tree() const { return *tree_; }
  const std::shared_ptr<const MissionTree>& shared_tree() const { return tree_; }
  uint64_t index() const { return records_.size(); }
  uint64_t size() const { return tree_->size(); }
  bool done() const { return index() == size(); }
  const std::vector<OperationRecord>& records() const { return records_; }
  uint64_t performed() const { return performed_; }

  // Completes operation index() with `evidence`. Fails, changing nothing, when
  // the mission is done or the evidence is not that operation.
  Status Complete(TreeHasher& hasher, const OperationHashes& evidence, Origin origin, RobotId from);

  // A state on `tree` that holds the first `keep` operations of `from` (all
  // it holds, if fewer), with their evidence and origin: how a robot moves
  // to the next version of its mission (mission_update.h). Each record is
  // checked again against `tree`; fails, with the operation that does not
  // match, if one is not the same operation there.
  // REQUIRES: tree != nullptr
  static Result<MissionState> Carry(std::shared_ptr<const MissionTree> tree, const MissionState& from, uint64_t keep);

  // The proof of completed operation k, to send to a verifier.
  // REQUIRES: k < index()
  OperationProof Prove(uint64_t k) const { return tree_->Prove(k, records_[k].evidence); }

 private:
  std::shared_ptr<const MissionTree> tree_;
  std::vector<OperationRecord> records_;
  uint64_t performed_ = 0;
};

// State files: a MissionState as bytes, and back.
//
//   "SWPSTATE" | version 1 | hash algorithm | 6 zero bytes | root (|H|) |
//   i (u64 LE) | i records: origin (1), from (u32 LE), has_l (1), h_s, h_a
//   [, h_l] | SHA-256 of all bytes before it
// (the magic, version and checksum frame it as crypto/framed_file.h says)
//
// Decoding checks the checksum, that the root is the tree's, and every
// record's evidence against the tree, so a truncated, corrupted or tampered
// file is refused as a whole, with the reason.
std::vector<uint8_t> EncodeMissionState(const MissionState& state);
Result<MissionState> DecodeMissionState(std::shared_ptr<const MissionTree> tree, std::span<const uint8_t> bytes);

}  // namespace swarmproof

#endif  // SWARMPROOF_SYNC_MISSION_STATE_H_
