#include "merkle/chunk_proof.h"

#include <algorithm>

#include "merkle/inclusion_proof.h"

namespace swarmproof {
namespace {

ChunkError Fail(ChunkFailure f, std::string m) { return {f, std::move(m)}; }

std::string N(uint64_t v) { return std::to_string(v); }

// The level of the node whose subtree is a chunk: a tree shallower than the
// width is a single chunk, under the root.
size_t ChunkLevel(const MerkleTree& tree, unsigned chunk_log2) { return std::min<size_t>(chunk_log2, tree.depth()); }

}  // namespace

std::string_view ChunkFailureName(ChunkFailure f) {
  switch (f) {
    case ChunkFailure::kWrongTreeSize: return "wrong tree size";
    case ChunkFailure::kWrongWidth: return "wrong chunk width";
    case ChunkFailure::kIndexOutOfRange: return "index out of range";
    case ChunkFailure::kWrongLeafCount: return "wrong leaf count";
    case ChunkFailure::kBadDigestSize: return "bad digest size";
    case ChunkFailure::kPathTooShort: return "path too short";
    case ChunkFailure::kPathTooLong: return "path too long";
    case ChunkFailure::kRootMismatch: return "root mismatch";
  }
  return "unknown";
}

uint64_t ChunkCount(uint64_t tree_size, unsigned chunk_log2) { return ((tree_size - 1) >> chunk_log2) + 1; }

uint64_t ChunkLeafCount(uint64_t tree_size, unsigned chunk_log2, uint64_t index) {
  const uint64_t begin = index << chunk_log2, width = uint64_t{1} << chunk_log2;
  return std::min(tree_size - begin, width);
}

size_t ChunkPathLength(uint64_t tree_size, unsigned chunk_log2, uint64_t index) {
  return InclusionPathLength(index, ChunkCount(tree_size, chunk_log2));
}

std::span<const uint8_t> ChunkLeaves(const MerkleTree& tree, unsigned chunk_log2, uint64_t index) {
  // Leaves are the first n stored nodes, in order.
  const uint64_t begin = index << chunk_log2;
  return {tree.Node(0, begin), ChunkLeafCount(tree.size(), chunk_log2, index) * tree.digest_size()};
}

void ChunkPath(const MerkleTree& tree, unsigned chunk_log2, uint64_t index, std::vector<Digest>* path) {
  path->clear();
  const uint64_t n = tree.size();
  for (size_t level = ChunkLevel(tree, chunk_log2); level < tree.depth(); ++level, index >>= 1) {
    const uint64_t sibling = index ^ 1, level_size = ((n - 1) >> level) + 1;
    if (sibling < level_size) path->push_back(Digest({tree.Node(level, sibling), tree.digest_size()}));
  }
}

TreeChunk ProveChunk(const MerkleTree& tree, unsigned chunk_log2, uint64_t index) {
  TreeChunk c;
  c.chunk_log2 = chunk_log2;
  c.index = index;
  c.tree_size = tree.size();
  const std::span<const uint8_t> leaves = ChunkLeaves(tree, chunk_log2, index);
  c.leaves.assign(leaves.begin(), leaves.end());
  ChunkPath(tree, chunk_log2, index, &c.path);
  return c;
}

std::optional<ChunkError> CheckChunkShape(const TreeChunk& c, const ChunkTarget& t, size_t h) {
  if (t.root.size() != h) return Fail(ChunkFailure::kBadDigestSize, "the signed root is not a " + N(h) + "-byte digest");
  if (t.tree_size == 0 || c.tree_size != t.tree_size) {
    return Fail(ChunkFailure::kWrongTreeSize,
                "the chunk is of a tree of " + N(c.tree_size) + " leaves, the signed tree has " + N(t.tree_size));
  }
  if (c.chunk_log2 != t.chunk_log2) {
    return Fail(ChunkFailure::kWrongWidth, "the chunk is 2^" + N(c.chunk_log2) + " leaves wide, 2^" +
                                               N(t.chunk_log2) + " were asked for");
  }
  const uint64_t chunks = ChunkCount(t.tree_size, t.chunk_log2);
  if (c.index >= chunks) {
    return Fail(ChunkFailure::kIndexOutOfRange,
                "chunk " + N(c.index) + " of a tree cut into " + N(chunks) + " chunks");
  }
  const uint64_t count = ChunkLeafCount(t.tree_size, t.chunk_log2, c.index);
  if (c.leaves.size() % h != 0 || c.leaves.size() / h != count) {
    return Fail(ChunkFailure::kWrongLeafCount, "chunk " + N(c.index) + " holds " + N(c.leaves.size()) +
                                                   " bytes of leaves, it must hold " + N(count) + " leaves of " +
                                                   N(h) + " bytes");
  }
  for (const Digest& d : c.path) {
    if (d.size() != h) return Fail(ChunkFailure::kBadDigestSize, "a path element is not a " + N(h) + "-byte digest");
  }
  const size_t expected = ChunkPathLength(t.tree_size, t.chunk_log2, c.index);
  if (c.path.size() < expected) {
    return Fail(ChunkFailure::kPathTooShort,
                "the path has " + N(c.path.size()) + " hashes, chunk " + N(c.index) + " needs " + N(expected));
  }
  if (c.path.size() > expected) {
    return Fail(ChunkFailure::kPathTooLong,
                "the path has " + N(c.path.size()) + " hashes, chunk " + N(c.index) + " needs " + N(expected));
  }
  return std::nullopt;
}

std::optional<ChunkError> CheckChunkPath(TreeHasher& hasher, const TreeChunk& c, const Digest& subtree_root,
                                         const ChunkTarget& t) {
  // Above the chunks' level the tree is RFC 9162's over ceil(n / 2^w)
  // nodes, the chunk's subtree root being node k of them.
  const InclusionProof proof{c.index, ChunkCount(t.tree_size, t.chunk_log2), c.path};
  auto root = RootFromInclusionProof(hasher, subtree_root, proof);
  if (!root.ok()) return Fail(ChunkFailure::kRootMismatch, root.error());  // unreachable after CheckChunkShape
  if (!(*root == t.root)) {
    return Fail(ChunkFailure::kRootMismatch, "chunk " + N(c.index) + " leads to root " + root->hex().substr(0, 16) +
                                                 "..., not the signed root " + t.root.hex().substr(0, 16) + "...");
  }
  return std::nullopt;
}

std::optional<ChunkError> CheckChunk(TreeHasher& hasher, const TreeChunk& c, const ChunkTarget& t) {
  if (auto e = CheckChunkShape(c, t, hasher.digest_size())) return e;
  // The chunk's leaves in RFC 9162's shape are a tree of their own, whose
  // root is the subtree's (merkle_tree.h): build it rather than hash twice.
  const MerkleTree subtree = MerkleTree::Build(hasher.scheme(), hasher.algorithm(), c.leaves);
  return CheckChunkPath(hasher, c, subtree.root(), t);
}

Status VerifyChunk(TreeHasher& hasher, const TreeChunk& c, const ChunkTarget& t) {
  auto e = CheckChunk(hasher, c, t);
  if (!e) return OkStatus();
  return Error{"tree chunk refused (" + std::string(ChunkFailureName(e->failure)) + "): " + e->message,
               e->failure == ChunkFailure::kRootMismatch ? ErrorCode::kMismatch : ErrorCode::kInvalidArgument};
}

}  // namespace swarmproof
