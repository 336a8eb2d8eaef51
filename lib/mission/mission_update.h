// Mission updates: how version v+1 of a mission relates to version v, and
// what a robot may keep of its progress when it moves from one to the other.
//
//   identical  the same leaves: nothing to announce.
//   append     v's leaves are a prefix of v+1's: operations were added at the
//              end. The update carries an RFC 9162 consistency proof from
//              v's root and size to v+1's (merkle/consistency_proof.h), and a
//              robot keeps every operation it holds.
//   edit       anything else (reordering, removing, replacing). The operator
//              says how many leading operations carry over, at most the
//              longest common prefix of leaves; a robot keeps exactly those.
//
// Invariant of a MissionUpdate a robot accepts (announcement.h checks it): the
// first `carried` leaves of the new tree are the first `carried` leaves of
// the tree the robot holds, so every evidence it keeps for them still hashes
// to its leaf in the new tree, and its proofs are derived afresh from it.
//
// Thread-safety: free functions on const trees.
#ifndef SWARMPROOF_MISSION_MISSION_UPDATE_H_
#define SWARMPROOF_MISSION_MISSION_UPDATE_H_

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "merkle/consistency_proof.h"
#include "mission/mission_tree.h"
#include "util/result.h"

namespace swarmproof {

// The numeric values are signed and stored: never reuse one.
enum class UpdateKind : uint8_t {
  kAppend = 1,
  kEdit = 2,
};
std::string_view UpdateKindName(UpdateKind k);  // "append", "edit"

// What an announcement of version v+1 says about the version it replaces.
struct MissionUpdate {
  UpdateKind kind = UpdateKind::kAppend;
  uint64_t from_version = 0;  // the version it extends or edits
  uint64_t old_size = 0;      // that version's number of operations
  Digest old_root;            // and its root
  uint64_t carried = 0;       // operations kept: old_size for an append
  std::vector<Digest> consistency;  // PROOF(old_size, D[new size]) for an append; empty for an edit
  friend bool operator==(const MissionUpdate&, const MissionUpdate&) = default;
};

// How two trees differ, leaf by leaf.
struct TreeDiff {
  enum class Kind { kIdentical, kAppend, kEdit };
  Kind kind = Kind::kIdentical;
  uint64_t old_size = 0, new_size = 0;
  uint64_t common_prefix = 0;  // longest common prefix of leaves
  bool same_encoding = true;   // scheme and hash; if not, nothing is common
};
TreeDiff DiffTrees(const MissionTree& old_tree, const MissionTree& new_tree);
std::string_view TreeDiffKindName(TreeDiff::Kind k);  // "identical", "append", "edit"

// The update from old_tree (version from_version) to new_tree. For an
// append, carry must be unset or old_tree.size(); for an edit, carry (at most
// the common prefix) is how many operations carry over, by default the whole
// common prefix. Fails when the trees are identical, use different schemes
// or hashes, or carry asks for more than the trees share.
Result<MissionUpdate> MakeUpdate(const MissionTree& old_tree, const MissionTree& new_tree, uint64_t from_version,
                                 std::optional<uint64_t> carry = std::nullopt);

// Checks `u` against the tree a robot holds (of version `held_version`) and
// the announced new tree. OkStatus() iff the update starts from exactly the
// held tree (version, root and size), and: for an append, the new tree is
// longer and the consistency proof leads from the held root to the new one;
// for an edit, carried is within both trees and those leaves are the same.
// Errors are one line saying why.
Status CheckUpdate(const MissionUpdate& u, uint64_t held_version, const MissionTree& held_tree,
                   const MissionTree& new_tree);

// The update as bytes, for the signed announcement, its file and the wire:
//   kind (1) | from_version (u64 BE) | old_size (u64 BE) | root length (1) |
//   old root | carried (u64 BE) | count (1) | count digests of root length
// Decoding refuses unknown kinds, lengths and trailing bytes.
std::vector<uint8_t> EncodeUpdate(const MissionUpdate& u);
Result<MissionUpdate> DecodeUpdate(std::span<const uint8_t> bytes);
// No encoding is longer: 64 proof hashes of 64 bytes and the fixed fields.
inline constexpr size_t kMaxEncodedUpdateBytes = 1 + 8 + 8 + 1 + 64 + 8 + 1 + 64 * 64;

}  // namespace swarmproof

#endif  // SWARMPROOF_MISSION_MISSION_UPDATE_H_
