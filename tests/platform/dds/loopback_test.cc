// Real DDS on loopback. Each test uses its own domain id (tests/support/test_domain.h) so the
// tests can run in parallel; two participants on one domain stand for two
// robots. Participants in one process are delivered to without the network,
// so CrossesProcessesOverUdp spawns a second process to cover the sockets.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "platform/dds/codec.h"
#include "platform/dds/config.h"
#include "platform/dds/entities.h"
#include "tests/support/test_domain.h"
#include "tests/support/must.h"

extern char** environ;

namespace swarmproof::dds {
namespace {

using std::chrono::milliseconds;
using Clock = std::chrono::steady_clock;

constexpr milliseconds kDeliveryTimeout(5000);

Digest MakeDigest(size_t size, uint8_t seed) {
  std::vector<uint8_t> bytes(size);
  for (size_t i = 0; i < size; ++i) bytes[i] = static_cast<uint8_t>(seed + 3 * i);
  return Digest(bytes);
}

Beacon MakeBeacon(RobotId from, uint64_t index) {
  Beacon b;
  b.from = from;
  b.root = MakeDigest(32, 1);
  b.index = index;
  b.position = {1.5, 1.5};
  return b;
}

// Writes `make()` every 50 ms while polling `reader` every 5 ms, until a
// message satisfying `wanted` arrives or `timeout` passes. Best-effort
// writers may lose samples written before matching, hence the repeats.
template <typename Wire, typename Message, typename MakeMessage, typename Wanted>
std::optional<Message> WriteUntilReceived(Writer<Wire>& writer, MakeMessage make, Reader<Wire>& reader, Wanted wanted,
                                          milliseconds timeout = kDeliveryTimeout) {
  const auto deadline = Clock::now() + timeout;
  auto next_write = Clock::now();
  while (Clock::now() < deadline) {
    if (Clock::now() >= next_write) {
      const auto message = make();
      EXPECT_TRUE(EncodeAndWrite(writer, message).ok());
      next_write += milliseconds(50);
    }
    auto batch = TakeDecoded(reader, 16);
    EXPECT_TRUE(batch.ok()) << batch.error();
    if (batch.ok()) {
      EXPECT_EQ(batch->refused, 0u) << batch->last_refusal;
      for (const Message& m : batch->messages) {
        if (wanted(m)) return m;
      }
    }
    std::this_thread::sleep_for(milliseconds(5));
  }
  return std::nullopt;
}

// ---- Configuration

TEST(DdsConfigTest, DefaultIsLoopbackUnicast) {
  auto xml = CycloneConfigXml(NetworkConfig{});
  ASSERT_TRUE(xml.ok()) << xml.error();
  EXPECT_NE(xml->find("<NetworkInterface name=\"lo\"/>"), std::string::npos) << *xml;
  EXPECT_NE(xml->find("<AllowMulticast>false</AllowMulticast>"), std::string::npos) << *xml;
  EXPECT_NE(xml->find("<Peer address=\"127.0.0.1\"/>"), std::string::npos) << *xml;
  EXPECT_NE(xml->find("<MaxAutoParticipantIndex>120</MaxAutoParticipantIndex>"), std::string::npos) << *xml;
  EXPECT_NE(xml->find("<ParticipantIndex>auto</ParticipantIndex>"), std::string::npos) << *xml;
  EXPECT_EQ(xml->find("LeaseDuration"), std::string::npos) << *xml;
  EXPECT_NE(xml->find("<Internal><HeartbeatInterval>100ms</HeartbeatInterval></Internal>"), std::string::npos)
      << *xml;
  // Small receive buffers (a daemon's memory bound); samples larger than a
  // block still cross (the whole-tree announcements of tests/daemon).
  EXPECT_NE(xml->find("<Sizing><ReceiveBufferSize>64KiB</ReceiveBufferSize><ReceiveBufferChunkSize>16KiB"
                      "</ReceiveBufferChunkSize></Sizing>"),
            std::string::npos)
      << *xml;
}

TEST(DdsConfigTest, MulticastAndPeersAndLease) {
  NetworkConfig multicast;
  multicast.interface = "wlan0";
  multicast.multicast = true;
  auto xml = CycloneConfigXml(multicast);
  ASSERT_TRUE(xml.ok()) << xml.error();
  EXPECT_NE(xml->find("<NetworkInterface name=\"wlan0\"/>"), std::string::npos) << *xml;
  EXPECT_NE(xml->find("<AllowMulticast>true</AllowMulticast>"), std::string::npos) << *xml;
  EXPECT_EQ(xml->find("<Peers>"), std::string::npos) << "the loopback default is not a peer list: " << *xml;

  multicast.peers = {"192.168.1.11", "robot-12.local", "[fe80::1%wlan0]:7410"};
  multicast.lease_ms = 2000;
  xml = CycloneConfigXml(multicast);
  ASSERT_TRUE(xml.ok()) << xml.error();
  EXPECT_NE(xml->find("<Peers><Peer address=\"192.168.1.11\"/><Peer address=\"robot-12.local\"/>"
                      "<Peer address=\"[fe80::1%wlan0]:7410\"/></Peers>"),
            std::string::npos)
      << *xml;
  EXPECT_NE(xml->find("<LeaseDuration>2000ms</LeaseDuration>"), std::string::npos) << *xml;
}

TEST(DdsConfigTest, RefusesWhatWouldMakeBadXml) {
  for (const char* bad : {"", "lo\"/><x", "eth0&amp;", "a<b", "a>b", "wl an0", "lo'", "lo\n"}) {
    NetworkConfig config;
    config.interface = bad;
    auto xml = CycloneConfigXml(config);
    EXPECT_FALSE(xml.ok()) << "accepted interface '" << bad << "': " << *xml;
    if (!xml.ok()) {
      EXPECT_EQ(xml.error().find('\n'), std::string::npos) << xml.error();
    }
  }
  for (const char* bad : {"", "127.0.0.1\"/>", "host<", "a&b"}) {
    NetworkConfig config;
    config.peers = {"127.0.0.1", bad};
    EXPECT_FALSE(CycloneConfigXml(config).ok()) << "accepted peer '" << bad << "'";
  }
  NetworkConfig nobody;
  nobody.peers.clear();
  EXPECT_FALSE(CycloneConfigXml(nobody).ok());
  NetworkConfig too_many;
  too_many.max_participants = 121;
  EXPECT_FALSE(CycloneConfigXml(too_many).ok());
  NetworkConfig short_lease;
  short_lease.lease_ms = 5;
  EXPECT_FALSE(CycloneConfigXml(short_lease).ok());
  EXPECT_EQ(HeartbeatMsForSwarm(1), 100);
  EXPECT_EQ(HeartbeatMsForSwarm(16), 160);
  EXPECT_EQ(HeartbeatMsForSwarm(64), 640);
  EXPECT_EQ(LeaseMsForSwarm(4), 10000);
  EXPECT_EQ(LeaseMsForSwarm(16), 10000);
  EXPECT_EQ(LeaseMsForSwarm(18), 10800);
  EXPECT_EQ(LeaseMsForSwarm(102), 61200);
  EXPECT_EQ(HeartbeatMsForSwarm(100), 1000);
  EXPECT_EQ(HeartbeatMsForSwarm(10000), 1000);
  for (int hb : {0, 9, 10001, -300}) {
    NetworkConfig config;
    config.heartbeat_interval_ms = hb;
    EXPECT_FALSE(CycloneConfigXml(config).ok()) << "accepted a heartbeat interval of " << hb << " ms";
  }
}

TEST(DdsDomainTest, RefusesBadInterfacesAndIds) {
  NetworkConfig bad_name;
  bad_name.interface = "lo\"/><General>";
  auto refused = Domain::Create(TestDomain(7), bad_name);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().find("interface"), std::string::npos) << refused.error();

