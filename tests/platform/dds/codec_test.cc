// The codec between wire samples and messages: round trips, every kind of
// garbled sample refused, and random mutations that never crash. No DDS
// traffic: samples are built and read in memory.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "crypto/hasher.h"
#include "platform/dds/codec.h"
#include "merkle/chunk_proof.h"
#include "merkle/tree_hasher.h"
#include "mission/mission.h"
#include "mission/mission_tree.h"

namespace swarmproof::dds {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

Digest MakeDigest(size_t size, uint8_t seed) {
  std::vector<uint8_t> bytes(size);
  for (size_t i = 0; i < size; ++i) bytes[i] = static_cast<uint8_t>(seed + 7 * i);
  return Digest(bytes);
}

Beacon MakeBeacon() {
  Beacon b;
  b.from = 7;
  b.root = MakeDigest(32, 1);
  b.index = 12;
  b.position = {1.5, -2.25};
  return b;
}

ProofQuery MakeQuery() {
  ProofQuery q;
  q.from = 3;
  q.to = 9;
  q.root = MakeDigest(64, 2);
  q.query_id = 44;
  q.start = 100;
  q.count = kMaxProofsPerQuery;
  q.position = {0, 10};
  return q;
}

ProofReply MakeReply(size_t digest_size, size_t path_length, bool with_location) {
  ProofReply r;
  r.from = 9;
  r.to = 3;
  r.root = MakeDigest(digest_size, 3);
  r.query_id = 44;
  r.proof.evidence.h_s = MakeDigest(digest_size, 4);
  r.proof.evidence.h_a = MakeDigest(digest_size, 5);
  if (with_location) r.proof.evidence.h_l = MakeDigest(digest_size, 6);
  r.proof.inclusion.index = 5;
  r.proof.inclusion.size = 1000;
  for (size_t i = 0; i < path_length; ++i) r.proof.inclusion.path.push_back(MakeDigest(digest_size, 10 + i));
  r.position = {-3, 4};
  return r;
}

MissionAnnouncement MakeAnnouncement() {
  MissionAnnouncement a;
  a.version = 2;
  a.root = MakeDigest(32, 8);
  a.tree_file = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  a.signature.assign(kSignatureLength, 0xab);
  return a;
}

void ExpectSameReply(const ProofReply& a, const ProofReply& b) {
  EXPECT_EQ(a.from, b.from);
  EXPECT_EQ(a.to, b.to);
  EXPECT_EQ(a.root, b.root);
  EXPECT_EQ(a.query_id, b.query_id);
  EXPECT_EQ(a.proof.evidence, b.proof.evidence);
  EXPECT_EQ(a.proof.inclusion.index, b.proof.inclusion.index);
  EXPECT_EQ(a.proof.inclusion.size, b.proof.inclusion.size);
  EXPECT_EQ(a.proof.inclusion.path, b.proof.inclusion.path);
  EXPECT_EQ(a.position, b.position);
}

// Asserts that Decode refuses `sample` and that the reason mentions `needle`.
template <typename Wire>
void ExpectRefused(const Wire& sample, const std::string& needle) {
  auto decoded = Decode(sample);
  ASSERT_FALSE(decoded.ok()) << "accepted a sample that should mention: " << needle;
  EXPECT_NE(decoded.error().find(needle), std::string::npos) << decoded.error();
  EXPECT_EQ(decoded.error().find('\n'), std::string::npos) << "reasons are one line";
}

// ---- Round trips

TEST(DdsCodecTest, BeaconRoundTrip) {
  const Beacon b = MakeBeacon();
  auto encoded = Encode(b);
  ASSERT_TRUE(encoded.ok()) << encoded.error();
  // The sample borrows the beacon's root rather than copying it.
  EXPECT_EQ(encoded->sample().root._buffer, b.root.data());
  EXPECT_FALSE(encoded->sample().root._release);
  auto decoded = Decode(encoded->sample());
  ASSERT_TRUE(decoded.ok()) << decoded.error();
  EXPECT_EQ(decoded->from, b.from);
  EXPECT_EQ(decoded->root, b.root);
  EXPECT_EQ(decoded->index, b.index);
  EXPECT_EQ(decoded->position, b.position);
}

TEST(DdsCodecTest, QueryRoundTrip) {
  const ProofQuery q = MakeQuery();
  auto encoded = Encode(q);
  ASSERT_TRUE(encoded.ok()) << encoded.error();
  auto decoded = Decode(encoded->sample());
  ASSERT_TRUE(decoded.ok()) << decoded.error();
  EXPECT_EQ(decoded->from, q.from);
  EXPECT_EQ(decoded->to, q.to);
  EXPECT_EQ(decoded->root, q.root);
  EXPECT_EQ(decoded->query_id, q.query_id);
  EXPECT_EQ(decoded->start, q.start);
  EXPECT_EQ(decoded->count, q.count);
  EXPECT_EQ(decoded->position, q.position);
}

TEST(DdsCodecTest, ReplyRoundTrips) {
  for (size_t digest_size : {32, 64}) {
    for (size_t path_length : {0, 1, 10, 24}) {
      for (bool with_location : {false, true}) {
        const ProofReply r = MakeReply(digest_size, path_length, with_location);
        auto encoded = Encode(r);
        ASSERT_TRUE(encoded.ok()) << encoded.error();
        // Moving the encoded sample keeps its path valid.
        Encoded<swarmproof_wire_ProofReply> moved = std::move(encoded).value();
        auto decoded = Decode(moved.sample());
        ASSERT_TRUE(decoded.ok()) << decoded.error();
        ExpectSameReply(*decoded, r);
      }
    }
  }
}

// A real proof, through the wire and back, still verifies against the root.
TEST(DdsCodecTest, RealProofVerifiesAfterRoundTrip) {
  Mission mission;
  for (int i = 0; i < 13; ++i) mission.operations.push_back({"(" + std::to_string(i) + ",0)", "stop", std::nullopt});
  const MissionTree tree = MissionTree::Encode(mission);
  Hasher hasher(HashAlgorithm::kSha256);
  TreeHasher tree_hasher(TreeScheme::kRfc9162, HashAlgorithm::kSha256);
  for (uint64_t index : {0, 6, 12}) {
    ProofReply r;
    r.root = tree.root();
    r.proof = tree.Prove(index, HashOperation(hasher, mission.operations[index]));
    auto encoded = Encode(r);
    ASSERT_TRUE(encoded.ok()) << encoded.error();
    auto decoded = Decode(encoded->sample());
    ASSERT_TRUE(decoded.ok()) << decoded.error();
    EXPECT_TRUE(tree.Verify(tree_hasher, decoded->proof).ok());
    EXPECT_TRUE(VerifyOperationProof(tree_hasher, decoded->proof, tree.root()).ok());
  }
}

TEST(DdsCodecTest, AnnouncementRoundTrip) {
  for (bool signed_announcement : {true, false}) {
    MissionAnnouncement a = MakeAnnouncement();
    if (!signed_announcement) a.signature.clear();
    auto encoded = Encode(a);
    ASSERT_TRUE(encoded.ok()) << encoded.error();
    EXPECT_EQ(encoded->sample().tree._buffer, a.tree_file.data());  // borrowed, not copied
    auto decoded = Decode(encoded->sample());
    ASSERT_TRUE(decoded.ok()) << decoded.error();
    EXPECT_EQ(decoded->version, a.version);
    EXPECT_EQ(decoded->root, a.root);
    EXPECT_EQ(decoded->tree_file, a.tree_file);
    EXPECT_EQ(decoded->signature, a.signature);
  }
}

TEST(DdsCodecTest, StatusRoundTrip) {
  StatusReport s;
  s.robot = 4;
  s.mission_version = 3;
  s.root = MakeDigest(32, 9);
  s.index = 5;
  s.size = 16;
  s.position = {2, 3};
  s.proofs_sent = 10;
  s.proofs_received = 11;
  s.proofs_rejected = 1;
  s.paper_bytes_sent = 1234;
  s.bytes_sent = 5678;
  s.operations_performed = 5;
  s.messages_received = 17;
  s.accepted_at_ms = {0, 100, 100, 2500, 1200};  // a restarted bridge may go back
  s.refused_version = 7;
  s.refused_root = MakeDigest(32, 3);
  s.refused_reason = "signature is not the operator's (unsigned, wrongly signed, or altered in transit)";
  for (bool has_mission : {true, false}) {
    if (!has_mission) {
      s = StatusReport();
      s.robot = 4;
    }
    auto encoded = Encode(s);
    ASSERT_TRUE(encoded.ok()) << encoded.error();
    auto decoded = Decode(encoded->sample());
    ASSERT_TRUE(decoded.ok()) << decoded.error();
    EXPECT_EQ(decoded->robot, s.robot);
    EXPECT_EQ(decoded->mission_version, s.mission_version);
    EXPECT_EQ(decoded->root, s.root);
    EXPECT_EQ(decoded->index, s.index);
    EXPECT_EQ(decoded->size, s.size);
    EXPECT_EQ(decoded->position, s.position);
    EXPECT_EQ(decoded->proofs_sent, s.proofs_sent);
    EXPECT_EQ(decoded->proofs_received, s.proofs_received);
    EXPECT_EQ(decoded->accepted_at_ms, s.accepted_at_ms);
    EXPECT_EQ(decoded->proofs_rejected, s.proofs_rejected);
    EXPECT_EQ(decoded->paper_bytes_sent, s.paper_bytes_sent);
    EXPECT_EQ(decoded->bytes_sent, s.bytes_sent);
    EXPECT_EQ(decoded->operations_performed, s.operations_performed);
    EXPECT_EQ(decoded->messages_received, s.messages_received);
    EXPECT_EQ(decoded->refused_version, s.refused_version);
    EXPECT_EQ(decoded->refused_root, s.refused_root);
    EXPECT_EQ(decoded->refused_reason, s.refused_reason);
  }
}

TEST(DdsCodecTest, StatusRefusalReasonIsCutToItsBoundAndMustEndInIt) {
  StatusReport report;
  report.robot = 2;
  report.refused_reason = std::string(kMaxRefusalLength + 40, 'r');
  auto encoded = Encode(report);
  ASSERT_TRUE(encoded.ok()) << encoded.error();
  auto decoded = Decode(encoded->sample());
  ASSERT_TRUE(decoded.ok()) << decoded.error();
  EXPECT_EQ(decoded->refused_reason, std::string(kMaxRefusalLength, 'r'));
  swarmproof_wire_RobotStatus s = encoded->sample();
  std::memset(s.refused_reason, 'x', sizeof s.refused_reason);
  ExpectRefused(s, "refused_reason");
  s = encoded->sample();
  s.refused_root._length = 40;
  ExpectRefused(s, "refused_root");
}

TEST(DdsCodecTest, BridgeMessagesRoundTrip) {
  const Pose pose{2, 77, {1.25, 2.5}, -3.0};
  auto pose_wire = Encode(pose);
  ASSERT_TRUE(pose_wire.ok()) << pose_wire.error();
  auto pose_back = Decode(pose_wire->sample());
  ASSERT_TRUE(pose_back.ok()) << pose_back.error();
  EXPECT_EQ(pose_back->robot, 2u);
  EXPECT_EQ(pose_back->tick, 77u);
  EXPECT_EQ(pose_back->position, pose.position);
  EXPECT_EQ(pose_back->theta, -3.0);

  const MotionCommand command{2, 78, 0.3, -0.5, WorldAction::kStop, "lime", {1.25, 0.75}, true};
  auto command_wire = Encode(command);
  ASSERT_TRUE(command_wire.ok()) << command_wire.error();
  auto command_back = Decode(command_wire->sample());
  ASSERT_TRUE(command_back.ok()) << command_back.error();
  EXPECT_EQ(command_back->robot, 2u);
  EXPECT_EQ(command_back->tick, 78u);
  EXPECT_EQ(command_back->v, 0.3);
  EXPECT_EQ(command_back->omega, -0.5);
  EXPECT_EQ(command_back->action, WorldAction::kStop);
  EXPECT_EQ(command_back->colour, "lime");
  EXPECT_EQ(command_back->point, command.point);
  EXPECT_TRUE(command_back->acknowledge);
  auto no_ack = Encode(MotionCommand{2, 79, 0, 0, WorldAction::kNone, "", {}, false});
  ASSERT_TRUE(no_ack.ok()) << no_ack.error();
  EXPECT_FALSE(Decode(no_ack->sample())->acknowledge);

  PerceptionReport perception;
  perception.robot = 3;
  perception.tick = 80;
  perception.time_ms = 8000;
  perception.sense.perception.pose = {0.4, 0.6, 1.0};
  perception.sense.perception.cell = {0, 1};
  world::Obstacle obstacle;
  obstacle.distance_m = 0.05;
  obstacle.bearing_rad = -0.3;
  perception.sense.perception.obstacles.push_back(obstacle);
  world::VisibleTask task;
  task.colour = "magenta";
  task.cell = {1, 1};
  task.centre = {0.75, 0.75};
  task.distance_m = 0.3;
  perception.sense.perception.tasks.push_back(task);
  perception.sense.carrying = "green";
  perception.sense.stopped = true;
  perception.sense.delivered = "cyan";
  auto perception_wire = Encode(perception);
  ASSERT_TRUE(perception_wire.ok()) << perception_wire.error();
  auto perception_back = Decode(perception_wire->sample());
  ASSERT_TRUE(perception_back.ok()) << perception_back.error();
  EXPECT_EQ(perception_back->time_ms, 8000u);
  EXPECT_EQ(perception_back->sense.perception.cell, perception.sense.perception.cell);
  ASSERT_EQ(perception_back->sense.perception.obstacles.size(), 1u);
  EXPECT_EQ(perception_back->sense.perception.obstacles[0].bearing_rad, -0.3);
  ASSERT_EQ(perception_back->sense.perception.tasks.size(), 1u);
  EXPECT_EQ(perception_back->sense.perception.tasks[0].colour, "magenta");
  EXPECT_EQ(perception_back->sense.carrying, "green");
  EXPECT_TRUE(perception_back->sense.stopped);
  EXPECT_EQ(perception_back->sense.delivered, "cyan");
  perception.sense.delivered.reset();  // empty on the wire: none
  auto none_wire = Encode(perception);
  ASSERT_TRUE(none_wire.ok()) << none_wire.error();
  EXPECT_FALSE(Decode(none_wire->sample())->sense.delivered.has_value());
  perception.sense.delivered = std::string(40, 'c');
  EXPECT_FALSE(Encode(perception).ok());

  for (const std::string& text :
       {std::string(), std::string("(3,4)"), std::string("gr\xc3\xbcn \xe2\x82\xac \xf0\x9f\xa4\x96"),
        std::string(kMaxSensorLength, 'x')}) {
    const SensorEvent event{5, 79, text};
    auto event_wire = Encode(event);
    ASSERT_TRUE(event_wire.ok()) << event_wire.error();
    auto event_back = Decode(event_wire->sample());
    ASSERT_TRUE(event_back.ok()) << event_back.error();
    EXPECT_EQ(event_back->robot, 5u);
    EXPECT_EQ(event_back->tick, 79u);
    EXPECT_EQ(event_back->sensor, text);
  }
}

// ---- Encoding refuses what decoding would

TEST(DdsCodecTest, EncodeRefusesBadMessages) {
  Beacon no_root = MakeBeacon();
  no_root.root = Digest();
  EXPECT_FALSE(Encode(no_root).ok());
  Beacon nan_beacon = MakeBeacon();
  nan_beacon.position.x = kNaN;
  EXPECT_FALSE(Encode(nan_beacon).ok());

  ProofQuery empty_query = MakeQuery();
  empty_query.count = 0;
  EXPECT_FALSE(Encode(empty_query).ok());

  ProofReply long_path = MakeReply(32, kMaxPathLength + 1, false);
  auto refused = Encode(long_path);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().find("path"), std::string::npos);
  ProofReply mixed = MakeReply(32, 3, false);
  mixed.proof.inclusion.path[1] = MakeDigest(64, 1);
  EXPECT_FALSE(Encode(mixed).ok());

