// TreeHasher: the two hash rules of a Merkle tree (leaf and interior node)
// under one of the supported schemes, over one hash function.
//
//   rfc9162 (default)  leaf = H(0x00 || leaf data), node = H(0x01 || left || right)
//                      as RFC 9162 section 2.1.1. The prefixes separate the two
//                      domains, so no interior node can be presented as a leaf.
//   paper              leaf = H(leaf data), node = H(left || right): the
//                      convention of the paper authors' published tools. It
//                      has no domain separation: the 64 bytes left || right of
//                      an interior node are valid "leaf data" whose leaf hash
//                      equals the node, a second-preimage forgery against any
//                      verifier that does not already know the tree size.
//                      Kept only to check missions encoded with those tools.
//
// Thread-safety: not thread-safe (owns a Hasher).
#ifndef SWARMPROOF_MERKLE_TREE_HASHER_H_
#define SWARMPROOF_MERKLE_TREE_HASHER_H_

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "crypto/hasher.h"

namespace swarmproof {

// The numeric values are stored in tree files and on the wire: never reuse one.
enum class TreeScheme : uint8_t {
  kRfc9162 = 1,
  kPaper = 2,
};

std::string_view TreeSchemeName(TreeScheme scheme);  // "rfc9162", "paper"
std::optional<TreeScheme> ParseTreeScheme(std::string_view name);
std::optional<TreeScheme> TreeSchemeFromByte(uint8_t value);

class TreeHasher {
 public:
  TreeHasher(TreeScheme scheme, HashAlgorithm algorithm) : scheme_(scheme), hasher_(algorithm) {}

  TreeScheme scheme() const { return scheme_; }
  HashAlgorithm algorithm() const { return hasher_.algorithm(); }
  size_t digest_size() const { return hasher_.digest_size(); }
  Hasher& hasher() { return hasher_; }

  void LeafHash(std::span<const uint8_t> leaf_data, uint8_t* out) {
    static constexpr uint8_t kLeafPrefix = 0x00;
    if (scheme_ == TreeScheme::kRfc9162) {
      hasher_.Hash({std::span<const uint8_t>(&kLeafPrefix, 1), leaf_data}, out);
    } else {
      hasher_.Hash({leaf_data}, out);
    }
  }
  Digest LeafHash(std::span<const uint8_t> leaf_data) {
    uint8_t out[kMaxDigestSize];
    LeafHash(leaf_data, out);
    return Digest(std::span<const uint8_t>(out, digest_size()));
  }

  // REQUIRES: left and right point at digest_size() bytes each.
  void NodeHash(const uint8_t* left, const uint8_t* right, uint8_t* out) {
    hasher_.HashPair(scheme_ == TreeScheme::kRfc9162 ? 0x01 : -1, left, right, out);
  }

 private:
  TreeScheme scheme_;
  Hasher hasher_;
};

}  // namespace swarmproof

#endif  // SWARMPROOF_MERKLE_TREE_HASHER_H_
