#include "merkle/tree_assembler.h"

#include <algorithm>
#include <cstring>
#include <string>

namespace swarmproof {

TreeAssembler::TreeAssembler(TreeScheme scheme, HashAlgorithm algorithm, const ChunkTarget& target)
    : target_(target),
      hasher_(scheme, algorithm),
      // The storage of the finished tree, uninitialised: each chunk writes its own.
      tree_(MerkleTree(scheme, algorithm, target.tree_size)),
      chunk_level_(std::min<size_t>(target.chunk_log2, tree_->depth())),
      held_(ChunkCount(target.tree_size, target.chunk_log2), false) {}

std::vector<uint64_t> TreeAssembler::Missing(size_t max, const std::function<bool(uint64_t)>& skip) const {
  std::vector<uint64_t> out;
  for (uint64_t k = first_missing_; k < held_.size() && out.size() < max; ++k) {
    if (!held_[k] && !(skip && skip(k))) out.push_back(k);
  }
  return out;
}

TreeAssembler::Verdict TreeAssembler::Offer(const TreeChunk& c) {
  const size_t h = hasher_.digest_size();
  if (auto e = CheckChunkShape(c, target_, h)) return {Verdict::Kind::kRefused, std::move(e)};
  if (held_[c.index]) return {Verdict::Kind::kAlreadyHeld, std::nullopt};
  MerkleTree& t = *tree_;
  // Checked in place: these slots and the subtree's nodes are this chunk's
  // alone, and unheld until the path checks.
  const uint64_t begin = c.index << target_.chunk_log2;
  const uint64_t end = begin + c.leaves.size() / h;
  std::memcpy(t.MutableLeaf(begin), c.leaves.data(), c.leaves.size());
  t.HashSubtree(hasher_, chunk_level_, begin, end);
  const Digest subtree_root({t.Node(chunk_level_, c.index), h});
  if (auto e = CheckChunkPath(hasher_, c, subtree_root, target_)) return {Verdict::Kind::kRefused, std::move(e)};
  held_[c.index] = true;
  ++held_count_;
  while (first_missing_ < held_.size() && held_[first_missing_]) ++first_missing_;
  return {Verdict::Kind::kKept, std::nullopt};
}

Result<MerkleTree> TreeAssembler::Finish() {
  MerkleTree& t = *tree_;
  // Every chunk's subtree is hashed: what is left is one node per chunk and
  // the levels above, as a build's last phase.
  for (size_t level = chunk_level_; level < t.depth(); ++level) t.HashPairs(hasher_, level, 0, t.Pairs(level));
  if (!(t.root() == target_.root)) {
    return Error::Mismatch("the assembled tree's root " + t.root().hex().substr(0, 16) + "... is not the signed " +
                           target_.root.hex().substr(0, 16) + "...");
  }
  MerkleTree out = std::move(t);
  tree_.reset();
  return out;
}

size_t TreeAssembler::memory_bytes() const {
  return (tree_ ? tree_->memory_bytes() : 0) + held_.capacity() / 8;
}

}  // namespace swarmproof
