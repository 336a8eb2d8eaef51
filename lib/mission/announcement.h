// Mission announcements: how the operator hands a mission to the swarm, and
// the rules by which a robot accepts one.
//
// An announcement carries a version, the root, the tree file, optionally an
// update from the version before (mission_update.h) and an Ed25519 signature
// by the operator over
//   "swarmproof-mission-announcement-v2" 0x00 | version (u64, big-endian) |
//   root length (1 byte) | root | SHA-256(tree file) |
//   0x00 (no update) or 0x01 | length (u16 BE) | EncodeUpdate(update)
// so the update's kind, the old root and size it starts from, the proof or
// the carried prefix are all the operator's word. Announcements signed before
// updates existed ("...-v1", the same bytes up to the tree file's digest)
// still verify when they carry no update: robots persist them.
//
// A robot accepts one only if the signature is the operator's (the key it was
// started with), the tree file decodes and hashes to the announced root, and
// the version is not older than the one it holds. The same version with the
// same root is the mission it already has; the same version with another
// root is refused (an operator bumps the version to change the mission).
// What it keeps of its progress (AnnouncementVerdict::carried):
//   - no update, or no mission held: nothing (a new mission);
//   - an update from the version it holds: the update must check against
//     its tree (CheckUpdate: the consistency proof of an append, the carried
//     prefix of an edit) or the announcement is refused; it keeps `carried`;
//   - an update from another version than it holds (it missed one): nothing,
//     as for a new mission; peers prove back what it lost. Only an update
//     that chains to its own tree lets it keep anything.
//
// A tree handed over in chunks (merkle/chunk_proof.h) is announced by its
// head instead (HeadAnnouncement): the operator signs
//   "swarmproof-mission-announcement-v3" 0x00 | version (u64 BE) |
//   scheme (1 byte) | hash algorithm (1 byte) | n (u64 BE) |
//   root length (1 byte) | root | 0x00 or 0x01 | length (u16 BE) | update
// so a robot checks the signature, the version and the head's bounds before
// it fetches or allocates anything (CheckHeadAnnouncement), fetches chunks
// each checked against that root and size, and applies the same update
// rules once the tree is whole (AcceptFetchedTree). The tree file's SHA-256,
// which v1 and v2 sign, binds the same things (the file states scheme, hash,
// n and the root, and the root binds the leaves), but can be checked only
// once the whole file is held, so a forged announcement could make a robot
// fetch, and hold, a tree of a forger's choosing first. The context strings
// differ, so no signature of one form passes for another.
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
#include <span>
#include <string>
#include <vector>

#include "crypto/ed25519.h"
#include "mission/mission_tree.h"
#include "mission/mission_update.h"
#include "util/result.h"

