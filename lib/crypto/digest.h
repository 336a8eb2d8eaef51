// Digest: the output of one hash function call, held by value.
//
// The largest supported digest is 64 bytes (SHA-512), so a Digest is a fixed
// 64-byte array plus a length: no allocation, cheap to copy, comparable.
// Invariant: bytes beyond size() are zero, so equality can compare the array.
#ifndef SWARMPROOF_CRYPTO_DIGEST_H_
#define SWARMPROOF_CRYPTO_DIGEST_H_

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace swarmproof {

inline constexpr size_t kMaxDigestSize = 64;

class Digest {
 public:
  Digest() = default;
  // REQUIRES: bytes.size() <= kMaxDigestSize
  explicit Digest(std::span<const uint8_t> bytes) : size_(static_cast<uint8_t>(bytes.size())) {
    // An empty span may have a null data(), which memcpy must never be given
    // (an empty wire sequence has no buffer).
    if (!bytes.empty()) std::memcpy(bytes_.data(), bytes.data(), bytes.size());
  }

  size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  const uint8_t* data() const { return bytes_.data(); }
  uint8_t* mutable_data() { return bytes_.data(); }
  std::span<const uint8_t> span() const { return {bytes_.data(), size_}; }

  // Lowercase hexadecimal, 2 x size() characters.
  std::string hex() const;
  // Parses lowercase or uppercase hex; nullopt for odd length, bad characters
  // or more than kMaxDigestSize bytes.
  static std::optional<Digest> FromHex(std::string_view hex);

  friend bool operator==(const Digest& a, const Digest& b) {
    return a.size_ == b.size_ && a.bytes_ == b.bytes_;
  }

 private:
  std::array<uint8_t, kMaxDigestSize> bytes_{};
  uint8_t size_ = 0;
};

// Hex helpers for arbitrary byte strings.
std::string ToHex(std::span<const uint8_t> bytes);
std::optional<std::string> FromHexString(std::string_view hex);

}  // namespace swarmproof

#endif  // SWARMPROOF_CRYPTO_DIGEST_H_
