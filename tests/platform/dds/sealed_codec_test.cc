// The sealed codec over real DDS on loopback: what one participant seals,
// another opens, and every sample that claims a sender other than its sealer,
// that is addressed elsewhere, or that carries a secret, is handled as
// platform/dds/sealed_codec.h says.
#include "platform/dds/sealed_codec.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <thread>

#include "merkle/chunk_proof.h"
#include "merkle/merkle_tree.h"
#include "platform/dds/contract.h"
#include "tests/support/must.h"
#include "tests/support/test_authority.h"
#include "tests/support/test_domain.h"

namespace swarmproof::dds {
namespace {

using std::chrono::milliseconds;
using swarmproof::test_support::TestAuthority;

constexpr uint32_t kDomain = TestDomain(0);

template <typename Wire>
struct Channel {
  explicit Channel(const Participant& p, const Place& place = {})
      : topic(Must(Topic<Wire>::Create(p))),
        writer(Must(ContractWriter(topic, place))),
        reader(Must(ContractReader(topic, place))) {
    EXPECT_TRUE(WaitForMatched(writer, 1, milliseconds(5000)));
  }
  // Waits for `n` samples to be opened or refused.
  template <typename Open>
  auto TakeAll(size_t n, Open open) {
    decltype(open()) all;
    const auto deadline = std::chrono::steady_clock::now() + milliseconds(5000);
    while (std::chrono::steady_clock::now() < deadline) {
      auto batch = open();
      all.messages.insert(all.messages.end(), batch.messages.begin(), batch.messages.end());
      all.refused += batch.refused;
      all.garbled += batch.garbled;
      all.not_for_us += batch.not_for_us;
      if (!batch.last_refusal.empty()) all.last_refusal = batch.last_refusal;
      if (all.messages.size() + all.refused + all.garbled + all.not_for_us >= n) break;
      std::this_thread::sleep_for(milliseconds(5));
    }
    return all;
  }
  Topic<Wire> topic;
  Writer<Wire> writer;
  Reader<Wire> reader;
};

struct SealedCodecTest : ::testing::Test {
  Domain domain = Must(Domain::Create(kDomain));
  TestAuthority& authority = TestAuthority::Get();
  Identity robot1 = authority.Robot(1);
  Identity robot2 = authority.Robot(2);
  Identity bridge = authority.Enroll(Role::kBridge, 0, 1000);
  Identity observer = authority.Enroll(Role::kObserver, 0, 1001);
  Sealer sealer1{robot1, kDomain, 5};
  Sealer bridge_sealer{bridge, kDomain, 6};
  Keyring ring2{authority.public_key(), kDomain, robot2};
  Receiver me2() const { return Receiver{2, robot2.credential.serial, UnixNowMs()}; }

