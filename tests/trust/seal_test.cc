#include "trust/seal.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "trust/test_identities.h"

namespace swarmproof {
namespace {

using test_support::kDay;
using test_support::kNow;
using test_support::TestOperator;

constexpr uint32_t kDomain = 7;

std::vector<uint8_t> Bytes(std::string_view s) { return {s.begin(), s.end()}; }

bool Contains(const std::vector<uint8_t>& hay, std::string_view needle) {
  return std::search(hay.begin(), hay.end(), needle.begin(), needle.end()) != hay.end();
}

// Robots 1 and 2, the bridge, and robot 2's keyring, which believes them all.
struct Swarm {
  TestOperator op;
  Identity robot1 = op.Enroll(Role::kRobot, 1, 11);
  Identity robot2 = op.Enroll(Role::kRobot, 2, 12);
  Identity bridge = op.Enroll(Role::kBridge, 0, 20);
  Keyring ring2{op.public_key(), kDomain, robot2};
  Sealer seal1{robot1, kDomain, SessionOf(kNow, 1)};
  Sealer bridge_sealer{bridge, kDomain, SessionOf(kNow, 2)};

  Swarm() {
    for (const Identity* i : {&robot1, &robot2, &bridge}) EXPECT_TRUE(ring2.Admit(i->credential, kNow).ok());
  }
};

TEST(SealTest, SignedSampleNamesItsSender) {
  Swarm s;
  const auto body = Bytes("beacon: index 3");
  auto seal = s.seal1.Sign(Channel::kBeacon, body);
  ASSERT_TRUE(seal.ok());
  auto sender = s.ring2.CheckSigned(Channel::kBeacon, *seal, body, kNow);
  ASSERT_TRUE(sender.ok()) << sender.error();
  EXPECT_EQ(sender->role, Role::kRobot);
  EXPECT_EQ(sender->id, 1u);
  EXPECT_EQ(s.ring2.refused_total(), 0u);
}

// Real forgeries of a signed sample: each changes what the signature covers.
TEST(SealTest, ForgedSignedSamplesAreRefused) {
  Swarm s;
  const auto body = Bytes("beacon: index 3");
  const Seal good = *s.seal1.Sign(Channel::kBeacon, body);
  struct Forgery {
    const char* name;
    Channel channel;
    Seal seal;
    std::vector<uint8_t> body;
    SealRefusal expect;
  };
  auto with = [&](auto change) {
    Seal x = good;
    change(x);
    return x;
  };
  const std::vector<Forgery> forgeries = {
      {"body changed", Channel::kBeacon, good, Bytes("beacon: index 9"), SealRefusal::kBadTag},
      {"sequence changed", Channel::kBeacon, with([](Seal& x) { x.seq += 1; }), body, SealRefusal::kBadTag},
      {"session changed", Channel::kBeacon, with([](Seal& x) { x.session += 1; }), body, SealRefusal::kBadTag},
      {"signer is robot 2", Channel::kBeacon, with([](Seal& x) { x.signer = 12; }), body, SealRefusal::kBadTag},
      {"signer unknown", Channel::kBeacon, with([](Seal& x) { x.signer = 999; }), body, SealRefusal::kUnknownSigner},
      {"tag bit flipped", Channel::kBeacon, with([](Seal& x) { x.tag[10] ^= 4; }), body, SealRefusal::kBadTag},
      {"tag truncated", Channel::kBeacon, with([](Seal& x) { x.tag.pop_back(); }), body, SealRefusal::kMalformed},
      {"no tag", Channel::kBeacon, with([](Seal& x) { x.tag.clear(); }), body, SealRefusal::kMalformed},
      // A robot's beacon passed off as its status: the channel is signed too.
      {"other channel", Channel::kRobotStatus, good, body, SealRefusal::kBadTag},
      {"boxed channel", Channel::kProofReply, good, body, SealRefusal::kMalformed},
  };
  for (const Forgery& f : forgeries) {
    const uint64_t before = s.ring2.refused(f.expect);
    auto r = s.ring2.CheckSigned(f.channel, f.seal, f.body, kNow);
    EXPECT_FALSE(r.ok()) << f.name;
    EXPECT_EQ(s.ring2.refused(f.expect), before + 1) << f.name << ": " << (r.ok() ? "accepted" : r.error());
  }
  // None of them moved the replay window: the genuine sample still passes.
  EXPECT_TRUE(s.ring2.CheckSigned(Channel::kBeacon, good, body, kNow).ok());
}

TEST(SealTest, AnotherDomainsSwarmDoesNotAccept) {
  Swarm s;
  Keyring elsewhere(s.op.public_key(), kDomain + 1, s.robot2);
  ASSERT_TRUE(elsewhere.Admit(s.robot1.credential, kNow).ok());
  const auto body = Bytes("status");
  const Seal seal = *s.seal1.Sign(Channel::kRobotStatus, body);
  EXPECT_FALSE(elsewhere.CheckSigned(Channel::kRobotStatus, seal, body, kNow).ok());
  EXPECT_EQ(elsewhere.refused(SealRefusal::kBadTag), 1u);
}

TEST(SealTest, OnlyTheBridgeSendsPerceptionsAndOnlyRobotsBeacon) {
  Swarm s;
  Sealer bridge_as_robot(s.bridge, kDomain, 1);
  const auto body = Bytes("beacon");
  EXPECT_FALSE(s.ring2.CheckSigned(Channel::kBeacon, *bridge_as_robot.Sign(Channel::kBeacon, body), body, kNow).ok());
  EXPECT_EQ(s.ring2.refused(SealRefusal::kWrongRole), 1u);
  auto boxed = s.seal1.Box(Channel::kPerception, s.robot2.credential, {}, Bytes("GREEN at (1,2)"));
  ASSERT_TRUE(boxed.ok());
  EXPECT_FALSE(s.ring2.OpenBox(Channel::kPerception, boxed->seal, 12, {}, boxed->ciphertext, kNow).ok());
  EXPECT_EQ(s.ring2.refused(SealRefusal::kWrongRole), 2u);
  // An observer may send nothing at all.
  Identity observer = s.op.Enroll(Role::kObserver, 0, 30);
  ASSERT_TRUE(s.ring2.Admit(observer.credential, kNow).ok());
  Sealer watcher(observer, kDomain, 1);
  EXPECT_FALSE(s.ring2.CheckSigned(Channel::kRobotStatus, *watcher.Sign(Channel::kRobotStatus, body), body, kNow).ok());
  EXPECT_EQ(s.ring2.refused(SealRefusal::kWrongRole), 3u);
}

// The push process's minted credential serves chunks and nothing else; a
// robot both asks and serves; the bridge does neither.
TEST(SealTest, TheOperatorRoleSendsChunkRepliesOnly) {
  Swarm s;
  Identity pusher = s.op.Enroll(Role::kOperator, 0, 40);
  ASSERT_TRUE(s.ring2.Admit(pusher.credential, kNow).ok());
  Sealer push(pusher, kDomain, 1);
  const auto header = Bytes("chunk 3");
  auto open = [&](Sealer& from, Channel c) {
    auto boxed = from.Box(c, s.robot2.credential, header, {});
    return boxed.ok() && s.ring2.OpenBox(c, boxed->seal, 12, header, boxed->ciphertext, kNow).ok();
  };
  EXPECT_TRUE(open(push, Channel::kChunkReply));
  EXPECT_FALSE(open(push, Channel::kChunkRequest));
  EXPECT_FALSE(open(push, Channel::kProofReply));
  EXPECT_EQ(s.ring2.refused(SealRefusal::kWrongRole), 2u);
  EXPECT_TRUE(open(s.seal1, Channel::kChunkRequest));
  EXPECT_TRUE(open(s.seal1, Channel::kChunkReply));
  EXPECT_FALSE(open(s.bridge_sealer, Channel::kChunkReply));
  EXPECT_FALSE(open(s.bridge_sealer, Channel::kChunkRequest));
  EXPECT_EQ(s.ring2.refused(SealRefusal::kWrongRole), 4u);
  EXPECT_FALSE(push.Sign(Channel::kBeacon, header).ok() &&
               s.ring2.CheckSigned(Channel::kBeacon, *push.Sign(Channel::kBeacon, header), header, kNow).ok());
}

TEST(SealTest, ReplaysAreRefusedAndReorderingWithinTheWindowIsNot) {
  Swarm s;
  const auto body = Bytes("status");
  std::vector<Seal> seals;
  for (int i = 0; i < 100; ++i) seals.push_back(*s.seal1.Sign(Channel::kRobotStatus, body));
  auto check = [&](const Seal& x) { return s.ring2.CheckSigned(Channel::kRobotStatus, x, body, kNow).ok(); };
  EXPECT_TRUE(check(seals[10]));
  EXPECT_FALSE(check(seals[10])) << "the same sample twice";
  EXPECT_TRUE(check(seals[5])) << "an older one not seen yet, inside the window";
  EXPECT_FALSE(check(seals[5]));
  EXPECT_TRUE(check(seals[90]));
  EXPECT_FALSE(check(seals[20])) << "70 behind the newest: outside the 64-wide window";
  EXPECT_TRUE(check(seals[30]));
  EXPECT_EQ(s.ring2.refused(SealRefusal::kReplayed), 3u);
  // The sender restarts: a new session starts a new window; the old
  // session's samples are refused from then on.
  Sealer restarted(s.robot1, kDomain, SessionOf(kNow + 5000, 0));
  EXPECT_TRUE(check(*restarted.Sign(Channel::kRobotStatus, body)));
  EXPECT_FALSE(check(seals[99]));
  // Windows are per channel: a beacon's numbers do not collide with a status's.
  const Seal beacon = *s.seal1.Sign(Channel::kBeacon, body);
  EXPECT_TRUE(s.ring2.CheckSigned(Channel::kBeacon, beacon, body, kNow).ok());
}

TEST(SealTest, BoxesKeepTheSecretAndOnlyTheAddresseeOpensThem) {
  Swarm s;
  const std::string secret = "GREEN#9f3c41 at (3,4)";
  const auto header = Bytes("robot 2, tick 40");
  auto boxed = s.bridge_sealer.Box(Channel::kSensorEvent, s.robot2.credential, header, Bytes(secret));
  ASSERT_TRUE(boxed.ok());
  EXPECT_EQ(boxed->ciphertext.size(), secret.size());
  EXPECT_FALSE(Contains(boxed->ciphertext, "GREEN"));
  auto opened = s.ring2.OpenBox(Channel::kSensorEvent, boxed->seal, 12, header, boxed->ciphertext, kNow);
  ASSERT_TRUE(opened.ok()) << opened.error();
  EXPECT_EQ(std::string(opened->plaintext.begin(), opened->plaintext.end()), secret);
  EXPECT_EQ(opened->sender.role, Role::kBridge);

  // Robot 1 overhears it (a shared partition): it is not addressed to it,
  // and pretending it is (its own serial) does not open it either.
  Keyring ring1(s.op.public_key(), kDomain, s.robot1);
  ASSERT_TRUE(ring1.Admit(s.bridge.credential, kNow).ok());
  auto again = s.bridge_sealer.Box(Channel::kSensorEvent, s.robot2.credential, header, Bytes(secret));
  EXPECT_FALSE(ring1.OpenBox(Channel::kSensorEvent, again->seal, 12, header, again->ciphertext, kNow).ok());
  EXPECT_EQ(ring1.refused(SealRefusal::kNotForUs), 1u);
  EXPECT_EQ(ring1.refused_total(), 0u) << "overheard boxes are not attacks";
  EXPECT_FALSE(ring1.OpenBox(Channel::kSensorEvent, again->seal, 11, header, again->ciphertext, kNow).ok());
  EXPECT_EQ(ring1.refused(SealRefusal::kBadTag), 1u);
}

TEST(SealTest, ForgedBoxesAreRefused) {
  Swarm s;
  const auto header = Bytes("query 5: from 1 to 2, operations [3, 4)");
  auto boxed = s.seal1.Box(Channel::kProofQuery, s.robot2.credential, header, {});
  ASSERT_TRUE(boxed.ok());
  auto open = [&](const Seal& seal, std::span<const uint8_t> h, std::span<const uint8_t> c) {
    return s.ring2.OpenBox(Channel::kProofQuery, seal, 12, h, c, kNow).ok();
  };
  auto changed_header = header;
  changed_header.back() ^= 1;
  EXPECT_FALSE(open(boxed->seal, changed_header, boxed->ciphertext));
  Seal tag = boxed->seal;
  tag.tag[0] ^= 1;
  EXPECT_FALSE(open(tag, header, boxed->ciphertext));
  Seal seq = boxed->seal;
  seq.seq += 1;
  EXPECT_FALSE(open(seq, header, boxed->ciphertext));
  EXPECT_FALSE(open(boxed->seal, header, Bytes("x")));  // ciphertext where there was none
  EXPECT_EQ(s.ring2.refused(SealRefusal::kBadTag), 4u);
  // An outsider with a credential it signed itself is never admitted, so
  // its boxes come from an unknown signer.
  TestOperator outsider;
  outsider.key = test_support::KeyFrom(77, 7);
  Identity fake = outsider.Enroll(Role::kRobot, 1, 11 + 1000);
  EXPECT_FALSE(s.ring2.Admit(fake.credential, kNow).ok());
  Sealer forger(fake, kDomain, 1);
  auto forged = forger.Box(Channel::kProofQuery, s.robot2.credential, header, {});
  EXPECT_FALSE(open(forged->seal, header, forged->ciphertext));
  EXPECT_EQ(s.ring2.refused(SealRefusal::kUnknownSigner), 1u);
  // The genuine one still opens, once.
  EXPECT_TRUE(open(boxed->seal, header, boxed->ciphertext));
  EXPECT_FALSE(open(boxed->seal, header, boxed->ciphertext));
}

// An outsider that knows a robot's serial (beacons show it) floods boxes
// under it, each with a session never seen: each costs one derivation and
// one failed open, never a key agreement, and none is kept, so the genuine
// link's key stays and the next genuine box opens without a derivation.
TEST(SealTest, ForgedBoxesUnderNewSessionsCostNoAgreementAndEvictNoLink) {
  Swarm s;
  const auto header = Bytes("query: from 1 to 2");
  auto open = [&](const Seal& seal, std::span<const uint8_t> c) {
    return s.ring2.OpenBox(Channel::kProofQuery, seal, 12, header, c, kNow).ok();
  };
  auto first = s.seal1.Box(Channel::kProofQuery, s.robot2.credential, header, {});
  ASSERT_TRUE(open(first->seal, first->ciphertext));
  EXPECT_EQ(s.ring2.agreements(), 1u);
  EXPECT_EQ(s.ring2.link_keys(), 1u);
  constexpr uint64_t kForgeries = Keyring::kMaxLinkKeys + 500;
  for (uint64_t i = 0; i < kForgeries; ++i) {
    Seal forged{11, SessionOf(kNow, 1) + 1 + i, 1, std::vector<uint8_t>(kAeadTagSize, static_cast<uint8_t>(i))};
    ASSERT_FALSE(open(forged, {}));
  }
  EXPECT_EQ(s.ring2.refused(SealRefusal::kBadTag), kForgeries);
  EXPECT_EQ(s.ring2.agreements(), 1u) << "the agreement depends on the static keys only";
  EXPECT_EQ(s.ring2.link_keys(), 1u) << "a forger's sessions are never kept";
  EXPECT_EQ(s.ring2.derivations(), 1 + kForgeries);
  auto second = s.seal1.Box(Channel::kProofQuery, s.robot2.credential, header, {});
  EXPECT_TRUE(open(second->seal, second->ciphertext));
  EXPECT_EQ(s.ring2.derivations(), 1 + kForgeries) << "the genuine link's key was kept";
}

// A full cache drops the link used longest ago, not every link.
TEST(SealTest, LinkKeysAreEvictedLeastRecentlyUsedFirst) {
  Swarm s;
  const auto header = Bytes("query");
  auto open = [&](Sealer& from, Channel c = Channel::kProofQuery) {
    auto b = from.Box(c, s.robot2.credential, header, {});
    return s.ring2.OpenBox(c, b->seal, 12, header, b->ciphertext, kNow).ok();
  };
  // Robot 1 restarted kMaxLinkKeys times: one genuine session each.
  std::vector<Sealer> sessions;
  sessions.reserve(Keyring::kMaxLinkKeys + 1);
  for (size_t i = 0; i <= Keyring::kMaxLinkKeys; ++i) sessions.emplace_back(s.robot1, kDomain, 1000 + i);
  Sealer bridge_link(s.bridge, kDomain, 5);
  ASSERT_TRUE(open(bridge_link, Channel::kPose));
  for (size_t i = 0; i + 1 < Keyring::kMaxLinkKeys; ++i) ASSERT_TRUE(open(sessions[i]));
  ASSERT_EQ(s.ring2.link_keys(), Keyring::kMaxLinkKeys);
  ASSERT_TRUE(open(bridge_link, Channel::kPose));  // the bridge's link is now the most recent
  const uint64_t before = s.ring2.derivations();
  ASSERT_TRUE(open(sessions[Keyring::kMaxLinkKeys - 1]));  // one more: the oldest goes
  EXPECT_EQ(s.ring2.link_keys(), Keyring::kMaxLinkKeys);
  EXPECT_EQ(s.ring2.derivations(), before + 1);
  EXPECT_TRUE(open(bridge_link, Channel::kPose));
  EXPECT_EQ(s.ring2.derivations(), before + 1) << "the bridge's link was kept";
  EXPECT_EQ(s.ring2.agreements(), 2u) << "one agreement per peer credential";
}

// A roster is admitted whole: the count is of credentials new to the
// keyring, and the first one refused (here one the operator did not sign:
// its signature one bit off) is the error, naming it, with the code kept.
TEST(SealTest, ARosterIsAdmittedUntilItsFirstRefusal) {
  Swarm s;
  Identity robot3 = s.op.Enroll(Role::kRobot, 3, 13);
  Identity robot4 = s.op.Enroll(Role::kRobot, 4, 14);
  auto fresh = s.ring2.AdmitRoster(std::vector<Credential>{s.robot1.credential, robot3.credential}, kNow);
  ASSERT_TRUE(fresh.ok()) << fresh.error();
  EXPECT_EQ(*fresh, 1u);  // robot 1 was believed already
  EXPECT_EQ(*s.ring2.AdmitRoster(std::vector<Credential>{}, kNow), 0u);

  Credential forged = robot4.credential;
  forged.signature.back() ^= 1;
  auto refused = s.ring2.AdmitRoster(std::vector<Credential>{forged, robot3.credential}, kNow);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().find("roster: " + forged.Describe() + ": "), std::string::npos) << refused.error();
  EXPECT_TRUE(refused.Is(ErrorCode::kMismatch)) << refused.error();
}

TEST(SealTest, RevokedSignersAreDroppedAndStayDropped) {
  Swarm s;
  const auto body = Bytes("beacon");
  ASSERT_TRUE(s.ring2.CheckSigned(Channel::kBeacon, *s.seal1.Sign(Channel::kBeacon, body), body, kNow).ok());
  auto has = [](const std::vector<uint64_t>& v, uint64_t x) { return std::find(v.begin(), v.end(), x) != v.end(); };
  EXPECT_TRUE(has(s.ring2.Serials(Role::kRobot), 11));
  EXPECT_FALSE(has(s.ring2.Serials(Role::kBridge), 11));
  auto revocation = SignRevocation(1, {11}, s.op.key);
  ASSERT_TRUE(revocation.ok());
  ASSERT_TRUE(*s.ring2.Revoke(*revocation));
  EXPECT_FALSE(s.ring2.CheckSigned(Channel::kBeacon, *s.seal1.Sign(Channel::kBeacon, body), body, kNow).ok());
  EXPECT_EQ(s.ring2.refused(SealRefusal::kRevoked), 1u);
  EXPECT_FALSE(s.ring2.Admit(s.robot1.credential, kNow).ok()) << "its credential cannot be brought back";
  EXPECT_EQ(s.ring2.Find(Role::kRobot, 1), nullptr);
  EXPECT_FALSE(has(s.ring2.Serials(Role::kRobot), 11)) << "a revoked robot is no source of anything";
  // An older or equal list does not undo it; a forged list is refused.
  EXPECT_FALSE(*s.ring2.Revoke(*SignRevocation(1, {}, s.op.key)));
  EXPECT_TRUE(s.ring2.IsRevoked(11));
  TestOperator other;
  other.key = test_support::KeyFrom(66, 6);
  EXPECT_FALSE(s.ring2.Revoke(*SignRevocation(9, {20}, other.key)).ok());
  EXPECT_FALSE(s.ring2.IsRevoked(20));
}

TEST(SealTest, ExpiredCredentialsStopVerifying) {
  Swarm s;
  Identity brief = s.op.Enroll(Role::kRobot, 5, 50, kNow - kDay, kNow + 1000);
  ASSERT_TRUE(s.ring2.Admit(brief.credential, kNow).ok());
  Sealer sealer(brief, kDomain, 1);
  const auto body = Bytes("beacon");
  EXPECT_TRUE(s.ring2.CheckSigned(Channel::kBeacon, *sealer.Sign(Channel::kBeacon, body), body, kNow).ok());
  EXPECT_FALSE(s.ring2.CheckSigned(Channel::kBeacon, *sealer.Sign(Channel::kBeacon, body), body, kNow + 2000).ok());
  EXPECT_EQ(s.ring2.refused(SealRefusal::kExpired), 1u);
}

}  // namespace
}  // namespace swarmproof
