// Credentials: the operator, acting as the swarm's certificate authority,
// binds a participant's role and id to its two public keys for a period of
// time, and signs that with the operator's Ed25519 key (the same key that
// signs mission announcements; the signed bytes start with their own
// context string, so neither signature can pass for the other).
//
//   role       robot, bridge (the world: simulator or tracker), observer
//              (swarmctl status, run, a viewer) or operator (the process
//              that pushes a mission and serves its tree: swarmctl push
//              mints its own, short-lived, with the operator key)
//   id         the robot's id; 0 for the bridge and observers
//   serial     unique per credential the operator issues; what a Seal names
//              and what a revocation lists
//   signing    Ed25519: signs the samples a participant broadcasts
//   agreement  X25519: keys the links between two participants
//   not_before, not_after   Unix time, ms (the wall clock, passed in)
//
// Binary form (kCredentialSize bytes), in files and on the wire:
//   "SPC1" | role u8 | id u32 | serial u64 | signing 32 | agreement 32 |
//   not_before u64 | not_after u64 | signature 64      (integers little-endian)
// The signature covers "swarmproof-credential-v1" 0x00 and every field before
// the signature, in that order.
#ifndef SWARMPROOF_TRUST_CREDENTIAL_H_
#define SWARMPROOF_TRUST_CREDENTIAL_H_

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "crypto/ed25519.h"
#include "crypto/x25519.h"
#include "util/result.h"

namespace swarmproof {

enum class Role : uint8_t { kRobot = 1, kBridge = 2, kObserver = 3, kOperator = 4 };

std::string_view RoleName(Role role);
// The roles `swarmctl enroll` issues: not kOperator, which only the process
// holding the operator key mints for itself, in memory.
std::optional<Role> RoleFromName(std::string_view name);

inline constexpr size_t kCredentialSize = 4 + 1 + 4 + 8 + 32 + 32 + 8 + 8 + 64;

struct Credential {
  Role role = Role::kRobot;
  uint32_t id = 0;
  uint64_t serial = 0;
  Ed25519PublicKey signing_key{};
  X25519PublicKey agreement_key{};
  uint64_t not_before_ms = 0;
  uint64_t not_after_ms = 0;
  std::vector<uint8_t> signature;  // kEd25519SignatureSize bytes once issued

  // "robot 3 (serial 12)", "bridge (serial 1)": for logs and errors.
  std::string Describe() const;
};

std::vector<uint8_t> CredentialSignedBytes(const Credential& c);

// `c` with its signature set. REQUIRES: c.not_before_ms <= c.not_after_ms
Result<Credential> IssueCredential(Credential c, const Ed25519PrivateKey& operator_key);

std::vector<uint8_t> EncodeCredential(const Credential& c);
// kCorruption for a wrong size, magic or role; does not check the signature.
Result<Credential> DecodeCredential(std::span<const uint8_t> bytes);

// Whether `c` is the operator's and valid at `now_unix_ms`: kMismatch for a
// signature that is not the operator's, kInvalidArgument for a credential
// that has expired or is not valid yet (the message says which, and when).
Status CheckCredential(const Credential& c, const Ed25519PublicKey& operator_key, uint64_t now_unix_ms);

// A participant's own credential and the private halves of its keys.
struct Identity {
  Credential credential;
  Ed25519PrivateKey signing_key{};
  X25519PrivateKey agreement_key{};
};

// kMismatch when a private key is not the one the credential names (a key
// file from another enrollment).
Status CheckIdentity(const Identity& identity);

}  // namespace swarmproof

#endif  // SWARMPROOF_TRUST_CREDENTIAL_H_
