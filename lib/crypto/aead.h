// The symmetric half of the trust boundary: HKDF-SHA256 (RFC 5869) to turn a
// key agreement into per-link keys, and ChaCha20-Poly1305 (RFC 8439) to
// encrypt and authenticate what travels on a link. Both through OpenSSL,
// both deterministic.
//
// Invariant the callers keep: a (key, nonce) pair seals one message only.
// lib/trust/seal.h derives a key per sender session and link, and takes the
// nonce from the sender's per-channel sequence number.
#ifndef SWARMPROOF_CRYPTO_AEAD_H_
#define SWARMPROOF_CRYPTO_AEAD_H_

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "util/result.h"

namespace swarmproof {

inline constexpr size_t kAeadKeySize = 32;
inline constexpr size_t kAeadNonceSize = 12;
inline constexpr size_t kAeadTagSize = 16;

using AeadKey = std::array<uint8_t, kAeadKeySize>;
using AeadNonce = std::array<uint8_t, kAeadNonceSize>;

// HKDF-SHA256 extract-then-expand to a 32-byte key.
Result<AeadKey> HkdfSha256(std::span<const uint8_t> salt, std::span<const uint8_t> secret,
                           std::span<const uint8_t> info);

// ChaCha20-Poly1305: the ciphertext (as long as the plaintext) followed by
// the 16-byte tag, which authenticates both the ciphertext and `aad`. An
// empty plaintext makes it a MAC over `aad`.
Result<std::vector<uint8_t>> AeadSeal(const AeadKey& key, const AeadNonce& nonce, std::span<const uint8_t> aad,
                                      std::span<const uint8_t> plaintext);

// The plaintext, or kMismatch when the tag does not check (wrong key, nonce,
// aad, or any bit of the ciphertext changed); kInvalidArgument when
// `sealed` is shorter than a tag.
Result<std::vector<uint8_t>> AeadOpen(const AeadKey& key, const AeadNonce& nonce, std::span<const uint8_t> aad,
                                      std::span<const uint8_t> sealed);

}  // namespace swarmproof

#endif  // SWARMPROOF_CRYPTO_AEAD_H_
