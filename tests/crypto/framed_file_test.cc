// Framed files (lib/crypto/framed_file.h): the layout is magic, version,
// payload and SHA-256, byte for byte; a frame round-trips for every version
// width, with and without a checksum; every truncation, a bit flip in each
// part, another magic and a version this build does not read are refused as
// kCorruption, naming what is wrong; and the header can be checked before
// the checksum.
#include "crypto/framed_file.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "crypto/hasher.h"

namespace swarmproof {
namespace {

constexpr FrameFormat kU32Frame{.magic = "TESTFRME",
                                .version_field = FrameVersion::kU32,
                                .version = 3,
                                .oldest_version = 2,
                                .kind = "test frame",
                                .name = "test"};
constexpr FrameFormat kU8Frame{.magic = "T8",
                               .version_field = FrameVersion::kU8,
                               .version = 1,
                               .oldest_version = 1,
                               .kind = "u8 frame",
                               .name = "u8"};
constexpr FrameFormat kNoVersionFrame{.magic = "TNV1", .kind = "bare frame", .name = "bare"};
constexpr FrameFormat kNoChecksumFrame{
    .magic = "TNC1", .checksum = false, .kind = "unsummed frame", .name = "unsummed"};

const std::vector<uint8_t> kPayload = {'p', 'a', 'y', 'l', 'o', 'a', 'd', 0, 0xff};

std::vector<uint8_t> Framed(const FrameFormat& f, std::span<const uint8_t> payload = kPayload) {
  ByteWriter w = BeginFrame(f, payload.size());
  w.Bytes(payload);
  return EndFrame(f, std::move(w));
}

// `b` with its last 32 bytes made the SHA-256 of the rest.
std::vector<uint8_t> Resummed(std::vector<uint8_t> b) {
  Hasher sha(HashAlgorithm::kSha256);
  sha.Hash({std::span<const uint8_t>(b.data(), b.size() - 32)}, b.data() + b.size() - 32);
  return b;
}

std::string Refusal(const FrameFormat& f, std::span<const uint8_t> bytes, size_t min_payload = 0) {
  const auto r = Unframe(f, bytes, min_payload);
  if (r.ok()) return "accepted";
  EXPECT_EQ(r.code(), ErrorCode::kCorruption) << r.error();
  return r.error();
}

TEST(FramedFileTest, TheLayoutIsMagicVersionPayloadAndSha256OfAllBefore) {
  const std::vector<uint8_t> bytes = Framed(kU32Frame);
  ASSERT_EQ(bytes.size(), 8 + 4 + kPayload.size() + 32);
  EXPECT_EQ(std::string(bytes.begin(), bytes.begin() + 8), "TESTFRME");
  EXPECT_EQ(std::vector<uint8_t>(bytes.begin() + 8, bytes.begin() + 12), (std::vector<uint8_t>{3, 0, 0, 0}));
  EXPECT_EQ(std::vector<uint8_t>(bytes.begin() + 12, bytes.end() - 32), kPayload);
  EXPECT_EQ(Resummed(bytes), bytes);

  const std::vector<uint8_t> u8 = Framed(kU8Frame);
  EXPECT_EQ(std::string(u8.begin(), u8.begin() + 3), std::string("T8\x01"));
  EXPECT_EQ(u8.size(), 3 + kPayload.size() + 32);
  EXPECT_EQ(Framed(kNoVersionFrame).size(), 4 + kPayload.size() + 32);
  const std::vector<uint8_t> bare = Framed(kNoChecksumFrame);
  EXPECT_EQ(std::string(bare.begin(), bare.end()), "TNC1" + std::string(kPayload.begin(), kPayload.end()));
}

TEST(FramedFileTest, RoundTripsEveryVersionFieldWithAndWithoutAChecksum) {
  for (const FrameFormat* f : {&kU32Frame, &kU8Frame, &kNoVersionFrame, &kNoChecksumFrame}) {
    for (const std::vector<uint8_t>& payload : {kPayload, std::vector<uint8_t>()}) {
      const std::vector<uint8_t> bytes = Framed(*f, payload);
      const auto back = Unframe(*f, bytes);
      ASSERT_TRUE(back.ok()) << f->kind << ": " << back.error();
      EXPECT_EQ(back->version, f->version) << f->kind;
      EXPECT_EQ(std::vector<uint8_t>(back->payload.begin(), back->payload.end()), payload) << f->kind;
    }
  }
}

TEST(FramedFileTest, EveryTruncationIsRefused) {
  for (const FrameFormat* f : {&kU32Frame, &kU8Frame, &kNoVersionFrame}) {
    const std::vector<uint8_t> bytes = Framed(*f);
    for (size_t n = 0; n < bytes.size(); ++n) {
      const std::string why = Refusal(*f, std::span(bytes).first(n));
      EXPECT_TRUE(why.starts_with("not a " + std::string(f->kind) + " (bad magic or too short)") ||
                  why == std::string(f->name) + " checksum does not match: truncated or corrupt")
          << f->kind << " cut at " << n << ": " << why;
    }
  }
  // Without a checksum the frame holds only its header: a cut payload is its
  // decoder's to find, a cut header is refused.
  const std::vector<uint8_t> bare = Framed(kNoChecksumFrame);
  for (size_t n = 0; n < 4; ++n) {
    EXPECT_EQ(Refusal(kNoChecksumFrame, std::span(bare).first(n)), "not a unsummed frame (bad magic or too short)");
  }
}

TEST(FramedFileTest, ABitFlipInAnyPartIsRefused) {
  for (const FrameFormat* f : {&kU32Frame, &kU8Frame, &kNoVersionFrame}) {
    const std::vector<uint8_t> bytes = Framed(*f);
    const std::string checksum = std::string(f->name) + " checksum does not match: truncated or corrupt";
    for (size_t bit = 0; bit < bytes.size() * 8; ++bit) {
      std::vector<uint8_t> bad = bytes;
      bad[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
      const size_t at = bit / 8;
      const std::string why = Refusal(*f, bad);
      if (at < f->magic.size()) {
        EXPECT_EQ(why, "not a " + std::string(f->kind) + " (bad magic or too short)") << f->kind << " bit " << bit;
      } else {
        EXPECT_EQ(why, checksum) << f->kind << " bit " << bit;  // version, payload or checksum
      }
    }
  }
  // A flip in the magic of a frame without a checksum.
  std::vector<uint8_t> bare = Framed(kNoChecksumFrame);
  bare[2] ^= 0x10;
  EXPECT_EQ(Refusal(kNoChecksumFrame, bare), "not a unsummed frame (bad magic or too short)");
}

TEST(FramedFileTest, AnotherFormatsMagicIsRefused) {
  EXPECT_EQ(Refusal(kNoVersionFrame, Framed(kNoChecksumFrame)), "not a bare frame (bad magic or too short)");
  EXPECT_EQ(Refusal(kU32Frame, Framed(kU8Frame)), "not a test frame (bad magic or too short)");
}

TEST(FramedFileTest, OnlyTheVersionsThisBuildReadsAreAccepted) {
  for (uint8_t v : {0, 1, 4, 0xff}) {
    std::vector<uint8_t> bytes = Framed(kU32Frame);
    bytes[8] = v;
    EXPECT_EQ(Refusal(kU32Frame, Resummed(bytes)),
              "test format version " + std::to_string(v) + " is not supported (this build reads 2 and 3)");
  }
  std::vector<uint8_t> older = Framed(kU32Frame);
  older[8] = 2;
  const auto back = Unframe(kU32Frame, Resummed(older));
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_EQ(back->version, 2u);
  std::vector<uint8_t> high = Framed(kU32Frame);
  high[11] = 1;  // the version's top byte: 2^24 + 3
  EXPECT_EQ(Refusal(kU32Frame, Resummed(high)),
            "test format version 16777219 is not supported (this build reads 2 and 3)");

  std::vector<uint8_t> u8 = Framed(kU8Frame);
  u8[2] = 2;
  EXPECT_EQ(Refusal(kU8Frame, Resummed(u8)), "u8 format version 2 is not supported (this build reads 1)");
  constexpr FrameFormat kWide{.magic = "W",
                              .version_field = FrameVersion::kU8,
                              .version = 5,
                              .oldest_version = 2,
                              .kind = "wide frame",
                              .name = "wide"};
  std::vector<uint8_t> wide = Framed(kWide);
  wide[1] = 1;
  EXPECT_EQ(Refusal(kWide, Resummed(wide)), "wide format version 1 is not supported (this build reads 2 to 5)");
}

// The checksum is checked before the version: a version read from a corrupt
// file says nothing.
TEST(FramedFileTest, ACorruptFileIsCorruptWhateverItsVersion) {
  std::vector<uint8_t> bytes = Framed(kU32Frame);
  bytes[8] = 9;
  EXPECT_EQ(Refusal(kU32Frame, bytes), "test checksum does not match: truncated or corrupt");
}

TEST(FramedFileTest, AFileShorterThanItsFormatsLeastPayloadIsRefused) {
  const std::vector<uint8_t> bytes = Framed(kU32Frame);
  EXPECT_EQ(Refusal(kU32Frame, bytes, kPayload.size()), "accepted");
  EXPECT_EQ(Refusal(kU32Frame, bytes, kPayload.size() + 1), "not a test frame (bad magic or too short)");
}

TEST(FramedFileTest, TheHeaderCanBeCheckedBeforeTheChecksum) {
  std::vector<uint8_t> bytes = Framed(kU32Frame);
  const auto header = UnframeHeader(kU32Frame, bytes, 12);
  ASSERT_TRUE(header.ok()) << header.error();
  EXPECT_EQ(header->version, 3u);
  EXPECT_EQ(header->payload.size(), kPayload.size() + 32) << "the checksum is not located yet";
  EXPECT_TRUE(CheckFrameChecksum(kU32Frame, bytes).ok());
  // Short for the format's own header, whatever the checksum would need.
  EXPECT_TRUE(UnframeHeader(kU32Frame, std::span(bytes).first(14), 14).ok());
  EXPECT_EQ(UnframeHeader(kU32Frame, std::span(bytes).first(13), 14).error(),
            "not a test frame (bad magic or too short)");
  // The version is refused even when the checksum would fail too.
  bytes[8] = 7;
  EXPECT_EQ(UnframeHeader(kU32Frame, bytes, 12).error(),
            "test format version 7 is not supported (this build reads 2 and 3)");
  const Status sum = CheckFrameChecksum(kU32Frame, bytes);
  EXPECT_TRUE(sum.Is(ErrorCode::kCorruption));
  EXPECT_EQ(sum.error(), "test checksum does not match: truncated or corrupt");
  EXPECT_TRUE(CheckFrameChecksum(kU32Frame, std::span(bytes).first(31)).Is(ErrorCode::kCorruption));
}

}  // namespace
}  // namespace swarmproof
