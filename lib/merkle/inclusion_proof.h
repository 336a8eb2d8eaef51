// Inclusion proofs: verification that a leaf hash sits at a given index of a
// tree of a given size with a given root, as RFC 9162 section 2.1.3.2.
//
// The path is the list of sibling hashes from the leaf up to the root, as
// MerkleTree::InclusionPath produces it. Which side each sibling is on is not
// carried: it is derived from (index, size), so verification binds both. A
// path of the wrong length, or for another index or size, fails.
#ifndef SWARMPROOF_MERKLE_INCLUSION_PROOF_H_
#define SWARMPROOF_MERKLE_INCLUSION_PROOF_H_

#include <cstdint>
#include <span>
#include <vector>

#include "crypto/digest.h"
#include "merkle/tree_hasher.h"
#include "util/result.h"

namespace swarmproof {

struct InclusionProof {
  uint64_t index = 0;  // 0-based leaf index
  uint64_t size = 0;   // number of leaves in the tree
  std::vector<Digest> path;
};

// The number of path elements of leaf `index` in a tree of `size` leaves.
// REQUIRES: index < size
size_t InclusionPathLength(uint64_t index, uint64_t size);

// Recomputes the root from a leaf hash and its proof. Fails, with the reason,
// when the index is out of range, the path has the wrong length or holds a
// digest of the wrong size.
Result<Digest> RootFromInclusionProof(TreeHasher& hasher, const Digest& leaf_hash, const InclusionProof& proof);

// OkStatus() iff the proof leads from leaf_hash to `root`.
Status VerifyInclusion(TreeHasher& hasher, const Digest& leaf_hash, const InclusionProof& proof, const Digest& root);

}  // namespace swarmproof

#endif  // SWARMPROOF_MERKLE_INCLUSION_PROOF_H_
