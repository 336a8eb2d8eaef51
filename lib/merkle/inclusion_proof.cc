#include "merkle/inclusion_proof.h"

#include <string>

namespace swarmproof {

size_t InclusionPathLength(uint64_t index, uint64_t size) {
  size_t length = 0;
  // Walk up the levels: a node has a sibling unless it is the last, unpaired
  // node of its level (which is then promoted). The next level's count is
  // ceil(count / 2), written so that it does not overflow at 2^64 - 1.
  for (uint64_t count = size; count > 1; count = count / 2 + (count & 1), index >>= 1) {
    if ((index ^ 1) < count) ++length;
  }
  return length;
}

Result<Digest> RootFromInclusionProof(TreeHasher& hasher, const Digest& leaf_hash, const InclusionProof& proof) {
  const size_t h = hasher.digest_size();
  if (proof.size == 0) return Error::InvalidArgument("tree size is 0");
  if (proof.index >= proof.size) {
    return Error::InvalidArgument("index " + std::to_string(proof.index) + " is outside a tree of " + std::to_string(proof.size) +
                                  " leaves");
  }
  if (leaf_hash.size() != h) return Error::InvalidArgument("leaf hash has " + std::to_string(leaf_hash.size()) + " bytes, expected " + std::to_string(h));
  const size_t expected = InclusionPathLength(proof.index, proof.size);
  if (proof.path.size() != expected) {
    return Error::InvalidArgument("path has " + std::to_string(proof.path.size()) + " hashes, index " + std::to_string(proof.index) +
                                  " of a tree of " + std::to_string(proof.size) + " needs " + std::to_string(expected));
  }
  // RFC 9162 section 2.1.3.2, steps 1 to 5.
  uint64_t fn = proof.index;
  uint64_t sn = proof.size - 1;
  uint8_t r[kMaxDigestSize];
  std::copy(leaf_hash.data(), leaf_hash.data() + h, r);
  for (const Digest& p : proof.path) {
    if (p.size() != h) return Error::InvalidArgument("path element has " + std::to_string(p.size()) + " bytes, expected " + std::to_string(h));
    if (sn == 0) return Error::InvalidArgument("path is longer than the tree is deep");
    if ((fn & 1) != 0 || fn == sn) {
      hasher.NodeHash(p.data(), r, r);
      while ((fn & 1) == 0 && fn != 0) {
        fn >>= 1;
        sn >>= 1;
      }
    } else {
      hasher.NodeHash(r, p.data(), r);
    }
    fn >>= 1;
    sn >>= 1;
  }
  if (sn != 0) return Error::InvalidArgument("path is shorter than the tree is deep");
  return Digest(std::span<const uint8_t>(r, h));
}

Status VerifyInclusion(TreeHasher& hasher, const Digest& leaf_hash, const InclusionProof& proof, const Digest& root) {
  auto computed = RootFromInclusionProof(hasher, leaf_hash, proof);
  if (!computed.ok()) return computed.failure();
  if (!(*computed == root)) return Error::Mismatch("proof leads to root " + computed->hex().substr(0, 16) + "..., not the mission root " + root.hex().substr(0, 16) + "...");
  return OkStatus();
}

}  // namespace swarmproof