  void SetUp() override {
    for (const Identity* i : {&robot1, &robot2, &bridge}) ASSERT_TRUE(ring2.Admit(i->credential, UnixNowMs()).ok());
  }
};

Beacon MakeBeacon(RobotId from) {
  Beacon b;
  b.from = from;
  b.root = Digest(std::vector<uint8_t>(32, 7));
  b.index = 3;
  b.position = {0.5, 0.5};
  return b;
}

TEST_F(SealedCodecTest, ASealedBeaconOpensAndOneClaimingAnotherRobotDoesNot) {
  Channel<swarmproof_wire_Beacon> c(domain.participant());
  ASSERT_TRUE(WriteSealed(c.writer, MakeBeacon(1), sealer1).ok());
  ASSERT_TRUE(WriteSealed(c.writer, MakeBeacon(3), sealer1).ok());  // robot 1 posing as robot 3
  auto got = c.TakeAll(2, [&] { return Must(TakeOpened(c.reader, 16, ring2, me2())); });
  ASSERT_EQ(got.messages.size(), 1u);
  EXPECT_EQ(got.messages[0].message.from, 1u);
  EXPECT_EQ(got.messages[0].sender.serial, robot1.credential.serial);
  EXPECT_EQ(got.refused, 1u);
  EXPECT_NE(got.last_refusal.find("claims robot 3"), std::string::npos) << got.last_refusal;
}

// A receiver that says where it is and how far it hears drops a beacon from
// beyond that range as not for it, before its seal is checked: an unsealed
// beacon from far away is not counted as refused, the same one from within
// range is; an honest one within range opens, and a claim of NaN or an
// infinite position is beyond any range.
TEST_F(SealedCodecTest, BeaconsFromBeyondHearingAreDroppedBeforeTheirSealIsChecked) {
  Channel<swarmproof_wire_Beacon> c(domain.participant());
  Receiver here = me2();
  here.hearing_at = Position{0.0, 0.0};
  here.hearing_range_m = 0.7;
  Beacon near = MakeBeacon(1);
  near.position = {0.3, 0.6};  // 0.67 m away
  Beacon far = MakeBeacon(1);
  far.position = {0.5, 0.5001};  // just over 0.7 m
  // One at a time: the topic keeps the last beacon per sender.
  auto one = [&](const Beacon& b, bool sealed) {
    EXPECT_TRUE((sealed ? WriteSealed(c.writer, b, sealer1) : EncodeAndWrite(c.writer, b)).ok());
    return c.TakeAll(1, [&] { return Must(TakeOpened(c.reader, 16, ring2, here)); });
  };
  auto got = one(near, true);
  ASSERT_EQ(got.messages.size(), 1u);
  EXPECT_EQ(got.messages[0].message.position, near.position);
  EXPECT_EQ(one(far, true).not_for_us, 1u);
  auto unsealed_far = one(far, false);  // not even looked at
  EXPECT_EQ(unsealed_far.not_for_us, 1u);
  EXPECT_EQ(unsealed_far.refused, 0u);
  EXPECT_EQ(one(near, false).refused, 1u);  // refused as ever

  EXPECT_FALSE(here.BeyondHearing(0.7, 0.0));
  EXPECT_TRUE(here.BeyondHearing(0.7000001, 0.0));
  EXPECT_TRUE(here.BeyondHearing(std::nan(""), 0.0));
  EXPECT_TRUE(here.BeyondHearing(0.0, std::numeric_limits<double>::infinity()));
  EXPECT_FALSE(me2().BeyondHearing(1e9, 1e9));  // no hearing range: everything is opened
}

// Chunk traffic is addressed by credential serial: a reply sealed by the
// push process's operator credential opens for its asker, one addressed to
// another serial is not for us, one that claims another sender than its
// sealer or is not sealed at all (an outsider's) is refused, and the
// bridge may not serve chunks.
TEST_F(SealedCodecTest, ChunkRepliesOpenOnlyFromTheirSealerAndForTheirAsker) {
  Channel<swarmproof_wire_ChunkReply> c(domain.participant());
  Identity pusher = authority.Enroll(Role::kOperator, 0, 1002);
  ASSERT_TRUE(ring2.Admit(pusher.credential, UnixNowMs()).ok());
  Sealer push(pusher, kDomain, 7);
  std::vector<uint8_t> leaves(32 * 4);
  for (size_t i = 0; i < leaves.size(); ++i) leaves[i] = static_cast<uint8_t>(i);
  const MerkleTree tree = MerkleTree::Build(TreeScheme::kRfc9162, HashAlgorithm::kSha256, leaves);
  const uint64_t to = robot2.credential.serial;
  const ChunkReply good{pusher.credential.serial, to, tree.root(), ProveChunk(tree, 1, 1)};
  ASSERT_TRUE(WriteSealed(c.writer, good, push, robot2.credential).ok());
  ChunkReply elsewhere = good;
  elsewhere.to = 77;
  ASSERT_TRUE(WriteSealed(c.writer, elsewhere, push, robot2.credential).ok());
  ChunkReply posing = good;
  posing.from = robot1.credential.serial;  // the push process posing as robot 1
  ASSERT_TRUE(WriteSealed(c.writer, posing, push, robot2.credential).ok());
  ASSERT_TRUE(EncodeAndWrite(c.writer, good).ok());  // unsealed
  const ChunkReply from_bridge{bridge.credential.serial, to, tree.root(), ProveChunk(tree, 1, 0)};
  ASSERT_TRUE(WriteSealed(c.writer, from_bridge, bridge_sealer, robot2.credential).ok());
  auto got = c.TakeAll(5, [&] { return Must(TakeOpened(c.reader, 16, ring2, me2())); });
  ASSERT_EQ(got.messages.size(), 1u);
  EXPECT_EQ(got.messages[0].sender.role, Role::kOperator);
  EXPECT_EQ(got.messages[0].message.chunk.leaves, good.chunk.leaves);
  EXPECT_EQ(got.not_for_us, 1u);
  EXPECT_EQ(got.refused, 3u);
  EXPECT_EQ(ring2.refused(SealRefusal::kWrongRole), 1u);
}

TEST_F(SealedCodecTest, AnUnsealedSampleIsRefused) {
  Channel<swarmproof_wire_Beacon> c(domain.participant());
  ASSERT_TRUE(EncodeAndWrite(c.writer, MakeBeacon(1)).ok());  // no seal at all
  auto got = c.TakeAll(1, [&] { return Must(TakeOpened(c.reader, 16, ring2, me2())); });
  EXPECT_TRUE(got.messages.empty());
  EXPECT_EQ(got.refused, 1u);
}

TEST_F(SealedCodecTest, PerceptionsAreSecretAndOnlyTheirRobotOpensThem) {
  Channel<swarmproof_wire_Perception> c(domain.participant(), Place{.robot = 2});
  PerceptionReport p;
  p.robot = 2;
  p.tick = 40;
  p.time_ms = 4000;
  world::VisibleTask t;
  t.colour = "magenta";
  t.cell = {3, 4};
  p.sense.perception.tasks.push_back(t);
  p.sense.carrying = "green";
  p.sense.cell_size_m = 0.5;
  ASSERT_TRUE(WriteSealed(c.writer, p, bridge_sealer, robot2.credential).ok());
  // What travels: no colour in the box.
  const std::vector<uint8_t> plain = ContentBytes(p);
  ASSERT_NE(std::search(plain.begin(), plain.end(), t.colour.begin(), t.colour.end()), plain.end());
  bool saw_sample = false;
  auto got = c.TakeAll(1, [&] {
    OpenedBatch<PerceptionReport> batch;
    (void)c.reader.TakeEach(16, [&](const swarmproof_wire_Perception& s) {
      saw_sample = true;
      const std::string box(reinterpret_cast<const char*>(s.box._buffer), s.box._length);
      EXPECT_EQ(box.find("magenta"), std::string::npos);
      EXPECT_EQ(box.find("green"), std::string::npos);
      // Robot 3 cannot open it; robot 2 can, once.
      Keyring ring3(authority.public_key(), kDomain, authority.Robot(3));
      (void)ring3.Admit(bridge.credential, UnixNowMs());
      EXPECT_TRUE(Open(s, ring3, Receiver{3, 3, UnixNowMs()}).Is(ErrorCode::kNotFound));
      // Nor an observer (swarmctl view's credential), even posing as robot 2:
      // it holds no link key of the robot and the bridge.
      Keyring observer_ring(authority.public_key(), kDomain, observer);
      (void)observer_ring.Admit(bridge.credential, UnixNowMs());
      EXPECT_FALSE(Open(s, observer_ring, Receiver{0, observer.credential.serial, UnixNowMs()}).ok());
      EXPECT_FALSE(Open(s, observer_ring, Receiver{2, observer.credential.serial, UnixNowMs()}).ok());
      auto opened = Open(s, ring2, me2());
      ASSERT_TRUE(opened.ok()) << opened.error();
      batch.messages.push_back(std::move(opened).value());
      EXPECT_TRUE(Open(s, ring2, me2()).Is(ErrorCode::kMismatch)) << "a replay opened";
    });
    return batch;
  });
  ASSERT_TRUE(saw_sample);
  ASSERT_EQ(got.messages.size(), 1u);
  const PerceptionReport& back = got.messages[0].message;
  EXPECT_EQ(back.tick, 40u);
  ASSERT_EQ(back.sense.perception.tasks.size(), 1u);
  EXPECT_EQ(back.sense.perception.tasks[0].colour, "magenta");
  EXPECT_EQ(back.sense.carrying, std::optional<std::string>("green"));
  EXPECT_EQ(got.messages[0].sender.role, Role::kBridge);
}

// The bridge's radio: beacons ride outside a Perception's box and seal, so
// each is opened on its own signature. An honest one opens, once; the same
// one altered after signing, one claiming another robot than its signer, and
// one from beyond hearing do not; a Perception cannot carry more than its
// bound, and lengths beyond it are garbled, not read.
TEST_F(SealedCodecTest, RadioBeaconsInAPerceptionOpenOnlyOnTheirOwnSignatures) {
  Channel<swarmproof_wire_Perception> c(domain.participant(), Place{.robot = 2});
  PerceptionReport p;
  p.robot = 2;
  p.tick = 7;
  p.time_ms = 700;
  const SealedBeacon honest = Must(SealBeacon(MakeBeacon(1), sealer1));
  SealedBeacon altered = Must(SealBeacon(MakeBeacon(1), sealer1));
  altered.message.index = 99;
  const SealedBeacon posing = Must(SealBeacon(MakeBeacon(3), sealer1));
  Radio heard;
  heard.beacons = {honest, altered, posing};
  // A query to robot 2 and one to robot 3: each opens only for its addressee.
  ProofQuery q;
  q.from = 1;
  q.to = 2;
  q.root = Digest(std::vector<uint8_t>(32, 7));
  q.start = 0;
  q.count = 1;
  heard.queries.push_back(Must(SealQuery(q, sealer1, robot2.credential)));
  q.to = 3;
  heard.queries.push_back(Must(SealQuery(q, sealer1, authority.Robot(3).credential)));
  ASSERT_TRUE(WriteSealed(c.writer, p, bridge_sealer, robot2.credential, heard).ok());
  std::vector<SealedBeacon> got;
  std::vector<SealedQuery> queries;
  const auto deadline = std::chrono::steady_clock::now() + milliseconds(5000);
  while (got.empty() && std::chrono::steady_clock::now() < deadline) {
    (void)c.reader.TakeEach(16, [&](const swarmproof_wire_Perception& s) {
      ASSERT_TRUE(Open(s, ring2, me2()).ok());
      RadioBatch r = RadioOf(s);
      EXPECT_EQ(r.garbled, 0u) << r.last_garbled;
      got = std::move(r.beacons);
      queries = std::move(r.queries);
    });
    std::this_thread::sleep_for(milliseconds(5));
  }
  ASSERT_EQ(got.size(), 3u);
  auto first = Open(got[0], ring2, me2());
  ASSERT_TRUE(first.ok()) << first.error();
  EXPECT_EQ(first->sender.serial, robot1.credential.serial);
  EXPECT_EQ(first->message.index, 3u);
  EXPECT_TRUE(Open(got[0], ring2, me2()).Is(ErrorCode::kMismatch)) << "a replay opened";
  EXPECT_TRUE(Open(got[1], ring2, me2()).Is(ErrorCode::kMismatch)) << "an altered beacon opened";
  auto third = Open(got[2], ring2, me2());
  ASSERT_TRUE(third.Is(ErrorCode::kMismatch));
  EXPECT_NE(third.error().find("claims robot 3"), std::string::npos) << third.error();
  ASSERT_EQ(queries.size(), 2u);
  auto mine = Open(queries[0], ring2, me2());
  ASSERT_TRUE(mine.ok()) << mine.error();
  EXPECT_EQ(mine->message.to, 2u);
  EXPECT_TRUE(Open(queries[1], ring2, me2()).Is(ErrorCode::kNotFound));
  SealedQuery forged = queries[0];
  forged.message.count = 2;  // altered after its MAC
  EXPECT_TRUE(Open(forged, ring2, me2()).Is(ErrorCode::kMismatch));
  Receiver far = me2();
  far.hearing_at = Position{5.0, 5.0};
  far.hearing_range_m = 1.0;
  EXPECT_TRUE(Open(Must(SealBeacon(MakeBeacon(1), sealer1)), ring2, far).Is(ErrorCode::kNotFound));

  Radio too_many;
  too_many.beacons.assign(kMaxHeardBeacons + 1, honest);
  EXPECT_TRUE(WriteSealed(c.writer, p, bridge_sealer, robot2.credential, too_many).Is(ErrorCode::kInvalidArgument));
  MotionCommand m;
  m.robot = 1;
  Channel<swarmproof_wire_MotionCommand> commands(domain.participant(), Place{.robot = 1});
  Radio two;
  two.beacons.assign(2, honest);
  EXPECT_TRUE(WriteSealed(commands.writer, m, sealer1, bridge.credential, two).Is(ErrorCode::kInvalidArgument));

  // Lengths a sender made up: beyond the bound, or with no buffer.
  std::vector<swarmproof_wire_Beacon> beacons(kMaxHeardBeacons + 1);
  swarmproof_wire_Perception sample{};
  sample.heard_beacons = {static_cast<uint32_t>(beacons.size()), static_cast<uint32_t>(beacons.size()), beacons.data(),
                          false};
  RadioBatch r = RadioOf(sample);
  EXPECT_TRUE(r.beacons.empty());
  EXPECT_EQ(r.garbled, 1u);
  sample.heard_beacons = {2, 2, nullptr, false};
  EXPECT_EQ(RadioOf(sample).garbled, 1u);
  // A zeroed beacon (no root) is garbled.
  sample.heard_beacons = {1, 1, beacons.data(), false};
  r = RadioOf(sample);
  EXPECT_EQ(r.garbled, 1u);
  EXPECT_TRUE(r.beacons.empty());
}

// What swarmctl view reads: a robot's signed status, its proof exchanges
// included, opens for an observer; the same status claiming another robot
// does not.
TEST_F(SealedCodecTest, AnObserverOpensARobotsStatusWithItsExchanges) {
  Channel<swarmproof_wire_RobotStatus> c(domain.participant());
  StatusReport r;
  r.robot = 1;
  r.root = Digest(std::vector<uint8_t>(32, 7));
  r.index = 2;
  r.size = 4;
  r.proofs_received = 2;
  r.theta = 1.5;
  r.controller_state = 2;
  r.exchanges_total = 3;
  r.exchanges = {{2, 0, 100, true}, {3, 1, 200, false}, {2, 1, 300, true}};
  ASSERT_TRUE(WriteSealed(c.writer, r, sealer1).ok());
  StatusReport forged = r;
  forged.robot = 3;
  ASSERT_TRUE(WriteSealed(c.writer, forged, sealer1).ok());
  Keyring observer_ring(authority.public_key(), kDomain, observer);
  ASSERT_TRUE(observer_ring.Admit(robot1.credential, UnixNowMs()).ok());
  const Receiver me{0, observer.credential.serial, UnixNowMs()};
  auto got = c.TakeAll(2, [&] { return Must(TakeOpened(c.reader, 16, observer_ring, me)); });
  ASSERT_EQ(got.messages.size(), 1u);
  EXPECT_EQ(got.refused, 1u);
  const StatusReport& back = got.messages[0].message;
  EXPECT_EQ(back.robot, 1u);
  EXPECT_EQ(back.theta, 1.5);
  ASSERT_EQ(back.exchanges.size(), 3u);
  EXPECT_FALSE(back.exchanges[1].accepted);
  EXPECT_EQ(back.exchanges[2].at_ms, 300u);
}

TEST_F(SealedCodecTest, ARobotCannotSendPerceptionsAndQueriesForOthersAreSkipped) {
  Channel<swarmproof_wire_SensorEvent> sensors(domain.participant(), Place{.robot = 2});
  ASSERT_TRUE(WriteSealed(sensors.writer, SensorEvent{2, 1, "red"}, sealer1, robot2.credential).ok());
  auto got = sensors.TakeAll(1, [&] { return Must(TakeOpened(sensors.reader, 16, ring2, me2())); });
  EXPECT_TRUE(got.messages.empty());
  EXPECT_EQ(got.refused, 1u);
  EXPECT_EQ(ring2.refused(SealRefusal::kWrongRole), 1u);

  Channel<swarmproof_wire_ProofQuery> queries(domain.participant());
  ProofQuery q;
  q.from = 1;
  q.to = 5;  // another robot
  q.root = Digest(std::vector<uint8_t>(32, 7));
  q.query_id = 1;
  q.start = 0;
  q.count = 1;
  Identity robot5 = authority.Robot(5);
  ASSERT_TRUE(WriteSealed(queries.writer, q, sealer1, robot5.credential).ok());
  q.to = 2;
  ASSERT_TRUE(WriteSealed(queries.writer, q, sealer1, robot2.credential).ok());
  auto qs = queries.TakeAll(2, [&] { return Must(TakeOpened(queries.reader, 16, ring2, me2())); });
  EXPECT_EQ(qs.not_for_us, 1u);
  ASSERT_EQ(qs.messages.size(), 1u);
  EXPECT_EQ(qs.messages[0].message.to, 2u);
}

// Replies: one for this robot is opened under its MAC (and refused when the
// MAC is another link's); a proof for another robot comes out as overheard,
// unauthenticated, for the core to check against its tree; a notice for
// another robot is of no use and is only counted.
TEST_F(SealedCodecTest, RepliesForUsAreOpenedAndProofsForOthersAreOverheard) {
  Channel<swarmproof_wire_ProofReply> replies(domain.participant());
  Identity robot5 = authority.Robot(5);
  ProofReply r;
  r.from = 1;
  r.root = Digest(std::vector<uint8_t>(32, 7));
  r.query_id = 1;
  r.proof.evidence = {Digest(std::vector<uint8_t>(32, 1)), Digest(std::vector<uint8_t>(32, 2)), std::nullopt};
  r.proof.inclusion = {0, 4, {}};
  r.to = 5;
  ASSERT_TRUE(WriteSealed(replies.writer, r, sealer1, robot5.credential).ok());  // overheard
  ProofReply notice = r;
  notice.kind = ReplyKind::kBusy;
  notice.proof.evidence = {};
  notice.retry_after_ms = 200;
  ASSERT_TRUE(WriteSealed(replies.writer, notice, sealer1, robot5.credential).ok());  // not for us
  r.to = 2;
  ASSERT_TRUE(WriteSealed(replies.writer, r, sealer1, robot5.credential).ok());  // for us, another link's MAC
  ASSERT_TRUE(WriteSealed(replies.writer, r, sealer1, robot2.credential).ok());  // for us
  ReplyBatch all;
  const auto deadline = std::chrono::steady_clock::now() + milliseconds(5000);
  while (std::chrono::steady_clock::now() < deadline &&
         all.messages.size() + all.overheard.size() + all.refused + all.not_for_us < 4) {
    ReplyBatch b = Must(TakeReplies(replies.reader, 16, ring2, me2()));
    all.messages.insert(all.messages.end(), b.messages.begin(), b.messages.end());
    all.overheard.insert(all.overheard.end(), b.overheard.begin(), b.overheard.end());
    all.refused += b.refused;
    all.not_for_us += b.not_for_us;
    std::this_thread::sleep_for(milliseconds(5));
  }
  ASSERT_EQ(all.messages.size(), 1u);
  EXPECT_EQ(all.messages[0].message.to, 2u);
  EXPECT_EQ(all.messages[0].sender.serial, robot1.credential.serial);
  ASSERT_EQ(all.overheard.size(), 1u);
  EXPECT_EQ(all.overheard[0].to, 5u);
  EXPECT_EQ(all.overheard[0].proof.evidence, r.proof.evidence);
  EXPECT_EQ(all.not_for_us, 1u);
  EXPECT_EQ(all.refused, 1u);
}

// Performance records carry their own signature and their signer's
// credential: a reader that never heard the signer's Credential sample still
// checks them, and refuses one re-signed by another robot, one carrying a
// credential the operator did not sign, and one of a revoked robot.
TEST_F(SealedCodecTest, PerformanceRecordsAreCheckedByTheCredentialTheyCarry) {
  Channel<swarmproof_wire_PerformanceRecord> c(domain.participant());
  PerformanceRecord r;
  r.root = Digest(std::vector<uint8_t>(32, 7));
  r.size = 4;
  r.index = 2;
  r.robot = 3;
  r.evidence = {Digest(std::vector<uint8_t>(32, 1)), Digest(std::vector<uint8_t>(32, 2)), std::nullopt};
  const Identity robot3 = authority.Robot(3);
  r.serial = robot3.credential.serial;
  const PerformanceRecord good = *SignPerformanceRecord(r, robot3.signing_key);
  const PerformanceRecord by_other = *SignPerformanceRecord(r, robot2.signing_key);
  Credential forged = robot3.credential;
  forged.signing_key = robot2.credential.signing_key;  // robot 2's key under robot 3's name
  ASSERT_TRUE(WritePerformanceRecord(c.writer, good, robot3.credential).ok());
  std::vector<SignedRecord> got;
  const auto deadline = std::chrono::steady_clock::now() + milliseconds(5000);
  while (got.empty() && std::chrono::steady_clock::now() < deadline) {
    (void)c.reader.TakeEach(8, [&](const swarmproof_wire_PerformanceRecord& s) { got.push_back(Must(Decode(s))); });
    std::this_thread::sleep_for(milliseconds(5));
  }
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].record, good);
  // ring2 has never admitted robot 3: the carried credential does it.
  ASSERT_EQ(ring2.BySerial(robot3.credential.serial), nullptr);
  auto signer = CheckRecordSigner(got[0], ring2, UnixNowMs());
  ASSERT_TRUE(signer.ok()) << signer.error();
  EXPECT_EQ((*signer)->id, 3u);
  EXPECT_TRUE(CheckRecordSigner({by_other, robot3.credential}, ring2, UnixNowMs()).Is(ErrorCode::kMismatch));
  Keyring fresh{authority.public_key(), kDomain, robot2};
  EXPECT_TRUE(CheckRecordSigner({*SignPerformanceRecord(r, robot2.signing_key), forged}, fresh, UnixNowMs())
                  .Is(ErrorCode::kNotFound));
  ASSERT_TRUE(fresh.Revoke(*SignRevocation(1, {robot3.credential.serial}, authority.key())).ok());
  EXPECT_TRUE(CheckRecordSigner(got[0], fresh, UnixNowMs()).Is(ErrorCode::kNotFound));
}

