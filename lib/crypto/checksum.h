// The SHA-256 trailer of the project's binary files (world snapshots, the
// sim-bridge's checkpoints): it tells a truncated or corrupted file from a
// good one before a decoder reads a field. It is an integrity check against
// accidents, not an authenticator: anyone can recompute it.
#ifndef SWARMPROOF_CRYPTO_CHECKSUM_H_
#define SWARMPROOF_CRYPTO_CHECKSUM_H_

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#include "crypto/hasher.h"

namespace swarmproof {

inline constexpr size_t kChecksumSize = 32;  // SHA-256

// `bytes` followed by the SHA-256 of `bytes`.
inline std::vector<uint8_t> AppendChecksum(std::vector<uint8_t> bytes) {
  const size_t n = bytes.size();
  bytes.resize(n + kChecksumSize);
  Hasher sha(HashAlgorithm::kSha256);
  sha.Hash({std::span<const uint8_t>(bytes.data(), n)}, bytes.data() + n);
  return bytes;
}

// Whether `bytes` ends with the SHA-256 of what comes before it.
inline bool HasValidChecksum(std::span<const uint8_t> bytes) {
  if (bytes.size() < kChecksumSize) return false;
  const size_t n = bytes.size() - kChecksumSize;
  uint8_t sum[kChecksumSize];
  Hasher sha(HashAlgorithm::kSha256);
  sha.Hash({bytes.first(n)}, sum);
  return std::memcmp(sum, bytes.data() + n, kChecksumSize) == 0;
}

}  // namespace swarmproof

#endif  // SWARMPROOF_CRYPTO_CHECKSUM_H_
