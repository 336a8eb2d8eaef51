#include "crypto/aead.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "crypto/x25519.h"

namespace swarmproof {
namespace {

std::vector<uint8_t> FromHex(std::string_view hex) {
  std::vector<uint8_t> out;
  for (size_t i = 0; i + 1 < hex.size(); i += 2) out.push_back(static_cast<uint8_t>(std::stoi(std::string(hex.substr(i, 2)), nullptr, 16)));
  return out;
}

template <size_t N>
std::array<uint8_t, N> ArrayFromHex(std::string_view hex) {
  std::array<uint8_t, N> a{};
  auto v = FromHex(hex);
  std::copy(v.begin(), v.end(), a.begin());
  return a;
}

std::vector<uint8_t> Bytes(std::string_view s) { return {s.begin(), s.end()}; }

TEST(X25519Test, Rfc7748Section6_1) {
  const auto alice = ArrayFromHex<32>("77076d0a7318a57d3c16c17251b26645df4c2f87ebc0992ab177fba51db92c2a");
  const auto bob = ArrayFromHex<32>("5dab087e624a8a4b79e17f8b83800ee66f3bb1292618b6fd1c2f8b27ff88e0eb");
  auto alice_pub = X25519PublicKeyOf(alice);
  auto bob_pub = X25519PublicKeyOf(bob);
  ASSERT_TRUE(alice_pub.ok() && bob_pub.ok());
  EXPECT_EQ(*alice_pub, (ArrayFromHex<32>("8520f0098930a754748b7ddcb43ef75a0dbf3a0d26381af4eba4a98eaa9b4e6a")));
  EXPECT_EQ(*bob_pub, (ArrayFromHex<32>("de9edb7d7b7dc1b4d35b61c2ece435373f8343c85b78674dadfc7e146f882b4f")));
  auto ab = X25519Agree(alice, *bob_pub);
  auto ba = X25519Agree(bob, *alice_pub);
  ASSERT_TRUE(ab.ok() && ba.ok());
  EXPECT_EQ(*ab, *ba);
  EXPECT_EQ(*ab, (ArrayFromHex<32>("4a5d9d5ba4ce2de1728e3bf480350f25e07e21c947d19e3376f09b3c1e161742")));
}

TEST(X25519Test, RefusesSmallOrderPeerKeys) {
  const auto mine = ArrayFromHex<32>("77076d0a7318a57d3c16c17251b26645df4c2f87ebc0992ab177fba51db92c2a");
  X25519PublicKey zero{};  // the point of order 1 (u = 0)
  X25519PublicKey one{};   // u = 1, order 4
  one[0] = 1;
  EXPECT_TRUE(X25519Agree(mine, zero).Is(ErrorCode::kMismatch));
  EXPECT_TRUE(X25519Agree(mine, one).Is(ErrorCode::kMismatch));
}

TEST(HkdfTest, Rfc5869TestCase1FirstKeyBytes) {
  auto okm = HkdfSha256(FromHex("000102030405060708090a0b0c"), std::vector<uint8_t>(22, 0x0b),
                        FromHex("f0f1f2f3f4f5f6f7f8f9"));
  ASSERT_TRUE(okm.ok());
  EXPECT_EQ(*okm, (ArrayFromHex<32>("3cb25f25faacd57a90434f64d0362f2a2d2d0a90cf1a5a4c5db02d56ecc4c5bf")));
}

// RFC 8439 section 2.8.2.
TEST(AeadTest, Rfc8439Section2_8_2) {
  AeadKey key;
  for (int i = 0; i < 32; ++i) key[i] = static_cast<uint8_t>(0x80 + i);
  const AeadNonce nonce = ArrayFromHex<12>("070000004041424344454647");
  const auto aad = FromHex("50515253c0c1c2c3c4c5c6c7");
  const auto text = Bytes(
      "Ladies and Gentlemen of the class of '99: If I could offer you only one tip for the future, sunscreen would "
      "be it.");
  auto sealed = AeadSeal(key, nonce, aad, text);
  ASSERT_TRUE(sealed.ok());
  ASSERT_EQ(sealed->size(), text.size() + kAeadTagSize);
  const std::vector<uint8_t> tag(sealed->end() - kAeadTagSize, sealed->end());
  EXPECT_EQ(tag, FromHex("1ae10b594f09e26a7e902ecbd0600691"));
  EXPECT_EQ(std::vector<uint8_t>(sealed->begin(), sealed->begin() + 4), FromHex("d31a8d34"));
  auto opened = AeadOpen(key, nonce, aad, *sealed);
  ASSERT_TRUE(opened.ok()) << opened.error();
  EXPECT_EQ(*opened, text);
}

TEST(AeadTest, EveryChangedBitIsRefused) {
  AeadKey key{};
  key[3] = 7;
  AeadNonce nonce{};
  const auto aad = Bytes("header");
  const auto text = Bytes("GREEN#4f2a");
  auto sealed = AeadSeal(key, nonce, aad, text);
  ASSERT_TRUE(sealed.ok());
  for (size_t i = 0; i < sealed->size() * 8; ++i) {
    auto bad = *sealed;
    bad[i / 8] ^= static_cast<uint8_t>(1u << (i % 8));
    EXPECT_TRUE(AeadOpen(key, nonce, aad, bad).Is(ErrorCode::kMismatch)) << "bit " << i;
  }
  auto bad_aad = aad;
  bad_aad[0] ^= 1;
  EXPECT_TRUE(AeadOpen(key, nonce, bad_aad, *sealed).Is(ErrorCode::kMismatch));
  AeadNonce other = nonce;
  other[11] = 1;
  EXPECT_TRUE(AeadOpen(key, other, aad, *sealed).Is(ErrorCode::kMismatch));
  AeadKey wrong = key;
  wrong[0] ^= 1;
  EXPECT_TRUE(AeadOpen(wrong, nonce, aad, *sealed).Is(ErrorCode::kMismatch));
  EXPECT_TRUE(AeadOpen(key, nonce, aad, std::vector<uint8_t>(5)).Is(ErrorCode::kInvalidArgument));
}

TEST(AeadTest, EmptyPlaintextIsAMacOverTheAad) {
  AeadKey key{};
  AeadNonce nonce{};
  auto sealed = AeadSeal(key, nonce, Bytes("a beacon"), {});
  ASSERT_TRUE(sealed.ok());
  EXPECT_EQ(sealed->size(), kAeadTagSize);
  EXPECT_TRUE(AeadOpen(key, nonce, Bytes("a beacon"), *sealed).ok());
  EXPECT_TRUE(AeadOpen(key, nonce, Bytes("a beacoN"), *sealed).Is(ErrorCode::kMismatch));
}

}  // namespace
}  // namespace swarmproof
