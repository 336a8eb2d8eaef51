#include "mission/tree_file.h"

#include <string>

#include "crypto/framed_file.h"
#include "util/byte_codec.h"

namespace swarmproof {
namespace {

// The header is checked before the checksum (UnframeHeader, then
// CheckFrameChecksum): it gives the file's length, so that a cut or padded
// file is refused as such, with both lengths.
constexpr FrameFormat kFrame{.magic = "SWPTREE\n",
                             .version_field = FrameVersion::kU8,
                             .version = 1,
                             .oldest_version = 1,
                             .kind = "swarmproof tree file",
                             .name = "tree file"};
constexpr size_t kHeaderSize = 24;
constexpr size_t kReservedBytes = 5;

}  // namespace

std::vector<uint8_t> EncodeTreeFile(const MissionTree& tree) {
  const size_t h = DigestSize(tree.algorithm());
  const uint64_t n = tree.size();
  ByteWriter out = BeginFrame(kFrame, kHeaderSize - kFrame.header_size() + h + n * h);
  out.U8(static_cast<uint8_t>(tree.scheme()));
  out.U8(static_cast<uint8_t>(tree.algorithm()));
  for (size_t i = 0; i < kReservedBytes; ++i) out.U8(0);
  out.U64(n);
  out.Bytes(tree.root().span());
  // Leaves are the first n stored nodes of the tree.
  out.Bytes(std::span<const uint8_t>(tree.tree().Node(0, 0), n * h));
  return EndFrame(kFrame, std::move(out));
}

Result<MissionTree> DecodeTreeFile(std::span<const uint8_t> bytes, unsigned threads) {
  if (const auto frame = UnframeHeader(kFrame, bytes, kHeaderSize); !frame.ok()) return frame.failure();
  const auto scheme = TreeSchemeFromByte(bytes[9]);
  if (!scheme) return Error::Corruption("tree file names unknown scheme " + std::to_string(bytes[9]));
  const auto algorithm = HashAlgorithmFromByte(bytes[10]);
  if (!algorithm) return Error::Corruption("tree file names unknown hash algorithm " + std::to_string(bytes[10]));
  // Zero as the format says, so that one tree has exactly one file.
  for (size_t i = 11; i < 11 + kReservedBytes; ++i) {
    if (bytes[i] != 0) return Error::Corruption("tree file has a non-zero reserved header byte at offset " + std::to_string(i));
  }
  uint64_t n = 0;
  for (int i = 0; i < 8; ++i) n |= uint64_t{bytes[16 + i]} << (8 * i);
  if (n == 0) return Error::Corruption("tree file holds no operations");
  if (n > kMaxTreeFileOperations) return Error::Corruption("tree file claims " + std::to_string(n) + " operations, more than the limit");
  const size_t h = DigestSize(*algorithm);
  const size_t expected = kHeaderSize + h + n * h + kFrameChecksumSize;
  if (bytes.size() != expected) {
    return Error::Corruption("tree file has " + std::to_string(bytes.size()) + " bytes, its header implies " +
                             std::to_string(expected) + " (truncated or padded)");
  }
  if (Status s = CheckFrameChecksum(kFrame, bytes); !s.ok()) return s.failure();
  const Digest stated_root(bytes.subspan(kHeaderSize, h));
  const auto leaves = bytes.subspan(kHeaderSize + h, n * h);
  MissionTree tree = MissionTree::FromLeafHashes(*scheme, *algorithm, leaves, threads);
  if (!(tree.root() == stated_root)) return Error::Corruption("tree file's leaves do not hash to its stated root");
  return tree;
}

}  // namespace swarmproof
