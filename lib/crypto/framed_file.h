// Framed files: the envelope around every binary format the project keeps on
// disk, so that each tells a file of another kind, of a version this build
// does not read, or truncated or corrupted, from a good one in the same way,
// before its decoder reads a field of its own.
//
//   magic (the format's own bytes) | version (none, u8, or u32 LE) |
//   payload | SHA-256 of every byte before it (if the format has one)
//
//   format           declared in                   magic        version         checksum
//   tree files       mission/tree_file.h           "SWPTREE\n"  u8: 1           yes
//   state files      sync/mission_state.h          "SWPSTATE"   u8: 1           yes
//   records files    receipt/performance_record.h  "SWPRECS1"   none            yes
//   records          receipt/performance_record.h  "SPR1"       none            no: signed, and
//                                                                               in records files
//   world snapshots  world/world_snapshot.h        "SWPWORLD"   u32: 2, 1 read  yes
//   checkpoints      sim-bridge/checkpoint.h       "SWPBRCKP"   u32: 1          yes
//
// A format without a version field carries its version in its magic. There
// is no length field: each payload's own fields say how long it is, and its
// decoder refuses bytes left over. The checksum is an integrity check against
// accidents, not an authenticator: anyone can recompute it.
//
// Unframe refuses with kCorruption, naming the format, in this order:
//   1. fewer bytes than the header, the format's least payload and the
//      checksum, or another magic: "not a <kind> (bad magic or too short)";
//   2. a checksum that does not match: "<name> checksum does not match:
//      truncated or corrupt";
//   3. a version outside [oldest_version, version]: "<name> format version V
//      is not supported (this build reads ...)".
// The checksum comes before the version because a version read from a corrupt
// file is noise. A format whose header must be checked before its checksum
// (tree files: the header gives the file's length, so a cut file is told by
// its length) calls UnframeHeader (1 without the checksum's room, and 3),
// makes its own checks, then CheckFrameChecksum (2).
//
// Thread-safety: pure functions of their arguments.
#ifndef SWARMPROOF_CRYPTO_FRAMED_FILE_H_
#define SWARMPROOF_CRYPTO_FRAMED_FILE_H_

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "util/byte_codec.h"
#include "util/result.h"

namespace swarmproof {

inline constexpr size_t kFrameChecksumSize = 32;  // SHA-256

// The version field after the magic.
enum class FrameVersion : uint8_t {
  kNone,  // the magic names the version
  kU8,
  kU32,  // little-endian
};

// One format's frame. Invariants (checked in debug builds): magic is not
// empty; oldest_version <= version; both 0 with kNone, at most 255 with kU8.
struct FrameFormat {
  std::string_view magic;
  FrameVersion version_field = FrameVersion::kNone;
  uint32_t version = 0;         // the version written, and the newest read
  uint32_t oldest_version = 0;  // the oldest still read
  bool checksum = true;         // whether a SHA-256 trailer ends the file
  std::string_view kind;        // "world snapshot", as in "not a world snapshot"
  std::string_view name;        // "world snapshot", as in "world snapshot checksum ..."

  // The magic and the version field.
  constexpr size_t header_size() const {
    return magic.size() + (version_field == FrameVersion::kU32 ? 4 : version_field == FrameVersion::kU8 ? 1 : 0);
  }
  constexpr size_t trailer_size() const { return checksum ? kFrameChecksumSize : 0; }
};

// A writer holding the header of a file of `format` (its magic and
// version), for the payload to be written after it. `payload_size`, when
// known, is reserved with the header and trailer, so the file is allocated once.
ByteWriter BeginFrame(const FrameFormat& format, size_t payload_size = 0);

// The file: what `w` holds (BeginFrame's header and the payload), followed
// by the checksum if the format has one.
// REQUIRES: w came from BeginFrame(format)
std::vector<uint8_t> EndFrame(const FrameFormat& format, ByteWriter w);

struct Unframed {
  uint32_t version = 0;  // 0 for a format without a version field
  // Unframe: the bytes between the header and the checksum. UnframeHeader:
  // every byte after the header, checksum included and unchecked.
  std::span<const uint8_t> payload;
};

// The version and payload of the file `bytes`, whose payload holds at least
// `min_payload` bytes (the fields every file of the format has). Refuses,
// saying why, as the file comment lists; `payload` points into `bytes`.
Result<Unframed> Unframe(const FrameFormat& format, std::span<const uint8_t> bytes, size_t min_payload = 0);

// Unframe's checks of the header alone (1 and 3 of the file comment), for a
// format that checks its own header fields before the checksum: `bytes`
// shorter than `header_size` (the format's whole fixed header, this frame's
// included) is too short, whatever its checksum would need.
// REQUIRES: header_size >= format.header_size()
Result<Unframed> UnframeHeader(const FrameFormat& format, std::span<const uint8_t> bytes, size_t header_size);

// The rest of Unframe: whether `bytes` ends with the SHA-256 of the bytes
// before it, refused as the file comment's 2 says.
// REQUIRES: format.checksum
Status CheckFrameChecksum(const FrameFormat& format, std::span<const uint8_t> bytes);

}  // namespace swarmproof

#endif  // SWARMPROOF_CRYPTO_FRAMED_FILE_H_
