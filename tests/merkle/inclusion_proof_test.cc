#include "merkle/inclusion_proof.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <utility>

#include "merkle/test_util.h"

namespace swarmproof {
namespace {

using test_support::Concatenate;
using test_support::FlipBit;
using test_support::SyntheticLeaves;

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

// ---- Named mutations of a valid proof (the idea of transparency-dev/merkle's
// corrupted inclusion probes): every proof of trees of several sizes, each
// mutated in each of the ways below, must fail, with the reason where the
// API reports one; the unmutated proof, the control, must pass.

// What a verifier is handed.
struct Probe {
  Digest leaf;
  InclusionProof proof;
  Digest root;
};

// The sides of the siblings on leaf m's path in a tree of n leaves (1: the
// sibling is on the left), bottom up.
std::vector<int> PathShape(uint64_t m, uint64_t n) {
  std::vector<int> sides;
  for (uint64_t count = n; count > 1; count = (count + 1) / 2, m >>= 1) {
    if ((m ^ 1) < count) sides.push_back(static_cast<int>(m & 1));
  }
  return sides;
}

struct Mutation {
  const char* name;
  // The mutated probe, or nullopt where the mutation does not apply (it
  // would leave the probe as it is, e.g. swapping hashes of a 1-hash path).
  std::function<std::optional<Probe>(const Probe& valid, TreeHasher& th, const std::vector<Digest>& leaves)> apply;
  // A part of the reason VerifyInclusion must give; nullptr where the
  // reason depends on the case.
  const char* reason;
  // Size changes verify where they leave the path's shape as it is (RFC 9162
  // takes the size from a trusted tree head; MissionTree::Verify binds its
  // own): for these, failure is required exactly where the shape changes.
  bool fails_unless_same_shape = false;
};

constexpr const char* kWrongLength = "needs";
constexpr const char* kOutside = "outside a tree";
constexpr const char* kWrongRoot = "leads to root";

std::vector<Mutation> Mutations() {
  using Leaves = std::vector<Digest>;
  auto with = [](const Probe& v, auto change) -> std::optional<Probe> {
    Probe p = v;
    if (!change(p)) return std::nullopt;
    return p;
  };
  return {
      {"index + 1", [with](const Probe& v, TreeHasher&, const Leaves&) {
         return with(v, [](Probe& p) { return ++p.proof.index, true; }); }, nullptr},
      {"index - 1", [with](const Probe& v, TreeHasher&, const Leaves&) {
         return with(v, [](Probe& p) { return --p.proof.index, true; }); },  // from 0: wraps to 2^64 - 1
       nullptr},
      {"index = size", [with](const Probe& v, TreeHasher&, const Leaves&) {
         return with(v, [](Probe& p) { return p.proof.index = p.proof.size, true; }); }, kOutside},
      {"index = 2^64 - 1", [with](const Probe& v, TreeHasher&, const Leaves&) {
         return with(v, [](Probe& p) { return p.proof.index = ~uint64_t{0}, true; }); }, kOutside},
      {"size + 1", [with](const Probe& v, TreeHasher&, const Leaves&) {
         return with(v, [](Probe& p) { return ++p.proof.size, true; }); }, nullptr, true},
      {"size - 1", [with](const Probe& v, TreeHasher&, const Leaves&) {
         return with(v, [](Probe& p) { return --p.proof.size, true; }); }, nullptr, true},
      // Doubling adds a level under every leaf: always a length mismatch.
      {"size doubled", [with](const Probe& v, TreeHasher&, const Leaves&) {
         return with(v, [](Probe& p) { return p.proof.size *= 2, true; }); }, kWrongLength},
      {"size 0", [with](const Probe& v, TreeHasher&, const Leaves&) {
         return with(v, [](Probe& p) { return p.proof.size = 0, true; }); }, "tree size is 0"},
      {"path truncated", [with](const Probe& v, TreeHasher&, const Leaves&) {
         return with(v, [](Probe& p) { return !p.proof.path.empty() && (p.proof.path.pop_back(), true); }); },
       kWrongLength},
      {"first path hash dropped", [with](const Probe& v, TreeHasher&, const Leaves&) {
         return with(v, [](Probe& p) {
           return !p.proof.path.empty() && (p.proof.path.erase(p.proof.path.begin()), true);
         }); }, kWrongLength},
      {"path extended with an extra hash", [with](const Probe& v, TreeHasher&, const Leaves& leaves) {
         return with(v, [&](Probe& p) { return p.proof.path.push_back(leaves[0]), true; }); }, kWrongLength},
      {"path extended with the root", [with](const Probe& v, TreeHasher&, const Leaves&) {
         return with(v, [](Probe& p) { return p.proof.path.push_back(p.root), true; }); }, kWrongLength},
      {"root prepended to the path", [with](const Probe& v, TreeHasher&, const Leaves&) {
         return with(v, [](Probe& p) { return p.proof.path.insert(p.proof.path.begin(), p.root), true; }); },
       kWrongLength},
      {"empty path when size > 1", [with](const Probe& v, TreeHasher&, const Leaves&) {
         return with(v, [](Probe& p) { return p.proof.size > 1 && (p.proof.path.clear(), true); }); }, kWrongLength},
      {"first two path hashes swapped", [with](const Probe& v, TreeHasher&, const Leaves&) {
         return with(v, [](Probe& p) {
           auto& path = p.proof.path;
           return path.size() >= 2 && !(path[0] == path[1]) && (std::swap(path[0], path[1]), true);
         }); }, kWrongRoot},
      {"first and last path hashes swapped", [with](const Probe& v, TreeHasher&, const Leaves&) {
         return with(v, [](Probe& p) {
           auto& path = p.proof.path;
           return path.size() >= 3 && !(path.front() == path.back()) && (std::swap(path.front(), path.back()), true);
         }); }, kWrongRoot},
      {"first path hash flipped", [with](const Probe& v, TreeHasher&, const Leaves&) {
         return with(v, [](Probe& p) {
           return !p.proof.path.empty() && (p.proof.path.front() = FlipBit(p.proof.path.front(), 3), true);
         }); }, kWrongRoot},
      {"last path hash flipped", [with](const Probe& v, TreeHasher&, const Leaves&) {
         return with(v, [](Probe& p) {
           return !p.proof.path.empty() && (p.proof.path.back() = FlipBit(p.proof.path.back(), 255), true);
         }); }, kWrongRoot},
      {"path hash of 16 bytes", [with](const Probe& v, TreeHasher&, const Leaves&) {
         return with(v, [](Probe& p) {
           return !p.proof.path.empty() &&
                  (p.proof.path.back() = Digest(std::span<const uint8_t>(p.proof.path.back().data(), 16)), true);
         }); }, "path element has"},
      {"leaf hash flipped", [with](const Probe& v, TreeHasher&, const Leaves&) {
         return with(v, [](Probe& p) { return p.leaf = FlipBit(p.leaf, 0), true; }); }, kWrongRoot},
      {"leaf hash of 16 bytes", [with](const Probe& v, TreeHasher&, const Leaves&) {
         return with(v, [](Probe& p) { return p.leaf = Digest(std::span<const uint8_t>(p.leaf.data(), 16)), true; }); },
       "leaf hash has"},
      // In a tree of one leaf the root is the leaf: nothing changes there.
      {"leaf replaced by the root", [with](const Probe& v, TreeHasher&, const Leaves&) {
         return with(v, [](Probe& p) { return !(p.leaf == p.root) && (p.leaf = p.root, true); }); }, kWrongRoot},
      {"another leaf's hash", [with](const Probe& v, TreeHasher&, const Leaves& leaves) {
         return with(v, [&](Probe& p) {
           return leaves.size() > 1 && (p.leaf = leaves[(p.proof.index + 1) % leaves.size()], true);
         }); }, kWrongRoot},
      {"root flipped", [with](const Probe& v, TreeHasher&, const Leaves&) {
         return with(v, [](Probe& p) { return p.root = FlipBit(p.root, 7), true; }); }, kWrongRoot},
      // The second-preimage forgery: the leaf's parent presented as a leaf
      // of the tree one level up (its two children as 64 bytes of leaf
      // data), at index m / 2 of ceil(n / 2), with the path above it. Only
      // RFC 9162's leaf prefix stops it (the paper scheme accepts it, see
      // InteriorNodeMutationIsAWellFormedForgery).
      {"interior node given as leaf", [with](const Probe& v, TreeHasher& th, const Leaves& leaves) {
         return with(v, [&](Probe& p) {
           const uint64_t m = p.proof.index, n = p.proof.size;
           if ((m ^ 1) >= n) return false;  // no sibling at the bottom: no parent of two leaves
           const uint64_t left = m & ~uint64_t{1};
           const std::vector<uint8_t> data = Concatenate({leaves[left], leaves[left + 1]});
           p.leaf = th.LeafHash(data);
           p.proof.index = m / 2;
           p.proof.size = (n + 1) / 2;
           p.proof.path.erase(p.proof.path.begin());
           return true;
         }); }, kWrongRoot},
  };
}

const size_t kMutationSizes[] = {1, 2, 3, 5, 7, 8, 16, 17, 100};

TEST(InclusionProofMutationTest, EveryNamedMutationOfEveryProofFailsAndTheControlPasses) {
  const std::vector<Mutation> mutations = Mutations();
  std::map<std::string, size_t> applied, verified_same_shape;
  for (size_t n : kMutationSizes) {
    Fixture f(n);
    for (uint64_t m = 0; m < n; ++m) {
      const Probe valid{f.leaves[m], f.Proof(m), f.tree.root()};
      const Status control = VerifyInclusion(f.th, valid.leaf, valid.proof, valid.root);
      ASSERT_TRUE(control.ok()) << "control, leaf " << m << " of " << n << ": " << control.error();
      for (const Mutation& mutation : mutations) {
        const std::optional<Probe> probe = mutation.apply(valid, f.th, f.leaves);
        if (!probe) continue;
        ++applied[mutation.name];
        const Status s = VerifyInclusion(f.th, probe->leaf, probe->proof, probe->root);
        const std::string where = std::string(mutation.name) + ", leaf " + std::to_string(m) + " of " + std::to_string(n);
        if (mutation.fails_unless_same_shape) {
          const bool same_shape = probe->proof.index < probe->proof.size &&
                                  PathShape(probe->proof.index, probe->proof.size) == PathShape(m, n);
          EXPECT_EQ(s.ok(), same_shape) << where;
          if (s.ok()) ++verified_same_shape[mutation.name];
          continue;
        }
        if (!s.ok() && mutation.reason != nullptr) {
          EXPECT_NE(s.error().find(mutation.reason), std::string::npos) << where << ": " << s.error();
        }
        EXPECT_FALSE(s.ok()) << where;
      }
    }
  }
  // Every mutation was really tried, on many proofs (159 proofs in all).
  for (const Mutation& mutation : mutations) EXPECT_GE(applied[mutation.name], 100u) << mutation.name;
  // Both outcomes of a size change occur: most proofs keep their shape at
  // size +- 1 (only the right edge of a tree changes), which is exactly why
  // a verifier must bind the size itself.
  for (const char* name : {"size + 1", "size - 1"}) {
    EXPECT_GT(verified_same_shape[name], 0u) << name;
    EXPECT_LT(verified_same_shape[name], applied[name]) << name;
  }
}

// The forgery above is well formed: with no domain separation (the paper's
// scheme) it verifies, so under rfc9162 it fails for the prefix alone.
TEST(InclusionProofMutationTest, InteriorNodeMutationIsAWellFormedForgery) {
  const std::vector<Mutation> mutations = Mutations();
  const auto forgery = std::find_if(mutations.begin(), mutations.end(), [](const Mutation& x) {
    return std::string(x.name) == "interior node given as leaf";
  });
  ASSERT_NE(forgery, mutations.end());
  size_t tried = 0;
  for (size_t n : kMutationSizes) {
    Fixture f(n, TreeScheme::kPaper);
    for (uint64_t m = 0; m < n; ++m) {
      const std::optional<Probe> probe = forgery->apply({f.leaves[m], f.Proof(m), f.tree.root()}, f.th, f.leaves);
      if (!probe) continue;
      ++tried;
      const Status s = VerifyInclusion(f.th, probe->leaf, probe->proof, probe->root);
      EXPECT_TRUE(s.ok()) << "leaf " << m << " of " << n << ": " << s.error();
    }
  }
  EXPECT_GE(tried, 100u);
}

}  // namespace
}  // namespace swarmproof