  SensorEvent with_nul{1, 1, std::string("ab\0cd", 5)};
  auto nul = Encode(with_nul);
  ASSERT_FALSE(nul.ok());
  EXPECT_NE(nul.error().find("NUL"), std::string::npos);
  EXPECT_FALSE(Encode(SensorEvent{1, 1, std::string(kMaxSensorLength + 1, 'x')}).ok());
  EXPECT_FALSE(Encode(SensorEvent{1, 1, "\xff"}).ok());

  MissionAnnouncement bad_signature = MakeAnnouncement();
  bad_signature.signature.resize(17);
  EXPECT_FALSE(Encode(bad_signature).ok());
  MissionAnnouncement empty_tree = MakeAnnouncement();
  empty_tree.tree_file.clear();
  EXPECT_FALSE(Encode(empty_tree).ok());

  EXPECT_FALSE(Encode(Pose{1, 1, {0, 0}, kInf}).ok());
  EXPECT_FALSE(Encode(MotionCommand{1, 1, kNaN, 0, WorldAction::kNone, "", {}}).ok());
  EXPECT_FALSE(Encode(MotionCommand{1, 1, 0, 0, WorldAction::kTake, std::string(40, 'c'), {}}).ok());
}

// ---- Garbled samples. Each fixture owns buffers as large as the IDL bounds
// allow, so a mutated length never points past memory the test owns: a
// decoder that read beyond a bound would be caught by ASan, not crash here.

