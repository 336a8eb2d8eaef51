// Revocations: the operator's signed list of credential serials the swarm
// must no longer believe (a captured robot, a lost bridge). Lists are
// cumulative and versioned: a list replaces an older one only if its version
// is higher, so an attacker cannot bring back an old, shorter list.
//
// Binary form: version u64 | count u32 | serials (u64 each) | signature 64;
// the signature covers "swarmproof-revocation-v1" 0x00 and everything before
// the signature.
#ifndef SWARMPROOF_TRUST_REVOCATION_H_
#define SWARMPROOF_TRUST_REVOCATION_H_

#include <cstdint>
#include <span>
#include <vector>

#include "crypto/ed25519.h"
#include "util/result.h"

namespace swarmproof {

inline constexpr size_t kMaxRevokedSerials = 4096;

struct Revocation {
  uint64_t version = 0;
  std::vector<uint64_t> serials;  // at most kMaxRevokedSerials
  std::vector<uint8_t> signature;
};

std::vector<uint8_t> RevocationSignedBytes(uint64_t version, std::span<const uint64_t> serials);
// REQUIRES: serials.size() <= kMaxRevokedSerials
Result<Revocation> SignRevocation(uint64_t version, std::vector<uint64_t> serials, const Ed25519PrivateKey& operator_key);
// kMismatch unless the operator signed it.
Status CheckRevocation(const Revocation& r, const Ed25519PublicKey& operator_key);

std::vector<uint8_t> EncodeRevocation(const Revocation& r);
Result<Revocation> DecodeRevocation(std::span<const uint8_t> bytes);

}  // namespace swarmproof

#endif  // SWARMPROOF_TRUST_REVOCATION_H_
