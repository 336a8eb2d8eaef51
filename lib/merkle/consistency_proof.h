// Consistency proofs: evidence that a tree of old_size leaves is a prefix of
// a tree of new_size leaves, given only the two roots, as RFC 9162 section
// 2.1.4 (PROOF(m, D[n]) and its verification, 2.1.4.2).
//
// MerkleTree is RFC 9162 shaped under both schemes (merkle_tree.h: the left
// subtree of every node holds the largest power of two of leaves below its
// count; the bottom-up build with promoted odd nodes yields exactly that), so
// the RFC's definitions apply as written; only the node rule differs by
// scheme (tree_hasher.h), and the hasher passed in supplies it. Under the
// `paper` scheme the proof inherits that scheme's weakness: without domain
// separation an interior node can pose as a leaf, so "prefix" then holds only
// for a verifier that also knows the leaf count, which both sizes here bind.
//
// Every failure says why, as a ConsistencyFailure a caller can act on and a
// one-line message. A proof is refused unless 1 <= old_size <= new_size, the
// proof has exactly the length (old_size, new_size) requires, every element is
// a digest of the hasher's size, and it recomputes both roots. The empty tree
// (old_size 0) is refused: a mission always has an operation, and the RFC's
// "anything extends nothing" would let a proof say nothing at all.
//
// Thread-safety: free functions; the hasher belongs to the caller.
#ifndef SWARMPROOF_MERKLE_CONSISTENCY_PROOF_H_
#define SWARMPROOF_MERKLE_CONSISTENCY_PROOF_H_

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "crypto/digest.h"
#include "merkle/merkle_tree.h"
#include "merkle/tree_hasher.h"
#include "util/result.h"

namespace swarmproof {

struct ConsistencyProof {
  uint64_t old_size = 0;
  uint64_t new_size = 0;
  std::vector<Digest> path;
};

// Why a consistency proof is refused. The numeric values are not stored.
enum class ConsistencyFailure : uint8_t {
  kOldSizeZero,        // old_size is 0
  kOldLargerThanNew,   // the new tree claims fewer leaves than the old
  kWrongLength,        // the path is not the length (old_size, new_size) needs
  kBadDigestSize,      // a path element or root is not a digest of the hash's size
  kOldRootMismatch,    // the path does not lead to the old root
  kNewRootMismatch,    // the path does not lead to the new root
};
std::string_view ConsistencyFailureName(ConsistencyFailure f);

struct ConsistencyError {
  ConsistencyFailure failure;
  std::string message;
};

// The number of path elements of PROOF(old_size, D[new_size]).
// REQUIRES: 1 <= old_size <= new_size
size_t ConsistencyPathLength(uint64_t old_size, uint64_t new_size);

// PROOF(old_size, D[tree.size()]), taken from the tree's stored nodes.
// REQUIRES: 1 <= old_size <= tree.size()
ConsistencyProof ProveConsistency(const MerkleTree& tree, uint64_t old_size);

// nullopt iff the proof shows that old_root, of old_size leaves, is a prefix
// of new_root, of new_size leaves.
std::optional<ConsistencyError> CheckConsistency(TreeHasher& hasher, const ConsistencyProof& proof,
                                                 const Digest& old_root, const Digest& new_root);

// The same as a Status: kInvalidArgument for malformed proofs (sizes, length,
// digest sizes), kMismatch for proofs that do not lead to the roots.
Status VerifyConsistency(TreeHasher& hasher, const ConsistencyProof& proof, const Digest& old_root,
                         const Digest& new_root);

}  // namespace swarmproof

#endif  // SWARMPROOF_MERKLE_CONSISTENCY_PROOF_H_
