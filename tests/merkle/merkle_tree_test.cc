#include "merkle/merkle_tree.h"

#include <gtest/gtest.h>

#include <string>

#include "merkle/test_util.h"

namespace swarmproof {
namespace {

using test_support::Concatenate;
using test_support::CtTree;
using test_support::kCtRoots;
using test_support::ReferencePath;
using test_support::ReferenceRoot;
using test_support::SyntheticLeaves;

TEST(MerkleTreeTest, CertificateTransparencyRoots) {
  for (size_t n = 1; n <= 8; ++n) EXPECT_EQ(CtTree(n).root().hex(), kCtRoots[n - 1]) << "size " << n;
}

TEST(MerkleTreeTest, CertificateTransparencyPaths) {
  struct Case {
    uint64_t index, size;
    std::vector<const char*> path;
  };
  const Case cases[] = {
      {0, 8,
       {"96a296d224f285c67bee93c30f8a309157f0daa35dc5b87e410b78630a09cfc7",
        "5f083f0a1a33ca076a95279832580db3e0ef4584bdff1f54c8a360f50de3031e",
        "6b47aaf29ee3c2af9af889bc1fb9254dabd31177f16232dd6aab035ca39bf6e4"}},
      {5, 8,
       {"bc1a0643b12e4d2d7c77918f44e0f4f79a838b6cf9ec5b5c283e1f4d88599e6b",
        "ca854ea128ed050b41b35ffc1b87b8eb2bde461e9e3b5596ece6b9d5975a0ae0",
        "d37ee418976dd95753c1c73862b9398fa2a2cf9b4ff0fdfe8b30cd95209614b7"}},
      {2, 3, {"fac54203e7cc696cf0dfcb42c92a1d9dbaf70ad9e621f4bd8d98662f00e3c125"}},
      {1, 5,
       {"6e340b9cffb37a989ca544e6bb780a2c78901d3fb33738768511a30617afa01d",
        "5f083f0a1a33ca076a95279832580db3e0ef4584bdff1f54c8a360f50de3031e",
        "bc1a0643b12e4d2d7c77918f44e0f4f79a838b6cf9ec5b5c283e1f4d88599e6b"}},
      {4, 5, {"d37ee418976dd95753c1c73862b9398fa2a2cf9b4ff0fdfe8b30cd95209614b7"}},
      {6, 7,
       {"0ebc5d3437fbe2db158b9f126a1d118e308181031d0a949f8dededebc558ef6a",
        "d37ee418976dd95753c1c73862b9398fa2a2cf9b4ff0fdfe8b30cd95209614b7"}},
  };
  for (const Case& c : cases) {
    std::vector<Digest> path;
    CtTree(c.size).InclusionPath(c.index, &path);
    ASSERT_EQ(path.size(), c.path.size()) << c.index << " of " << c.size;
    for (size_t i = 0; i < path.size(); ++i) EXPECT_EQ(path[i].hex(), c.path[i]) << c.index << " of " << c.size;
  }
}

// The flat tree with promoted nodes must have RFC 9162's recursive shape.
TEST(MerkleTreeTest, MatchesRecursiveDefinitionForEverySizeTo300) {
  for (auto scheme : {TreeScheme::kRfc9162, TreeScheme::kPaper}) {
    TreeHasher th(scheme, HashAlgorithm::kSha256);
    for (size_t n = 1; n <= 300; ++n) {
      const auto leaves = SyntheticLeaves(th, n);
      const MerkleTree t = MerkleTree::Build(scheme, HashAlgorithm::kSha256, Concatenate(leaves));
      ASSERT_EQ(t.size(), n);
      ASSERT_EQ(t.root(), ReferenceRoot(th, leaves, 0, n)) << "size " << n;
      std::vector<Digest> path;
      for (size_t m = 0; m < n; ++m) {
        t.InclusionPath(m, &path);
        ASSERT_EQ(path, ReferencePath(th, leaves, m, 0, n)) << m << " of " << n;
        ASSERT_EQ(t.leaf(m), leaves[m]);
      }
    }
  }
}

TEST(MerkleTreeTest, DepthAndMemory) {
  TreeHasher th(TreeScheme::kRfc9162, HashAlgorithm::kSha256);
  for (size_t n : {1, 2, 3, 4, 5, 7, 8, 9, 1000, 7541}) {
    const MerkleTree t = MerkleTree::Build(TreeScheme::kRfc9162, HashAlgorithm::kSha256,
                                           Concatenate(SyntheticLeaves(th, n)));
    size_t depth = 0;
    while ((size_t{1} << depth) < n) ++depth;
    EXPECT_EQ(t.depth(), depth) << n;
    // 2n - 1 digests: at most 2n x 32 bytes, the goal for a robot's copy.
    EXPECT_EQ(t.memory_bytes(), (2 * n - 1) * 32) << n;
  }
}

TEST(MerkleTreeTest, ParallelBuildEqualsSerialBuild) {
  TreeHasher th(TreeScheme::kRfc9162, HashAlgorithm::kSha256);
  for (size_t n : {8191, 8192, 20001}) {
    const auto leaves = Concatenate(SyntheticLeaves(th, n));
    const MerkleTree serial = MerkleTree::Build(TreeScheme::kRfc9162, HashAlgorithm::kSha256, leaves, 1);
    const MerkleTree parallel = MerkleTree::Build(TreeScheme::kRfc9162, HashAlgorithm::kSha256, leaves, 2);
    EXPECT_EQ(serial.root(), parallel.root()) << n;
  }
}

TEST(MerkleTreeTest, LargerHashesBuildTrees) {
  for (auto a : {HashAlgorithm::kSha3_256, HashAlgorithm::kSha512}) {
    TreeHasher th(TreeScheme::kRfc9162, a);
    const auto leaves = SyntheticLeaves(th, 37);
    const MerkleTree t = MerkleTree::Build(TreeScheme::kRfc9162, a, Concatenate(leaves));
    EXPECT_EQ(t.root(), ReferenceRoot(th, leaves, 0, 37));
    EXPECT_EQ(t.root().size(), DigestSize(a));
  }
}

}  // namespace
}  // namespace swarmproof
