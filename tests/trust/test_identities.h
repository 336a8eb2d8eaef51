// Deterministic operators and identities for the trust tests: private keys
// are fixed bytes (any 32 bytes are an Ed25519 seed and an X25519 key).
#ifndef SWARMPROOF_TESTS_TRUST_TEST_IDENTITIES_H_
#define SWARMPROOF_TESTS_TRUST_TEST_IDENTITIES_H_

#include <gtest/gtest.h>

#include "trust/credential.h"

namespace swarmproof::test_support {

inline constexpr uint64_t kNow = 1'800'000'000'000;  // a Unix time, ms
inline constexpr uint64_t kDay = 86'400'000;

inline Ed25519PrivateKey KeyFrom(uint8_t seed, uint8_t salt) {
  Ed25519PrivateKey k{};
  for (size_t i = 0; i < k.size(); ++i) k[i] = static_cast<uint8_t>(seed * 31 + salt * 7 + i);
  return k;
}

struct TestOperator {
  Ed25519PrivateKey key = KeyFrom(200, 1);
  Ed25519PublicKey public_key() const { return *Ed25519PublicKeyOf(key); }

  // An identity the operator enrolled: valid from a day before kNow to a day after.
  Identity Enroll(Role role, uint32_t id, uint64_t serial, uint64_t not_before = kNow - kDay,
                  uint64_t not_after = kNow + kDay) const {
    Identity identity;
    identity.signing_key = KeyFrom(static_cast<uint8_t>(serial), 2);
    identity.agreement_key = KeyFrom(static_cast<uint8_t>(serial), 3);
    Credential c;
    c.role = role;
    c.id = id;
    c.serial = serial;
    c.signing_key = *Ed25519PublicKeyOf(identity.signing_key);
    c.agreement_key = *X25519PublicKeyOf(identity.agreement_key);
    c.not_before_ms = not_before;
    c.not_after_ms = not_after;
    auto issued = IssueCredential(c, key);
    EXPECT_TRUE(issued.ok());
    identity.credential = *issued;
    return identity;
  }
};

}  // namespace swarmproof::test_support

#endif  // SWARMPROOF_TESTS_TRUST_TEST_IDENTITIES_H_
