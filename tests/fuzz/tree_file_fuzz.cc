// libFuzzer target: tree files (lib/mission/tree_file.h), what a robot gets
// in the operator's announcement and `swarmctl mission show` reads.
// Each input is decoded as it is, with its checksum made right
// (checksum.h), and with both its root and checksum made right, which an
// independent reading of the documented format says must then decode.
// Invariants: nothing crashes; every refusal is one line; a file that
// decodes is exactly the encoding of the tree it decodes to (so the format
// is canonical: one tree, one file) with the operation count its header
// states; and a file that is well formed by the format's description is
// never refused.
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <vector>

#include "checksum.h"
#include "fuzz_check.h"
#include "mission/tree_file.h"

namespace swarmproof::fuzz {
namespace {

constexpr size_t kHeaderBytes = 24;

uint64_t StatedCount(std::span<const uint8_t> bytes) {
  uint64_t n = 0;
  for (int i = 0; i < 8; ++i) n |= uint64_t{bytes[16 + i]} << (8 * i);
  return n;
}

// The format of tree_file.h's table, read independently of the decoder:
// the digest size if `bytes` is well formed apart from its root and
// checksum, else 0.
size_t WellFormedDigestSize(std::span<const uint8_t> bytes) {
  if (bytes.size() < kHeaderBytes || std::memcmp(bytes.data(), "SWPTREE\n", 8) != 0 || bytes[8] != 1) return 0;
  if (bytes[9] != 1 && bytes[9] != 2) return 0;
  const size_t h = bytes[10] == 1 || bytes[10] == 2 ? 32 : bytes[10] == 3 ? 64 : 0;
  if (h == 0) return 0;
  for (size_t i = 11; i < 16; ++i) {
    if (bytes[i] != 0) return 0;
  }
  const uint64_t n = StatedCount(bytes);
  if (n == 0 || n > kMaxTreeFileOperations) return 0;
  if (bytes.size() != kHeaderBytes + h + n * h + kChecksumBytes) return 0;
  return h;
}

// Returns whether it decoded.
bool DecodeAndCheck(std::span<const uint8_t> bytes) {
  Result<MissionTree> tree = DecodeTreeFile(bytes);
  if (!tree.ok()) {
    CheckRefusal(tree.error());
    return false;
  }
  FUZZ_CHECK(tree->size() == StatedCount(bytes), "decoded operation count differs from the header's");
  const std::vector<uint8_t> again = EncodeTreeFile(*tree);
  FUZZ_CHECK(std::equal(again.begin(), again.end(), bytes.begin(), bytes.end()),
             "a decoded tree file is not the encoding of its tree (" + std::to_string(bytes.size()) + " bytes)");
  return true;
}

void Run(std::span<const uint8_t> input) {
  DecodeAndCheck(input);
  std::optional<std::vector<uint8_t>> fixed = WithChecksumFixed(input);
  if (!fixed) return;
  DecodeAndCheck(*fixed);

  const size_t h = WellFormedDigestSize(*fixed);
  if (h == 0) return;
  const auto scheme = static_cast<TreeScheme>((*fixed)[9]);
  const auto algorithm = static_cast<HashAlgorithm>((*fixed)[10]);
  const uint64_t n = StatedCount(*fixed);
  std::vector<uint8_t> leaves(fixed->begin() + kHeaderBytes + h, fixed->begin() + kHeaderBytes + h + n * h);
  const Digest root = MissionTree::FromLeafHashes(scheme, algorithm, std::move(leaves)).root();
  std::memcpy(fixed->data() + kHeaderBytes, root.data(), h);
  fixed = WithChecksumFixed(*fixed);
  FUZZ_CHECK(DecodeAndCheck(*fixed), "a well-formed tree file was refused");
}

}  // namespace
}  // namespace swarmproof::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  swarmproof::fuzz::Run({data, size});
  return 0;
}
