#include "merkle/tree_assembler.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <string>

#include "merkle/test_util.h"
#include "util/rng.h"

namespace swarmproof {
namespace {

using test_support::Concatenate;
using test_support::SyntheticLeaves;

MerkleTree Built(TreeScheme scheme, size_t n, const std::string& salt = "leaf ") {
  TreeHasher th(scheme, HashAlgorithm::kSha256);
  std::vector<Digest> leaves;
  for (size_t i = 0; i < n; ++i) {
    const std::string data = salt + std::to_string(i);
    leaves.push_back(th.LeafHash({reinterpret_cast<const uint8_t*>(data.data()), data.size()}));
  }
  return MerkleTree::Build(scheme, HashAlgorithm::kSha256, Concatenate(leaves));
}

ChunkTarget TargetOf(const MerkleTree& t, unsigned w) { return {t.root(), t.size(), w}; }

// Every node of `a`, level by level, is `b`'s.
void ExpectSameNodes(const MerkleTree& a, const MerkleTree& b) {
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.depth(), b.depth());
  for (size_t level = 0; level <= a.depth(); ++level) {
    const uint64_t count = ((a.size() - 1) >> level) + 1;
    for (uint64_t i = 0; i < count; ++i) {
      ASSERT_EQ(Digest({a.Node(level, i), 32}), Digest({b.Node(level, i), 32})) << "level " << level << " node " << i;
    }
  }
}

std::vector<uint64_t> Shuffled(uint64_t count, uint64_t seed) {
  std::vector<uint64_t> order(count);
  std::iota(order.begin(), order.end(), 0);
  world::Rng rng(seed);
  for (size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng.Next() % i]);
  return order;
}

TEST(TreeAssemblerTest, AssemblesEveryTreeTo300FromChunksInAnyOrder) {
  for (TreeScheme scheme : {TreeScheme::kRfc9162, TreeScheme::kPaper}) {
    for (size_t n = 1; n <= 300; ++n) {
      const MerkleTree source = Built(scheme, n);
      for (unsigned w : {0u, 1u, 3u, 6u, 12u}) {
        TreeAssembler a(scheme, HashAlgorithm::kSha256, TargetOf(source, w));
        ASSERT_EQ(a.chunks(), ChunkCount(n, w));
        for (uint64_t k : Shuffled(a.chunks(), n * 16 + w)) {
          ASSERT_FALSE(a.complete());
          const auto v = a.Offer(ProveChunk(source, w, k));
          ASSERT_EQ(v.kind, TreeAssembler::Verdict::Kind::kKept) << "n " << n << " w " << w << " k " << k << ": "
                                                                 << (v.error ? v.error->message : "");
        }
        ASSERT_TRUE(a.complete());
        ASSERT_EQ(a.held(), a.chunks());
        auto tree = a.Finish();
        ASSERT_TRUE(tree.ok()) << tree.error();
        ASSERT_EQ(tree->root(), source.root());
        ExpectSameNodes(*tree, source);
        // The same 2n - 1 digests a build holds, and nothing beside them.
        ASSERT_EQ(tree->memory_bytes(), source.memory_bytes());
      }
    }
  }
}

// A forger answers first, with each kind of bad chunk, for the one chunk
// still missing (the last one too, whose subtree holds the promoted nodes);
// then the honest chunk arrives. Nothing the forger sent stays.
TEST(TreeAssemblerTest, ABadChunkIsRefusedAndLeavesNoTrace) {
  for (size_t n : {1, 2, 7, 8, 9, 100, 257}) {
    const MerkleTree source = Built(TreeScheme::kRfc9162, n), other = Built(TreeScheme::kRfc9162, n, "other ");
    for (unsigned w : {0u, 2u, 4u}) {
      for (uint64_t missing : {uint64_t{0}, ChunkCount(n, w) / 2, ChunkCount(n, w) - 1}) {
        TreeAssembler a(TreeScheme::kRfc9162, HashAlgorithm::kSha256, TargetOf(source, w));
        for (uint64_t k = 0; k < a.chunks(); ++k) {
          if (k == missing) continue;
          ASSERT_EQ(a.Offer(ProveChunk(source, w, k)).kind, TreeAssembler::Verdict::Kind::kKept);
        }
        const TreeChunk honest = ProveChunk(source, w, missing);
        std::vector<std::pair<std::string, TreeChunk>> forgeries;
        TreeChunk c = honest;
        c.leaves[c.leaves.size() - 1] ^= 0x10;
        forgeries.push_back({"a wrong leaf", c});
        forgeries.push_back({"the chunk of another tree", ProveChunk(other, w, missing)});
        if (!honest.path.empty()) {
          c = honest;
          c.path.back().mutable_data()[0] ^= 1;
          forgeries.push_back({"a wrong path", c});
          c = honest;
          c.path.pop_back();
          forgeries.push_back({"a short path", c});
        }
        c = honest;
        c.leaves.resize(c.leaves.size() - 32);
        forgeries.push_back({"a leaf missing", c});
        for (const auto& [name, forged] : forgeries) {
          const auto v = a.Offer(forged);
          ASSERT_EQ(v.kind, TreeAssembler::Verdict::Kind::kRefused) << name << ", n " << n << " w " << w;
          ASSERT_TRUE(v.error.has_value());
          ASSERT_FALSE(a.Holds(missing));
          ASSERT_EQ(a.held(), a.chunks() - 1);
          ASSERT_EQ(a.Missing(4), std::vector<uint64_t>{missing});
        }
        ASSERT_EQ(a.Offer(honest).kind, TreeAssembler::Verdict::Kind::kKept);
        auto tree = a.Finish();
        ASSERT_TRUE(tree.ok()) << tree.error();
        ExpectSameNodes(*tree, source);
      }
    }
  }
}

