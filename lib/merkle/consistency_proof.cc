#include "merkle/consistency_proof.h"

#include <algorithm>
#include <bit>
#include <cstring>
#include <string>

namespace swarmproof {
namespace {

// The largest power of two strictly below n. REQUIRES: n >= 2
uint64_t Split(uint64_t n) { return std::bit_floor(n - 1); }

// MTH(D[begin:end]) for a range SUBPROOF visits. Every such range is a node
// of the tree: either a full subtree of 2^k leaves starting at a multiple of
// 2^k, or the right edge [begin, n) under a node at that level, which the
// bottom-up build stores as that node (or promotes into it).
Digest SubtreeRoot(const MerkleTree& tree, uint64_t begin, uint64_t end) {
  const uint64_t width = std::bit_ceil(end - begin);
  const size_t level = static_cast<size_t>(std::countr_zero(width));
  return Digest({tree.Node(level, begin >> level), tree.digest_size()});
}

// SUBPROOF(m, D[begin:end], b) of RFC 9162 section 2.1.4.1, appended to out.
void SubProof(const MerkleTree& tree, uint64_t m, uint64_t begin, uint64_t end, bool whole,
              std::vector<Digest>* out) {
  const uint64_t n = end - begin;
  if (m == n) {
    if (!whole) out->push_back(SubtreeRoot(tree, begin, end));
    return;
  }
  const uint64_t k = Split(n);
  if (m <= k) {
    SubProof(tree, m, begin, begin + k, whole, out);
    out->push_back(SubtreeRoot(tree, begin + k, end));
  } else {
    SubProof(tree, m - k, begin + k, end, false, out);
    out->push_back(SubtreeRoot(tree, begin, begin + k));
  }
}

ConsistencyError Fail(ConsistencyFailure f, std::string m) { return {f, std::move(m)}; }

}  // namespace

std::string_view ConsistencyFailureName(ConsistencyFailure f) {
  switch (f) {
    case ConsistencyFailure::kOldSizeZero: return "old size is zero";
    case ConsistencyFailure::kOldLargerThanNew: return "new tree is shorter";
    case ConsistencyFailure::kWrongLength: return "wrong proof length";
    case ConsistencyFailure::kBadDigestSize: return "bad digest size";
    case ConsistencyFailure::kOldRootMismatch: return "old root mismatch";
    case ConsistencyFailure::kNewRootMismatch: return "new root mismatch";
  }
  return "unknown";
}

size_t ConsistencyPathLength(uint64_t old_size, uint64_t new_size) {
  // The recursion of SUBPROOF without the hashes: one element per level it
  // descends, plus the subtree it stops at unless that is the old tree whole.
  size_t length = 0;
  bool whole = true;
  uint64_t m = old_size, n = new_size;
  while (m != n) {
    const uint64_t k = Split(n);
    ++length;
    if (m <= k) {
      n = k;
    } else {
      m -= k;
      n -= k;
      whole = false;
    }
  }
  return length + (whole ? 0 : 1);
}

ConsistencyProof ProveConsistency(const MerkleTree& tree, uint64_t old_size) {
  ConsistencyProof p{old_size, tree.size(), {}};
  SubProof(tree, old_size, 0, tree.size(), true, &p.path);
  return p;
}

std::optional<ConsistencyError> CheckConsistency(TreeHasher& hasher, const ConsistencyProof& proof,
                                                 const Digest& old_root, const Digest& new_root) {
  const size_t h = hasher.digest_size();
  const uint64_t m = proof.old_size, n = proof.new_size;
  if (m == 0) return Fail(ConsistencyFailure::kOldSizeZero, "the old tree has no leaves");
  if (m > n) {
    return Fail(ConsistencyFailure::kOldLargerThanNew, "the new tree (" + std::to_string(n) +
                                                           " leaves) is shorter than the old (" + std::to_string(m) + ")");
  }
  if (old_root.size() != h || new_root.size() != h) {
    return Fail(ConsistencyFailure::kBadDigestSize, "a root is not a " + std::to_string(h) + "-byte digest");
  }
  const size_t expected = ConsistencyPathLength(m, n);
  if (proof.path.size() != expected) {
    return Fail(ConsistencyFailure::kWrongLength, "the proof has " + std::to_string(proof.path.size()) +
                                                      " hashes, from " + std::to_string(m) + " to " + std::to_string(n) +
                                                      " leaves needs " + std::to_string(expected));
  }
  for (const Digest& d : proof.path) {
    if (d.size() != h) return Fail(ConsistencyFailure::kBadDigestSize, "a proof element is not a " + std::to_string(h) + "-byte digest");
  }
  if (m == n) {
    if (old_root == new_root) return std::nullopt;
    return Fail(ConsistencyFailure::kNewRootMismatch, "equal sizes with different roots");
  }
  // RFC 9162 section 2.1.4.2. When m is a power of two the old root is itself
  // a node of the new tree, and the proof leaves it out: start from it.
  std::vector<Digest> path;
  path.reserve(proof.path.size() + 1);
  if (std::has_single_bit(m)) path.push_back(old_root);
  path.insert(path.end(), proof.path.begin(), proof.path.end());
  uint64_t fn = m - 1, sn = n - 1;
  while ((fn & 1) != 0) {
    fn >>= 1;
    sn >>= 1;
  }
  uint8_t fr[kMaxDigestSize], sr[kMaxDigestSize];
  std::copy(path[0].data(), path[0].data() + h, fr);
  std::copy(path[0].data(), path[0].data() + h, sr);
  for (size_t i = 1; i < path.size(); ++i) {
    const uint8_t* c = path[i].data();
    // The length check makes this unreachable; kept so that no path, however
    // it got here, walks above the root.
    if (sn == 0) return Fail(ConsistencyFailure::kWrongLength, "the proof is longer than the tree is deep");
    if ((fn & 1) != 0 || fn == sn) {
      hasher.NodeHash(c, fr, fr);
      hasher.NodeHash(c, sr, sr);
      while ((fn & 1) == 0 && fn != 0) {
        fn >>= 1;
        sn >>= 1;
      }
    } else {
      hasher.NodeHash(sr, c, sr);
    }
    fn >>= 1;
    sn >>= 1;
  }
  if (sn != 0) return Fail(ConsistencyFailure::kWrongLength, "the proof is shorter than the tree is deep");
  if (std::memcmp(fr, old_root.data(), h) != 0) {
    return Fail(ConsistencyFailure::kOldRootMismatch, "the proof does not lead to the old root " + old_root.hex().substr(0, 16) + "...");
  }
  if (std::memcmp(sr, new_root.data(), h) != 0) {
    return Fail(ConsistencyFailure::kNewRootMismatch, "the proof does not lead to the new root " + new_root.hex().substr(0, 16) + "...");
  }
  return std::nullopt;
}

Status VerifyConsistency(TreeHasher& hasher, const ConsistencyProof& proof, const Digest& old_root,
                         const Digest& new_root) {
  auto e = CheckConsistency(hasher, proof, old_root, new_root);
  if (!e) return OkStatus();
  const bool mismatch = e->failure == ConsistencyFailure::kOldRootMismatch || e->failure == ConsistencyFailure::kNewRootMismatch;
  return Error{"consistency proof refused (" + std::string(ConsistencyFailureName(e->failure)) + "): " + e->message,
               mismatch ? ErrorCode::kMismatch : ErrorCode::kInvalidArgument};
}

}  // namespace swarmproof
