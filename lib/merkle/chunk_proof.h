// Chunk proofs: evidence that a run of leaf hashes is exactly the leaves of
// one aligned stretch of a tree with a given root and size, so that a tree can
// be fetched piece by piece from peers nobody trusts and each piece checked
// before it is kept (merkle/tree_assembler.h puts them together).
//
// Chunk k of width C = 2^w of a tree of n leaves is the leaves
// [k C, min((k + 1) C, n)). In RFC 9162's shape (merkle_tree.h; both of this
// project's schemes) every such range is the subtree under one node at level
// min(w, depth): a full subtree of C leaves, or, for a short last chunk, the
// right edge that the bottom-up build promotes into that node. Above level w
// the tree is the RFC 9162 tree over its ceil(n / C) level-w nodes, so the
// chunk's path to the root is exactly the inclusion path (RFC 9162 section
// 2.1.3) of node k in a tree of ceil(n / C) leaves, and its verification is
// the RFC's: recompute the chunk's subtree root from its leaves (MTH of the
// range, section 2.1.1), then walk the path with sides derived from
// (k, ceil(n / C)), and compare with the signed root.
//
// What a chunk states is (w, k, n), its leaves and its path; the verifier
// takes the root and n from a signed tree head and w from what it asked for,
// so a chunk cannot choose where it starts (it is named by its index, never
// by a leaf offset: there is no misaligned chunk to refuse) nor how many
// leaves it holds (fixed by w, k and n). The leaf count is what keeps the
// `paper` scheme's weakness out: without domain separation the 64 bytes of an
// interior node's children hash to the node as a leaf, so a "chunk" of one
// leaf could stand for two; with the count fixed it cannot.
//
// Every refusal says why, as a ChunkFailure a caller can act on and a
// one-line message. A peer whose chunk is refused for any reason sent bytes
// no honest holder of the signed tree sends: it is a forger.
//
// Thread-safety: free functions; the hasher belongs to the caller.
#ifndef SWARMPROOF_MERKLE_CHUNK_PROOF_H_
#define SWARMPROOF_MERKLE_CHUNK_PROOF_H_

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "crypto/digest.h"
#include "merkle/merkle_tree.h"
#include "merkle/tree_hasher.h"
#include "util/result.h"

namespace swarmproof {

// The widest chunk: 2^12 leaves, 128 KiB of SHA-256 leaves (256 KiB of
// SHA-512), so that one chunk is one bounded DDS sample and the scratch of
// checking one stays small.
inline constexpr unsigned kMaxChunkLog2 = 12;

// A chunk as it travels: its place, its leaves and its path.
struct TreeChunk {
  unsigned chunk_log2 = 0;     // w: the chunk is 2^w leaves wide (the last may be shorter)
  uint64_t index = 0;          // k
  uint64_t tree_size = 0;      // n, as the sender states it
  std::vector<uint8_t> leaves; // the leaf hashes of [k 2^w, min((k + 1) 2^w, n)), concatenated
  std::vector<Digest> path;    // siblings from the chunk's subtree root up to the root
};

// What a chunk is checked against: the signed root and size, and the width
// the verifier asked for.
struct ChunkTarget {
  Digest root;
  uint64_t tree_size = 0;
  unsigned chunk_log2 = 0;
};

// Why a chunk is refused. The numeric values are not stored.
enum class ChunkFailure : uint8_t {
  kWrongTreeSize,    // it states another tree size than the signed one
  kWrongWidth,       // it is cut at another width than the one asked for
  kIndexOutOfRange,  // k >= ceil(n / 2^w)
  kWrongLeafCount,   // its leaves are not the count (w, k, n) fixes, in whole digests
  kBadDigestSize,    // a path element or the root is not a digest of the hash's size
  kPathTooShort,     // fewer siblings than the chunk's depth below the root
  kPathTooLong,      // more siblings than that
  kRootMismatch,     // leaves and path do not lead to the signed root
};
std::string_view ChunkFailureName(ChunkFailure f);

struct ChunkError {
  ChunkFailure failure;
  std::string message;
};

// ceil(tree_size / 2^chunk_log2). REQUIRES: tree_size >= 1, chunk_log2 <= 63
uint64_t ChunkCount(uint64_t tree_size, unsigned chunk_log2);
// How many leaves chunk `index` holds. REQUIRES: index < ChunkCount(...)
uint64_t ChunkLeafCount(uint64_t tree_size, unsigned chunk_log2, uint64_t index);
// The number of path elements of chunk `index`. REQUIRES: index < ChunkCount(...)
size_t ChunkPathLength(uint64_t tree_size, unsigned chunk_log2, uint64_t index);

// The leaves of chunk `index`, in the tree's own storage (valid while the
// tree lives), and its path, as a holder serves them.
// REQUIRES: chunk_log2 <= kMaxChunkLog2, index < ChunkCount(tree.size(), chunk_log2)
std::span<const uint8_t> ChunkLeaves(const MerkleTree& tree, unsigned chunk_log2, uint64_t index);
void ChunkPath(const MerkleTree& tree, unsigned chunk_log2, uint64_t index, std::vector<Digest>* path);
// Both, copied into a TreeChunk.
TreeChunk ProveChunk(const MerkleTree& tree, unsigned chunk_log2, uint64_t index);

// The checks that need no hashing: size, width, index, leaf count, digest
// sizes and path length, against the target. `digest_size` is the hash's.
// REQUIRES: target.chunk_log2 <= kMaxChunkLog2
std::optional<ChunkError> CheckChunkShape(const TreeChunk& chunk, const ChunkTarget& target, size_t digest_size);

// Given a chunk that passed CheckChunkShape and the root of the subtree its
// leaves make, whether its path leads from there to target.root.
std::optional<ChunkError> CheckChunkPath(TreeHasher& hasher, const TreeChunk& chunk, const Digest& subtree_root,
                                         const ChunkTarget& target);

// nullopt iff the chunk is chunk `chunk.index` of the tree the target names.
// REQUIRES: target.chunk_log2 <= kMaxChunkLog2
std::optional<ChunkError> CheckChunk(TreeHasher& hasher, const TreeChunk& chunk, const ChunkTarget& target);

// The same as a Status: kMismatch when the chunk is well formed but does not
// lead to the root, kInvalidArgument for every other refusal.
Status VerifyChunk(TreeHasher& hasher, const TreeChunk& chunk, const ChunkTarget& target);

}  // namespace swarmproof

#endif  // SWARMPROOF_MERKLE_CHUNK_PROOF_H_