struct ReplyFixture {
  std::array<std::array<uint8_t, kMaxHashLength>, 4> fields{};  // root, h_s, h_a, h_l
  std::array<std::array<uint8_t, kMaxHashLength>, kMaxPathLength> path_bytes{};
  std::array<swarmproof_wire_Hash, kMaxPathLength> path{};
  swarmproof_wire_ProofReply sample{};

  // A valid reply with `digest_size`-byte hashes and a path of `path_length`.
  ReplyFixture(uint32_t digest_size, uint32_t path_length) {
    for (size_t f = 0; f < fields.size(); ++f) {
      for (size_t i = 0; i < kMaxHashLength; ++i) fields[f][i] = static_cast<uint8_t>(f * 31 + i);
    }
    auto hash = [&](size_t f) { return swarmproof_wire_Hash{digest_size, digest_size, fields[f].data(), false}; };
    sample.from = 1;
    sample.to = 2;
    sample.root = hash(0);
    sample.h_s = hash(1);
    sample.h_a = hash(2);
    sample.h_l = hash(3);
    sample.index = 3;
    sample.size = 9;
    for (size_t i = 0; i < kMaxPathLength; ++i) {
      path[i] = swarmproof_wire_Hash{digest_size, digest_size, path_bytes[i].data(), false};
    }
    sample.path = dds_sequence_swarmproof_wire_Hash{path_length, path_length, path.data(), false};
  }
};