  NetworkConfig missing;
  missing.interface = "nosuchif0";
  auto absent = Domain::Create(TestDomain(7), missing);
  EXPECT_FALSE(absent.ok()) << "Cyclone accepted an interface that does not exist";

  EXPECT_FALSE(Domain::Create(Domain::kMaxDomainId + 1).ok());

  // The domain works after the failures, once; a second Create on the same
  // id is refused with a hint.
  auto domain = Domain::Create(TestDomain(7));
  ASSERT_TRUE(domain.ok()) << domain.error();
  EXPECT_NE(domain->config_xml().find("<NetworkInterface name=\"lo\"/>"), std::string::npos);
  auto again = Domain::Create(TestDomain(7));
  ASSERT_FALSE(again.ok());
  EXPECT_NE(again.error().find("AddParticipant"), std::string::npos) << again.error();
}

TEST(DdsDomainTest, AcceptsLeaseAndParticipantLimit) {
  NetworkConfig config;
  config.lease_ms = 2000;
  config.max_participants = 40;
  auto domain = Domain::Create(TestDomain(8), config);
  ASSERT_TRUE(domain.ok()) << domain.error();
  EXPECT_NE(domain->config_xml().find("<LeaseDuration>2000ms</LeaseDuration>"), std::string::npos);
  auto second = domain->AddParticipant();
  ASSERT_TRUE(second.ok()) << second.error();
  EXPECT_NE(second->handle(), domain->participant().handle());
  EXPECT_EQ(second->domain_id(), TestDomain(8));
}

// ---- Delivery

TEST(DdsLoopbackTest, BeaconReachesNeighbourCellsOnly) {
  Domain domain = Must(Domain::Create(TestDomain(1)));
  Participant other = Must(domain.AddParticipant());
  auto sender_topic = Must(Topic<swarmproof_wire_Beacon>::Create(domain.participant()));
  auto receiver_topic = Must(Topic<swarmproof_wire_Beacon>::Create(other));
  auto writer = Must(Writer<swarmproof_wire_Beacon>::Create(sender_topic, {"cell.1.1"}, Qos::BestEffortLatest()));
  auto near =
      Must(Reader<swarmproof_wire_Beacon>::Create(receiver_topic, {"cell.1.1", "cell.1.2"}, Qos::BestEffortLatest()));
  auto far = Must(Reader<swarmproof_wire_Beacon>::Create(receiver_topic, {"cell.3.3"}, Qos::BestEffortLatest()));

  EXPECT_TRUE(WaitForMatched(writer, 1, kDeliveryTimeout));
  uint64_t index = 0;
  auto got = WriteUntilReceived<swarmproof_wire_Beacon, Beacon>(
      writer, [&] { return MakeBeacon(7, ++index); }, near, [](const Beacon& b) { return b.from == 7; });
  ASSERT_TRUE(got.has_value()) << "no beacon within 5 s";
  EXPECT_EQ(got->root, MakeDigest(32, 1));
  EXPECT_EQ(got->position, (Position{1.5, 1.5}));

  // Give the far reader time to (wrongly) receive one.
  std::this_thread::sleep_for(milliseconds(200));
  EXPECT_EQ(*writer.MatchedCount(), 1u) << "only the reader in cell.1.1 matches";
  EXPECT_EQ(*far.MatchedCount(), 0u);
  auto nothing = Must(far.Take(16));
  EXPECT_TRUE(nothing.empty()) << "a reader in cell.3.3 got a beacon from cell.1.1";
}

TEST(DdsLoopbackTest, TransientLocalAnnouncementReachesLateReader) {
  Domain domain = Must(Domain::Create(TestDomain(2)));
  Participant operator_side = Must(domain.AddParticipant());
  auto writer_topic = Must(Topic<swarmproof_wire_MissionAnnouncement>::Create(operator_side));
  auto writer = Must(Writer<swarmproof_wire_MissionAnnouncement>::Create(writer_topic, {kMissionPartition},
                                                                         Qos::ReliableTransientLocal()));
  MissionAnnouncement announcement;
  announcement.version = 3;
  announcement.root = MakeDigest(32, 9);
  announcement.tree_file.resize(200'000);  // several fragments
  for (size_t i = 0; i < announcement.tree_file.size(); ++i) announcement.tree_file[i] = static_cast<uint8_t>(i * 13);
  announcement.signature.assign(kSignatureLength, 0x42);
  ASSERT_TRUE(EncodeAndWrite(writer, announcement).ok());

  // The robot starts later.
  std::this_thread::sleep_for(milliseconds(100));
  auto reader_topic = Must(Topic<swarmproof_wire_MissionAnnouncement>::Create(domain.participant()));
  auto reader = Must(Reader<swarmproof_wire_MissionAnnouncement>::Create(reader_topic, {kMissionPartition},
                                                                         Qos::ReliableTransientLocal()));
  WaitSet waitset = Must(WaitSet::Create(domain.participant()));
  ASSERT_TRUE(waitset.Attach(reader).ok());
  std::optional<MissionAnnouncement> got;
  const auto deadline = Clock::now() + kDeliveryTimeout;
  while (!got && Clock::now() < deadline) {
    ASSERT_TRUE(waitset.Wait(milliseconds(500)).ok());
    // The owning Take: samples keep their (Cyclone-allocated) tree buffers.
    for (const Sample<swarmproof_wire_MissionAnnouncement>& sample : Must(reader.Take(4))) {
      auto decoded = Decode(*sample);
      ASSERT_TRUE(decoded.ok()) << decoded.error();
      got = std::move(decoded).value();
    }
  }
  ASSERT_TRUE(got.has_value()) << "the late reader did not get the announcement";
  EXPECT_EQ(got->version, 3u);
  EXPECT_EQ(got->root, announcement.root);
  EXPECT_EQ(got->tree_file, announcement.tree_file);
  EXPECT_EQ(got->signature, announcement.signature);
}

TEST(DdsLoopbackTest, RepartitionMovesWriterAndReader) {
  Domain domain = Must(Domain::Create(TestDomain(3)));
  Participant other = Must(domain.AddParticipant());
  auto sender_topic = Must(Topic<swarmproof_wire_Beacon>::Create(domain.participant()));
  auto receiver_topic = Must(Topic<swarmproof_wire_Beacon>::Create(other));
  auto writer = Must(Writer<swarmproof_wire_Beacon>::Create(sender_topic, {"cell.1.1"}, Qos::BestEffortLatest()));
  auto there = Must(Reader<swarmproof_wire_Beacon>::Create(receiver_topic, {"cell.5.5"}, Qos::BestEffortLatest()));

  // Not in the same cell yet: nothing arrives.
  const Beacon first = MakeBeacon(8, 1);
  ASSERT_TRUE(EncodeAndWrite(writer, first).ok());
  std::this_thread::sleep_for(milliseconds(200));
  EXPECT_TRUE(Must(there.Take(16)).empty());

  const dds_entity_t old_handle = writer.handle();
  ASSERT_TRUE(writer.Repartition({"cell.5.5"}).ok());
  EXPECT_NE(writer.handle(), old_handle);
  EXPECT_EQ(writer.partitions(), std::vector<std::string>{"cell.5.5"});
  uint64_t index = 1;
  auto got = WriteUntilReceived<swarmproof_wire_Beacon, Beacon>(
      writer, [&] { return MakeBeacon(8, ++index); }, there, [](const Beacon& b) { return b.from == 8; });
  ASSERT_TRUE(got.has_value()) << "the moved writer's beacon did not reach cell.5.5";
  EXPECT_GE(got->index, 2u);

  // A reader attached to a wait set moves too, and stays attached.
  auto mover = Must(Reader<swarmproof_wire_Beacon>::Create(receiver_topic, {"cell.9.9"}, Qos::BestEffortLatest()));
  WaitSet waitset = Must(WaitSet::Create(other));
  ASSERT_TRUE(waitset.Attach(mover).ok());
  ASSERT_TRUE(mover.Repartition({"cell.5.5"}).ok());
  ASSERT_TRUE(WaitForMatched(mover, 1, kDeliveryTimeout));
  bool woke_with_data = false;
  const auto deadline = Clock::now() + kDeliveryTimeout;
  while (!woke_with_data && Clock::now() < deadline) {
    const Beacon next = MakeBeacon(8, ++index);
    ASSERT_TRUE(EncodeAndWrite(writer, next).ok());
    auto ready = waitset.Wait(milliseconds(100));
    ASSERT_TRUE(ready.ok()) << ready.error();
    if (*ready > 0) {
      auto batch = Must(TakeDecoded(mover, 16));
      woke_with_data = !batch.messages.empty();
    }
  }
  EXPECT_TRUE(woke_with_data) << "the repartitioned reader did not wake its wait set";
}

TEST(DdsLoopbackTest, ReliableQueryAndReplyWithPath) {
  Domain domain = Must(Domain::Create(TestDomain(4)));
  Participant prover_side = Must(domain.AddParticipant());
  auto query_topic_v = Must(Topic<swarmproof_wire_ProofQuery>::Create(domain.participant()));
  auto query_topic_p = Must(Topic<swarmproof_wire_ProofQuery>::Create(prover_side));
  auto reply_topic_v = Must(Topic<swarmproof_wire_ProofReply>::Create(domain.participant()));
  auto reply_topic_p = Must(Topic<swarmproof_wire_ProofReply>::Create(prover_side));
  const std::vector<std::string> cell = {"cell.0.0"};
  auto query_writer = Must(Writer<swarmproof_wire_ProofQuery>::Create(query_topic_v, cell, Qos::Reliable(32)));
  auto query_reader = Must(Reader<swarmproof_wire_ProofQuery>::Create(query_topic_p, cell, Qos::Reliable(32)));
  auto reply_writer = Must(Writer<swarmproof_wire_ProofReply>::Create(reply_topic_p, cell, Qos::Reliable(32)));
  auto reply_reader = Must(Reader<swarmproof_wire_ProofReply>::Create(reply_topic_v, cell, Qos::Reliable(32)));
  ASSERT_TRUE(WaitForMatched(query_writer, 1, kDeliveryTimeout));
  ASSERT_TRUE(WaitForMatched(reply_writer, 1, kDeliveryTimeout));

  WaitSet prover = Must(WaitSet::Create(prover_side));
  WaitSet verifier = Must(WaitSet::Create(domain.participant()));
  ASSERT_TRUE(prover.Attach(query_reader).ok());
  ASSERT_TRUE(verifier.Attach(reply_reader).ok());

  // Nothing yet: Wait times out with 0.
  auto idle = prover.Wait(milliseconds(50));
  ASSERT_TRUE(idle.ok());
  EXPECT_EQ(*idle, 0u);

  ProofQuery query;
  query.from = 1;
  query.to = 2;
  query.root = MakeDigest(64, 5);
  query.query_id = 99;
  query.start = 0;
  query.count = 3;
  ASSERT_TRUE(EncodeAndWrite(query_writer, query).ok());
  std::vector<ProofQuery> queries;
  for (auto deadline = Clock::now() + kDeliveryTimeout; queries.empty() && Clock::now() < deadline;) {
    ASSERT_TRUE(prover.Wait(milliseconds(200)).ok());
    queries = Must(TakeDecoded(query_reader, 8)).messages;
  }
  ASSERT_EQ(queries.size(), 1u);
  EXPECT_EQ(queries[0].query_id, 99u);
  EXPECT_EQ(queries[0].root, query.root);

  // Reliable: every reply arrives, in order, sequences of sequences intact.
  std::vector<ProofReply> replies(queries[0].count);
  for (uint32_t i = 0; i < queries[0].count; ++i) {
    ProofReply& r = replies[i];
    r.from = 2;
    r.to = 1;
    r.root = query.root;
    r.query_id = 99;
    r.proof.evidence.h_s = MakeDigest(64, static_cast<uint8_t>(i));
    r.proof.evidence.h_a = MakeDigest(64, static_cast<uint8_t>(i + 1));
    if (i == 1) r.proof.evidence.h_l = MakeDigest(64, 77);
    r.proof.inclusion.index = i;
    r.proof.inclusion.size = 1 << 20;
    for (uint8_t k = 0; k < 20; ++k) r.proof.inclusion.path.push_back(MakeDigest(64, static_cast<uint8_t>(k + i)));
    ASSERT_TRUE(EncodeAndWrite(reply_writer, r).ok());
  }
  std::vector<ProofReply> received;
  for (auto deadline = Clock::now() + kDeliveryTimeout; received.size() < replies.size() && Clock::now() < deadline;) {
    ASSERT_TRUE(verifier.Wait(milliseconds(200)).ok());
    auto batch = Must(TakeDecoded(reply_reader, 8));
    EXPECT_EQ(batch.refused, 0u) << batch.last_refusal;
    for (ProofReply& r : batch.messages) received.push_back(std::move(r));
  }
  ASSERT_EQ(received.size(), replies.size());
  for (size_t i = 0; i < replies.size(); ++i) {
    EXPECT_EQ(received[i].proof.inclusion.index, i);
    EXPECT_EQ(received[i].proof.evidence, replies[i].proof.evidence);
    EXPECT_EQ(received[i].proof.inclusion.path, replies[i].proof.inclusion.path);
  }

  // The owning Take frees nested sequences (a path of hashes) itself; ASan
  // builds check that nothing leaks.
  ASSERT_TRUE(EncodeAndWrite(reply_writer, replies[2]).ok());
  std::vector<Sample<swarmproof_wire_ProofReply>> owned;
  for (auto deadline = Clock::now() + kDeliveryTimeout; owned.empty() && Clock::now() < deadline;) {
    ASSERT_TRUE(verifier.Wait(milliseconds(200)).ok());
    owned = Must(reply_reader.Take(8));
  }
  ASSERT_EQ(owned.size(), 1u);
  Sample<swarmproof_wire_ProofReply> kept = std::move(owned[0]);
  owned.clear();
  EXPECT_TRUE(kept->path._release) << "Cyclone allocated the path, the Sample frees it";
  auto decoded = Decode(*kept);
  ASSERT_TRUE(decoded.ok()) << decoded.error();
  EXPECT_EQ(decoded->proof.inclusion.path, replies[2].proof.inclusion.path);

  // Wake() ends a Wait from another thread.
  std::thread waker([&] {
    std::this_thread::sleep_for(milliseconds(50));
    EXPECT_TRUE(prover.Wake().ok());
  });
  const auto before = Clock::now();
  auto woken = prover.Wait(milliseconds(10'000));
  waker.join();
  ASSERT_TRUE(woken.ok());
  EXPECT_EQ(*woken, 0u);
  EXPECT_LT(Clock::now() - before, milliseconds(5000));
}

TEST(DdsLoopbackTest, WriterRefusesSamplesBeyondIdlBounds) {
  Domain domain = Must(Domain::Create(TestDomain(5)));
  auto topic = Must(Topic<swarmproof_wire_Beacon>::Create(domain.participant()));
  auto writer = Must(Writer<swarmproof_wire_Beacon>::Create(topic, {"cell.0.0"}, Qos::BestEffortLatest()));
  std::vector<uint8_t> long_root(80, 1);
  swarmproof_wire_Beacon sample{};
  sample.root = swarmproof_wire_Hash{80, 80, long_root.data(), false};
  EXPECT_FALSE(writer.Write(sample).ok()) << "Cyclone wrote a Hash of 80 bytes, above its bound of 64";
}

// A second process writes beacons; this one reads them: the samples crossed
// a loopback UDP socket.
TEST(DdsLoopbackTest, CrossesProcessesOverUdp) {
  constexpr uint32_t kDomain = TestDomain(6);
  Domain domain = Must(Domain::Create(kDomain));
  auto topic = Must(Topic<swarmproof_wire_Beacon>::Create(domain.participant()));
  auto reader =
      Must(Reader<swarmproof_wire_Beacon>::Create(topic, NeighbourhoodPartitions(2, 2), Qos::BestEffortLatest()));

  const std::string domain_arg = std::to_string(kDomain);
  const char* peer_path = SWARMPROOF_DDS_LOOPBACK_PEER;
  char* argv[] = {const_cast<char*>(peer_path), const_cast<char*>(domain_arg.c_str()), const_cast<char*>("20"),
                  nullptr};
  pid_t peer = 0;
  ASSERT_EQ(posix_spawn(&peer, peer_path, nullptr, nullptr, argv, environ), 0) << peer_path;

  // And a sample of 300,000 bytes, several receive buffer blocks, whole.
  auto mission_topic = Must(Topic<swarmproof_wire_MissionAnnouncement>::Create(domain.participant()));
  auto mission_reader = Must(Reader<swarmproof_wire_MissionAnnouncement>::Create(
      mission_topic, {kMissionPartition}, Qos::ReliableTransientLocal()));

  std::optional<Beacon> got;
  std::optional<MissionAnnouncement> big;
  const auto deadline = Clock::now() + milliseconds(10'000);  // includes discovery
  while ((!got || !big) && Clock::now() < deadline) {
    for (const Beacon& b : Must(TakeDecoded(reader, 16)).messages) {
      if (b.from == 4242) got = b;
    }
    for (const Sample<swarmproof_wire_MissionAnnouncement>& sample : Must(mission_reader.Take(4))) {
      auto decoded = Decode(*sample);
      ASSERT_TRUE(decoded.ok()) << decoded.error();
      big = std::move(decoded).value();
    }
    std::this_thread::sleep_for(milliseconds(10));
  }
  kill(peer, SIGTERM);
  int status = 0;
  waitpid(peer, &status, 0);
  ASSERT_TRUE(got.has_value()) << "no beacon from the peer process within 10 s";
  EXPECT_EQ(got->root, Digest(std::vector<uint8_t>(32, 0x5a)));
  EXPECT_GE(got->index, 1u);
  ASSERT_TRUE(big.has_value()) << "no announcement from the peer process within 10 s";
  EXPECT_EQ(big->version, 9u);
  ASSERT_EQ(big->tree_file.size(), 300'000u);
  size_t wrong = 0;
  for (size_t k = 0; k < big->tree_file.size(); ++k) wrong += big->tree_file[k] == static_cast<uint8_t>(k * 7) ? 0 : 1;
  EXPECT_EQ(wrong, 0u);
}

}  // namespace
}  // namespace swarmproof::dds