TEST(TreeAssemblerTest, AHeldChunkIsNeverWrittenAgain) {
  const MerkleTree source = Built(TreeScheme::kRfc9162, 50), other = Built(TreeScheme::kRfc9162, 50, "other ");
  TreeAssembler a(TreeScheme::kRfc9162, HashAlgorithm::kSha256, TargetOf(source, 3));
  ASSERT_EQ(a.Offer(ProveChunk(source, 3, 2)).kind, TreeAssembler::Verdict::Kind::kKept);
  // A late answer to a request sent twice, and a forgery for a held chunk:
  // neither is checked, neither changes anything.
  EXPECT_EQ(a.Offer(ProveChunk(source, 3, 2)).kind, TreeAssembler::Verdict::Kind::kAlreadyHeld);
  EXPECT_EQ(a.Offer(ProveChunk(other, 3, 2)).kind, TreeAssembler::Verdict::Kind::kAlreadyHeld);
  // A malformed one is refused even for a held chunk: its shape alone shows
  // it is no honest answer.
  TreeChunk malformed = ProveChunk(source, 3, 2);
  malformed.path.clear();
  EXPECT_EQ(a.Offer(malformed).kind, TreeAssembler::Verdict::Kind::kRefused);
  for (uint64_t k = 0; k < a.chunks(); ++k) (void)a.Offer(ProveChunk(source, 3, k));
  auto tree = a.Finish();
  ASSERT_TRUE(tree.ok()) << tree.error();
  ExpectSameNodes(*tree, source);
}

TEST(TreeAssemblerTest, MissingListsLowestFirstAndLeavesOutWhatIsInFlight) {
  const MerkleTree source = Built(TreeScheme::kRfc9162, 100);
  TreeAssembler a(TreeScheme::kRfc9162, HashAlgorithm::kSha256, TargetOf(source, 3));  // 13 chunks
  ASSERT_EQ(a.chunks(), 13u);
  EXPECT_EQ(a.Missing(3), (std::vector<uint64_t>{0, 1, 2}));
  ASSERT_EQ(a.Offer(ProveChunk(source, 3, 0)).kind, TreeAssembler::Verdict::Kind::kKept);
  ASSERT_EQ(a.Offer(ProveChunk(source, 3, 2)).kind, TreeAssembler::Verdict::Kind::kKept);
  EXPECT_EQ(a.Missing(3), (std::vector<uint64_t>{1, 3, 4}));
  EXPECT_EQ(a.Missing(3, [](uint64_t k) { return k == 1 || k == 4; }), (std::vector<uint64_t>{3, 5, 6}));
  EXPECT_EQ(a.Missing(100).size(), 11u);
  EXPECT_EQ(a.held(), 2u);
}

TEST(TreeAssemblerTest, ALargeTreeAssemblesWithinItsOwnStorage) {
  const size_t n = 100003;
  TreeHasher th(TreeScheme::kRfc9162, HashAlgorithm::kSha256);
  const MerkleTree source = MerkleTree::Build(TreeScheme::kRfc9162, HashAlgorithm::kSha256,
                                              Concatenate(SyntheticLeaves(th, n)));
  TreeAssembler a(TreeScheme::kRfc9162, HashAlgorithm::kSha256, TargetOf(source, 10));
  // 2n - 1 digests and a bit per chunk, before any chunk arrives.
  EXPECT_LE(a.memory_bytes(), (2 * n - 1) * 32 + 64);
  for (uint64_t k : Shuffled(a.chunks(), 7)) ASSERT_EQ(a.Offer(ProveChunk(source, 10, k)).kind, TreeAssembler::Verdict::Kind::kKept);
  auto tree = a.Finish();
  ASSERT_TRUE(tree.ok()) << tree.error();
  EXPECT_EQ(tree->root(), source.root());
  EXPECT_EQ(tree->memory_bytes(), (2 * n - 1) * 32);
  std::vector<Digest> p1, p2;
  for (uint64_t i : {uint64_t{0}, uint64_t{4095}, uint64_t{65536}, uint64_t{n - 1}}) {
    tree->InclusionPath(i, &p1);
    source.InclusionPath(i, &p2);
    EXPECT_EQ(p1, p2) << i;
  }
}

TEST(TreeAssemblerTest, AChunkForAnotherWidthOrSizeIsRefused) {
  const MerkleTree source = Built(TreeScheme::kRfc9162, 64);
  TreeAssembler a(TreeScheme::kRfc9162, HashAlgorithm::kSha256, TargetOf(source, 3));
  auto v = a.Offer(ProveChunk(source, 4, 1));
  ASSERT_EQ(v.kind, TreeAssembler::Verdict::Kind::kRefused);
  EXPECT_EQ(v.error->failure, ChunkFailure::kWrongWidth);
  v = a.Offer(ProveChunk(Built(TreeScheme::kRfc9162, 65), 3, 1));
  ASSERT_EQ(v.kind, TreeAssembler::Verdict::Kind::kRefused);
  EXPECT_EQ(v.error->failure, ChunkFailure::kWrongTreeSize);
  EXPECT_EQ(a.held(), 0u);
}

}  // namespace
}  // namespace swarmproof