TEST(DdsCodecTest, GarbledBeaconsRefused) {
  const Beacon b = MakeBeacon();
  auto encoded = Encode(b);
  ASSERT_TRUE(encoded.ok());
  std::array<uint8_t, kMaxHashLength> root_bytes{};
  for (uint32_t length : {0u, 1u, 16u, 31u, 33u, 48u, 63u}) {
    swarmproof_wire_Beacon s = encoded->sample();
    s.root = swarmproof_wire_Hash{length, length, root_bytes.data(), false};
    ExpectRefused(s, "root");
  }
  swarmproof_wire_Beacon over_bound = encoded->sample();
  over_bound.root._length = 65;  // above the bound: refused before reading
  ExpectRefused(over_bound, "bound");
  swarmproof_wire_Beacon no_buffer = encoded->sample();
  no_buffer.root._buffer = nullptr;
  ExpectRefused(no_buffer, "no buffer");
  swarmproof_wire_PerceptionContent unterminated_delivery{};
  unterminated_delivery.cell_size = 0.5;
  std::memset(unterminated_delivery.delivered, 'c', sizeof unterminated_delivery.delivered);
  ExpectRefused(unterminated_delivery, "delivered");
  for (double bad : {kNaN, kInf, -kInf}) {
    swarmproof_wire_Beacon s = encoded->sample();
    s.x = bad;
    ExpectRefused(s, "position");
    s = encoded->sample();
    s.y = bad;
    ExpectRefused(s, "position");
  }
}

TEST(DdsCodecTest, GarbledQueriesRefused) {
  const ProofQuery q = MakeQuery();
  auto encoded = Encode(q);
  ASSERT_TRUE(encoded.ok());
  swarmproof_wire_ProofQuery s = encoded->sample();
  s.count = 0;
  ExpectRefused(s, "count is 0");
  s = encoded->sample();
  s.count = kMaxProofsPerQuery + 1;
  ExpectRefused(s, "count");
  s.count = std::numeric_limits<uint32_t>::max();
  ExpectRefused(s, "count");
  s = encoded->sample();
  s.start = std::numeric_limits<uint64_t>::max();
  ExpectRefused(s, "overflows");
  s = encoded->sample();
  s.root._length = 20;
  ExpectRefused(s, "root");
  s = encoded->sample();
  s.x = kNaN;
  ExpectRefused(s, "position");
}

