#include "mission/mission_tree.h"

#include <algorithm>
#include <string>
#include <thread>

namespace swarmproof {
namespace {

// As in MerkleTree::Build: below this, a thread costs more than it saves.
constexpr size_t kParallelLeaves = 8192;

}  // namespace

MissionTree MissionTree::FromLeafHashes(TreeScheme scheme, HashAlgorithm algorithm, std::vector<uint8_t> leaf_hashes,
                                        unsigned threads) {
  return MissionTree(MerkleTree::Build(scheme, algorithm, std::move(leaf_hashes), threads));
}

MissionTree MissionTree::FromOperations(TreeScheme scheme, HashAlgorithm algorithm,
                                        std::span<const OperationHashes> ops, unsigned threads) {
  const size_t h = DigestSize(algorithm);
  std::vector<uint8_t> leaves(ops.size() * h);
  auto hash_range = [&](size_t begin, size_t end) {
    TreeHasher th(scheme, algorithm);
    for (size_t i = begin; i < end; ++i) OperationLeafHash(th, ops[i], leaves.data() + i * h);
  };
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  if (threads > 1 && ops.size() >= kParallelLeaves) {
    const size_t mid = ops.size() / 2;
    std::thread helper(hash_range, mid, ops.size());
    hash_range(0, mid);
    helper.join();
  } else {
    hash_range(0, ops.size());
  }
  return FromLeafHashes(scheme, algorithm, std::move(leaves), threads);
}

MissionTree MissionTree::Encode(const Mission& mission, unsigned threads) {
  Hasher hasher(mission.hash);
  std::vector<OperationHashes> ops;
  ops.reserve(mission.operations.size());
  for (const Operation& op : mission.operations) ops.push_back(HashOperation(hasher, op));
  return FromOperations(mission.scheme, mission.hash, ops, threads);
}

bool MissionTree::Matches(TreeHasher& hasher, uint64_t index, const OperationHashes& evidence) const {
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
    return Error{"proof is for a tree of " + std::to_string(proof.inclusion.size) + " operations, the mission has " +
                 std::to_string(size())};
  }
  return VerifyOperationProof(hasher, proof, root());
}

Status VerifyOperationProof(TreeHasher& hasher, const OperationProof& proof, const Digest& root) {
  const size_t h = hasher.digest_size();
  const OperationHashes& e = proof.evidence;
  if (e.h_s.size() != h || e.h_a.size() != h || (e.h_l && e.h_l->size() != h)) {
    return Error{"evidence hashes are not " + std::to_string(h) + "-byte " + std::string(HashAlgorithmName(hasher.algorithm())) + " digests"};
  }
  return VerifyInclusion(hasher, OperationLeafHash(hasher, e), proof.inclusion, root);
}

}  // namespace swarmproof
