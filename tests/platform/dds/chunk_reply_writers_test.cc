// A holder's writers of chunk replies over real DDS on loopback: one per
// asker, in that asker's partition only, null until it has matched, and the
// requests held meanwhile come back once it has (or are dropped in time).
#include "platform/dds/chunk_reply_writers.h"

#include <gtest/gtest.h>

#include <chrono>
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

Opened<ChunkRequest> RequestFrom(uint64_t serial, uint64_t index) {
  Opened<ChunkRequest> r;
  r.message = ChunkRequest{serial, 99, Digest(std::vector<uint8_t>(32, 1)), 2, index};
  r.sender = Sender{Role::kRobot, static_cast<uint32_t>(serial), serial};
  return r;
}

// Polls For(asker) until it gives a writer, or 5 s pass.
Writer<swarmproof_wire_ChunkReply>* WaitFor(ChunkReplyWriters& w, uint64_t asker) {
  const auto deadline = std::chrono::steady_clock::now() + milliseconds(5000);
  while (std::chrono::steady_clock::now() < deadline) {
    if (auto* got = w.For(asker)) return got;
    std::this_thread::sleep_for(milliseconds(10));
  }
  return nullptr;
}

TEST(ChunkReplyWritersTest, AReplyReachesItsAskerAndNoOther) {
  Domain domain = Must(Domain::Create(kDomain));
  auto topic = Must(Topic<swarmproof_wire_ChunkReply>::Create(domain.participant()));
  auto asker = Must(ContractReader(topic, Place{.serial = 1}));
  auto other = Must(ContractReader(topic, Place{.serial = 2}));
  ChunkReplyWriters writers(topic);
  // (Within one participant a new writer matches at once; across processes
  // it does not, which is what Hold is for.)
  Writer<swarmproof_wire_ChunkReply>* w = WaitFor(writers, 1);
  ASSERT_NE(w, nullptr);
  std::vector<uint8_t> leaves(4 * 32, 3);
  const MerkleTree tree = MerkleTree::Build(TreeScheme::kRfc9162, HashAlgorithm::kSha256, leaves);
  const ChunkReply reply{5, 1, tree.root(), ProveChunk(tree, 1, 0)};
  ASSERT_TRUE(EncodeAndWrite(*w, reply).ok());
  size_t got = 0;
  const auto deadline = std::chrono::steady_clock::now() + milliseconds(5000);
  while (got == 0 && std::chrono::steady_clock::now() < deadline) {
    got += Must(asker.TakeEach(4, [](const swarmproof_wire_ChunkReply&) {}));
    std::this_thread::sleep_for(milliseconds(10));
  }
  EXPECT_EQ(got, 1u);
  std::this_thread::sleep_for(milliseconds(100));
  EXPECT_EQ(Must(other.TakeEach(4, [](const swarmproof_wire_ChunkReply&) {})), 0u);
  EXPECT_EQ(Must(other.MatchedCount()), 0u);
}

TEST(ChunkReplyWritersTest, HeldRequestsComeBackOnceMatchedAndExpireOtherwise) {
  Domain domain = Must(Domain::Create(kDomain));
  auto topic = Must(Topic<swarmproof_wire_ChunkReply>::Create(domain.participant()));
  ChunkReplyWriters writers(topic, 2);
  // Nobody reads serial 7's partition: held, then dropped after kHoldMs.
  ASSERT_EQ(writers.For(7), nullptr);
  writers.Hold(RequestFrom(7, 0), 1000);
  EXPECT_TRUE(writers.TakeReady(1000 + ChunkReplyWriters::kHoldMs).empty());
  EXPECT_TRUE(writers.TakeReady(1001 + ChunkReplyWriters::kHoldMs).empty());
  // Serial 8's reader shows up: its held request comes back, once.
  ASSERT_EQ(writers.For(8), nullptr);
  writers.Hold(RequestFrom(8, 3), 5000);
  auto reader = Must(ContractReader(topic, Place{.serial = 8}));
  ASSERT_NE(WaitFor(writers, 8), nullptr);
  auto ready = writers.TakeReady(5001);
  ASSERT_EQ(ready.size(), 1u);
  EXPECT_EQ(ready[0].message.index, 3u);
  EXPECT_TRUE(writers.TakeReady(5002).empty());
  // At most kMaxHeld wait: a flood keeps only the newest.
  for (uint64_t i = 0; i < ChunkReplyWriters::kMaxHeld + 10; ++i) writers.Hold(RequestFrom(8, i), 6000);
  ready = writers.TakeReady(6001);
  ASSERT_EQ(ready.size(), ChunkReplyWriters::kMaxHeld);
  EXPECT_EQ(ready.front().message.index, 10u);
}

}  // namespace
}  // namespace swarmproof::dds