TEST(DdsCodecTest, GarbledRepliesRefused) {
  {
    ReplyFixture f(32, 4);
    ASSERT_TRUE(Decode(f.sample).ok()) << Decode(f.sample).error();
  }
  {
    ReplyFixture f(32, 4);
    f.sample.root._length = 31;
    ExpectRefused(f.sample, "root");
  }
  {
    ReplyFixture f(32, 4);
    f.sample.h_s._length = 64;  // a SHA-512 h_s with a SHA-256 root
    ExpectRefused(f.sample, "h_s");
  }
  {
    ReplyFixture f(64, 4);
    f.sample.h_a._length = 32;
    ExpectRefused(f.sample, "h_a");
  }
  {
    ReplyFixture f(32, 4);
    f.sample.h_l._length = 16;
    ExpectRefused(f.sample, "h_l");
  }
  {
    ReplyFixture f(32, 4);
    f.sample.h_l._length = 0;  // no location: fine
    auto decoded = Decode(f.sample);
    ASSERT_TRUE(decoded.ok()) << decoded.error();
    EXPECT_FALSE(decoded->proof.evidence.h_l.has_value());
  }
  {
    ReplyFixture f(32, 4);
    f.sample.h_a._buffer = nullptr;
    ExpectRefused(f.sample, "no buffer");
  }
  {
    ReplyFixture f(32, 4);
    f.sample.path._length = kMaxPathLength + 1;  // refused before reading the 25th
    ExpectRefused(f.sample, "path");
  }
  {
    ReplyFixture f(32, 4);
    f.path[2]._length = 64;  // mixed lengths
    ExpectRefused(f.sample, "path[2]");
  }
  {
    ReplyFixture f(32, 4);
    f.path[3]._length = 0;
    ExpectRefused(f.sample, "path[3]");
  }
  {
    ReplyFixture f(32, 4);
    f.path[0]._buffer = nullptr;
    ExpectRefused(f.sample, "path[0]");
  }
  {
    ReplyFixture f(32, 4);
    f.sample.path._buffer = nullptr;
    ExpectRefused(f.sample, "path");
  }
  {
    ReplyFixture f(32, 4);
    f.sample.size = 0;
    ExpectRefused(f.sample, "size is 0");
  }
  {
    ReplyFixture f(32, 4);
    f.sample.index = f.sample.size;
    ExpectRefused(f.sample, "index");
  }
  {
    ReplyFixture f(32, 4);
    f.sample.y = kInf;
    ExpectRefused(f.sample, "position");
  }
}

TEST(DdsCodecTest, GarbledAnnouncementsRefused) {
  const MissionAnnouncement a = MakeAnnouncement();
  auto encoded = Encode(a);
  ASSERT_TRUE(encoded.ok());
  swarmproof_wire_MissionAnnouncement s = encoded->sample();
  s.tree._length = 0;
  ExpectRefused(s, "tree is empty");
  s = encoded->sample();
  s.tree._buffer = nullptr;
  ExpectRefused(s, "tree");
  s = encoded->sample();
  s.tree._length = static_cast<uint32_t>(kMaxTreeFileBytes + 1);
  ExpectRefused(s, "bound");
  s = encoded->sample();
  s.signature._length = 63;
  ExpectRefused(s, "signature");
  s = encoded->sample();
  s.root._length = 0;
  ExpectRefused(s, "root");
}

// ---- Tree distribution: the head and chunk traffic.

MerkleTree ChunkTestTree(uint64_t n) {
  std::vector<uint8_t> leaves(n * 32);
  for (size_t i = 0; i < leaves.size(); ++i) leaves[i] = static_cast<uint8_t>(i * 31 + 5);
  return MissionTree::FromLeafHashes(TreeScheme::kRfc9162, HashAlgorithm::kSha256, leaves).tree();
}

TEST(DdsCodecTest, HeadAndChunksRoundTripAndAGenuineChunkStillChecks) {
  HeadAnnouncement h;
  h.version = 9;
  h.head = {TreeScheme::kPaper, HashAlgorithm::kSha512, 77, MakeDigest(64, 3)};
  h.signature.assign(64, 0xab);
  auto eh = Encode(h);
  ASSERT_TRUE(eh.ok()) << eh.error();
  auto dh = Decode(eh->sample());
  ASSERT_TRUE(dh.ok()) << dh.error();
  EXPECT_EQ(dh->version, 9u);
  EXPECT_EQ(dh->head, h.head);
  EXPECT_EQ(dh->signature, h.signature);
  EXPECT_FALSE(dh->update.has_value());

  const ChunkRequest q{11, 1ull << 63, MakeDigest(32, 4), 10, 5};
  auto eq = Encode(q);
  ASSERT_TRUE(eq.ok()) << eq.error();
  auto dq = Decode(eq->sample());
  ASSERT_TRUE(dq.ok()) << dq.error();
  EXPECT_EQ(std::tie(dq->from, dq->to, dq->chunk_log2, dq->index), std::tie(q.from, q.to, q.chunk_log2, q.index));
  EXPECT_EQ(dq->root, q.root);

  const MerkleTree tree = ChunkTestTree(1000);
  const ChunkTarget target{tree.root(), tree.size(), 7};
  for (uint64_t k : {uint64_t{0}, uint64_t{3}, ChunkCount(1000, 7) - 1}) {
    const ChunkReply r{12, 11, tree.root(), ProveChunk(tree, 7, k)};
    auto er = Encode(r);
    ASSERT_TRUE(er.ok()) << er.error();
    auto dr = Decode(er->sample());
    ASSERT_TRUE(dr.ok()) << dr.error();
    EXPECT_EQ(dr->chunk.leaves, r.chunk.leaves);
    EXPECT_EQ(dr->chunk.path, r.chunk.path);
    TreeHasher hasher(TreeScheme::kRfc9162, HashAlgorithm::kSha256);
    EXPECT_FALSE(CheckChunk(hasher, dr->chunk, target).has_value()) << "chunk " << k;
  }
}

