// TreeAssembler: a tree fetched chunk by chunk (merkle/chunk_proof.h) from
// peers nobody trusts, against a root and size someone trusted signed.
//
// It tracks which chunks are held, says which are still wanted (whom to ask
// is the caller's choice), checks each chunk offered against the signed root
// before keeping it, refuses a bad one with the reason (its sender sent what
// no honest holder sends: the caller treats it as a forger), and yields the
// MerkleTree once every chunk is held.
//
// Memory: the tree's own storage, 2n - 1 digests, allocated (and not
// touched) when the assembler is made, plus one bit per chunk. A chunk is
// checked where it will stay: its leaves are written into the leaf slots the
// tree reserves for them and its subtree is hashed in place (the same nodes a
// build computes, merkle_tree.h), so a verified chunk costs no copy and the
// finished tree hashes only the levels above the chunks. A refused chunk
// leaves its slots as unheld as before and touches no other chunk's nodes
// (a chunk's subtree owns its nodes, the last chunk its promoted ones).
//
// Invariants: held() == number of chunks offered and kept; every held
// chunk's leaves and subtree nodes are the signed tree's (each led, with its
// path, to the signed root; another would need a hash collision); a chunk
// once held is never written again.
//
// Thread-safety: none; one owner.
#ifndef SWARMPROOF_MERKLE_TREE_ASSEMBLER_H_
#define SWARMPROOF_MERKLE_TREE_ASSEMBLER_H_

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "merkle/chunk_proof.h"
#include "merkle/merkle_tree.h"
#include "merkle/tree_hasher.h"
#include "util/result.h"

namespace swarmproof {

class TreeAssembler {
 public:
  // REQUIRES: target.tree_size >= 1, target.chunk_log2 <= kMaxChunkLog2,
  // target.root.size() == DigestSize(algorithm)
  TreeAssembler(TreeScheme scheme, HashAlgorithm algorithm, const ChunkTarget& target);

  const ChunkTarget& target() const { return target_; }
  TreeScheme scheme() const { return hasher_.scheme(); }
  HashAlgorithm algorithm() const { return hasher_.algorithm(); }
  uint64_t chunks() const { return held_.size(); }
  uint64_t held() const { return held_count_; }
  bool complete() const { return held_count_ == held_.size(); }
  // REQUIRES: index < chunks()
  bool Holds(uint64_t index) const { return held_[index]; }

  // Up to `max` chunks not held, lowest first, leaving out those `skip`
  // says true for (the caller's requests in flight).
  std::vector<uint64_t> Missing(size_t max, const std::function<bool(uint64_t)>& skip = nullptr) const;

  struct Verdict {
    enum class Kind {
      kKept,         // checked and kept
      kAlreadyHeld,  // that chunk is held: not checked, nothing changed (a late answer)
      kRefused,      // not the signed tree's: `error` says why; its sender is a forger
    };
    Kind kind;
    std::optional<ChunkError> error;
  };
  // Checks `chunk` against the target and keeps it if it passes.
  // REQUIRES: not Finish()ed
  Verdict Offer(const TreeChunk& chunk);

  // Hashes the levels above the chunks and hands the tree over; the
  // assembler is spent. Fails only if the root is not the signed one, which
  // chunks that each passed cannot cause short of a hash collision.
  // REQUIRES: complete(), not Finish()ed
  Result<MerkleTree> Finish();

  // Bytes the assembler holds: the tree's storage and the chunk bits.
  size_t memory_bytes() const;

 private:
  ChunkTarget target_;
  TreeHasher hasher_;
  std::optional<MerkleTree> tree_;  // unset once finished
  size_t chunk_level_;              // where the chunks' subtree roots sit: min(w, depth)
  std::vector<bool> held_;
  uint64_t held_count_ = 0;
  uint64_t first_missing_ = 0;  // every chunk below it is held
};

}  // namespace swarmproof

#endif  // SWARMPROOF_MERKLE_TREE_ASSEMBLER_H_
