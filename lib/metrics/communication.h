// The paper's accounting of communication (Materials and Methods,
// "Amount of communication"), so that measured traffic can be compared with
// the figures the paper reports.
//
// A proof counts P_l = log2(n_hat) + 2 hashes of |H| bytes, n_hat being the
// smallest power of two >= n: the path to the root plus h_s and h_a. When all
// R_n robots must complete all n operations, at most P_n = (R_n - 1) n proofs
// are exchanged, so AC_ul = P_n P_l |H|.
#ifndef SWARMPROOF_METRICS_COMMUNICATION_H_
#define SWARMPROOF_METRICS_COMMUNICATION_H_

#include <cstdint>

namespace swarmproof {

// log2 of the smallest power of two >= n. REQUIRES: n >= 1
inline uint64_t CeilLog2(uint64_t n) {
  uint64_t k = 0;
  while ((uint64_t{1} << k) < n) ++k;
  return k;
}

// P_l: hashes per proof by the paper's accounting. REQUIRES: n >= 1
inline uint64_t PaperProofHashes(uint64_t n) { return CeilLog2(n) + 2; }

// P_l |H| bytes. REQUIRES: n >= 1
inline uint64_t PaperProofBytes(uint64_t n, uint64_t hash_bytes) { return PaperProofHashes(n) * hash_bytes; }

// AC_ul = (R_n - 1) n P_l |H| bytes. REQUIRES: robots >= 1, n >= 1
inline uint64_t PaperAcUpperLimit(uint64_t robots, uint64_t n, uint64_t hash_bytes) {
  return (robots - 1) * n * PaperProofBytes(n, hash_bytes);
}

}  // namespace swarmproof

#endif  // SWARMPROOF_METRICS_COMMUNICATION_H_
