// Seals: how every DDS sample is bound to an enrolled sender, to the swarm's
// domain, to its channel (topic) and to its place in the sender's stream, and
// how the secret ones are kept from listeners. The model is DDS Security's
// (an identity CA, per-topic permissions, per-participant keys) built at the
// application layer, since the packaged Cyclone DDS has no security plugins.
//
// Two kinds, chosen per channel by cost (docs/security.md has the figures):
//  - Signed (Beacon, RobotStatus, WorldStatus: one sender, many readers):
//    Ed25519 by the sender's signing key over
//      "swarmproof-seal-v1" 0x00 | domain u32 | channel u8 | signer u64 |
//      session u64 | seq u64 | body
//  - Boxed (every channel with one reader: queries, replies, the bridge's
//    poses, sensor events and perceptions, the robots' motion commands):
//    ChaCha20-Poly1305 under a link key that only the two ends can compute,
//      key   = HKDF-SHA256(salt "swarmproof-link-v1",
//                          X25519(sender, receiver),
//                          domain u32 | sender serial | receiver serial | session)
//      nonce = seq u64 | channel u8 | 0 0 0
//      aad   = the signed kind's header (context .. seq) | receiver serial | header
//    The secret part of the message is the plaintext (empty for a MAC only);
//    its clear fields are `header`.
//
// Freshness: each sender stamps a session (chosen at its start by the shell:
// later starts must choose larger sessions; see SessionOf) and a per-channel
// sequence number counting from 1. A receiver keeps, per sender and channel,
// the newest session and a 64-wide window of the sequence numbers seen, and
// refuses anything older or seen (the IPsec anti-replay window, RFC 4303
// 3.4.3), so a captured sample cannot be played again. A new session from a
// sender starts a new window (the sender restarted).
//
// Roles: only robots send Beacon, ProofQuery, ProofReply, MotionCommand,
// RobotStatus and ChunkRequest; only the bridge sends Pose, SensorEvent,
// Perception and WorldStatus; robots and the operator's push process send
// ChunkReply. That the sender's id is the one the message claims (a
// beacon's `from`) is the caller's check, on the Sender returned.
//
// Work before authentication is bounded: a sample under an admitted serial
// costs its receiver at most one HKDF and one AEAD open (or one signature
// check) before its tag fails. The X25519 agreement depends on the two
// static keys only and is computed once per peer credential; a session's
// link key is kept only once a box opened under it, so forged boxes with
// ever new sessions neither cost an agreement each nor evict a genuine
// link's key (kept least recently used first, at most kMaxLinkKeys).
//
// Thread-safety: none; a Sealer and a Keyring belong to one thread.
#ifndef SWARMPROOF_TRUST_SEAL_H_
#define SWARMPROOF_TRUST_SEAL_H_

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <span>
#include <string_view>
#include <utility>
#include <vector>

#include "crypto/aead.h"
#include "crypto/x25519.h"
#include "trust/credential.h"
#include "trust/revocation.h"
#include "util/result.h"

