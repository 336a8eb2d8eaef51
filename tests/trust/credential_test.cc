#include "trust/credential.h"

#include <gtest/gtest.h>

#include "trust/revocation.h"
#include "trust/test_identities.h"

namespace swarmproof {
namespace {

using test_support::kDay;
using test_support::kNow;
using test_support::TestOperator;

TEST(CredentialTest, EncodesDecodesAndChecks) {
  TestOperator op;
  Identity id = op.Enroll(Role::kRobot, 7, 42);
  std::vector<uint8_t> bytes = EncodeCredential(id.credential);
  ASSERT_EQ(bytes.size(), kCredentialSize);
  auto back = DecodeCredential(bytes);
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_EQ(EncodeCredential(*back), bytes);
  EXPECT_EQ(back->id, 7u);
  EXPECT_EQ(back->serial, 42u);
  EXPECT_TRUE(CheckCredential(*back, op.public_key(), kNow).ok());
  EXPECT_TRUE(CheckIdentity(id).ok());
  EXPECT_EQ(back->Describe(), "robot 7 (serial 42)");
}

TEST(CredentialTest, RefusesTruncatedAndGarbledBytes) {
  TestOperator op;
  std::vector<uint8_t> bytes = EncodeCredential(op.Enroll(Role::kBridge, 0, 1).credential);
  for (size_t n : {size_t{0}, size_t{4}, kCredentialSize - 1}) {
    EXPECT_TRUE(DecodeCredential(std::span(bytes).first(n)).Is(ErrorCode::kCorruption)) << n;
  }
  auto longer = bytes;
  longer.push_back(0);
  EXPECT_TRUE(DecodeCredential(longer).Is(ErrorCode::kCorruption));
  auto magic = bytes;
  magic[0] = 'X';
  EXPECT_TRUE(DecodeCredential(magic).Is(ErrorCode::kCorruption));
  auto role = bytes;
  role[4] = 9;
  EXPECT_TRUE(DecodeCredential(role).Is(ErrorCode::kCorruption));
}

// Every field is under the operator's signature: changing any bit of the
// signed part (a robot promoting itself to bridge, another id, a longer
// validity, a key of its own) makes the credential someone else's forgery.
TEST(CredentialTest, EveryChangedBitBreaksTheSignature) {
  TestOperator op;
  std::vector<uint8_t> bytes = EncodeCredential(op.Enroll(Role::kRobot, 3, 9).credential);
  for (size_t bit = 4 * 8; bit < kCredentialSize * 8; ++bit) {
    auto bad = bytes;
    bad[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
    auto c = DecodeCredential(bad);
    if (!c.ok()) continue;  // e.g. an unknown role
    EXPECT_TRUE(CheckCredential(*c, op.public_key(), kNow).Is(ErrorCode::kMismatch)) << "bit " << bit;
  }
}

TEST(CredentialTest, RefusesAnotherOperatorsCredential) {
  TestOperator op;
  TestOperator other;
  other.key = test_support::KeyFrom(99, 9);
  Identity id = other.Enroll(Role::kRobot, 1, 5);
  auto s = CheckCredential(id.credential, op.public_key(), kNow);
  ASSERT_TRUE(s.Is(ErrorCode::kMismatch));
  EXPECT_NE(s.error().find("not signed by this operator"), std::string::npos) << s.error();
}

TEST(CredentialTest, RefusesOutsideItsValidity) {
  TestOperator op;
  Identity id = op.Enroll(Role::kObserver, 0, 3, kNow, kNow + kDay);
  EXPECT_TRUE(CheckCredential(id.credential, op.public_key(), kNow).ok());
  auto early = CheckCredential(id.credential, op.public_key(), kNow - 1);
  auto late = CheckCredential(id.credential, op.public_key(), kNow + kDay + 1);
  ASSERT_TRUE(early.Is(ErrorCode::kInvalidArgument));
  ASSERT_TRUE(late.Is(ErrorCode::kInvalidArgument));
  EXPECT_NE(early.error().find("not valid until"), std::string::npos);
  EXPECT_NE(late.error().find("expired"), std::string::npos);
  Credential backwards = id.credential;
  backwards.not_before_ms = kNow + 1;
  backwards.not_after_ms = kNow;
  EXPECT_TRUE(IssueCredential(backwards, op.key).Is(ErrorCode::kInvalidArgument));
}

TEST(CredentialTest, IdentityWithAnotherEnrollmentsKeyIsRefused) {
  TestOperator op;
  Identity a = op.Enroll(Role::kRobot, 1, 10);
  Identity b = op.Enroll(Role::kRobot, 1, 11);
  Identity mixed = a;
  mixed.signing_key = b.signing_key;
  EXPECT_TRUE(CheckIdentity(mixed).Is(ErrorCode::kMismatch));
  mixed = a;
  mixed.agreement_key = b.agreement_key;
  EXPECT_TRUE(CheckIdentity(mixed).Is(ErrorCode::kMismatch));
}

TEST(CredentialTest, RoleNamesRoundTrip) {
  for (Role r : {Role::kRobot, Role::kBridge, Role::kObserver}) EXPECT_EQ(RoleFromName(RoleName(r)), r);
  EXPECT_FALSE(RoleFromName("operator").has_value());
}

TEST(RevocationTest, SignedListsRoundTripAndForgeriesFail) {
  TestOperator op;
  auto r = SignRevocation(2, {5, 9}, op.key);
  ASSERT_TRUE(r.ok());
  auto back = DecodeRevocation(EncodeRevocation(*r));
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_EQ(back->serials, (std::vector<uint64_t>{5, 9}));
  EXPECT_TRUE(CheckRevocation(*back, op.public_key()).ok());
  Revocation shorter = *back;  // an attacker dropping its own serial from the list
  shorter.serials = {5};
  EXPECT_TRUE(CheckRevocation(shorter, op.public_key()).Is(ErrorCode::kMismatch));
  TestOperator other;
  other.key = test_support::KeyFrom(98, 8);
  EXPECT_TRUE(CheckRevocation(*SignRevocation(3, {}, other.key), op.public_key()).Is(ErrorCode::kMismatch));
  auto bytes = EncodeRevocation(*r);
  bytes.pop_back();
  EXPECT_TRUE(DecodeRevocation(bytes).Is(ErrorCode::kCorruption));
  std::vector<uint8_t> huge(12, 0xff);  // a count of 2^32 - 1
  EXPECT_TRUE(DecodeRevocation(huge).Is(ErrorCode::kCorruption));
}

}  // namespace
}  // namespace swarmproof
