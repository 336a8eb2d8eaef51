// The fixed missions some harnesses check their inputs against (a robot's
// tree for state files, the operator's key for announcements), built in
// code so that the harnesses read no files; make_seeds.cc writes the seed
// corpora from the same fixtures, so those seeds are valid for them.
//
//   fixture 0: 16 maze-style operations "(x,y)"/"stop", rfc9162, SHA-256
//   fixture 1: 5 operations, every odd one with a location, paper, SHA-512
#ifndef SWARMPROOF_TESTS_FUZZ_FIXTURES_H_
#define SWARMPROOF_TESTS_FUZZ_FIXTURES_H_

#include <memory>
#include <string>
#include <vector>

#include "crypto/ed25519.h"
#include "mission/mission.h"
#include "mission/mission_tree.h"
#include "mission/operation.h"
#include "trust/credential.h"

namespace swarmproof::fuzz {

struct Fixture {
  Mission mission;
  std::vector<OperationHashes> evidence;  // of each operation, in order
  std::shared_ptr<const MissionTree> tree;
};

inline constexpr size_t kFixtureCount = 2;

// REQUIRES: which < kFixtureCount
inline const Fixture& GetFixture(size_t which) {
  static const std::vector<Fixture> fixtures = [] {
    std::vector<Fixture> all(kFixtureCount);
    for (int i = 0; i < 16; ++i) {
      all[0].mission.operations.push_back({"(" + std::to_string(i % 5) + "," + std::to_string(i / 5) + ")", "stop", {}});
    }
    all[1].mission.scheme = TreeScheme::kPaper;
    all[1].mission.hash = HashAlgorithm::kSha512;
    for (int i = 0; i < 5; ++i) {
      all[1].mission.operations.push_back(
          {"block (" + std::to_string(i) + ")", "push",
           i % 2 ? std::optional<std::string>("cell " + std::to_string(i)) : std::nullopt});
    }
    for (Fixture& f : all) {
      Hasher hasher(f.mission.hash);
      for (const Operation& op : f.mission.operations) f.evidence.push_back(HashOperation(hasher, op));
      f.tree = std::make_shared<const MissionTree>(MissionTree::Encode(f.mission));
    }
    return all;
  }();
  return fixtures[which];
}

// The operator's key of the announcement fixtures: a fixed RFC 8032 seed.
inline Ed25519PrivateKey FixtureOperatorKey() {
  Ed25519PrivateKey key;
  for (size_t i = 0; i < key.size(); ++i) key[i] = static_cast<uint8_t>(0x5a ^ (i * 29));
  return key;
}

inline const Ed25519PublicKey& FixtureOperatorPublicKey() {
  static const Ed25519PublicKey key = Ed25519PublicKeyOf(FixtureOperatorKey()).value();
  return key;
}

// Participants the fixture operator enrolled, with fixed keys, valid around
// kFixtureNowMs; robot N has serial N.
inline constexpr uint64_t kFixtureNowMs = 1'800'000'000'000;

inline Identity FixtureIdentity(Role role, uint32_t id, uint64_t serial) {
  Identity identity;
  for (size_t i = 0; i < 32; ++i) {
    identity.signing_key[i] = static_cast<uint8_t>(serial * 13 + i);
    identity.agreement_key[i] = static_cast<uint8_t>(serial * 17 + i * 3);
  }
  Credential c;
  c.role = role;
  c.id = id;
  c.serial = serial;
  c.signing_key = Ed25519PublicKeyOf(identity.signing_key).value();
  c.agreement_key = X25519PublicKeyOf(identity.agreement_key).value();
  c.not_before_ms = kFixtureNowMs - 1000;
  c.not_after_ms = kFixtureNowMs + 1000;
  identity.credential = IssueCredential(c, FixtureOperatorKey()).value();
  return identity;
}

inline const Identity& FixtureRobot(uint32_t id) {
  static const Identity one = FixtureIdentity(Role::kRobot, 1, 1);
  static const Identity two = FixtureIdentity(Role::kRobot, 2, 2);
  return id == 1 ? one : two;
}

}  // namespace swarmproof::fuzz

#endif  // SWARMPROOF_TESTS_FUZZ_FIXTURES_H_