namespace swarmproof {

enum class Channel : uint8_t {
  kBeacon = 1,
  kProofQuery = 2,
  kProofReply = 3,
  kPose = 4,
  kSensorEvent = 5,
  kPerception = 6,
  kMotionCommand = 7,
  kRobotStatus = 8,
  kWorldStatus = 9,
  kChunkRequest = 10,
  kChunkReply = 11,
};
inline constexpr size_t kChannelCount = 11;

// The facts of each channel are constexpr so that the DDS contract, which
// states each topic's seal and sender beside its QoS (platform/dds/topics.h),
// can be checked against them at compile time.
constexpr std::string_view ChannelName(Channel c) {
  switch (c) {
    case Channel::kBeacon: return "Beacon";
    case Channel::kProofQuery: return "ProofQuery";
    case Channel::kProofReply: return "ProofReply";
    case Channel::kPose: return "Pose";
    case Channel::kSensorEvent: return "SensorEvent";
    case Channel::kPerception: return "Perception";
    case Channel::kMotionCommand: return "MotionCommand";
    case Channel::kRobotStatus: return "RobotStatus";
    case Channel::kWorldStatus: return "WorldStatus";
    case Channel::kChunkRequest: return "ChunkRequest";
    case Channel::kChunkReply: return "ChunkReply";
  }
  return "unknown";
}

// The role that may send on `c` (for kChunkReply, also kOperator: see
// MaySend).
constexpr Role SenderRoleOf(Channel c) {
  switch (c) {
    case Channel::kPose:
    case Channel::kSensorEvent:
    case Channel::kPerception:
    case Channel::kWorldStatus:
      return Role::kBridge;
    default:
      return Role::kRobot;
  }
}

// Whether `role` may send on `c`: SenderRoleOf(c), and the operator's push
// process on kChunkReply (it serves the tree it announced; a chunk is
// checked against the signed root whoever sends it, the seal says who did).
constexpr bool MaySend(Role role, Channel c) {
  return role == SenderRoleOf(c) || (c == Channel::kChunkReply && role == Role::kOperator);
}

// Whether `c` is signed (else boxed).
constexpr bool IsSigned(Channel c) {
  return c == Channel::kBeacon || c == Channel::kRobotStatus || c == Channel::kWorldStatus;
}

struct Seal {
  uint64_t signer = 0;   // the sender's credential serial
  uint64_t session = 0;
  uint64_t seq = 0;
  std::vector<uint8_t> tag;  // 64 bytes (signed) or 16 (boxed)
};

// A session for a process started at `unix_ms`, given 16 random bits: later
// starts get larger sessions (while the wall clock does not go back), and two
// starts in the same millisecond still differ.
inline uint64_t SessionOf(uint64_t unix_ms, uint16_t random) { return (unix_ms << 16) | random; }

// Who sent a sample that passed its seal.
struct Sender {
  Role role = Role::kRobot;
  uint32_t id = 0;
  uint64_t serial = 0;
};

// Why a sample was dropped at the trust boundary.
enum class SealRefusal : uint8_t {
  kUnknownSigner,  // no admitted credential has that serial (an outsider, or one not heard from yet)
  kRevoked,        // the operator revoked the signer
  kExpired,        // the signer's credential is outside its validity period
  kWrongRole,      // the signer's role may not send on this channel
  kBadTag,         // the signature or MAC does not check: forged or altered
  kReplayed,       // seen before, or older than the window or the session
  kNotForUs,       // a box addressed to another participant (not an attack: a shared partition)
  kMalformed,      // a tag of the wrong length
};
inline constexpr size_t kSealRefusalCount = 8;
std::string_view SealRefusalName(SealRefusal r);

// A sender's side. REQUIRES: CheckIdentity(identity) is ok.
class Sealer {
 public:
  Sealer(Identity identity, uint32_t domain, uint64_t session);

  const Credential& credential() const { return identity_.credential; }
  uint64_t session() const { return session_; }

  Result<Seal> Sign(Channel c, std::span<const uint8_t> body);

  struct Boxed {
    Seal seal;
    std::vector<uint8_t> ciphertext;  // as long as the plaintext
  };
  // REQUIRES: `to` passed CheckCredential (the caller's Keyring admitted it).
  Result<Boxed> Box(Channel c, const Credential& to, std::span<const uint8_t> header,
                    std::span<const uint8_t> plaintext);

 private:
  uint64_t NextSeq(Channel c) { return ++next_seq_[static_cast<size_t>(c) - 1]; }

  Identity identity_;
  uint32_t domain_;
  uint64_t session_;
  std::optional<Ed25519Signer> signer_;  // loaded at the first signature
  std::array<uint64_t, kChannelCount> next_seq_{};
  std::map<uint64_t, AeadKey> link_keys_;  // by receiver serial
};

// A receiver's side: the credentials it believes, the revocations, the
// replay windows, and what it dropped.
class Keyring {
 public:
  // `self`: set to open boxes addressed to this participant (observers that
  // only read signed channels need none).
  Keyring(Ed25519PublicKey operator_key, uint32_t domain, std::optional<Identity> self = std::nullopt);

  // Believes `c` from now on, if the operator signed it, it is valid at
  // `now_unix_ms` and not revoked. True if it is new to this keyring.
  Result<bool> Admit(const Credential& c, uint64_t now_unix_ms);
  // Admits every credential of a roster (platform/credentials.h LoadRoster),
  // all or nothing as far as the caller goes: the first one refused is the
  // error, naming it (the ones before it stay believed; a caller refuses to
  // start). The count is of those new to this keyring.
  Result<size_t> AdmitRoster(std::span<const Credential> roster, uint64_t now_unix_ms);