TEST(SealedContentTest, BoxContentsRoundTripAndRefuseGarbage) {
  MotionCommand c{2, 9, 0.1, -0.2, WorldAction::kTake, "green", {1.25, 0.75}};
  auto back = ParseMotionCommandContent(ContentBytes(c));
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_EQ(back->colour, "green");
  EXPECT_EQ(back->action, WorldAction::kTake);
  std::vector<uint8_t> bytes = ContentBytes(c);
  bytes.push_back(0);
  EXPECT_TRUE(ParseMotionCommandContent(bytes).Is(ErrorCode::kCorruption)) << "trailing byte";
  bytes = ContentBytes(SensorEvent{1, 2, "red"});
  bytes[4 + 8 + 4 + 1] = 0;  // a NUL inside the string (robot, tick, its length, then "red")
  EXPECT_TRUE(ParseSensorEventContent(bytes).Is(ErrorCode::kCorruption));
  EXPECT_TRUE(ParsePerceptionContent(std::vector<uint8_t>(5, 0xff)).Is(ErrorCode::kCorruption));

  // The acknowledgement is the command's last byte, 0 or 1 only.
  c.acknowledge = true;
  bytes = ContentBytes(c);
  auto acked = ParseMotionCommandContent(bytes);
  ASSERT_TRUE(acked.ok()) << acked.error();
  EXPECT_TRUE(acked->acknowledge);
  bytes.back() = 2;
  EXPECT_TRUE(ParseMotionCommandContent(bytes).Is(ErrorCode::kCorruption)) << "ack 2";

  PerceptionReport p;
  p.robot = 2;
  p.sense.delivered = "blue";
  auto perceived = ParsePerceptionContent(ContentBytes(p));
  ASSERT_TRUE(perceived.ok()) << perceived.error();
  EXPECT_EQ(perceived->sense.delivered, "blue");
  EXPECT_FALSE(perceived->sense.carrying.has_value());
  p.sense.delivered.reset();
  perceived = ParsePerceptionContent(ContentBytes(p));
  ASSERT_TRUE(perceived.ok()) << perceived.error();
  EXPECT_FALSE(perceived->sense.delivered.has_value());
}

