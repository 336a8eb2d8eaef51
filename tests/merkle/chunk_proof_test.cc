#include "merkle/chunk_proof.h"

#include <gtest/gtest.h>

#include <functional>
#include <optional>
#include <string>

#include "merkle/inclusion_proof.h"
#include "merkle/test_util.h"

namespace swarmproof {
namespace {

using test_support::Concatenate;
using test_support::FlipBit;
using test_support::ReferencePath;
using test_support::ReferenceRoot;
using test_support::SyntheticLeaves;

struct Fixture {
  Fixture(size_t n, TreeScheme scheme, const std::string& salt = "")
      : th(scheme, HashAlgorithm::kSha256), leaves(Leaves(th, n, salt)),
        tree(MerkleTree::Build(scheme, HashAlgorithm::kSha256, Concatenate(leaves))) {}
  static std::vector<Digest> Leaves(TreeHasher& hasher, size_t n, const std::string& salt) {
    if (salt.empty()) return SyntheticLeaves(hasher, n);
    std::vector<Digest> out;
    for (size_t i = 0; i < n; ++i) {
      const std::string data = salt + std::to_string(i);
      out.push_back(hasher.LeafHash({reinterpret_cast<const uint8_t*>(data.data()), data.size()}));
    }
    return out;
  }
  ChunkTarget Target(unsigned w) const { return {tree.root(), tree.size(), w}; }
  TreeHasher th;
  std::vector<Digest> leaves;
  MerkleTree tree;
};

// The widths tried: one leaf, two, and wider than many of the trees.
constexpr unsigned kWidths[] = {0, 1, 2, 3, 5, 9};

// A chunk's path is the top of the inclusion path of its first leaf: the
// siblings inside the chunk's subtree come first, then those above it.
// Checked against the recursive reference (test_util.h), which shares no
// code with the library, and the chunk's leaves against the leaves built.
TEST(ChunkProofTest, HonestChunksOfEveryTreeTo300VerifyUnderBothSchemes) {
  size_t checked = 0;
  for (TreeScheme scheme : {TreeScheme::kRfc9162, TreeScheme::kPaper}) {
    for (size_t n = 1; n <= 300; ++n) {
      Fixture f(n, scheme);
      ASSERT_EQ(f.tree.root(), ReferenceRoot(f.th, f.leaves, 0, n));
      for (unsigned w : kWidths) {
        const uint64_t chunks = ChunkCount(n, w);
        ASSERT_EQ(chunks, (n + (size_t{1} << w) - 1) >> w);
        uint64_t leaves_seen = 0;
        for (uint64_t k = 0; k < chunks; ++k) {
          const TreeChunk c = ProveChunk(f.tree, w, k);
          const uint64_t begin = k << w, count = ChunkLeafCount(n, w, k);
          ASSERT_EQ(begin, leaves_seen);
          leaves_seen += count;
          ASSERT_EQ(c.leaves, Concatenate(std::vector<Digest>(f.leaves.begin() + begin, f.leaves.begin() + begin + count)));
          // The recursive reference is O(n) a path; past 64 leaves the
          // tree's own inclusion path, which MerkleTreeTest checks against
          // it for every leaf of every size to 300, stands in for it.
          std::vector<Digest> full;
          if (n <= 64) full = ReferencePath(f.th, f.leaves, begin, 0, n);
          else f.tree.InclusionPath(begin, &full);
          const size_t inside = InclusionPathLength(0, count);
          ASSERT_EQ(c.path, std::vector<Digest>(full.begin() + inside, full.end()))
              << TreeSchemeName(scheme) << " n " << n << " w " << w << " k " << k;
          ASSERT_EQ(c.path.size(), ChunkPathLength(n, w, k));
          const auto e = CheckChunk(f.th, c, f.Target(w));
          ASSERT_FALSE(e.has_value()) << TreeSchemeName(scheme) << " n " << n << " w " << w << " k " << k << ": "
                                      << e->message;
          ++checked;
        }
        ASSERT_EQ(leaves_seen, n);
      }
    }
  }
  EXPECT_GT(checked, 20000u);
}

TEST(ChunkProofTest, LargerHashesToo) {
  for (HashAlgorithm a : {HashAlgorithm::kSha3_256, HashAlgorithm::kSha512}) {
    TreeHasher th(TreeScheme::kRfc9162, a);
    const MerkleTree tree = MerkleTree::Build(TreeScheme::kRfc9162, a, Concatenate(SyntheticLeaves(th, 77)));
    for (uint64_t k = 0; k < ChunkCount(77, 3); ++k) {
      EXPECT_TRUE(VerifyChunk(th, ProveChunk(tree, 3, k), {tree.root(), 77, 3}).ok()) << k;
    }
  }
}

struct Mutation {
  std::string name;
  std::function<bool(TreeChunk&, ChunkTarget&)> apply;  // false: does not apply to this chunk
  std::optional<ChunkFailure> failure;                   // where the reason does not depend on the case
};

std::vector<Mutation> Mutations(const Fixture& other_tree) {
  using F = ChunkFailure;
  std::vector<Mutation> out = {
      {"tree size + 1", [](TreeChunk& c, ChunkTarget&) { return ++c.tree_size, true; }, F::kWrongTreeSize},
      {"tree size - 1", [](TreeChunk& c, ChunkTarget&) { return --c.tree_size, true; }, F::kWrongTreeSize},
      {"width + 1", [](TreeChunk& c, ChunkTarget&) { return ++c.chunk_log2, true; }, F::kWrongWidth},
      {"width - 1", [](TreeChunk& c, ChunkTarget&) { return c.chunk_log2 > 0 && (--c.chunk_log2, true); }, F::kWrongWidth},
      {"index + 1", [](TreeChunk& c, ChunkTarget&) { return ++c.index, true; }, std::nullopt},
      {"index - 1", [](TreeChunk& c, ChunkTarget&) { return c.index > 0 && (--c.index, true); }, std::nullopt},
      {"index far out", [](TreeChunk& c, ChunkTarget&) { return c.index += uint64_t{1} << 40, true; }, F::kIndexOutOfRange},
      {"last leaf dropped", [](TreeChunk& c, ChunkTarget&) {
         c.leaves.resize(c.leaves.size() - 32);
         return true;
       }, F::kWrongLeafCount},
      {"a leaf added", [](TreeChunk& c, ChunkTarget&) {
         c.leaves.insert(c.leaves.end(), c.leaves.begin(), c.leaves.begin() + 32);
         return true;
       }, F::kWrongLeafCount},
      {"one byte short", [](TreeChunk& c, ChunkTarget&) { return c.leaves.pop_back(), true; }, F::kWrongLeafCount},
      {"path truncated", [](TreeChunk& c, ChunkTarget&) { return !c.path.empty() && (c.path.pop_back(), true); },
       F::kPathTooShort},
      {"path's first element dropped", [](TreeChunk& c, ChunkTarget&) {
         if (c.path.empty()) return false;
         c.path.erase(c.path.begin());
         return true;
       }, F::kPathTooShort},
      {"path extended by the root", [](TreeChunk& c, ChunkTarget& t) { return c.path.push_back(t.root), true; },
       F::kPathTooLong},
      {"path element short", [](TreeChunk& c, ChunkTarget&) {
         if (c.path.empty()) return false;
         c.path[0] = Digest(c.path[0].span().first(31));
         return true;
       }, F::kBadDigestSize},
      {"path elements swapped", [](TreeChunk& c, ChunkTarget&) {
         if (c.path.size() < 2 || c.path[0] == c.path[1]) return false;
         std::swap(c.path[0], c.path[1]);
         return true;
       }, F::kRootMismatch},
      {"leaves reversed", [](TreeChunk& c, ChunkTarget&) {
         if (c.leaves.size() < 64) return false;
         std::vector<uint8_t> r;
         for (size_t i = c.leaves.size(); i >= 32; i -= 32) r.insert(r.end(), c.leaves.begin() + (i - 32), c.leaves.begin() + i);
         c.leaves = r;
         return true;
       }, F::kRootMismatch},
      {"signed root another", [](TreeChunk&, ChunkTarget& t) { return t.root = FlipBit(t.root, 200), true; },
       F::kRootMismatch},
      // The same place in another tree of the same size: its own leaves and
      // path, honest there, lead to the other root.
      {"the chunk of another tree", [&other_tree](TreeChunk& c, ChunkTarget&) {
         if (other_tree.tree.size() != c.tree_size) return false;
         c = ProveChunk(other_tree.tree, c.chunk_log2, c.index);
         return true;
       }, F::kRootMismatch},
      {"another tree's leaves on this path", [&other_tree](TreeChunk& c, ChunkTarget&) {
         if (other_tree.tree.size() != c.tree_size) return false;
         c.leaves = ProveChunk(other_tree.tree, c.chunk_log2, c.index).leaves;
         return true;
       }, F::kRootMismatch},
      {"another tree's path under these leaves", [&other_tree](TreeChunk& c, ChunkTarget&) {
         if (other_tree.tree.size() != c.tree_size || c.path.empty()) return false;
         c.path = ProveChunk(other_tree.tree, c.chunk_log2, c.index).path;
         return true;
       }, F::kRootMismatch},
  };
  // Every byte of every leaf and every path entry, one at a time.
  for (size_t byte = 0; byte < 32; ++byte) {
    for (size_t leaf = 0; leaf < 8; ++leaf) {
      out.push_back({"byte " + std::to_string(byte) + " of leaf " + std::to_string(leaf),
                     [leaf, byte](TreeChunk& c, ChunkTarget&) {
                       if ((leaf + 1) * 32 > c.leaves.size()) return false;
                       c.leaves[leaf * 32 + byte] ^= 0x01;
                       return true;
                     }, F::kRootMismatch});
    }
    for (size_t e = 0; e < 9; ++e) {
      out.push_back({"byte " + std::to_string(byte) + " of path entry " + std::to_string(e),
                     [e, byte](TreeChunk& c, ChunkTarget&) {
                       if (e >= c.path.size()) return false;
                       c.path[e].mutable_data()[byte] ^= 0x80;
                       return true;
                     }, F::kRootMismatch});
    }
  }
  return out;
}

TEST(ChunkProofTest, EveryMutationOfAnHonestChunkIsRefusedWithItsReason) {
  size_t applied = 0;
  for (TreeScheme scheme : {TreeScheme::kRfc9162, TreeScheme::kPaper}) {
    for (size_t n : {1, 2, 3, 5, 8, 13, 31, 64, 100, 257}) {
      Fixture f(n, scheme), other(n, scheme, "other ");
      const std::vector<Mutation> mutations = Mutations(other);
      for (unsigned w : {0u, 2u, 3u, 9u}) {
        for (uint64_t k = 0; k < ChunkCount(n, w); ++k) {
          const TreeChunk honest = ProveChunk(f.tree, w, k);
          ASSERT_FALSE(CheckChunk(f.th, honest, f.Target(w)).has_value());
          for (const Mutation& mu : mutations) {
            TreeChunk c = honest;
            ChunkTarget t = f.Target(w);
            if (!mu.apply(c, t)) continue;
            ++applied;
            const auto e = CheckChunk(f.th, c, t);
            ASSERT_TRUE(e.has_value()) << mu.name << " of chunk " << k << " (w " << w << ", n " << n << ", "
                                       << TreeSchemeName(scheme) << ") was accepted";
            if (mu.failure) {
              ASSERT_EQ(e->failure, *mu.failure) << mu.name << " of chunk " << k << " (w " << w << ", n " << n
                                                 << "): " << e->message;
            }
            EXPECT_FALSE(e->message.empty());
          }
        }
      }
    }
  }
  EXPECT_GT(applied, 50000u);
}

// Under `paper` an interior node is the leaf hash of its children's 64
// bytes. A chunk of width 1 whose two leaves are replaced by their parent
// would, as a "leaf", hash to the same subtree root from a count of one; the
// count is fixed by the width, so it is refused under both schemes.
TEST(ChunkProofTest, AnInteriorNodePassedOffAsTheChunksLeavesIsRefused) {
  for (TreeScheme scheme : {TreeScheme::kRfc9162, TreeScheme::kPaper}) {
    Fixture f(16, scheme);
    TreeChunk c = ProveChunk(f.tree, 1, 3);
    TreeHasher th(scheme, HashAlgorithm::kSha256);
    const Digest parent({f.tree.Node(1, 3), 32});
    // What the forger would want: the parent, posing as the leaf data.
    if (scheme == TreeScheme::kPaper) {
      ASSERT_EQ(th.LeafHash(c.leaves), parent);
    }
    c.leaves.assign(parent.data(), parent.data() + 32);
    const auto e = CheckChunk(f.th, c, f.Target(1));
    ASSERT_TRUE(e.has_value());
    EXPECT_EQ(e->failure, ChunkFailure::kWrongLeafCount) << e->message;
  }
}

TEST(ChunkProofTest, ATreeShallowerThanTheWidthIsOneChunkUnderTheRoot) {
  Fixture f(5, TreeScheme::kRfc9162);
  EXPECT_EQ(ChunkCount(5, 9), 1u);
  const TreeChunk c = ProveChunk(f.tree, 9, 0);
  EXPECT_TRUE(c.path.empty());
  EXPECT_EQ(c.leaves.size(), 5u * 32);
  EXPECT_TRUE(VerifyChunk(f.th, c, f.Target(9)).ok());
}

TEST(ChunkProofTest, StatusCodesTellMalformedFromMismatched) {
  Fixture f(40, TreeScheme::kRfc9162);
  TreeChunk c = ProveChunk(f.tree, 2, 4);
  c.leaves[0] ^= 1;
  const Status mismatch = VerifyChunk(f.th, c, f.Target(2));
  EXPECT_TRUE(mismatch.Is(ErrorCode::kMismatch)) << mismatch.error();
  EXPECT_NE(mismatch.error().find("root mismatch"), std::string::npos) << mismatch.error();
  c.path.pop_back();
  const Status malformed = VerifyChunk(f.th, c, f.Target(2));
  EXPECT_TRUE(malformed.Is(ErrorCode::kInvalidArgument)) << malformed.error();
  EXPECT_NE(malformed.error().find("path too short"), std::string::npos) << malformed.error();
}

}  // namespace
}  // namespace swarmproof
