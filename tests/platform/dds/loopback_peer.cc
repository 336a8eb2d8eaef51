// A second process for dds_loopback_test: joins a domain on loopback and
// writes beacons from robot kPeerRobot in partition "cell.2.2" every 20 ms
// until killed or `seconds` pass, so that the test sees samples that really
// crossed a UDP socket (participants in one process are delivered to
// in-process, without the network). It also offers one transient-local
// mission announcement whose tree file (300,000 bytes, byte k = k * 7) is
// several times a receive buffer block (platform/dds/config.cc).
//
// Usage: dds_loopback_peer DOMAIN_ID SECONDS
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "platform/dds/codec.h"
#include "platform/dds/entities.h"
#include "platform/dds/topics.h"

int main(int argc, char** argv) {
  using namespace swarmproof;
  using namespace swarmproof::dds;
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s DOMAIN_ID SECONDS\n", argv[0]);
    return 2;
  }
  const auto domain_id = static_cast<uint32_t>(std::strtoul(argv[1], nullptr, 10));
  const auto seconds = std::strtol(argv[2], nullptr, 10);
  Domain domain = Domain::CreateOrDie(domain_id);
  auto topic = Topic<swarmproof_wire_Beacon>::Create(domain.participant());
  if (!topic.ok()) {
    std::fprintf(stderr, "peer: %s\n", topic.error().c_str());
    return 1;
  }
  auto writer = Writer<swarmproof_wire_Beacon>::Create(*topic, {"cell.2.2"}, Qos::BestEffortLatest());
  if (!writer.ok()) {
    std::fprintf(stderr, "peer: %s\n", writer.error().c_str());
    return 1;
  }
  auto mission_topic = Topic<swarmproof_wire_MissionAnnouncement>::Create(domain.participant());
  if (!mission_topic.ok()) {
    std::fprintf(stderr, "peer: %s\n", mission_topic.error().c_str());
    return 1;
  }
  auto mission_writer = Writer<swarmproof_wire_MissionAnnouncement>::Create(*mission_topic, {kMissionPartition},
                                                                            Qos::ReliableTransientLocal());
  if (!mission_writer.ok()) {
    std::fprintf(stderr, "peer: %s\n", mission_writer.error().c_str());
    return 1;
  }
  MissionAnnouncement big;
  big.version = 9;
  big.root = Digest(std::vector<uint8_t>(32, 0x33));
  big.tree_file.resize(300'000);
  for (size_t k = 0; k < big.tree_file.size(); ++k) big.tree_file[k] = static_cast<uint8_t>(k * 7);
  big.signature.assign(kSignatureLength, 0x42);
  if (Status s = EncodeAndWrite(*mission_writer, big); !s.ok()) {
    std::fprintf(stderr, "peer: %s\n", s.error().c_str());
    return 1;
  }
  std::vector<uint8_t> root_bytes(32, 0x5a);
  Beacon beacon;
  beacon.from = 4242;
  beacon.root = Digest(root_bytes);
  beacon.position = {2.5, 2.5};
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
  while (std::chrono::steady_clock::now() < deadline) {
    ++beacon.index;
    if (Status s = EncodeAndWrite(*writer, beacon); !s.ok()) {
      std::fprintf(stderr, "peer: %s\n", s.error().c_str());
      return 1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return 0;
}