TEST(DdsCodecTest, GarbledHeadsAndChunksRefused) {
  HeadAnnouncement h;
  h.version = 1;
  h.head = {TreeScheme::kRfc9162, HashAlgorithm::kSha256, 10, MakeDigest(32, 1)};
  auto eh = Encode(h);
  ASSERT_TRUE(eh.ok());
  swarmproof_wire_MissionHead hs = eh->sample();
  hs.scheme = 9;
  ExpectRefused(hs, "scheme");
  hs = eh->sample();
  hs.algorithm = 0;
  ExpectRefused(hs, "algorithm");
  hs = eh->sample();
  hs.algorithm = static_cast<uint8_t>(HashAlgorithm::kSha512);  // a 32-byte root is no SHA-512 digest
  ExpectRefused(hs, "not a sha512 digest");
  hs = eh->sample();
  hs.size = 0;
  ExpectRefused(hs, "size is 0");
  hs = eh->sample();
  hs.signature._length = 12;
  ExpectRefused(hs, "signature");

  const ChunkRequest q{1, 2, MakeDigest(32, 4), 3, 0};
  auto eq = Encode(q);
  ASSERT_TRUE(eq.ok());
  swarmproof_wire_ChunkRequest qs = eq->sample();
  qs.chunk_log2 = kMaxChunkLog2 + 1;
  ExpectRefused(qs, "chunk width");
  qs = eq->sample();
  qs.root._length = 5;
  ExpectRefused(qs, "root");

  const MerkleTree tree = ChunkTestTree(100);
  const ChunkReply r{2, 1, tree.root(), ProveChunk(tree, 3, 2)};
  auto er = Encode(r);
  ASSERT_TRUE(er.ok());
  swarmproof_wire_ChunkReply rs = er->sample();
  rs.leaves._length = 31;
  ExpectRefused(rs, "whole number");
  rs = er->sample();
  rs.leaves._length = 0;
  ExpectRefused(rs, "leaves");
  rs = er->sample();
  rs.leaves._length = static_cast<uint32_t>(kMaxChunkLeafBytes + 32);
  ExpectRefused(rs, "bound");
  rs = er->sample();
  rs.path._length = static_cast<uint32_t>(kMaxChunkPathLength + 1);
  ExpectRefused(rs, "path");
  rs = er->sample();
  rs.path._buffer[0]._length = 64;
  ExpectRefused(rs, "path[0]");
  rs = er->sample();
  rs.tree_size = 0;
  ExpectRefused(rs, "tree_size");
  rs = er->sample();
  rs.chunk_log2 = 13;
  ExpectRefused(rs, "chunk width");
  // Encoding refuses what would not fit the wire.
  ChunkReply big = r;
  big.chunk.leaves.assign(kMaxChunkLeafBytes + 32, 0);
  EXPECT_FALSE(Encode(big).ok());
}

// What swarmctl view draws (docs/view.md): heading, controller state, time,
// suspensions and the latest proof exchanges survive the round trip; a list
// above its bound, longer than the count it claims, an unknown state or a
// NaN heading is refused.
TEST(DdsCodecTest, StatusViewFieldsRoundTripAndBadOnesAreRefused) {
  StatusReport report;
  report.robot = 2;
  report.root = MakeDigest(32, 1);
  report.index = 1;
  report.size = 4;
  report.theta = -1.25;
  report.controller_state = 3;
  report.time_ms = 12300;
  report.suspensions = 1;
  report.exchanges_total = 5;
  report.exchanges = {{1, 0, 11000, true}, {3, 1, 12000, false}};
  auto encoded = Encode(report);
  ASSERT_TRUE(encoded.ok()) << encoded.error();
  auto back = Decode(encoded->sample());
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_EQ(back->theta, -1.25);
  EXPECT_EQ(back->controller_state, 3u);
  EXPECT_EQ(back->time_ms, 12300u);
  EXPECT_EQ(back->suspensions, 1u);
  EXPECT_EQ(back->exchanges_total, 5u);
  ASSERT_EQ(back->exchanges.size(), 2u);
  EXPECT_EQ(back->exchanges[1].prover, 3u);
  EXPECT_EQ(back->exchanges[1].index, 1u);
  EXPECT_EQ(back->exchanges[1].at_ms, 12000u);
  EXPECT_FALSE(back->exchanges[1].accepted);
  swarmproof_wire_RobotStatus s = encoded->sample();
  s.exchanges_total = 1;
  ExpectRefused(s, "exchanges");
  s = encoded->sample();
  s.exchanges._length = kMaxStatusExchanges + 1;
  ExpectRefused(s, "bound");
  s = encoded->sample();
  s.exchanges._buffer = nullptr;
  ExpectRefused(s, "no buffer");
  s = encoded->sample();
  s.controller_state = kMaxControllerState + 1;
  ExpectRefused(s, "controller_state");
  s = encoded->sample();
  s.theta = kNaN;
  ExpectRefused(s, "theta");
  report.exchanges.assign(kMaxStatusExchanges + 1, {1, 0, 0, true});
  report.exchanges_total = 100;
  EXPECT_FALSE(Encode(report).ok());
}

