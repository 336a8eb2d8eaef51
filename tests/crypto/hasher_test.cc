#include "crypto/hasher.h"

#include <openssl/evp.h>

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace swarmproof {
namespace {

std::string HexOf(HashAlgorithm a, std::string_view text) {
  Hasher h(a);
  return h.Hash(text).hex();
}

TEST(HasherTest, KnownAnswersFromFips180AndFips202) {
  EXPECT_EQ(HexOf(HashAlgorithm::kSha256, "abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(HexOf(HashAlgorithm::kSha256, ""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(HexOf(HashAlgorithm::kSha3_256, "abc"), "3a985da74fe225b2045c172d6bd390bd855f086e3e9d525b46bfe24511431532");
  EXPECT_EQ(HexOf(HashAlgorithm::kSha512, "abc"),
            "ddaf35a193617abacc417349ae20413112e6fa4e89a97ea20a9eeee64b55d39a2192992a274fc1a836ba3c23a3feebbd454d4423643c"
            "e80e2a9ac94fa54ca49f");
}

// The SHA-256 fast path pads messages itself; check it against OpenSSL's
// one-shot digest at every length around the one- and two-block boundaries.
TEST(HasherTest, FastPathAgreesWithOpenSslAtEveryLength) {
  Hasher h(HashAlgorithm::kSha256);
  std::vector<uint8_t> msg;
  for (size_t len = 0; len <= 200; ++len) {
    msg.resize(len);
    for (size_t i = 0; i < len; ++i) msg[i] = static_cast<uint8_t>(i * 31 + len);
    uint8_t expected[32];
    unsigned int out_len = 0;
    ASSERT_EQ(EVP_Digest(msg.data(), msg.size(), expected, &out_len, EVP_sha256(), nullptr), 1);
    uint8_t got[32];
    // Split into three parts so multi-part assembly is exercised too.
    const size_t a = len / 3, b = len / 2;
    h.Hash({std::span<const uint8_t>(msg.data(), a), std::span<const uint8_t>(msg.data() + a, b - a),
            std::span<const uint8_t>(msg.data() + b, len - b)},
           got);
    EXPECT_EQ(0, std::memcmp(expected, got, 32)) << "length " << len;
  }
}

TEST(HasherTest, HashPairUsesPrefixOnlyWhenAsked) {
  Hasher h(HashAlgorithm::kSha256);
  const Digest l = h.Hash(std::string_view("left")), r = h.Hash(std::string_view("right"));
  uint8_t with[32], without[32];
  h.HashPair(0x01, l.data(), r.data(), with);
  h.HashPair(-1, l.data(), r.data(), without);
  const uint8_t one = 0x01;
  uint8_t expect_with[32], expect_without[32];
  h.Hash({std::span<const uint8_t>(&one, 1), l.span(), r.span()}, expect_with);
  h.Hash({l.span(), r.span()}, expect_without);
  EXPECT_EQ(0, std::memcmp(with, expect_with, 32));
  EXPECT_EQ(0, std::memcmp(without, expect_without, 32));
  EXPECT_NE(0, std::memcmp(with, without, 32));
}

TEST(HasherTest, NamesRoundTripAndUnknownsAreRejected) {
  for (auto a : {HashAlgorithm::kSha256, HashAlgorithm::kSha3_256, HashAlgorithm::kSha512}) {
    EXPECT_EQ(ParseHashAlgorithm(HashAlgorithmName(a)), a);
    EXPECT_EQ(HashAlgorithmFromByte(static_cast<uint8_t>(a)), a);
  }
  EXPECT_FALSE(ParseHashAlgorithm("md5"));
  EXPECT_FALSE(HashAlgorithmFromByte(0));
  EXPECT_FALSE(HashAlgorithmFromByte(4));
  EXPECT_EQ(DigestSize(HashAlgorithm::kSha512), 64u);
}

TEST(DigestTest, HexRoundTripAndRejectsBadHex) {
  Hasher h(HashAlgorithm::kSha256);
  const Digest d = h.Hash(std::string_view("x"));
  EXPECT_EQ(Digest::FromHex(d.hex()), d);
  std::string upper = d.hex();
  for (auto& c : upper) c = static_cast<char>(std::toupper(c));
  EXPECT_EQ(Digest::FromHex(upper), d);
  EXPECT_FALSE(Digest::FromHex("abc"));           // odd length
  EXPECT_FALSE(Digest::FromHex("zz"));            // not hex
  EXPECT_FALSE(Digest::FromHex(std::string(130, 'a')));  // longer than any digest
}

}  // namespace
}  // namespace swarmproof
