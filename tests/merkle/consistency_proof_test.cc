#include "merkle/consistency_proof.h"

#include <gtest/gtest.h>

#include <functional>
#include <optional>
#include <string>

#include "merkle/test_util.h"

namespace swarmproof {
namespace {

using test_support::Concatenate;
using test_support::CtTree;
using test_support::kCtRoots;
using test_support::FlipBit;
using test_support::ReferenceRoot;
using test_support::SplitPoint;
using test_support::SyntheticLeaves;

// SUBPROOF(m, D[begin:end], b) straight from RFC 9162 section 2.1.4.1, over
// the recursive MTH of test_util.h: shares no code with the library, which
// reads its nodes from the flat tree.
std::vector<Digest> ReferenceSubProof(TreeHasher& th, const std::vector<Digest>& leaves, size_t m, size_t begin,
                                      size_t end, bool b) {
  const size_t n = end - begin;
  if (m == n) {
    if (b) return {};
    return {ReferenceRoot(th, leaves, begin, end)};
  }
  const size_t k = SplitPoint(n);
  std::vector<Digest> p;
  if (m <= k) {
    p = ReferenceSubProof(th, leaves, m, begin, begin + k, b);
    p.push_back(ReferenceRoot(th, leaves, begin + k, end));
  } else {
    p = ReferenceSubProof(th, leaves, m - k, begin + k, end, false);
    p.push_back(ReferenceRoot(th, leaves, begin, begin + k));
  }
  return p;
}

struct Fixture {
  explicit Fixture(size_t n, TreeScheme scheme = TreeScheme::kRfc9162)
      : th(scheme, HashAlgorithm::kSha256),
        leaves(SyntheticLeaves(th, n)),
        tree(MerkleTree::Build(scheme, HashAlgorithm::kSha256, Concatenate(leaves))) {}
  Digest RootOf(size_t m) { return ReferenceRoot(th, leaves, 0, m); }
  TreeHasher th;
  std::vector<Digest> leaves;
  MerkleTree tree;
};

TEST(ConsistencyProofTest, MatchesTheRecursiveDefinitionAndVerifiesForEverySizeTo64) {
  for (TreeScheme scheme : {TreeScheme::kRfc9162, TreeScheme::kPaper}) {
    for (size_t n = 1; n <= 64; ++n) {
      Fixture f(n, scheme);
      ASSERT_EQ(f.tree.root(), f.RootOf(n));
      for (size_t m = 1; m <= n; ++m) {
        const ConsistencyProof p = ProveConsistency(f.tree, m);
        ASSERT_EQ(p.old_size, m);
        ASSERT_EQ(p.new_size, n);
        ASSERT_EQ(p.path, ReferenceSubProof(f.th, f.leaves, m, 0, n, true)) << m << " -> " << n;
        ASSERT_EQ(p.path.size(), ConsistencyPathLength(m, n)) << m << " -> " << n;
        const Status s = VerifyConsistency(f.th, p, f.RootOf(m), f.tree.root());
        ASSERT_TRUE(s.ok()) << TreeSchemeName(scheme) << " " << m << " -> " << n << ": " << s.error();
      }
    }
  }
}

// The published consistency proofs of the Certificate Transparency test
// trees (test_util.h).
struct Vector {
  uint64_t m, n;
  std::vector<const char*> path;
};

const std::vector<Vector>& CtConsistencyVectors() {
  static const std::vector<Vector> v = {
      {1, 1, {}},
      {1, 8,
       {"96a296d224f285c67bee93c30f8a309157f0daa35dc5b87e410b78630a09cfc7",
        "5f083f0a1a33ca076a95279832580db3e0ef4584bdff1f54c8a360f50de3031e",
        "6b47aaf29ee3c2af9af889bc1fb9254dabd31177f16232dd6aab035ca39bf6e4"}},
      {6, 8,
       {"0ebc5d3437fbe2db158b9f126a1d118e308181031d0a949f8dededebc558ef6a",
        "ca854ea128ed050b41b35ffc1b87b8eb2bde461e9e3b5596ece6b9d5975a0ae0",
        "d37ee418976dd95753c1c73862b9398fa2a2cf9b4ff0fdfe8b30cd95209614b7"}},
      {2, 5,
       {"5f083f0a1a33ca076a95279832580db3e0ef4584bdff1f54c8a360f50de3031e",
        "bc1a0643b12e4d2d7c77918f44e0f4f79a838b6cf9ec5b5c283e1f4d88599e6b"}},
  };
  return v;
}

Digest Hex(const char* h) { return *Digest::FromHex(h); }

TEST(ConsistencyProofTest, CertificateTransparencyVectors) {
  TreeHasher th(TreeScheme::kRfc9162, HashAlgorithm::kSha256);
  for (const Vector& v : CtConsistencyVectors()) {
    const MerkleTree tree = CtTree(v.n);
    ASSERT_EQ(tree.root().hex(), kCtRoots[v.n - 1]);
    const ConsistencyProof p = ProveConsistency(tree, v.m);
    ASSERT_EQ(p.path.size(), v.path.size()) << v.m << " -> " << v.n;
    for (size_t i = 0; i < v.path.size(); ++i) EXPECT_EQ(p.path[i].hex(), v.path[i]) << v.m << " -> " << v.n << " [" << i << "]";
    ConsistencyProof published{v.m, v.n, {}};
    for (const char* h : v.path) published.path.push_back(Hex(h));
    const Status s = VerifyConsistency(th, published, Hex(kCtRoots[v.m - 1]), Hex(kCtRoots[v.n - 1]));
    EXPECT_TRUE(s.ok()) << v.m << " -> " << v.n << ": " << s.error();
  }
}

// The verifier's steps for (m, n), as RFC 9162 section 2.1.4.2 derives them
// from the sizes alone: whether the old root is prepended, then per element
// whether it is hashed into both roots from the left ('B') or into the new
// root from the right ('R'). Two size pairs with the same steps accept the
// same hashes, so a size can be changed without detection exactly when its
// steps stay the same: the sizes must come from elsewhere (the signed
// announcement and the held tree bind them, mission_update.h).
std::string VerifierSteps(uint64_t m, uint64_t n) {
  if (m == 0 || m > n) return "invalid";
  if (m == n) return "equal";
  std::string steps = (m & (m - 1)) == 0 ? "P" : "-";
  uint64_t fn = m - 1, sn = n - 1;
  while (fn & 1) fn >>= 1, sn >>= 1;
  for (size_t i = 0; i < ConsistencyPathLength(m, n); ++i) {
    if (i == 0 && steps[0] == '-') continue;  // the first element seeds fr and sr
    if ((fn & 1) || fn == sn) {
      steps += 'B';
      while (!(fn & 1) && fn != 0) fn >>= 1, sn >>= 1;
    } else {
      steps += 'R';
    }
    fn >>= 1, sn >>= 1;
  }
  return steps + (sn == 0 ? "" : "!");
}

struct Probe {
  ConsistencyProof proof;
  Digest old_root, new_root;
};

struct Mutation {
  const char* name;
  std::function<std::optional<Probe>(const Probe&)> apply;  // nullopt: does not apply
  std::optional<ConsistencyFailure> failure;  // the reason required, where it does not depend on the case
  bool fails_unless_same_steps = false;
};

std::vector<Mutation> Mutations() {
  auto with = [](auto change) {
    return [change](const Probe& v) -> std::optional<Probe> {
      Probe p = v;
      if (!change(p)) return std::nullopt;
      return p;
    };
  };
  using F = ConsistencyFailure;
  std::vector<Mutation> out = {
      {"old size + 1", with([](Probe& p) { return ++p.proof.old_size, true; }), std::nullopt, true},
      {"old size - 1", with([](Probe& p) { return --p.proof.old_size, true; }), std::nullopt, true},
      {"new size + 1", with([](Probe& p) { return ++p.proof.new_size, true; }), std::nullopt, true},
      {"new size - 1", with([](Probe& p) { return --p.proof.new_size, true; }), std::nullopt, true},
      {"old size 0", with([](Probe& p) { return p.proof.old_size = 0, true; }), F::kOldSizeZero},
      {"sizes swapped", with([](Probe& p) {
         if (p.proof.old_size == p.proof.new_size) return false;
         std::swap(p.proof.old_size, p.proof.new_size);
         return true;
       }), F::kOldLargerThanNew},
      {"truncated", with([](Probe& p) {
         if (p.proof.path.empty()) return false;
         p.proof.path.pop_back();
         return true;
       }), F::kWrongLength},
      {"first element dropped", with([](Probe& p) {
         if (p.proof.path.empty()) return false;
         p.proof.path.erase(p.proof.path.begin());
         return true;
       }), F::kWrongLength},
      {"extended", with([](Probe& p) { return p.proof.path.push_back(p.new_root), true; }), F::kWrongLength},
      {"short digest", with([](Probe& p) {
         if (p.proof.path.empty()) return false;
         p.proof.path[0] = Digest(p.proof.path[0].span().first(31));
         return true;
       }), F::kBadDigestSize},
      {"wrong old root", with([](Probe& p) { return p.old_root = FlipBit(p.old_root, 77), true; }), std::nullopt},
      {"wrong new root", with([](Probe& p) { return p.new_root = FlipBit(p.new_root, 3), true; }), std::nullopt},
      {"roots swapped", with([](Probe& p) {
         if (p.old_root == p.new_root) return false;
         std::swap(p.old_root, p.new_root);
         return true;
       }), std::nullopt},
  };
  for (size_t e = 0; e < 8; ++e) {
    for (size_t byte : {size_t{0}, size_t{17}, size_t{31}}) {
      static std::vector<std::string> names;
      names.push_back("byte " + std::to_string(byte) + " of node " + std::to_string(e) + " flipped");
      out.push_back({names.back().c_str(), with([e, byte](Probe& p) {
                       if (e >= p.proof.path.size()) return false;
                       p.proof.path[e].mutable_data()[byte] ^= 0x40;
                       return true;
                     }), std::nullopt});
    }
  }
  return out;
}

TEST(ConsistencyProofTest, EveryMutationOfAGoodProofIsRefused) {
  size_t applied = 0;
  for (size_t n = 1; n <= 40; ++n) {
    Fixture f(n);
    for (size_t m = 1; m <= n; ++m) {
      const Probe valid{ProveConsistency(f.tree, m), f.RootOf(m), f.tree.root()};
      ASSERT_FALSE(CheckConsistency(f.th, valid.proof, valid.old_root, valid.new_root).has_value());
      for (const Mutation& mu : Mutations()) {
        const auto p = mu.apply(valid);
        if (!p) continue;
        const auto e = CheckConsistency(f.th, p->proof, p->old_root, p->new_root);
        if (mu.fails_unless_same_steps &&
            VerifierSteps(p->proof.old_size, p->proof.new_size) == VerifierSteps(m, n)) {
          continue;
        }
        ++applied;
        ASSERT_TRUE(e.has_value()) << mu.name << " of " << m << " -> " << n << " was accepted";
        if (mu.failure) {
          EXPECT_EQ(e->failure, *mu.failure) << mu.name << " of " << m << " -> " << n << ": " << e->message;
        }
      }
    }
  }
  EXPECT_GT(applied, 10000u);
}

// Where an old size can change unnoticed, only because the verifier's steps
// are the same; a verifier that takes the sizes from what it holds refuses.
TEST(ConsistencyProofTest, SizeChangesGoUnnoticedOnlyWithTheSameSteps) {
  size_t same = 0;
  for (uint64_t n = 2; n <= 64; ++n) {
    for (uint64_t m = 1; m < n; ++m) {
      if (VerifierSteps(m, n + 1) == VerifierSteps(m, n)) ++same;
    }
  }
  // The new size is the least bound: 4 -> 8 and 4 -> 7 both prove with one
  // hash hashed from the right, so n must come from the signed tree.
  EXPECT_EQ(VerifierSteps(4, 8), VerifierSteps(4, 7));
  EXPECT_GT(same, 0u);
}

TEST(ConsistencyProofTest, AProofBetweenTreesThatDivergeIsRefused) {
  for (size_t n = 2; n <= 33; ++n) {
    Fixture f(n);
    for (size_t m = 1; m < n; ++m) {
      for (size_t changed : {size_t{0}, m - 1}) {
        std::vector<Digest> other = f.leaves;
        other[changed] = FlipBit(other[changed], 5);
        TreeHasher th(TreeScheme::kRfc9162, HashAlgorithm::kSha256);
        const Digest other_old_root = ReferenceRoot(th, other, 0, m);
        const auto e = CheckConsistency(f.th, ProveConsistency(f.tree, m), other_old_root, f.tree.root());
        ASSERT_TRUE(e.has_value()) << m << " -> " << n;
        // When m is a power of two the old root is a node of the new tree
        // and starts the walk, so the divergence shows at the new root.
        const bool old_root_is_a_node = (m & (m - 1)) == 0;
        EXPECT_EQ(e->failure, old_root_is_a_node ? ConsistencyFailure::kNewRootMismatch : ConsistencyFailure::kOldRootMismatch)
            << m << " -> " << n << ": " << e->message;
      }
    }
  }
}

TEST(ConsistencyProofTest, StatusCodesTellMalformedFromMismatched) {
  Fixture f(9);
  ConsistencyProof p = ProveConsistency(f.tree, 5);
  EXPECT_TRUE(VerifyConsistency(f.th, p, f.RootOf(5), FlipBit(f.tree.root(), 0)).Is(ErrorCode::kMismatch));
  p.path.pop_back();
  const Status s = VerifyConsistency(f.th, p, f.RootOf(5), f.tree.root());
  EXPECT_TRUE(s.Is(ErrorCode::kInvalidArgument));
  EXPECT_NE(s.error().find("wrong proof length"), std::string::npos) << s.error();
}

}  // namespace
}  // namespace swarmproof
