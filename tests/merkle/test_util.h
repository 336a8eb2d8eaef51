// Test helpers for Merkle trees: an independent, recursive implementation of
// RFC 9162's MTH and PATH (section 2.1.1 and 2.1.3.1), written straight from
// the definitions, to check the flat bottom-up tree against.
#ifndef SWARMPROOF_TESTS_MERKLE_TEST_UTIL_H_
#define SWARMPROOF_TESTS_MERKLE_TEST_UTIL_H_

#include <string>
#include <vector>

#include "merkle/merkle_tree.h"
#include "merkle/tree_hasher.h"

namespace swarmproof::test_support {

// The largest power of two strictly less than n. REQUIRES: n >= 2
inline uint64_t SplitPoint(uint64_t n) {
  uint64_t k = 1;
  while (k * 2 < n) k *= 2;
  return k;
}

// MTH over leaf hashes [begin, end).
inline Digest ReferenceRoot(TreeHasher& th, const std::vector<Digest>& leaves, size_t begin, size_t end) {
  if (end - begin == 1) return leaves[begin];
  const size_t k = SplitPoint(end - begin);
  const Digest l = ReferenceRoot(th, leaves, begin, begin + k), r = ReferenceRoot(th, leaves, begin + k, end);
  uint8_t out[kMaxDigestSize];
  th.NodeHash(l.data(), r.data(), out);
  return Digest({out, th.digest_size()});
}

// PATH(m, D[begin:end]).
inline std::vector<Digest> ReferencePath(TreeHasher& th, const std::vector<Digest>& leaves, size_t m, size_t begin,
                                         size_t end) {
  if (end - begin == 1) return {};
  const size_t k = SplitPoint(end - begin);
  std::vector<Digest> p;
  if (m < k) {
    p = ReferencePath(th, leaves, m, begin, begin + k);
    p.push_back(ReferenceRoot(th, leaves, begin + k, end));
  } else {
    p = ReferencePath(th, leaves, m - k, begin + k, end);
    p.push_back(ReferenceRoot(th, leaves, begin, begin + k));
  }
  return p;
}

// n leaf hashes of distinct synthetic leaf data.
inline std::vector<Digest> SyntheticLeaves(TreeHasher& th, size_t n) {
  std::vector<Digest> leaves;
  for (size_t i = 0; i < n; ++i) {
    const std::string data = "leaf " + std::to_string(i);
    leaves.push_back(th.LeafHash({reinterpret_cast<const uint8_t*>(data.data()), data.size()}));
  }
  return leaves;
}

inline std::vector<uint8_t> Concatenate(const std::vector<Digest>& ds) {
  std::vector<uint8_t> out;
  for (const Digest& d : ds) out.insert(out.end(), d.data(), d.data() + d.size());
  return out;
}

// The eight leaf inputs of the Certificate Transparency test trees (RFC 6962
// reference code, whose SHA-256 hashing RFC 9162 keeps), and the roots of
// their prefixes of 1 to 8 leaves, computed independently by a recursive
// Python MTH over hashlib.sha256.
inline const std::vector<std::string>& CtLeafInputs() {
  static const std::vector<std::string> inputs = {
      std::string(),
      std::string("\x00", 1),
      "\x10",
      "\x20\x21",
      "\x30\x31",
      "\x40\x41\x42\x43",
      "\x50\x51\x52\x53\x54\x55\x56\x57",
      "\x60\x61\x62\x63\x64\x65\x66\x67\x68\x69\x6a\x6b\x6c\x6d\x6e\x6f"};
  return inputs;
}
inline constexpr const char* kCtRoots[] = {
    "6e340b9cffb37a989ca544e6bb780a2c78901d3fb33738768511a30617afa01d",
    "fac54203e7cc696cf0dfcb42c92a1d9dbaf70ad9e621f4bd8d98662f00e3c125",
    "aeb6bcfe274b70a14fb067a5e5578264db0fa9b51af5e0ba159158f329e06e77",
    "d37ee418976dd95753c1c73862b9398fa2a2cf9b4ff0fdfe8b30cd95209614b7",
    "4e3bbb1f7b478dcfe71fb631631519a3bca12c9aefca1612bfce4c13a86264d4",
    "76e67dadbcdf1e10e1b74ddc608abd2f98dfb16fbce75277b5232a127f2087ef",
    "ddb89be403809e325750d3d263cd78929c2942b7942a34b77e122c9594a74c8c",
    "5dc9da79a70659a9ad559cb701ded9a2ab9d823aad2f4960cfe370eff4604328",
};

// The CT test tree of the first n inputs (rfc9162, SHA-256). REQUIRES: 1 <= n <= 8
inline MerkleTree CtTree(size_t n) {
  TreeHasher th(TreeScheme::kRfc9162, HashAlgorithm::kSha256);
  std::vector<Digest> leaves;
  for (size_t i = 0; i < n; ++i) {
    const std::string& in = CtLeafInputs()[i];
    leaves.push_back(th.LeafHash({reinterpret_cast<const uint8_t*>(in.data()), in.size()}));
  }
  return MerkleTree::Build(TreeScheme::kRfc9162, HashAlgorithm::kSha256, Concatenate(leaves));
}

inline Digest FlipBit(Digest d, size_t bit) {
  d.mutable_data()[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
  return d;
}

}  // namespace swarmproof::test_support

#endif  // SWARMPROOF_TESTS_MERKLE_TEST_UTIL_H_
