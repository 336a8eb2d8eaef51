#include "merkle/inclusion_proof.h"

#include <gtest/gtest.h>

#include "merkle/test_util.h"

namespace swarmproof {
namespace {

using testing::Concatenate;
using testing::FlipBit;
using testing::SyntheticLeaves;

struct Fixture {
  explicit Fixture(size_t n, TreeScheme scheme = TreeScheme::kRfc9162)
      : th(scheme, HashAlgorithm::kSha256),
        leaves(SyntheticLeaves(th, n)),
        tree(MerkleTree::Build(scheme, HashAlgorithm::kSha256, Concatenate(leaves))) {}
  InclusionProof Proof(uint64_t m) {
    InclusionProof p{m, tree.size(), {}};
    tree.InclusionPath(m, &p.path);
    return p;
  }
  TreeHasher th;
  std::vector<Digest> leaves;
  MerkleTree tree;
};

TEST(InclusionProofTest, EveryProofOfEveryTreeTo300Verifies) {
  for (size_t n = 1; n <= 300; ++n) {
    Fixture f(n);
    for (uint64_t m = 0; m < n; ++m) {
      const InclusionProof p = f.Proof(m);
      ASSERT_EQ(p.path.size(), InclusionPathLength(m, n));
      const Status s = VerifyInclusion(f.th, f.leaves[m], p, f.tree.root());
      ASSERT_TRUE(s.ok()) << m << " of " << n << ": " << s.error();
    }
  }
}

const size_t kSizes[] = {1, 2, 3, 5, 6, 7, 8, 13, 16, 31, 64, 100, 255, 300};

TEST(InclusionProofTest, EverySingleBitChangeOfRootOrPathFails) {
  for (size_t n : kSizes) {
    Fixture f(n);
    for (uint64_t m : {uint64_t{0}, uint64_t(n / 2), uint64_t(n - 1)}) {
      InclusionProof p = f.Proof(m);
      const Digest root = f.tree.root();
      for (size_t bit = 0; bit < 256; ++bit) {
        ASSERT_TRUE(VerifyInclusion(f.th, f.leaves[m], p, FlipBit(root, bit)).Is(ErrorCode::kMismatch));
        ASSERT_TRUE(VerifyInclusion(f.th, FlipBit(f.leaves[m], bit), p, root).Is(ErrorCode::kMismatch));
        for (size_t e = 0; e < p.path.size(); ++e) {
          const Digest saved = p.path[e];
          p.path[e] = FlipBit(saved, bit);
          ASSERT_TRUE(VerifyInclusion(f.th, f.leaves[m], p, root).Is(ErrorCode::kMismatch))
              << n << " " << m << " " << e << " " << bit;
          p.path[e] = saved;
        }
      }
    }
  }
}

TEST(InclusionProofTest, EverySingleBitChangeOfIndexFails) {
  for (size_t n : kSizes) {
    Fixture f(n);
    for (uint64_t m = 0; m < n; ++m) {
      InclusionProof p = f.Proof(m);
      for (int bit = 0; bit < 64; ++bit) {
        p.index = m ^ (uint64_t{1} << bit);
        ASSERT_FALSE(VerifyInclusion(f.th, f.leaves[m], p, f.tree.root()).ok()) << m << " of " << n << " bit " << bit;
      }
    }
  }
}

// The path alone cannot always tell two sizes apart (leaf 0 of a tree of 6
// has three right-hand siblings, as in a tree of 7), which is why RFC 9162
// verifiers take the size from a trusted tree head. A changed size must fail
// whenever it changes the path's length or the sides of its siblings; the
// mission layer (MissionTree::Verify) then binds the size itself.
TEST(InclusionProofTest, SizeChangesFailUnlessThePathShapeIsIdentical) {
  auto shape = [](uint64_t m, uint64_t n) {
    std::vector<int> sides;
    for (uint64_t count = n; count > 1; count = (count + 1) / 2, m >>= 1) {
      if ((m ^ 1) < count) sides.push_back(static_cast<int>(m & 1));
    }
    return sides;
  };
  size_t rejected = 0, tried = 0;
  for (size_t n : kSizes) {
    Fixture f(n);
    for (uint64_t m = 0; m < n; ++m) {
      InclusionProof p = f.Proof(m);
      for (int bit = 0; bit < 64; ++bit) {
        p.size = n ^ (uint64_t{1} << bit);
        const bool ok = VerifyInclusion(f.th, f.leaves[m], p, f.tree.root()).ok();
        ++tried;
        rejected += ok ? 0 : 1;
        if (m < p.size && shape(m, p.size) != shape(m, n)) {
          ASSERT_FALSE(ok) << m << " of " << n << " as " << p.size;
        }
        if (ok) {
          ASSERT_EQ(shape(m, p.size), shape(m, n));
        }
      }
    }
  }
  EXPECT_GT(rejected, tried * 9 / 10);
}

TEST(InclusionProofTest, WrongLengthPathsFailWithAReason) {
  Fixture f(13);
  InclusionProof p = f.Proof(4);
  const Digest extra = f.leaves[0];
  p.path.push_back(extra);
  auto s = VerifyInclusion(f.th, f.leaves[4], p, f.tree.root());
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().find("needs"), std::string::npos) << s.error();
  // Malformed, not merely wrong: no root was computed to compare.
  EXPECT_EQ(s.code(), ErrorCode::kInvalidArgument);
  p.path.pop_back();
  p.path.pop_back();
  EXPECT_FALSE(VerifyInclusion(f.th, f.leaves[4], p, f.tree.root()).ok());
  p = f.Proof(4);
  p.path.clear();
  EXPECT_FALSE(VerifyInclusion(f.th, f.leaves[4], p, f.tree.root()).ok());
}

TEST(InclusionProofTest, DegenerateClaimsFail) {
  Fixture f(4);
  InclusionProof p = f.Proof(1);
  p.size = 0;
  EXPECT_FALSE(VerifyInclusion(f.th, f.leaves[1], p, f.tree.root()).ok());
  p = f.Proof(1);
  p.index = 4;
  EXPECT_FALSE(VerifyInclusion(f.th, f.leaves[1], p, f.tree.root()).ok());
  p = f.Proof(1);
  p.path[0] = Digest(std::span<const uint8_t>(f.leaves[0].data(), 16));  // short digest
  EXPECT_FALSE(VerifyInclusion(f.th, f.leaves[1], p, f.tree.root()).ok());
  EXPECT_TRUE(VerifyInclusion(f.th, f.leaves[1], p, f.tree.root()).Is(ErrorCode::kInvalidArgument));
  // A proof taken from another leaf does not prove this one.
  EXPECT_TRUE(VerifyInclusion(f.th, f.leaves[2], f.Proof(1), f.tree.root()).Is(ErrorCode::kMismatch));
}

// Found by tests/fuzz (inclusion_proof): the level count (count + 1) / 2
// overflowed at size 2^64 - 1, giving a path length of 1 instead of 64.
// RFC 9162's PATH(m, D[n]) first splits 2^64 - 1 leaves at k = 2^63.
TEST(InclusionProofTest, PathLengthAtTheLargestSizeHasEveryLevel) {
  constexpr uint64_t kMax = ~uint64_t{0};
  EXPECT_EQ(InclusionPathLength(0, kMax), 64u);         // one split, then a full tree of 2^63
  EXPECT_EQ(InclusionPathLength(255, kMax), 64u);
  EXPECT_EQ(InclusionPathLength(kMax - 1, kMax), 63u);  // the last leaf: 2^64 - 1, 2^63 - 1, ..., 1
  EXPECT_EQ(InclusionPathLength(0, kMax - 1), 64u);
  EXPECT_EQ(InclusionPathLength(0, uint64_t{1} << 63), 63u);
}

// The second-preimage attack that RFC 9162's prefixes exist to stop: present
// the two children of an interior node as 64 bytes of leaf data, claiming a
// tree half the size. Under `paper` the leaf hash of those bytes is the
// interior node itself, so the forged proof verifies; under rfc9162 it fails.
TEST(InclusionProofTest, InteriorNodeAsLeafSucceedsOnlyWithoutDomainSeparation) {
  for (auto scheme : {TreeScheme::kPaper, TreeScheme::kRfc9162}) {
    Fixture f(8, scheme);
    std::vector<uint8_t> forged_leaf_data = Concatenate({f.leaves[0], f.leaves[1]});
    const Digest forged_leaf = f.th.LeafHash(forged_leaf_data);
    // Leaf 0 of a 4-leaf tree whose leaves are the 8-leaf tree's level 1.
    InclusionProof forged{0, 4, {}};
    forged.path.push_back(Digest({f.tree.Node(1, 1), 32}));
    forged.path.push_back(Digest({f.tree.Node(2, 1), 32}));
    const bool accepted = VerifyInclusion(f.th, forged_leaf, forged, f.tree.root()).ok();
    EXPECT_EQ(accepted, scheme == TreeScheme::kPaper) << TreeSchemeName(scheme);
  }
}

}  // namespace
}  // namespace swarmproof
