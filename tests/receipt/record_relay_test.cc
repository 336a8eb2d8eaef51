// Rendezvous choice of a record's relayers: a fixed number whatever the
// swarm's size, never the performer, agreed on whatever the order of the
// believed set, spread over the swarm from record to record.
#include "receipt/record_relay.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <random>
#include <vector>

namespace swarmproof {
namespace {

PerformanceRecord Record(uint32_t robot, uint64_t index, uint8_t root_byte = 7) {
  PerformanceRecord r;
  std::vector<uint8_t> root(32, root_byte);
  r.root = Digest(root);
  r.size = 64;
  r.index = index;
  r.robot = robot;
  r.serial = robot;  // as swarmctl run enrolls them
  return r;
}

std::vector<uint64_t> Serials(uint64_t n) {
  std::vector<uint64_t> v(n);
  std::iota(v.begin(), v.end(), 1);
  return v;
}

std::vector<uint64_t> RelayersOf(const PerformanceRecord& r, const std::vector<uint64_t>& robots) {
  std::vector<uint64_t> out;
  for (uint64_t s : robots) {
    if (IsRecordRelayer(r, s, robots)) out.push_back(s);
  }
  return out;
}

TEST(RecordRelayTest, ARecordHasTheSameNumberOfRelayersWhateverTheSwarmsSize) {
  for (uint64_t n : {4, 16, 100, 1000}) {
    const auto robots = Serials(n);
    for (uint64_t k = 0; k < 20; ++k) {
      const PerformanceRecord r = Record(static_cast<uint32_t>(1 + k % n), k);
      const auto relayers = RelayersOf(r, robots);
      EXPECT_EQ(relayers.size(), kRecordRelayers) << n << " robots, record " << k;
      EXPECT_EQ(std::count(relayers.begin(), relayers.end(), r.serial), 0) << "the performer relays its own";
    }
  }
}

TEST(RecordRelayTest, ASmallSwarmRelaysFromEveryRobotButThePerformer) {
  EXPECT_EQ(RelayersOf(Record(1, 0), Serials(2)), (std::vector<uint64_t>{2}));
  EXPECT_EQ(RelayersOf(Record(2, 5), Serials(3)), (std::vector<uint64_t>{1, 3}));
  EXPECT_EQ(RelayersOf(Record(1, 0), Serials(1)), (std::vector<uint64_t>{}));
}

TEST(RecordRelayTest, EveryRobotAgreesWhateverTheOrderItBelievesThemIn) {
  auto robots = Serials(50);
  std::mt19937_64 rng(5);
  for (uint64_t k = 0; k < 10; ++k) {
    const PerformanceRecord r = Record(3, k);
    const auto relayers = RelayersOf(r, robots);
    auto shuffled = robots;
    std::shuffle(shuffled.begin(), shuffled.end(), rng);
    for (uint64_t s : robots) {
      const bool chosen = std::find(relayers.begin(), relayers.end(), s) != relayers.end();
      EXPECT_EQ(IsRecordRelayer(r, s, shuffled), chosen) << "robot " << s << ", record " << k;
    }
  }
}

TEST(RecordRelayTest, TheRelayersChangeFromRecordToRecord) {
  const auto robots = Serials(100);
  std::map<uint64_t, int> relayed;
  for (uint64_t k = 0; k < 200; ++k) {
    for (uint64_t s : RelayersOf(Record(static_cast<uint32_t>(1 + k % 100), k), robots)) ++relayed[s];
  }
  // 400 relays over 100 robots: no robot carries the swarm's records.
  EXPECT_GT(relayed.size(), 70u);
  for (const auto& [serial, n] : relayed) EXPECT_LT(n, 20) << "robot " << serial;
  // Another mission's record of the same robot and index: other relayers, in general.
  int same = 0;
  for (uint64_t k = 0; k < 50; ++k) {
    same += RelayersOf(Record(1, k, 7), robots) == RelayersOf(Record(1, k, 8), robots) ? 1 : 0;
  }
  EXPECT_LT(same, 5);
}

}  // namespace
}  // namespace swarmproof