TEST(DdsCodecTest, GarbledStatusAndBridgeMessagesRefused) {
  StatusReport report;
  report.robot = 1;
  report.root = MakeDigest(32, 1);
  report.index = 3;
  report.size = 4;
  auto status = Encode(report);
  ASSERT_TRUE(status.ok()) << status.error();
  swarmproof_wire_RobotStatus s = status->sample();
  s.index = 5;
  ExpectRefused(s, "index");
  s = status->sample();
  s.root._length = 40;
  ExpectRefused(s, "root");
  s = status->sample();
  s.x = kNaN;
  ExpectRefused(s, "position");

  // The acceptance times: within the IDL's bound, with a buffer, and never
  // more of them than proofs received.
  report.proofs_received = kMaxAcceptedTimes + 10;
  report.accepted_at_ms.assign(kMaxAcceptedTimes, 700);
  auto full = Encode(report);
  ASSERT_TRUE(full.ok()) << full.error();
  ASSERT_TRUE(Decode(full->sample()).ok());
  s = full->sample();
  s.accepted_at_ms._length = kMaxAcceptedTimes + 1;
  ExpectRefused(s, "bound");
  s = full->sample();
  s.accepted_at_ms._length = std::numeric_limits<uint32_t>::max();
  ExpectRefused(s, "bound");
  s = full->sample();
  s.accepted_at_ms._buffer = nullptr;
  ExpectRefused(s, "no buffer");
  s = full->sample();
  s.proofs_received = kMaxAcceptedTimes - 1;
  ExpectRefused(s, "acceptance times");
  swarmproof_wire_RobotStatus none{};
  none.accepted_at_ms._length = 1;  // one time, no proof
  none.accepted_at_ms._buffer = s.accepted_at_ms._buffer;
  ExpectRefused(none, "acceptance times");
  // And the encoder refuses what the decoder would.
  report.accepted_at_ms.push_back(800);
  EXPECT_FALSE(Encode(report).ok());
  report.accepted_at_ms.assign(3, 100);
  report.proofs_received = 2;
  EXPECT_FALSE(Encode(report).ok());

  swarmproof_wire_Pose pose{};
  pose.theta = kNaN;
  ExpectRefused(pose, "pose");
  swarmproof_wire_MotionCommandContent command{};
  command.omega = -kInf;
  ExpectRefused(command, "command");
  swarmproof_wire_MotionCommandContent bad_action{};
  bad_action.action = 9;
  ExpectRefused(bad_action, "action");
  swarmproof_wire_MotionCommandContent unterminated{};
  std::memset(unterminated.colour, 'c', sizeof unterminated.colour);
  ExpectRefused(unterminated, "NUL");

  swarmproof_wire_PerceptionContent p{};
  p.cell_size = 0.5;
  p.x = kNaN;
  ExpectRefused(p, "pose");
  swarmproof_wire_PerceptionContent no_cell{};
  ExpectRefused(no_cell, "cell size");
  swarmproof_wire_PerceptionContent many{};
  many.cell_size = 0.5;
  many.obstacles._length = 17;
  ExpectRefused(many, "obstacles");
  swarmproof_wire_PerceptionContent no_buffer{};
  no_buffer.cell_size = 0.5;
  no_buffer.tasks._length = 1;
  ExpectRefused(no_buffer, "no buffer");

  swarmproof_wire_SensorEventContent event{};
  std::memset(event.sensor, 'a', sizeof event.sensor);  // no terminator anywhere
  ExpectRefused(event, "NUL");
  for (const char* bad : {"\xff", "\xc0\x80", "\xed\xa0\x80", "\xe2\x82", "ok\x80", "\xf4\x90\x80\x80"}) {
    swarmproof_wire_SensorEventContent e{};
    std::strncpy(e.sensor, bad, sizeof e.sensor - 1);
    ExpectRefused(e, "UTF-8");
  }
}

TEST(DdsCodecTest, Utf8Validation) {
  EXPECT_TRUE(IsValidUtf8(""));
  EXPECT_TRUE(IsValidUtf8("plain"));
  EXPECT_TRUE(IsValidUtf8("\xc3\xa9\xe2\x82\xac\xf0\x9f\x98\x80\xf4\x8f\xbf\xbf"));  // e-acute, euro, emoji, U+10FFFF
  EXPECT_FALSE(IsValidUtf8("\x80"));
  EXPECT_FALSE(IsValidUtf8("\xc1\xbf"));          // overlong
  EXPECT_FALSE(IsValidUtf8("\xe0\x80\xaf"));      // overlong
  EXPECT_FALSE(IsValidUtf8("\xed\xbf\xbf"));      // surrogate
  EXPECT_FALSE(IsValidUtf8("\xf4\x90\x80\x80"));  // above U+10FFFF
  EXPECT_FALSE(IsValidUtf8("\xf8\x88\x80\x80\x80"));
  EXPECT_FALSE(IsValidUtf8("\xe2\x82"));  // truncated
}

// ---- Random mutations of lengths and values: never a crash, and whatever is
// accepted satisfies the documented bounds and re-encodes to itself.

