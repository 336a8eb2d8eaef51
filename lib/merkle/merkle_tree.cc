#include "merkle/merkle_tree.h"

#include <algorithm>
#include <thread>

namespace swarmproof {
namespace {

// Below this many pairs a level is hashed on one thread: starting a thread
// costs tens of microseconds, about as much as hashing a few hundred nodes.
constexpr uint64_t kParallelPairs = 4096;

}  // namespace

MerkleTree::MerkleTree(TreeScheme scheme, HashAlgorithm algorithm)
    : scheme_(scheme), algorithm_(algorithm), digest_size_(DigestSize(algorithm)) {}

MerkleTree MerkleTree::Build(TreeScheme scheme, HashAlgorithm algorithm, std::vector<uint8_t> leaf_hashes,
                             unsigned threads) {
  MerkleTree t(scheme, algorithm);
  const size_t h = t.digest_size_;
  const uint64_t n = leaf_hashes.size() / h;
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());

  // Exactly 2n - 1 digests: reserve first so growth does not over-allocate.
  t.nodes_.reserve((2 * n - 1) * h);
  t.nodes_.assign(leaf_hashes.begin(), leaf_hashes.end());
  t.nodes_.resize((2 * n - 1) * h);
  t.level_size_.push_back(n);
  t.level_stored_.push_back(n);
  t.level_offset_.push_back(0);
  uint64_t next_offset = n;

  while (t.level_size_.back() > 1) {
    const size_t level = t.level_size_.size() - 1;
    const uint64_t count = t.level_size_.back();
    const uint64_t pairs = count / 2;
    uint8_t* out = t.nodes_.data() + next_offset * h;
    // Hashes pairs [begin, end) of `level`; Node() resolves the one right
    // child per level that may be a promoted node.
    auto hash_range = [&t, level, out, h](TreeHasher& th, uint64_t begin, uint64_t end) {
      for (uint64_t k = begin; k < end; ++k) {
        th.NodeHash(t.Node(level, 2 * k), t.Node(level, 2 * k + 1), out + k * h);
      }
    };
    if (threads > 1 && pairs >= kParallelPairs) {
      const uint64_t mid = pairs / 2;
      std::thread helper([&hash_range, &t, mid, pairs] {
        TreeHasher th(t.scheme_, t.algorithm_);
        hash_range(th, mid, pairs);
      });
      TreeHasher th(t.scheme_, t.algorithm_);
      hash_range(th, 0, mid);
      helper.join();
    } else {
      TreeHasher th(t.scheme_, t.algorithm_);
      hash_range(th, 0, pairs);
    }
    t.level_size_.push_back(count - pairs);
    t.level_stored_.push_back(pairs);
    t.level_offset_.push_back(next_offset);
    next_offset += pairs;
  }
  return t;
}

const uint8_t* MerkleTree::Node(size_t level, uint64_t index) const {
  // A node past the stored ones is the promoted last node of the level below.
  while (index >= level_stored_[level]) {
    --level;
    index *= 2;
  }
  return nodes_.data() + (level_offset_[level] + index) * digest_size_;
}

void MerkleTree::InclusionPath(uint64_t index, std::vector<Digest>* path) const {
  path->clear();
  for (size_t level = 0; level < depth(); ++level) {
    const uint64_t sibling = index ^ 1;
    if (sibling < level_size_[level]) path->emplace_back(std::span<const uint8_t>(Node(level, sibling), digest_size_));
    index >>= 1;
  }
}

}  // namespace swarmproof
