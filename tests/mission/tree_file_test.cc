#include "mission/tree_file.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace swarmproof {
namespace {

Mission Sample(size_t n, HashAlgorithm hash = HashAlgorithm::kSha256) {
  Mission m;
  m.hash = hash;
  for (size_t i = 0; i < n; ++i) m.operations.push_back({"secret sensor " + std::to_string(i), "secret action", std::nullopt});
  return m;
}

TEST(TreeFileTest, RoundTripsEveryHashAndScheme) {
  for (auto hash : {HashAlgorithm::kSha256, HashAlgorithm::kSha3_256, HashAlgorithm::kSha512}) {
    for (auto scheme : {TreeScheme::kRfc9162, TreeScheme::kPaper}) {
      Mission m = Sample(11, hash);
      m.scheme = scheme;
      const MissionTree t = MissionTree::Encode(m);
      auto back = DecodeTreeFile(EncodeTreeFile(t));
      ASSERT_TRUE(back.ok()) << back.error();
      EXPECT_EQ(back->root(), t.root());
      EXPECT_EQ(back->size(), t.size());
      EXPECT_EQ(back->scheme(), scheme);
      EXPECT_EQ(back->algorithm(), hash);
    }
  }
}

TEST(TreeFileTest, HoldsNoRawStrings) {
  const auto bytes = EncodeTreeFile(MissionTree::Encode(Sample(5)));
  const std::string text(bytes.begin(), bytes.end());
  EXPECT_EQ(text.find("secret"), std::string::npos);
}

TEST(TreeFileTest, EveryTruncationIsRefused) {
  const auto bytes = EncodeTreeFile(MissionTree::Encode(Sample(7)));
  for (size_t len = 0; len < bytes.size(); ++len) {
    auto r = DecodeTreeFile(std::span<const uint8_t>(bytes.data(), len));
    ASSERT_FALSE(r.ok()) << "length " << len;
    EXPECT_EQ(r.code(), ErrorCode::kCorruption) << "length " << len << ": " << r.error();
  }
  std::vector<uint8_t> padded = bytes;
  padded.push_back(0);
  EXPECT_TRUE(DecodeTreeFile(padded).Is(ErrorCode::kCorruption));
}

TEST(TreeFileTest, EverySingleBitFlipIsRefused) {
  const auto bytes = EncodeTreeFile(MissionTree::Encode(Sample(5)));
  for (size_t bit = 0; bit < bytes.size() * 8; ++bit) {
    std::vector<uint8_t> bad = bytes;
    bad[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
    auto r = DecodeTreeFile(bad);
    ASSERT_FALSE(r.ok()) << "bit " << bit;
    EXPECT_EQ(r.code(), ErrorCode::kCorruption) << "bit " << bit << ": " << r.error();
  }
}

// A file whose checksum is right but whose leaves do not match its root (a
// deliberately forged file, not a corrupt one) is refused too.
TEST(TreeFileTest, ConsistentChecksumButWrongRootIsRefused) {
  auto bytes = EncodeTreeFile(MissionTree::Encode(Sample(5)));
  bytes[24] ^= 1;  // first byte of the stated root
  Hasher sha(HashAlgorithm::kSha256);
  sha.Hash({std::span<const uint8_t>(bytes.data(), bytes.size() - 32)}, bytes.data() + bytes.size() - 32);
  auto r = DecodeTreeFile(bytes);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("stated root"), std::string::npos) << r.error();
}

// Found by tests/fuzz (tree_file): the five reserved header bytes were not
// checked, so with a consistent checksum several files decoded to one tree.
TEST(TreeFileTest, NonZeroReservedBytesAreRefusedEvenWithAConsistentChecksum) {
  for (size_t offset = 11; offset < 16; ++offset) {
    auto bytes = EncodeTreeFile(MissionTree::Encode(Sample(3)));
    bytes[offset] = 0x99;
    Hasher sha(HashAlgorithm::kSha256);
    sha.Hash({std::span<const uint8_t>(bytes.data(), bytes.size() - 32)}, bytes.data() + bytes.size() - 32);
    auto r = DecodeTreeFile(bytes);
    ASSERT_FALSE(r.ok()) << offset;
    EXPECT_NE(r.error().find("reserved"), std::string::npos) << r.error();
  }
}

TEST(TreeFileTest, HugeClaimedSizeIsRefusedBeforeAllocating) {
  auto bytes = EncodeTreeFile(MissionTree::Encode(Sample(2)));
  for (int i = 0; i < 8; ++i) bytes[16 + i] = 0xff;
  auto r = DecodeTreeFile(bytes);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("limit"), std::string::npos) << r.error();
}

}  // namespace
}  // namespace swarmproof