// A box's length must not name what it holds: every colour, label and
// sensor reading gives one length per type (a Perception's depends on the
// number of walls and tasks in range only), and the padding is checked.
TEST(SealedContentTest, BoxLengthsShowNoColourLabelOrReading) {
  const std::string token_label = "magenta#YyT0e5L17kKIkOVk8z0P1w";
  std::set<size_t> sensed, commanded, perceived;
  for (const std::string& label : {std::string(), std::string("red"), std::string("magenta"), token_label}) {
    sensed.insert(ContentBytes(SensorEvent{1, 2, label.empty() ? "x" : label}).size());
    sensed.insert(ContentBytes(SensorEvent{1, 2, "(3,4)"}).size());
    sensed.insert(ContentBytes(SensorEvent{1, 2, std::string(kMaxSensorLength, 's')}).size());
    commanded.insert(ContentBytes(MotionCommand{2, 9, 0.1, -0.2, WorldAction::kTake, label, {1.25, 0.75}}).size());
    PerceptionReport p;
    p.robot = 2;
    world::VisibleTask t;
    t.colour = label;
    p.sense.perception.tasks.push_back(t);
    if (!label.empty()) p.sense.carrying = label;
    if (!label.empty()) p.sense.delivered = label;
    perceived.insert(ContentBytes(p).size());
  }
  EXPECT_EQ(sensed.size(), 1u);
  EXPECT_EQ(commanded.size(), 1u);
  EXPECT_EQ(perceived.size(), 1u);
  // Each round-trips through its padding; a non-zero byte in it is refused.
  MotionCommand c{2, 9, 0.1, -0.2, WorldAction::kTake, "red", {1.25, 0.75}};
  std::vector<uint8_t> bytes = ContentBytes(c);
  ASSERT_TRUE(ParseMotionCommandContent(bytes).ok());
  bytes[bytes.size() - 3] = 1;
  EXPECT_TRUE(ParseMotionCommandContent(bytes).Is(ErrorCode::kCorruption)) << "padding not zero";
  bytes = ContentBytes(c);
  bytes.pop_back();
  EXPECT_TRUE(ParseMotionCommandContent(bytes).Is(ErrorCode::kCorruption)) << "padding cut short";
  bytes = ContentBytes(SensorEvent{1, 2, "red"});
  ASSERT_TRUE(ParseSensorEventContent(bytes).ok());
  bytes.back() = 7;
  EXPECT_TRUE(ParseSensorEventContent(bytes).Is(ErrorCode::kCorruption)) << "padding not zero";
}

}  // namespace
}  // namespace swarmproof::dds
