// MerkleTree: a complete Merkle tree over n >= 1 leaf hashes, shaped as RFC
// 9162 section 2.1.1 (the left subtree of any node holds the largest power of
// two of leaves strictly below the node's count), able to produce the
// inclusion path of any leaf.
//
// Storage is flat: one buffer holding each level in turn, leaves first. Built
// bottom-up, RFC 9162's shape is the one where the last node of a level with
// an odd count is promoted unchanged to the next level. A promoted node is not
// stored again, so the buffer holds exactly 2n - 1 digests: each pairing of
// two nodes into one removes one node from the count.
//
// Invariants: size() >= 1; every stored interior node equals
// NodeHash(left child, right child) under the tree's scheme.
//
// Building is the costly operation (2n - 1 hashes, two SHA-256 blocks each;
// docs/table1.md measures it): leaves are hashed straight into the node storage,
// which is never zero-filled and comes in huge pages when large (PageAllocator),
// and a parallel build starts its threads once; they claim pair-aligned
// chunks of leaves in turn and hash each chunk's subtree, so they need no
// synchronisation but the claims and the final join.
//
// A tree can also be put together from aligned chunks of its leaves, each
// checked against a signed root before it is kept (merkle/tree_assembler.h):
// the assembler writes each chunk and its subtree straight into the storage a
// built tree would have, so the assembled tree is the same 2n - 1 digests.
//
// Thread-safety: const methods may be called concurrently.
#ifndef SWARMPROOF_MERKLE_MERKLE_TREE_H_
#define SWARMPROOF_MERKLE_MERKLE_TREE_H_

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "crypto/digest.h"
#include "merkle/tree_hasher.h"
#include "util/page_allocator.h"

namespace swarmproof {

class MerkleTree {
 public:
  // Builds the tree over leaf_hashes, a concatenation of n digests of the
  // algorithm's size, copied into the tree's storage (a caller's buffer is
  // never copied whole first: decoding a tree file holds the file and the
  // tree, not a third copy of the leaves). Uses up to `threads` threads for
  // large trees (0 = one per hardware core).
  // REQUIRES: leaf_hashes non-empty, its size a multiple of the digest size.
  static MerkleTree Build(TreeScheme scheme, HashAlgorithm algorithm, std::span<const uint8_t> leaf_hashes,
                          unsigned threads = 1);

  // Writes the hashes of leaves [begin, end) to out, digest_size() bytes
  // each, out pointing at leaf `begin`'s slot; `hasher` belongs to the
  // calling thread.
  using LeafFiller = std::function<void(TreeHasher& hasher, uint64_t begin, uint64_t end, uint8_t* out)>;

  // Builds the tree over n leaves that `fill` hashes directly into the tree's
  // storage, with no intermediate leaf buffer. fill is called on disjoint
  // ranges that together cover [0, n): in one call on one thread, or, for a
  // large tree built on up to `threads` threads (0 = one per hardware core),
  // in several calls made concurrently, each with its own thread's hasher.
  // An exception thrown by fill propagates to the caller.
  // REQUIRES: n >= 1; fill writes every byte of its range, and is safe to call
  // concurrently on disjoint ranges.
  static MerkleTree Build(TreeScheme scheme, HashAlgorithm algorithm, uint64_t n, const LeafFiller& fill,
                          unsigned threads = 1);

  TreeScheme scheme() const { return scheme_; }
  HashAlgorithm algorithm() const { return algorithm_; }
  size_t digest_size() const { return digest_size_; }
  uint64_t size() const { return level_size_[0]; }
  // Number of levels above the leaves: ceil(log2 n); 0 for a single leaf.
  size_t depth() const { return level_size_.size() - 1; }
  Digest root() const { return Digest({Node(depth(), 0), digest_size_}); }

  // REQUIRES: index < size()
  Digest leaf(uint64_t index) const { return Digest({Node(0, index), digest_size_}); }
  // The node at `index` in `level` (0 = leaves), resolving promoted nodes.
  // REQUIRES: level <= depth(), index < level size
  const uint8_t* Node(size_t level, uint64_t index) const;

  // Sibling hashes from the leaf up to the root (RFC 9162's PATH(m, D[n])).
  // Allocates only if *path has too little capacity.
  // REQUIRES: index < size()
  void InclusionPath(uint64_t index, std::vector<Digest>* path) const;

  // Bytes held by the tree's node storage.
  size_t memory_bytes() const { return nodes_.capacity(); }

 private:
  // Sizes every level of a tree of n leaves and allocates (without
  // initialising) the node storage.
  MerkleTree(TreeScheme scheme, HashAlgorithm algorithm, uint64_t n);

  friend class TreeAssembler;

  // Pairs at `level`: the number of nodes stored at level + 1.
  uint64_t Pairs(size_t level) const { return level_stored_[level + 1]; }
  // Hashes pairs [begin, end) of `level` into level + 1.
  // REQUIRES: the children of those pairs are hashed.
  void HashPairs(TreeHasher& hasher, size_t level, uint64_t begin, uint64_t end);
  // Hashes levels [0, levels) above the stored leaves [begin, end), so that
  // their subtree's root is Node(levels, begin >> levels). Touches only the
  // nodes over those leaves: the promoted last node of a level, and
  // everything below it, belong to the last range, so disjoint ranges can be
  // hashed in any order, or concurrently.
  // REQUIRES: levels <= depth(); begin a multiple of 2^levels; end ==
  // min(size(), begin + 2^levels); leaves [begin, end) written.
  void HashSubtree(TreeHasher& hasher, size_t levels, uint64_t begin, uint64_t end);
  uint8_t* MutableLeaf(uint64_t index) { return nodes_.data() + index * digest_size_; }

  TreeScheme scheme_;
  HashAlgorithm algorithm_;
  size_t digest_size_;
  std::vector<uint8_t, PageAllocator<uint8_t>> nodes_;  // all stored levels, leaves first
  std::vector<uint64_t> level_size_;    // nodes per level, promoted included
  std::vector<uint64_t> level_stored_;  // nodes per level actually stored
  std::vector<uint64_t> level_offset_;  // first stored node of each level
};

}  // namespace swarmproof

#endif  // SWARMPROOF_MERKLE_MERKLE_TREE_H_
