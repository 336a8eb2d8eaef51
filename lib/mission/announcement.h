// Mission announcements: how the operator hands a mission to the swarm, and
// the rules by which a robot accepts one.
//
// An announcement carries a version, the root, the tree file and an Ed25519
// signature by the operator over
//   "swarmproof-mission-announcement-v1" 0x00 | version (u64, big-endian) |
//   root length (1 byte) | root | SHA-256(tree file)
// A robot accepts one only if the signature is the operator's (the key it was
// started with), the tree file decodes and hashes to the announced root, and
// the version is not older than the one it holds. The same version with the
// same root is the mission it already has; the same version with another
// root is refused (an operator bumps the version to change the mission).
//
// Versions are bounded by kMaxAnnouncementVersion: one mistyped number (an
// unsigned -1 is 2^64 - 1) would otherwise leave no higher version, and the
// swarm would refuse every later push for good. An announcement above the
// bound is refused; a robot that holds one (persisted before the bound) is
// let out by any operator-signed announcement within it, which it treats as
// newer: the signature still decides.
#ifndef SWARMPROOF_MISSION_ANNOUNCEMENT_H_
#define SWARMPROOF_MISSION_ANNOUNCEMENT_H_

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "crypto/ed25519.h"
#include "mission/mission_tree.h"
#include "util/result.h"

namespace swarmproof {

struct MissionAnnouncement {
  uint64_t version = 0;
  Digest root;
  std::vector<uint8_t> tree_file;
  std::vector<uint8_t> signature;
};

std::vector<uint8_t> AnnouncementSignedBytes(uint64_t version, const Digest& root, std::span<const uint8_t> tree_file);

Result<MissionAnnouncement> SignAnnouncement(uint64_t version, const MissionTree& tree, const Ed25519PrivateKey& key);

inline constexpr uint64_t kMaxAnnouncementVersion = uint64_t{1} << 32;

struct HeldMission {
  uint64_t version = 0;
  Digest root;
};

struct AnnouncementVerdict {
  enum class Kind { kNew, kAlreadyHeld };
  Kind kind;
  std::shared_ptr<const MissionTree> tree;  // set for kNew
};

// Applies the acceptance rules above. Errors say why the announcement is
// refused, in one line.
Result<AnnouncementVerdict> CheckAnnouncement(const MissionAnnouncement& a, const Ed25519PublicKey& operator_key,
                                              const std::optional<HeldMission>& held);

// Announcements as bytes, for swarmd's state directory (it keeps the one it
// accepted, and checks it again on restart).
std::vector<uint8_t> EncodeAnnouncement(const MissionAnnouncement& a);
Result<MissionAnnouncement> DecodeAnnouncement(std::span<const uint8_t> bytes);

}  // namespace swarmproof

#endif  // SWARMPROOF_MISSION_ANNOUNCEMENT_H_
