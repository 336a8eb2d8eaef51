// Test helpers for Merkle trees: an independent, recursive implementation of
// RFC 9162's MTH and PATH (section 2.1.1 and 2.1.3.1), written straight from
// the definitions, to check the flat bottom-up tree against.
#ifndef SWARMPROOF_TESTS_MERKLE_TEST_UTIL_H_
#define SWARMPROOF_TESTS_MERKLE_TEST_UTIL_H_

#include <vector>

#include "merkle/merkle_tree.h"
#include "merkle/tree_hasher.h"

namespace swarmproof::testing {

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

inline Digest FlipBit(Digest d, size_t bit) {
  d.mutable_data()[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
  return d;
}

}  // namespace swarmproof::testing

#endif  // SWARMPROOF_TESTS_MERKLE_TEST_UTIL_H_
