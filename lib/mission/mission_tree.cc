#include "mission/mission_tree.h"

#include <string>

namespace swarmproof {

MissionTree MissionTree::FromLeafHashes(TreeScheme scheme, HashAlgorithm algorithm, std::span<const uint8_t> leaf_hashes,
                                        unsigned threads) {
  return MissionTree(MerkleTree::Build(scheme, algorithm, leaf_hashes, threads));
}

MissionTree MissionTree::FromOperations(TreeScheme scheme, HashAlgorithm algorithm,
                                        std::span<const OperationHashes> ops, unsigned threads) {
  // Each leaf is hashed straight into the tree's storage, by whichever of
  // the build's threads owns it: no leaf buffer to fill, then copy.
  const size_t h = DigestSize(algorithm);
  auto hash_leaves = [ops, h](TreeHasher& th, uint64_t begin, uint64_t end, uint8_t* out) {
    for (uint64_t i = begin; i < end; ++i, out += h) OperationLeafHash(th, ops[i], out);
  };
  return MissionTree(MerkleTree::Build(scheme, algorithm, ops.size(), hash_leaves, threads));
}

MissionTree MissionTree::Encode(const Mission& mission, unsigned threads) {
  Hasher hasher(mission.hash);
  std::vector<OperationHashes> ops;
  ops.reserve(mission.operations.size());
  for (const Operation& op : mission.operations) ops.push_back(HashOperation(hasher, op));
  return FromOperations(mission.scheme, mission.hash, ops, threads);
}

bool MissionTree::Matches(TreeHasher& hasher, uint64_t index, const OperationHashes& evidence) const {
  // Digests of the wrong size are refused before hashing: H(0x00 || h_s ||
  // h_a) alone cannot tell a 31-byte h_s and a 33-byte h_a from the true
  // pair, so bytes moved across the boundary would match the leaf.
  const size_t h = hasher.digest_size();
  if (evidence.h_s.size() != h || evidence.h_a.size() != h || (evidence.h_l && evidence.h_l->size() != h)) return false;
  return OperationLeafHash(hasher, evidence) == tree_.leaf(index);
}

OperationProof MissionTree::Prove(uint64_t index, const OperationHashes& evidence) const {
  OperationProof p;
  p.evidence = evidence;
  p.inclusion.index = index;
  p.inclusion.size = tree_.size();
  tree_.InclusionPath(index, &p.inclusion.path);
  return p;
}

Status MissionTree::Verify(TreeHasher& hasher, const OperationProof& proof) const {
  if (proof.inclusion.size != size()) {
    return Error::Mismatch("proof is for a tree of " + std::to_string(proof.inclusion.size) + " operations, the mission has " +
                           std::to_string(size()));
  }
  return VerifyOperationProof(hasher, proof, root());
}

Status VerifyOperationProof(TreeHasher& hasher, const OperationProof& proof, const Digest& root) {
  const size_t h = hasher.digest_size();
  const OperationHashes& e = proof.evidence;
  if (e.h_s.size() != h || e.h_a.size() != h || (e.h_l && e.h_l->size() != h)) {
    return Error::InvalidArgument("evidence hashes are not " + std::to_string(h) + "-byte " +
                                  std::string(HashAlgorithmName(hasher.algorithm())) + " digests");
  }
  return VerifyInclusion(hasher, OperationLeafHash(hasher, e), proof.inclusion, root);
}

}  // namespace swarmproof
