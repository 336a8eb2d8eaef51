#include "sync/tree_fetch.h"

#include <gtest/gtest.h>

#include <functional>
#include <map>
#include <set>
#include <string>

namespace swarmproof {
namespace {

MerkleTree Built(size_t n, const std::string& salt = "leaf ") {
  TreeHasher th(TreeScheme::kRfc9162, HashAlgorithm::kSha256);
  std::vector<uint8_t> leaves;
  for (size_t i = 0; i < n; ++i) {
    const std::string data = salt + std::to_string(i);
    const Digest d = th.LeafHash({reinterpret_cast<const uint8_t*>(data.data()), data.size()});
    leaves.insert(leaves.end(), d.data(), d.data() + d.size());
  }
  return MerkleTree::Build(TreeScheme::kRfc9162, HashAlgorithm::kSha256, leaves);
}

constexpr unsigned kWidth = 3;  // 8 leaves a chunk

struct Fixture {
  explicit Fixture(size_t n, TreeFetchConfig config = {})
      : tree(Built(n)), other(Built(n, "other ")),
        fetch(TreeScheme::kRfc9162, HashAlgorithm::kSha256, {tree.root(), n, kWidth}, config) {}
  // Answers every request as `honest` sources would and `forgers` do (with
  // the chunk of another tree); silent sources answer nothing.
  void Serve(const std::vector<TreeFetch::Request>& requests, const std::set<uint64_t>& forgers,
             const std::set<uint64_t>& silent = {}) {
    for (const TreeFetch::Request& r : requests) {
      if (silent.contains(r.source)) continue;
      const MerkleTree& from = forgers.contains(r.source) ? other : tree;
      const auto a = fetch.Take(r.source, ProveChunk(from, kWidth, r.chunk));
      if (!forgers.contains(r.source)) {
        ASSERT_EQ(a.kind, TreeFetch::Answer::Kind::kKept) << "chunk " << r.chunk;
      } else {
        // Its first answer makes it a forger and gives up its other requests,
        // whose answers then come unasked.
        ASSERT_NE(a.kind, TreeFetch::Answer::Kind::kKept) << "chunk " << r.chunk;
      }
    }
  }
  MerkleTree tree, other;
  TreeFetch fetch;
};

TEST(TreeFetchTest, FetchesTheWholeTreeFromHonestSourcesWithinItsBounds) {
  Fixture f(1000, {.max_in_flight = 6, .max_per_source = 2});
  ASSERT_EQ(f.fetch.chunks(), 125u);
  for (uint64_t s : {11, 12, 13, 14}) f.fetch.Offer(s);
  uint64_t now = 0;
  while (!f.fetch.complete()) {
    const auto requests = f.fetch.Poll(now);
    ASSERT_FALSE(requests.empty());
    ASSERT_LE(requests.size(), 6u);
    std::map<uint64_t, int> per_source;
    std::set<uint64_t> chunks;
    for (const auto& r : requests) {
      ASSERT_LE(++per_source[r.source], 2);
      ASSERT_TRUE(chunks.insert(r.chunk).second) << "chunk " << r.chunk << " asked twice";
    }
    f.Serve(requests, {});
    now += 10;
  }
  EXPECT_EQ(f.fetch.counters().requests, 125u);
  EXPECT_EQ(f.fetch.counters().kept, 125u);
  auto tree = f.fetch.Finish();
  ASSERT_TRUE(tree.ok()) << tree.error();
  EXPECT_EQ(tree->root(), f.tree.root());
}

TEST(TreeFetchTest, AForgerIsRefusedNeverAskedAgainAndHonestSourcesFinish) {
  Fixture f(300);
  for (uint64_t s : {1, 2, 3}) f.fetch.Offer(s);
  uint64_t now = 0, asked_of_forger = 0;
  for (int round = 0; !f.fetch.complete(); ++round) {
    ASSERT_LT(round, 100);
    const auto requests = f.fetch.Poll(now);
    for (const auto& r : requests) asked_of_forger += r.source == 2;
    f.Serve(requests, {2});
    now += 10;
  }
  // Asked once per request it had out when its first answer was refused.
  EXPECT_TRUE(f.fetch.IsForger(2));
  EXPECT_FALSE(f.fetch.IsForger(1));
  EXPECT_EQ(f.fetch.counters().forgers, 1u);
  EXPECT_EQ(f.fetch.counters().forged, 1u);
  EXPECT_LE(asked_of_forger, 2u);
  // Offered again (it beacons the root), it is still not asked.
  f.fetch.Offer(2);
  auto tree = f.fetch.Finish();
  ASSERT_TRUE(tree.ok()) << tree.error();
  EXPECT_EQ(tree->root(), f.tree.root());
}

TEST(TreeFetchTest, EachKindOfBadChunkMakesAForger) {
  const MerkleTree tree = Built(100), other = Built(100, "other ");
  struct Case {
    const char* name;
    std::function<TreeChunk(uint64_t)> answer;
    ChunkFailure failure;
  };
  const std::vector<Case> cases = {
      {"a wrong leaf", [&](uint64_t k) { TreeChunk c = ProveChunk(tree, kWidth, k); c.leaves[5] ^= 1; return c; },
       ChunkFailure::kRootMismatch},
      {"a valid chunk of another tree", [&](uint64_t k) { return ProveChunk(other, kWidth, k); }, ChunkFailure::kRootMismatch},
      {"a wrong path", [&](uint64_t k) { TreeChunk c = ProveChunk(tree, kWidth, k); c.path[0].mutable_data()[9] ^= 4; return c; },
       ChunkFailure::kRootMismatch},
      {"a truncated path", [&](uint64_t k) { TreeChunk c = ProveChunk(tree, kWidth, k); c.path.pop_back(); return c; },
       ChunkFailure::kPathTooShort},
      {"another width", [&](uint64_t k) { return ProveChunk(tree, kWidth + 1, k); }, ChunkFailure::kWrongWidth},
  };
  for (const Case& c : cases) {
    TreeFetch fetch(TreeScheme::kRfc9162, HashAlgorithm::kSha256, {tree.root(), 100, kWidth});
    fetch.Offer(7);
    const auto requests = fetch.Poll(0);
    ASSERT_FALSE(requests.empty());
    const auto a = fetch.Take(7, c.answer(requests[0].chunk));
    ASSERT_EQ(a.kind, TreeFetch::Answer::Kind::kForged) << c.name;
    EXPECT_EQ(a.error->failure, c.failure) << c.name << ": " << a.error->message;
    EXPECT_TRUE(fetch.IsForger(7)) << c.name;
    EXPECT_TRUE(fetch.Poll(1).empty()) << c.name << ": the only source is a forger";
    EXPECT_EQ(fetch.held(), 0u);
  }
}

TEST(TreeFetchTest, OnlyAnswersToOutstandingRequestsAreChecked) {
  Fixture f(64);
  f.fetch.Offer(1);
  f.fetch.Offer(2);
  const auto requests = f.fetch.Poll(0);
  ASSERT_FALSE(requests.empty());
  const TreeFetch::Request r = requests[0];
  const uint64_t other_source = r.source == 1 ? 2 : 1;
  // The right chunk from a source not asked for it, a chunk nobody asked
  // for, a forgery from a source nobody asked: dropped, nobody blamed.
  EXPECT_EQ(f.fetch.Take(other_source, ProveChunk(f.tree, kWidth, r.chunk)).kind, TreeFetch::Answer::Kind::kUnsolicited);
  EXPECT_EQ(f.fetch.Take(r.source, ProveChunk(f.tree, kWidth, 7)).kind, TreeFetch::Answer::Kind::kUnsolicited);
  EXPECT_EQ(f.fetch.Take(99, ProveChunk(f.other, kWidth, r.chunk)).kind, TreeFetch::Answer::Kind::kUnsolicited);
  EXPECT_FALSE(f.fetch.IsForger(99));
  EXPECT_EQ(f.fetch.counters().unsolicited, 3u);
  EXPECT_EQ(f.fetch.held(), 0u);
  EXPECT_EQ(f.fetch.Take(r.source, ProveChunk(f.tree, kWidth, r.chunk)).kind, TreeFetch::Answer::Kind::kKept);
  // A second answer to the same request is unsolicited too.
  EXPECT_EQ(f.fetch.Take(r.source, ProveChunk(f.tree, kWidth, r.chunk)).kind, TreeFetch::Answer::Kind::kUnsolicited);
}

TEST(TreeFetchTest, ASilentSourceTimesOutRestsAndItsChunksGoToAnother) {
  Fixture f(64, {.max_in_flight = 2, .max_per_source = 2, .request_timeout_ms = 1000, .max_silences = 2,
                 .rest_ms = 5000, .first_request_timeout_ms = 1000});
  f.fetch.Offer(5);  // silent
  auto first = f.fetch.Poll(0);
  ASSERT_EQ(first.size(), 2u);
  EXPECT_TRUE(f.fetch.Poll(999).empty());  // still waiting
  f.fetch.Offer(6);  // honest, comes into range
  const auto again = f.fetch.Poll(1000);
  ASSERT_EQ(again.size(), 2u);
  for (const auto& r : again) EXPECT_EQ(r.source, 6u) << "chunk " << r.chunk << " asked again of the silent source";
  EXPECT_EQ(f.fetch.counters().timed_out, 2u);
  EXPECT_FALSE(f.fetch.IsForger(5));
  f.Serve(again, {});
  // Source 5 rests: everything goes to 6 until 6000.
  uint64_t now = 1010;
  while (!f.fetch.complete()) {
    const auto requests = f.fetch.Poll(now);
    for (const auto& r : requests) EXPECT_EQ(r.source, 6u);
    f.Serve(requests, {});
    now += 10;
  }
  ASSERT_LT(now, 6000u);
  EXPECT_TRUE(f.fetch.Finish().ok());
}

// With 100 robots fetching at once, answers came after their requests had
// timed out; dropping them all kept every asker waiting for tens of seconds.
TEST(TreeFetchTest, ALateAnswerToATimedOutRequestIsKeptOnce) {
  Fixture f(16, {.max_in_flight = 1, .max_per_source = 1, .request_timeout_ms = 1000, .max_silences = 1,
                 .rest_ms = 60000, .first_request_timeout_ms = 1000});
  f.fetch.Offer(5);
  const auto first = f.fetch.Poll(0);
  ASSERT_EQ(first.size(), 1u);
  const uint64_t chunk = first[0].chunk;
  f.fetch.Offer(6);
  const auto again = f.fetch.Poll(1000);  // 5's request timed out: asked of 6, and 5 rests
  ASSERT_EQ(again.size(), 1u);
  EXPECT_EQ(again[0].source, 6u);
  EXPECT_EQ(again[0].chunk, chunk);
  // 5's answer comes now: kept, and it answers the chunk asked of 6 too.
  EXPECT_EQ(f.fetch.Take(5, ProveChunk(f.tree, kWidth, chunk)).kind, TreeFetch::Answer::Kind::kKept);
  EXPECT_EQ(f.fetch.counters().late, 1u);
  EXPECT_EQ(f.fetch.Take(6, ProveChunk(f.tree, kWidth, chunk)).kind, TreeFetch::Answer::Kind::kUnsolicited);
  EXPECT_EQ(f.fetch.Take(5, ProveChunk(f.tree, kWidth, chunk)).kind, TreeFetch::Answer::Kind::kUnsolicited);
  // 5 is resting no more: asked longest ago, it gets the next chunk (it
  // would rest until 61000 otherwise, and 6 would).
  const auto next = f.fetch.Poll(1001);
  ASSERT_EQ(next.size(), 1u);
  EXPECT_NE(next[0].chunk, chunk);
  EXPECT_EQ(next[0].source, 5u);
  EXPECT_EQ(f.fetch.held(), 1u);
}

TEST(TreeFetchTest, ALateForgeryMakesAForgerAndIsCheckedOnce) {
  Fixture f(16, {.max_in_flight = 1, .max_per_source = 1, .request_timeout_ms = 1000, .max_silences = 5,
                 .rest_ms = 1000, .first_request_timeout_ms = 1000});
  f.fetch.Offer(5);
  const auto first = f.fetch.Poll(0);
  ASSERT_EQ(first.size(), 1u);
  const uint64_t chunk = first[0].chunk;
  ASSERT_EQ(f.fetch.Poll(1000).size(), 1u);  // timed out, asked of 5 again (the only source)
  // Two answers of 5 are owed (the late one and the new one); the first
  // forgery makes 5 a forger, and nothing of it is checked after that.
  EXPECT_EQ(f.fetch.Take(5, ProveChunk(f.other, kWidth, chunk)).kind, TreeFetch::Answer::Kind::kForged);
  EXPECT_TRUE(f.fetch.IsForger(5));
  EXPECT_EQ(f.fetch.Take(5, ProveChunk(f.other, kWidth, chunk)).kind, TreeFetch::Answer::Kind::kUnsolicited);
  EXPECT_EQ(f.fetch.Take(5, ProveChunk(f.tree, kWidth, chunk)).kind, TreeFetch::Answer::Kind::kUnsolicited);
  EXPECT_EQ(f.fetch.counters().forged, 1u);
  EXPECT_EQ(f.fetch.held(), 0u);
  // A chunk never asked of a source is no late answer.
  EXPECT_EQ(f.fetch.Take(7, ProveChunk(f.tree, kWidth, chunk)).kind, TreeFetch::Answer::Kind::kUnsolicited);
}

// A source that never answered gets first_request_timeout_ms; once it has
// answered, request_timeout_ms.
TEST(TreeFetchTest, AFirstRequestWaitsLonger) {
  Fixture f(64, {.max_in_flight = 1, .max_per_source = 1, .request_timeout_ms = 1000, .max_silences = 10,
                 .rest_ms = 1000, .first_request_timeout_ms = 5000});
  f.fetch.Offer(5);
  const auto first = f.fetch.Poll(0);
  ASSERT_EQ(first.size(), 1u);
  EXPECT_TRUE(f.fetch.Poll(4999).empty());
  EXPECT_EQ(f.fetch.counters().timed_out, 0u);
  f.Serve(first, {});
  const auto second = f.fetch.Poll(5000);
  ASSERT_EQ(second.size(), 1u);
  EXPECT_TRUE(f.fetch.Poll(5999).empty());
  const auto third = f.fetch.Poll(6000);  // answered once: the short timeout
  EXPECT_EQ(f.fetch.counters().timed_out, 1u);
  ASSERT_EQ(third.size(), 1u);
  EXPECT_EQ(third[0].chunk, second[0].chunk);
}

// A robot that joins late, out of range of every holder, after the push
// process has gone: the peers it believes are candidates, asked only once
// the fetch has waited candidate_after_ms with no claiming source to ask.
TEST(TreeFetchTest, CandidatesAreAskedOnlyWhenNoClaimingSourceCanBe) {
  Fixture f(32, {.max_in_flight = 2, .max_per_source = 1, .request_timeout_ms = 1000, .max_silences = 1,
                 .rest_ms = 60000, .first_request_timeout_ms = 1000, .candidate_after_ms = 3000});
  for (uint64_t c : {7, 8, 9}) f.fetch.OfferCandidate(c);
  EXPECT_TRUE(f.fetch.Poll(0).empty());
  EXPECT_TRUE(f.fetch.Poll(2999).empty());
  // A source that claims the tree (the push process that has exited) comes:
  // it alone is asked, even past candidate_after_ms, while it can be.
  f.fetch.Offer(5);
  const auto first = f.fetch.Poll(3000);
  ASSERT_EQ(first.size(), 1u);
  EXPECT_EQ(first[0].source, 5u);
  EXPECT_TRUE(f.fetch.Poll(3999).empty()) << "a candidate asked while the claiming source is busy";
  // 5 is silent, rests: now the candidates, one request each.
  const auto second = f.fetch.Poll(4000);
  ASSERT_EQ(second.size(), 2u);
  std::set<uint64_t> asked;
  for (const auto& r : second) asked.insert(r.source);
  EXPECT_EQ(asked, (std::set<uint64_t>{7, 8}));
  EXPECT_EQ(f.fetch.counters().candidate_requests, 2u);
  // 7 lacks the tree (silent); 8 holds it and answers: from then on 8 is a
  // claiming source, asked before any candidate.
  f.Serve(second, {}, {7});
  const auto third = f.fetch.Poll(4001);
  ASSERT_EQ(third.size(), 1u);
  EXPECT_EQ(third[0].source, 8u);
  uint64_t now = 4002;
  while (!f.fetch.complete() && now < 20000) {
    const auto requests = f.fetch.Poll(now);
    for (const auto& r : requests) EXPECT_NE(r.source, 7u);
    f.Serve(requests, {}, {7});
    now += 10;
  }
  EXPECT_TRUE(f.fetch.complete());
  EXPECT_TRUE(f.fetch.Finish().ok());
}

// Offering a claiming source again as a candidate demotes nothing; a
// candidate that sends a bad chunk is a forger like any source.
TEST(TreeFetchTest, ACandidateThatForgesIsAForgerAndAClaimStaysAClaim) {
  Fixture f(8, {.max_in_flight = 1, .max_per_source = 1, .candidate_after_ms = 0});
  f.fetch.Offer(5);
  f.fetch.OfferCandidate(5);
  f.fetch.OfferCandidate(6);
  const auto first = f.fetch.Poll(0);
  ASSERT_EQ(first.size(), 1u);
  EXPECT_EQ(first[0].source, 5u);
  EXPECT_EQ(f.fetch.counters().candidate_requests, 0u);
  // 5 forges: the candidate is asked next, and finishes.
  EXPECT_EQ(f.fetch.Take(5, ProveChunk(f.other, kWidth, first[0].chunk)).kind, TreeFetch::Answer::Kind::kForged);
  const auto second = f.fetch.Poll(1);
  ASSERT_EQ(second.size(), 1u);
  EXPECT_EQ(second[0].source, 6u);
  EXPECT_EQ(f.fetch.Take(6, ProveChunk(f.other, kWidth, second[0].chunk)).kind, TreeFetch::Answer::Kind::kForged);
  EXPECT_TRUE(f.fetch.IsForger(6));
  EXPECT_TRUE(f.fetch.Poll(2).empty());
}

TEST(TreeFetchTest, WithNoSourceNothingIsAsked) {
  Fixture f(10);
  EXPECT_TRUE(f.fetch.Poll(0).empty());
  EXPECT_EQ(f.fetch.counters().requests, 0u);
}

}  // namespace
}  // namespace swarmproof
