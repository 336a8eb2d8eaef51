// Tree and state files end in a SHA-256 of everything before it, which a
// fuzzer cannot forge: mutations of the body would never get past it. The
// harnesses therefore decode each input twice, as it is and with its last
// 32 bytes replaced by the right checksum of the rest, so that every
// mutation of the body reaches the checks behind the checksum.
#ifndef SWARMPROOF_TESTS_FUZZ_CHECKSUM_H_
#define SWARMPROOF_TESTS_FUZZ_CHECKSUM_H_

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "crypto/hasher.h"

namespace swarmproof::fuzz {

inline constexpr size_t kChecksumBytes = 32;

// `bytes` with its trailing checksum made right; nullopt when too short to
// have one.
inline std::optional<std::vector<uint8_t>> WithChecksumFixed(std::span<const uint8_t> bytes) {
  if (bytes.size() < kChecksumBytes) return std::nullopt;
  std::vector<uint8_t> fixed(bytes.begin(), bytes.end());
  Hasher sha(HashAlgorithm::kSha256);
  sha.Hash({std::span<const uint8_t>(fixed.data(), fixed.size() - kChecksumBytes)},
           fixed.data() + fixed.size() - kChecksumBytes);
  return fixed;
}

}  // namespace swarmproof::fuzz

#endif  // SWARMPROOF_TESTS_FUZZ_CHECKSUM_H_
