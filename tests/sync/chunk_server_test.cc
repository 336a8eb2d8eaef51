#include "sync/chunk_server.h"

#include <gtest/gtest.h>

#include <string>

namespace swarmproof {
namespace {

MerkleTree Built(size_t n) {
  TreeHasher th(TreeScheme::kRfc9162, HashAlgorithm::kSha256);
  std::vector<uint8_t> leaves;
  for (size_t i = 0; i < n; ++i) {
    const std::string data = "leaf " + std::to_string(i);
    const Digest d = th.LeafHash({reinterpret_cast<const uint8_t*>(data.data()), data.size()});
    leaves.insert(leaves.end(), d.data(), d.data() + d.size());
  }
  return MerkleTree::Build(TreeScheme::kRfc9162, HashAlgorithm::kSha256, leaves);
}

bool Served(const std::variant<TreeChunk, ChunkServer::Refusal>& v) { return std::holds_alternative<TreeChunk>(v); }
ChunkServer::Refusal RefusalOf(const std::variant<TreeChunk, ChunkServer::Refusal>& v) {
  return std::get<ChunkServer::Refusal>(v);
}

TEST(ChunkServerTest, AnswersWithTheChunksProofAndRefusesChunksThatDoNotExist) {
  const MerkleTree tree = Built(100);
  ChunkServer server;
  auto v = server.Answer(tree, 1, 3, 12, 0);
  ASSERT_TRUE(Served(v));
  TreeHasher th(TreeScheme::kRfc9162, HashAlgorithm::kSha256);
  EXPECT_TRUE(VerifyChunk(th, std::get<TreeChunk>(v), {tree.root(), 100, 3}).ok());
  EXPECT_EQ(RefusalOf(server.Answer(tree, 1, 3, 13, 0)), ChunkServer::Refusal::kNoSuchChunk);  // 13 chunks: 0..12
  EXPECT_EQ(RefusalOf(server.Answer(tree, 1, kMaxChunkLog2 + 1, 0, 0)), ChunkServer::Refusal::kNoSuchChunk);
  EXPECT_EQ(RefusalOf(server.Answer(tree, 1, 0, uint64_t{1} << 62, 0)), ChunkServer::Refusal::kNoSuchChunk);
  EXPECT_EQ(server.counters().answered, 1u);
  EXPECT_EQ(server.counters().no_such_chunk, 3u);
  // 4 leaves and 2 siblings (chunk 12 of 13 at width 3 is the short last one).
  EXPECT_EQ(server.counters().bytes, (4u + 2u) * 32);
}

TEST(ChunkServerTest, OneAskerGetsItsRateAndNoMore) {
  const MerkleTree tree = Built(4096);
  ChunkServer server({.chunks_per_second_per_asker = 10, .bytes_per_second_total = 1e9, .max_askers = 8});
  size_t served = 0;
  // Ten seconds of an asker asking every millisecond.
  for (uint64_t now = 0; now < 10000; ++now) served += Served(server.Answer(tree, 7, 4, now % 256, now));
  EXPECT_GE(served, 100u);
  EXPECT_LE(served, 110u);  // the first second's burst, then 10 a second
  EXPECT_EQ(server.counters().over_budget, 10000u - served);
  // Another asker is not held back by the first's budget.
  EXPECT_TRUE(Served(server.Answer(tree, 8, 4, 0, 10000)));
}

TEST(ChunkServerTest, ACrowdOfAskersSharesTheTotalAndTheTableStaysBounded) {
  const MerkleTree tree = Built(4096);
  // 1024 leaves of 32 bytes and their path: about 32 KiB a chunk, so 64 KiB
  // a second is two chunks a second whoever asks.
  ChunkServer server({.chunks_per_second_per_asker = 100, .bytes_per_second_total = 65536, .max_askers = 16});
  uint64_t bytes = 0;
  for (uint64_t now = 0; now < 5000; ++now) {
    const auto v = server.Answer(tree, 1000 + now, 10, now % 4, now);  // a new made-up asker every time
    if (Served(v)) bytes += std::get<TreeChunk>(v).leaves.size();
  }
  EXPECT_LE(bytes, 65536u * 6);  // a second's burst and five seconds' refill
  EXPECT_GE(server.counters().answered, 8u);
  EXPECT_LE(server.askers(), 16u);
}

}  // namespace
}  // namespace swarmproof
