// MissionTree: the encoded mission every robot holds, its "blueprint": the
// Merkle tree over the operations' leaf hashes, with no raw sensor or action
// string anywhere in it.
//
// It answers the two questions of the paper's protocol: does this evidence
// (h_s, h_a) match operation i (the Check behaviour), and what is the proof of
// operation i to send to a verifier. Verification of a received proof needs
// only the root, but a robot also binds the tree size it knows.
//
// Thread-safety: const methods may be called concurrently.
#ifndef SWARMPROOF_MISSION_MISSION_TREE_H_
#define SWARMPROOF_MISSION_MISSION_TREE_H_

#include <cstdint>
#include <span>
#include <vector>

#include "merkle/inclusion_proof.h"
#include "merkle/merkle_tree.h"
#include "mission/mission.h"
#include "mission/operation.h"
#include "util/result.h"

namespace swarmproof {

// What a prover sends: the evidence of one operation and its inclusion path.
struct OperationProof {
  OperationHashes evidence;
  InclusionProof inclusion;
};

class MissionTree {
 public:
  // REQUIRES: !mission.operations.empty()
  static MissionTree Encode(const Mission& mission, unsigned threads = 1);
  // Hashes each operation's leaf and builds the tree; large missions are
  // hashed on up to `threads` threads (0 = one per core).
  // REQUIRES: !ops.empty(), every digest of the algorithm's size
  static MissionTree FromOperations(TreeScheme scheme, HashAlgorithm algorithm, std::span<const OperationHashes> ops,
                                    unsigned threads = 1);
  // REQUIRES: leaf_hashes non-empty, a multiple of the digest size
  static MissionTree FromLeafHashes(TreeScheme scheme, HashAlgorithm algorithm, std::span<const uint8_t> leaf_hashes,
                                    unsigned threads = 1);
  // The mission whose tree `tree` is (one assembled from checked chunks,
  // merkle/tree_assembler.h).
  static MissionTree FromTree(MerkleTree tree) { return MissionTree(std::move(tree)); }

  TreeScheme scheme() const { return tree_.scheme(); }
  HashAlgorithm algorithm() const { return tree_.algorithm(); }
  uint64_t size() const { return tree_.size(); }
  size_t depth() const { return tree_.depth(); }
  Digest root() const { return tree_.root(); }
  const MerkleTree& tree() const { return tree_; }

  // True iff `evidence` is operation `index` of this mission: every digest
  // of the mission's size, and their leaf hash is leaf `index`.
  // REQUIRES: index < size()
  bool Matches(TreeHasher& hasher, uint64_t index, const OperationHashes& evidence) const;

  // The proof of operation `index`, given the evidence the prover holds.
  // REQUIRES: index < size()
  OperationProof Prove(uint64_t index, const OperationHashes& evidence) const;

  // Checks a received proof against this tree: its size must be this tree's
  // size and it must lead to this tree's root.
  Status Verify(TreeHasher& hasher, const OperationProof& proof) const;

 private:
  explicit MissionTree(MerkleTree tree) : tree_(std::move(tree)) {}
  MerkleTree tree_;
};

// Checks a proof against a root alone, as an outside verifier holding only
// the root does. The size is taken from the proof.
Status VerifyOperationProof(TreeHasher& hasher, const OperationProof& proof, const Digest& root);

}  // namespace swarmproof

#endif  // SWARMPROOF_MISSION_MISSION_TREE_H_
