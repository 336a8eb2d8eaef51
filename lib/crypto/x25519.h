// X25519 key agreement (RFC 7748) through OpenSSL: how two enrolled
// participants (a robot and the bridge, two robots) come to share a secret
// that no listener can compute, from their credentials' public keys alone.
// Deterministic given the keys; generating a key needs randomness and so
// lives in the platform layer (platform/keys.h).
#ifndef SWARMPROOF_CRYPTO_X25519_H_
#define SWARMPROOF_CRYPTO_X25519_H_

#include <array>
#include <cstdint>

#include "util/result.h"

namespace swarmproof {

inline constexpr size_t kX25519KeySize = 32;

using X25519PublicKey = std::array<uint8_t, kX25519KeySize>;
using X25519PrivateKey = std::array<uint8_t, kX25519KeySize>;
using SharedSecret = std::array<uint8_t, 32>;

Result<X25519PublicKey> X25519PublicKeyOf(const X25519PrivateKey& key);

// The RFC 7748 shared secret of `mine` and `theirs`. Refuses (kMismatch) a
// peer key of small order, whose shared secret is all zeros whatever our
// key is (RFC 7748 section 6.1): such a key would let anyone compute it.
Result<SharedSecret> X25519Agree(const X25519PrivateKey& mine, const X25519PublicKey& theirs);

}  // namespace swarmproof

#endif  // SWARMPROOF_CRYPTO_X25519_H_
