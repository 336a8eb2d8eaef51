// Tree files: the encoded mission as robots receive it, and its byte format.
//
//   offset  size  field
//   0       8     magic "SWPTREE\n"
//   8       1     format version (1)
//   9       1     scheme (TreeScheme value)
//   10      1     hash algorithm (HashAlgorithm value)
//   11      5     zero
//   16      8     n, the number of operations, little-endian
//   24      |H|   root
//   24+|H|  n|H|  leaf hashes in operation order
//   end-32  32    SHA-256 of every byte before it
//
// The magic, version and checksum frame it as crypto/framed_file.h says.
// The file holds hashes only. Decoding checks everything: a truncated,
// corrupted or inconsistent file (leaves that do not hash to the stated root)
// is an error, never a tree.
#ifndef SWARMPROOF_MISSION_TREE_FILE_H_
#define SWARMPROOF_MISSION_TREE_FILE_H_

#include <cstdint>
#include <span>
#include <vector>

#include "mission/mission_tree.h"
#include "util/result.h"

namespace swarmproof {

// Upper bound on n accepted from a file: 2^24 operations, far beyond any
// mission a swarm carries out, and a bound on what a bad file can allocate.
inline constexpr uint64_t kMaxTreeFileOperations = uint64_t{1} << 24;

std::vector<uint8_t> EncodeTreeFile(const MissionTree& tree);
Result<MissionTree> DecodeTreeFile(std::span<const uint8_t> bytes, unsigned threads = 1);

}  // namespace swarmproof

#endif  // SWARMPROOF_MISSION_TREE_FILE_H_