  // Applies an operator-signed revocation list newer than the one held:
  // its serials are dropped and refused from now on. True if it was newer.
  Result<bool> Revoke(const Revocation& r);
  uint64_t revocation_version() const { return revocation_version_; }
  bool IsRevoked(uint64_t serial) const { return revoked_.contains(serial); }

  // The sender of a signed sample, or why it is refused.
  Result<Sender> CheckSigned(Channel c, const Seal& seal, std::span<const uint8_t> body, uint64_t now_unix_ms);

  struct Opened {
    Sender sender;
    std::vector<uint8_t> plaintext;
  };
  // The sender and plaintext of a boxed sample addressed to `to_serial`, or
  // why it is refused (kNotForUs when `to_serial` is not this keyring's
  // own).
  Result<Opened> OpenBox(Channel c, const Seal& seal, uint64_t to_serial, std::span<const uint8_t> header,
                         std::span<const uint8_t> ciphertext, uint64_t now_unix_ms);

  // The newest admitted, unrevoked credential of (role, id), or null.
  const Credential* Find(Role role, uint32_t id) const;
  // The admitted, unrevoked credential with `serial`, or null.
  const Credential* BySerial(uint64_t serial) const;
  // The serials of every admitted, unrevoked credential of `role`.
  std::vector<uint64_t> Serials(Role role) const;
  size_t admitted() const { return by_serial_.size(); }

  // How many samples were refused, by reason.
  uint64_t refused(SealRefusal r) const { return refused_[static_cast<size_t>(r)]; }
  // All refusals but kNotForUs (which is ordinary traffic, not an attack).
  uint64_t refused_total() const;

  // The link keys kept (one per sender session that opened a box), and how
  // many X25519 agreements and HKDF derivations opening boxes has cost: what
  // an attacker can make a receiver spend, for tests and benchmarks.
  static constexpr size_t kMaxLinkKeys = 4096;
  size_t link_keys() const { return link_keys_.size(); }
  uint64_t agreements() const { return agreements_; }
  uint64_t derivations() const { return derivations_; }

 private:
  struct Window {
    uint64_t session = 0;
    uint64_t highest = 0;
    uint64_t seen = 0;  // bit k: highest - k was seen
  };
  Result<const Credential*> Signer(Channel c, const Seal& seal, uint64_t now_unix_ms);
  // Records `seal` as seen, if it is fresh. Called only after the tag checked,
  // so forged samples cannot move a window.
  Status Fresh(Channel c, const Seal& seal);
  Error Refuse(SealRefusal r, std::string detail);
  // The X25519 secret shared with `cred`'s agreement key, computed at the
  // first box from it. REQUIRES: self_.
  Result<const SharedSecret*> SharedWith(const Credential& cred);
  // Keeps `key` for `link`, evicting the least recently used when full.
  void KeepLinkKey(std::pair<uint64_t, uint64_t> link, const AeadKey& key);

  Ed25519PublicKey operator_key_;
  uint32_t domain_;
  std::optional<Identity> self_;
  std::map<uint64_t, Credential> by_serial_;
  std::map<uint64_t, Ed25519Verifier> verifiers_;  // by serial, loaded at the first check
  std::set<uint64_t> revoked_;
  uint64_t revocation_version_ = 0;
  std::map<std::pair<uint64_t, uint8_t>, Window> windows_;  // by (signer, channel)
  struct LinkKeyEntry {
    AeadKey key;
    uint64_t used = 0;  // use_clock_ at its last box opened
  };
  std::map<std::pair<uint64_t, uint64_t>, LinkKeyEntry> link_keys_;  // by (sender serial, session)
  std::map<uint64_t, SharedSecret> shared_;  // by peer serial: admitted credentials only
  uint64_t use_clock_ = 0;
  uint64_t agreements_ = 0;
  uint64_t derivations_ = 0;
  std::array<uint64_t, kSealRefusalCount> refused_{};
};

}  // namespace swarmproof

#endif  // SWARMPROOF_TRUST_SEAL_H_