namespace swarmproof {

struct MissionAnnouncement {
  uint64_t version = 0;
  Digest root;
  std::vector<uint8_t> tree_file;
  std::optional<MissionUpdate> update;
  std::vector<uint8_t> signature;
};

// The bytes signed, in the current form (v2).
std::vector<uint8_t> AnnouncementSignedBytes(uint64_t version, const Digest& root, std::span<const uint8_t> tree_file,
                                             const std::optional<MissionUpdate>& update = std::nullopt);
// The form before updates (v1), still verified for announcements without one.
std::vector<uint8_t> AnnouncementSignedBytesV1(uint64_t version, const Digest& root, std::span<const uint8_t> tree_file);

Result<MissionAnnouncement> SignAnnouncement(uint64_t version, const MissionTree& tree, const Ed25519PrivateKey& key,
                                             std::optional<MissionUpdate> update = std::nullopt);

inline constexpr uint64_t kMaxAnnouncementVersion = uint64_t{1} << 32;

// What the v3 form signs of the tree: all a robot needs to fetch and check
// it chunk by chunk.
struct TreeHead {
  TreeScheme scheme = TreeScheme::kRfc9162;
  HashAlgorithm algorithm = HashAlgorithm::kSha256;
  uint64_t size = 0;  // n, the number of operations
  Digest root;
  friend bool operator==(const TreeHead&, const TreeHead&) = default;
};
TreeHead HeadOf(const MissionTree& tree);

struct HeadAnnouncement {
  uint64_t version = 0;
  TreeHead head;
  std::optional<MissionUpdate> update;
  std::vector<uint8_t> signature;
};

std::vector<uint8_t> AnnouncementSignedBytesV3(uint64_t version, const TreeHead& head,
                                               const std::optional<MissionUpdate>& update = std::nullopt);
Result<HeadAnnouncement> SignHeadAnnouncement(uint64_t version, const MissionTree& tree, const Ed25519PrivateKey& key,
                                              std::optional<MissionUpdate> update = std::nullopt);

// Whether `key` signed these fields of a tree-file announcement: the v2
// form, or the v1 form when there is no update. Signature only, no other
// rule: for a receipt, which keeps the fields and not the announcement.
bool TreeFileSignatureHolds(uint64_t version, const Digest& root, std::span<const uint8_t> tree_file,
                            const std::optional<MissionUpdate>& update, std::span<const uint8_t> signature,
                            const Ed25519PublicKey& key);
// Whether `key` signed the head announcement (v3). Signature only.
bool HeadSignatureHolds(const HeadAnnouncement& a, const Ed25519PublicKey& key);

struct HeldMission {
  uint64_t version = 0;
  Digest root;
  std::shared_ptr<const MissionTree> tree;  // the held tree; without it no update can be checked
};

struct AnnouncementVerdict {
  enum class Kind { kNew, kAlreadyHeld };
  Kind kind;
  std::shared_ptr<const MissionTree> tree;  // set for kNew
  // For kNew: how many leading operations of the held mission carry over
  // (0 for a new mission), and one line on why, for the log.
  uint64_t carried = 0;
  std::string how;
};

// Applies the acceptance rules above. Errors say why the announcement is
// refused, in one line.
Result<AnnouncementVerdict> CheckAnnouncement(const MissionAnnouncement& a, const Ed25519PublicKey& operator_key,
                                              const std::optional<HeldMission>& held);

// The checks before a tree is fetched: the operator's signature over the
// head, the version rules above, n within 1..kMaxTreeFileOperations and a
// root of the hash's size. kNew: fetch the tree the head names;
// kAlreadyHeld: nothing to do. Errors as CheckAnnouncement's.
Result<AnnouncementVerdict::Kind> CheckHeadAnnouncement(const HeadAnnouncement& a, const Ed25519PublicKey& operator_key,
                                                        const std::optional<HeldMission>& held);

// Once the tree the head names is held whole (assembled from checked
// chunks): that it is the head's tree, then what carries over, by the rules
// above. `held` is what the robot held when it checked the head.
// REQUIRES: CheckHeadAnnouncement(a, ...) gave kNew; tree not null
Result<AnnouncementVerdict> AcceptFetchedTree(const HeadAnnouncement& a, std::shared_ptr<const MissionTree> tree,
                                              const std::optional<HeldMission>& held);

// Announcements as bytes, for swarmd's state directory (it keeps the one it
// accepted, and checks it again on restart).
std::vector<uint8_t> EncodeAnnouncement(const MissionAnnouncement& a);
Result<MissionAnnouncement> DecodeAnnouncement(std::span<const uint8_t> bytes);

// A head with the leaves of the tree it names, as swarmd keeps a fetched
// mission:
//   "SWPHEAD1" | version u64 | scheme u8 | algorithm u8 | n u64 |
//   root length u8 | root | signature length u8 | signature |
//   update length u64 | EncodeUpdate(update) or nothing |
//   leaves length u64 | the n leaf hashes              (integers little-endian)
// Integrity is the signature's and the root's job: the reader checks the
// head again (CheckHeadAnnouncement) and that the tree the leaves build is
// the head's (AcceptFetchedTree). The leaves are written after the prefix
// from the tree's own storage, so keeping a 10^6-operation tree copies none
// of its 32 MB.
std::vector<uint8_t> EncodeHeldHeadPrefix(const HeadAnnouncement& a, uint64_t leaf_bytes);
// The head, and in *leaves the leaf hashes (a part of `bytes`). kCorruption
// for a file that is not one, truncated or padded, or whose leaves are not
// n digests of the head's hash.
Result<HeadAnnouncement> DecodeHeldHead(std::span<const uint8_t> bytes, std::span<const uint8_t>* leaves);

}  // namespace swarmproof

#endif  // SWARMPROOF_MISSION_ANNOUNCEMENT_H_
