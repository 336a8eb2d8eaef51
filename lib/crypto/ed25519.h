// Ed25519 signatures (RFC 8032) through OpenSSL: how the operator's mission
// announcements are signed and how robots check them. Signing and verifying
// are deterministic computations; generating a key needs randomness and so
// lives in the platform layer (platform/keys.h).
#ifndef SWARMPROOF_CRYPTO_ED25519_H_
#define SWARMPROOF_CRYPTO_ED25519_H_

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "util/result.h"

namespace swarmproof {

inline constexpr size_t kEd25519KeySize = 32;
inline constexpr size_t kEd25519SignatureSize = 64;

using Ed25519PublicKey = std::array<uint8_t, kEd25519KeySize>;
using Ed25519PrivateKey = std::array<uint8_t, kEd25519KeySize>;  // the RFC 8032 seed

Result<std::vector<uint8_t>> Ed25519Sign(const Ed25519PrivateKey& key, std::span<const uint8_t> message);
Result<Ed25519PublicKey> Ed25519PublicKeyOf(const Ed25519PrivateKey& key);
// False for a bad signature, a signature of the wrong length, or a key that
// is not a curve point.
bool Ed25519Verify(const Ed25519PublicKey& key, std::span<const uint8_t> message, std::span<const uint8_t> signature);

// The same with the key loaded once: loading an Ed25519 key into OpenSSL
// (deriving the public point from a seed, decoding a public point) costs
// about as much as the signature itself, so a Sealer keeps its signer and a
// Keyring a verifier per credential. Move-only.
class Ed25519Signer {
 public:
  static Result<Ed25519Signer> Create(const Ed25519PrivateKey& key);
  Result<std::vector<uint8_t>> Sign(std::span<const uint8_t> message) const;

 private:
  struct Free {
    void operator()(void* k) const;
  };
  explicit Ed25519Signer(void* pkey) : pkey_(pkey) {}
  std::unique_ptr<void, Free> pkey_;  // EVP_PKEY
};

class Ed25519Verifier {
 public:
  // Fails for a key that is not a curve point.
  static Result<Ed25519Verifier> Create(const Ed25519PublicKey& key);
  bool Verify(std::span<const uint8_t> message, std::span<const uint8_t> signature) const;

 private:
  struct Free {
    void operator()(void* k) const;
  };
  explicit Ed25519Verifier(void* pkey) : pkey_(pkey) {}
  std::unique_ptr<void, Free> pkey_;  // EVP_PKEY
};

}  // namespace swarmproof

#endif  // SWARMPROOF_CRYPTO_ED25519_H_