TEST(DdsCodecTest, RandomReplyMutationsNeverCrash) {
  std::mt19937_64 rng(20240611);
  auto pick = [&](uint64_t n) { return std::uniform_int_distribution<uint64_t>(0, n - 1)(rng); };
  const double specials[] = {0.0, -1.5, 1e300, kNaN, kInf, -kInf};
  size_t accepted = 0;
  for (int iteration = 0; iteration < 20000; ++iteration) {
    ReplyFixture f(pick(2) ? 32 : 64, static_cast<uint32_t>(pick(kMaxPathLength + 1)));
    const int mutations = 1 + static_cast<int>(pick(3));
    for (int m = 0; m < mutations; ++m) {
      const auto length = static_cast<uint32_t>(pick(kMaxHashLength + 20));
      switch (pick(12)) {
        case 0:
          f.sample.root._length = length;
          break;
        case 1:
          f.sample.h_s._length = length;
          break;
        case 2:
          f.sample.h_a._length = length;
          break;
        case 3:
          f.sample.h_l._length = length;
          break;
        case 4:
          f.sample.path._length = static_cast<uint32_t>(pick(kMaxPathLength + 10));
          break;
        case 5:
          f.path[pick(kMaxPathLength)]._length = length;
          break;
        case 6:
          f.path[pick(kMaxPathLength)]._buffer = nullptr;
          break;
        case 7:
          (pick(2) ? f.sample.h_s : f.sample.root)._buffer = nullptr;
          break;
        case 8:
          f.sample.index = pick(2) ? pick(20) : rng();
          break;
        case 9:
          f.sample.size = pick(2) ? pick(20) : rng();
          break;
        case 10:
          f.sample.x = specials[pick(6)];
          break;
        default:
          f.sample.y = specials[pick(6)];
          break;
      }
    }
    auto decoded = Decode(f.sample);
    if (!decoded.ok()) {
      EXPECT_FALSE(decoded.error().empty());
      continue;
    }
    ++accepted;
    const ProofReply& r = *decoded;
    const size_t n = r.root.size();
    ASSERT_TRUE(n == 32 || n == 64);
    ASSERT_EQ(r.proof.evidence.h_s.size(), n);
    ASSERT_EQ(r.proof.evidence.h_a.size(), n);
    if (r.proof.evidence.h_l) {
      ASSERT_EQ(r.proof.evidence.h_l->size(), n);
    }
    ASSERT_LE(r.proof.inclusion.path.size(), kMaxPathLength);
    for (const Digest& d : r.proof.inclusion.path) {
      ASSERT_EQ(d.size(), n);
    }
    ASSERT_LT(r.proof.inclusion.index, r.proof.inclusion.size);
    ASSERT_TRUE(std::isfinite(r.position.x) && std::isfinite(r.position.y));
    auto again = Encode(r);
    ASSERT_TRUE(again.ok()) << again.error();
    auto twice = Decode(again->sample());
    ASSERT_TRUE(twice.ok()) << twice.error();
    ExpectSameReply(*twice, r);
  }
  // Both outcomes are exercised.
  EXPECT_GT(accepted, 100u);
  EXPECT_LT(accepted, 20000u);
}

TEST(DdsCodecTest, RandomOtherMutationsNeverCrash) {
  std::mt19937_64 rng(7);
  auto pick = [&](uint64_t n) { return std::uniform_int_distribution<uint64_t>(0, n - 1)(rng); };
  std::array<uint8_t, kMaxHashLength> root{};
  std::vector<uint8_t> tree(64, 1);
  std::array<uint8_t, kSignatureLength> signature{};
  for (int iteration = 0; iteration < 20000; ++iteration) {
    const auto length = static_cast<uint32_t>(pick(kMaxHashLength + 10));
    const swarmproof_wire_Hash hash{length, length, pick(8) ? root.data() : nullptr, false};

    swarmproof_wire_Beacon beacon{};
    beacon.root = hash;
    beacon.x = pick(10) ? 1.0 : kNaN;
    if (auto b = Decode(beacon); b.ok()) {
      ASSERT_TRUE(b->root.size() == 32 || b->root.size() == 64);
      ASSERT_TRUE(Encode(*b).ok());
    }

    swarmproof_wire_ProofQuery query{};
    query.root = hash;
    query.count = static_cast<uint32_t>(pick(kMaxProofsPerQuery + 3));
    query.start = pick(2) ? pick(100) : rng();
    if (auto q = Decode(query); q.ok()) {
      ASSERT_GE(q->count, 1u);
      ASSERT_LE(q->count, kMaxProofsPerQuery);
      ASSERT_TRUE(Encode(*q).ok());
    }

    swarmproof_wire_MissionAnnouncement announcement{};
    announcement.root = hash;
    const auto tree_length = static_cast<uint32_t>(pick(tree.size() + 1));
    announcement.tree = dds_sequence_octet{tree_length, tree_length, pick(8) ? tree.data() : nullptr, false};
    const auto signature_length = static_cast<uint32_t>(pick(kSignatureLength + 8));
    announcement.signature = dds_sequence_octet{signature_length, signature_length, signature.data(), false};
    if (auto a = Decode(announcement); a.ok()) {
      ASSERT_FALSE(a->tree_file.empty());
      ASSERT_TRUE(a->signature.empty() || a->signature.size() == kSignatureLength);
      ASSERT_TRUE(Encode(*a).ok());
    }

    swarmproof_wire_SensorEventContent event{};
    for (char& c : event.sensor) c = static_cast<char>(pick(2) ? 'a' + pick(26) : pick(256));
    if (pick(4)) event.sensor[pick(sizeof event.sensor)] = '\0';
    if (auto e = Decode(event); e.ok()) {
      ASSERT_LE(e->sensor.size(), kMaxSensorLength);
      ASSERT_TRUE(IsValidUtf8(e->sensor));
      auto again = Encode(*e);
      ASSERT_TRUE(again.ok()) << again.error();
      ASSERT_EQ(Decode(again->sample())->sensor, e->sensor);
    }
  }
}

}  // namespace
}  // namespace swarmproof::dds
