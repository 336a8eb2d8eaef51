#include "mission/tree_file.h"

#include <cstring>
#include <string>

namespace swarmproof {
namespace {

constexpr char kMagic[8] = {'S', 'W', 'P', 'T', 'R', 'E', 'E', '\n'};
constexpr uint8_t kFormatVersion = 1;
constexpr size_t kHeaderSize = 24;
constexpr size_t kChecksumSize = 32;

}  // namespace

std::vector<uint8_t> EncodeTreeFile(const MissionTree& tree) {
  const size_t h = DigestSize(tree.algorithm());
  const uint64_t n = tree.size();
  std::vector<uint8_t> out(kHeaderSize + h + n * h + kChecksumSize, 0);
  std::memcpy(out.data(), kMagic, sizeof kMagic);
  out[8] = kFormatVersion;
  out[9] = static_cast<uint8_t>(tree.scheme());
  out[10] = static_cast<uint8_t>(tree.algorithm());
  for (int i = 0; i < 8; ++i) out[16 + i] = static_cast<uint8_t>(n >> (8 * i));
  const Digest root = tree.root();
  std::memcpy(out.data() + kHeaderSize, root.data(), h);
  // Leaves are the first n stored nodes of the tree.
  std::memcpy(out.data() + kHeaderSize + h, tree.tree().Node(0, 0), n * h);
  Hasher sha(HashAlgorithm::kSha256);
  sha.Hash({std::span<const uint8_t>(out.data(), out.size() - kChecksumSize)}, out.data() + out.size() - kChecksumSize);
  return out;
}

Result<MissionTree> DecodeTreeFile(std::span<const uint8_t> bytes, unsigned threads) {
  if (bytes.size() < kHeaderSize || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) {
    return Error::Corruption("not a swarmproof tree file (bad magic or too short)");
  }
  if (bytes[8] != kFormatVersion) return Error::Corruption("tree file format version " + std::to_string(bytes[8]) + " is not supported");
  const auto scheme = TreeSchemeFromByte(bytes[9]);
  if (!scheme) return Error::Corruption("tree file names unknown scheme " + std::to_string(bytes[9]));
  const auto algorithm = HashAlgorithmFromByte(bytes[10]);
  if (!algorithm) return Error::Corruption("tree file names unknown hash algorithm " + std::to_string(bytes[10]));
  // Zero as the format says, so that one tree has exactly one file.
  for (size_t i = 11; i < 16; ++i) {
    if (bytes[i] != 0) return Error::Corruption("tree file has a non-zero reserved header byte at offset " + std::to_string(i));
  }
  uint64_t n = 0;
  for (int i = 0; i < 8; ++i) n |= uint64_t{bytes[16 + i]} << (8 * i);
  if (n == 0) return Error::Corruption("tree file holds no operations");
  if (n > kMaxTreeFileOperations) return Error::Corruption("tree file claims " + std::to_string(n) + " operations, more than the limit");
  const size_t h = DigestSize(*algorithm);
  const size_t expected = kHeaderSize + h + n * h + kChecksumSize;
  if (bytes.size() != expected) {
    return Error::Corruption("tree file has " + std::to_string(bytes.size()) + " bytes, its header implies " +
                             std::to_string(expected) + " (truncated or padded)");
  }
  uint8_t sum[32];
  Hasher sha(HashAlgorithm::kSha256);
  sha.Hash({bytes.first(bytes.size() - kChecksumSize)}, sum);
  if (std::memcmp(sum, bytes.data() + bytes.size() - kChecksumSize, kChecksumSize) != 0) {
    return Error::Corruption("tree file checksum does not match: the file is corrupt");
  }
  const Digest stated_root(bytes.subspan(kHeaderSize, h));
  const auto leaves = bytes.subspan(kHeaderSize + h, n * h);
  MissionTree tree = MissionTree::FromLeafHashes(*scheme, *algorithm, leaves, threads);
  if (!(tree.root() == stated_root)) return Error::Corruption("tree file's leaves do not hash to its stated root");
  return tree;
}

}  // namespace swarmproof
