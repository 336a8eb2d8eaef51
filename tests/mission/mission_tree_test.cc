#include "mission/mission_tree.h"

#include <gtest/gtest.h>

#include "merkle/test_util.h"
#include "merkle/tree_assembler.h"

namespace swarmproof {
namespace {

using test_support::FlipBit;

Mission Foraging(size_t n, TreeScheme scheme) {
  Mission m = PaperForagingMission(n);
  m.scheme = scheme;
  return m;
}

// Roots computed independently with Python's hashlib: for `paper`, leaf =
// sha256(hex(sha256(action)) + hex(sha256(colour))), node = sha256(l || r),
// odd nodes promoted; for rfc9162, leaf = sha256(0x00 || h_s || h_a).
TEST(MissionTreeTest, KnownAnswers) {
  EXPECT_EQ(MissionTree::Encode(Foraging(1, TreeScheme::kPaper)).root().hex(),
            "a9e48c4509007eb79a535ab43bc56597f5706324b6d50bc83cc37a97cfb40215");
  EXPECT_EQ(MissionTree::Encode(Foraging(2, TreeScheme::kPaper)).root().hex(),
            "17c93d8f23a834457cd443b88667539157cdf7c00141578cf3dc38ef9515104a");
  EXPECT_EQ(MissionTree::Encode(Foraging(3, TreeScheme::kPaper)).root().hex(),
            "a20b429c44e05db07941604071d3b931da46aa70499b2ca8fb89004a86bbf2d9");
  EXPECT_EQ(MissionTree::Encode(Foraging(5, TreeScheme::kPaper)).root().hex(),
            "937c002018318ab9f54cc384e57faadcf7eaf37188ff3008c3da2953c49b88df");
  EXPECT_EQ(MissionTree::Encode(Foraging(8, TreeScheme::kPaper)).root().hex(),
            "ef40e01dce13a35ff0cae947f56928acddbfdac88353d69b0fe6c881520fea1d");
  EXPECT_EQ(MissionTree::Encode(Foraging(4, TreeScheme::kRfc9162)).root().hex(),
            "ada5ef8aa4e0dad078220675f77194664cc68fd18a10f2247c953644649fc4ca");
  EXPECT_EQ(MissionTree::Encode(Foraging(8, TreeScheme::kRfc9162)).root().hex(),
            "f6cda62ac9e05e3407842b44fe20ec097e1e2f285b6f666bc1baa2db3e203c72");
  Mission sha3 = Foraging(4, TreeScheme::kRfc9162);
  sha3.hash = HashAlgorithm::kSha3_256;
  EXPECT_EQ(MissionTree::Encode(sha3).root().hex(), "4d3651c5cd5ba6fdfb74359037d0d33361d742e94a069e9426db953186d02a89");
  Mission sha512 = Foraging(4, TreeScheme::kRfc9162);
  sha512.hash = HashAlgorithm::kSha512;
  EXPECT_EQ(MissionTree::Encode(sha512).root().hex(),
            "9af521260ac0b6ea95431f19b55455d87c0aa2645ba2c3910aa17451ccaebd4fd32cda0606c22dacf69eb004d5dce565595290f61680f"
            "11fefd59719c38ce63d");
}

struct MissionFixture {
  MissionFixture(size_t n, TreeScheme scheme) : mission(Synthetic(n, scheme)), tree(MissionTree::Encode(mission)), th(scheme, mission.hash) {
    Hasher h(mission.hash);
    for (const auto& op : mission.operations) evidence.push_back(HashOperation(h, op));
  }
  static Mission Synthetic(size_t n, TreeScheme scheme) {
    Mission m;
    m.scheme = scheme;
    for (size_t i = 0; i < n; ++i) m.operations.push_back({"piece " + std::to_string(i), "place", std::nullopt});
    return m;
  }
  Mission mission;
  MissionTree tree;
  TreeHasher th;
  std::vector<OperationHashes> evidence;
};

TEST(MissionTreeTest, CheckMatchesOnlyTheRightOperation) {
  MissionFixture f(9, TreeScheme::kRfc9162);
  for (uint64_t i = 0; i < 9; ++i) {
    for (uint64_t j = 0; j < 9; ++j) EXPECT_EQ(f.tree.Matches(f.th, i, f.evidence[j]), i == j);
  }
}

TEST(MissionTreeTest, EveryProofVerifiesAndEveryBitFlipOfEvidenceFails) {
  for (auto scheme : {TreeScheme::kRfc9162, TreeScheme::kPaper}) {
    for (size_t n : {1, 2, 3, 7, 16, 17}) {
      MissionFixture f(n, scheme);
      for (uint64_t i = 0; i < n; ++i) {
        OperationProof p = f.tree.Prove(i, f.evidence[i]);
        ASSERT_TRUE(f.tree.Verify(f.th, p).ok());
        for (size_t bit = 0; bit < 256; ++bit) {
          OperationProof q = p;
          q.evidence.h_s = FlipBit(p.evidence.h_s, bit);
          ASSERT_FALSE(f.tree.Verify(f.th, q).ok());
          q = p;
          q.evidence.h_a = FlipBit(p.evidence.h_a, bit);
          ASSERT_FALSE(f.tree.Verify(f.th, q).ok());
        }
      }
    }
  }
}

// A robot that fetched its tree in chunks (merkle/tree_assembler.h) holds
// the mission the operator encoded: the same checks, the same proofs.
TEST(MissionTreeTest, AMissionAssembledFromChunksIsTheEncodedOne) {
  for (auto scheme : {TreeScheme::kRfc9162, TreeScheme::kPaper}) {
    MissionFixture f(23, scheme);
    TreeAssembler a(scheme, HashAlgorithm::kSha256, {f.tree.root(), 23, 2});
    for (uint64_t k = a.chunks(); k-- > 0;) ASSERT_EQ(a.Offer(ProveChunk(f.tree.tree(), 2, k)).kind, TreeAssembler::Verdict::Kind::kKept);
    auto assembled = a.Finish();
    ASSERT_TRUE(assembled.ok()) << assembled.error();
    const MissionTree fetched = MissionTree::FromTree(std::move(assembled).value());
    ASSERT_EQ(fetched.root(), f.tree.root());
    for (uint64_t i = 0; i < 23; ++i) {
      ASSERT_TRUE(fetched.Matches(f.th, i, f.evidence[i]));
      const OperationProof p = fetched.Prove(i, f.evidence[i]);
      ASSERT_EQ(p.inclusion.path, f.tree.Prove(i, f.evidence[i]).inclusion.path);
      ASSERT_TRUE(f.tree.Verify(f.th, p).ok());
    }
  }
}

TEST(MissionTreeTest, ATreeBindsItsOwnSize) {
  MissionFixture f(6, TreeScheme::kRfc9162);
  for (uint64_t i = 0; i < 6; ++i) {
    OperationProof p = f.tree.Prove(i, f.evidence[i]);
    for (int bit = 0; bit < 64; ++bit) {
      p.inclusion.size = 6 ^ (uint64_t{1} << bit);
      EXPECT_FALSE(f.tree.Verify(f.th, p).ok());
    }
  }
}

TEST(MissionTreeTest, LocationHashIsPartOfTheLeaf) {
  Mission m;
  m.operations.push_back({"block", "push", std::string("(1,2)")});
  m.operations.push_back({"block", "push", std::nullopt});
  const MissionTree t = MissionTree::Encode(m);
  Hasher h(m.hash);
  TreeHasher th(m.scheme, m.hash);
  const OperationHashes with = HashOperation(h, m.operations[0]);
  const OperationHashes without = HashOperation(h, m.operations[1]);
  EXPECT_TRUE(t.Matches(th, 0, with));
  EXPECT_FALSE(t.Matches(th, 0, without));
  OperationProof p = t.Prove(0, with);
  EXPECT_TRUE(t.Verify(th, p).ok());
  p.evidence.h_l = FlipBit(*p.evidence.h_l, 3);
  EXPECT_FALSE(t.Verify(th, p).ok());
}

TEST(MissionTreeTest, EvidenceOfTheWrongHashSizeFails) {
  MissionFixture f(4, TreeScheme::kRfc9162);
  OperationProof p = f.tree.Prove(1, f.evidence[1]);
  p.evidence.h_s = Digest(std::span<const uint8_t>(p.evidence.h_s.data(), 31));
  EXPECT_FALSE(f.tree.Verify(f.th, p).ok());
}

// A proof from another mission of the same size does not verify.
TEST(MissionTreeTest, ProofFromAnotherMissionFails) {
  MissionFixture a(8, TreeScheme::kRfc9162);
  Mission other = Foraging(8, TreeScheme::kRfc9162);
  const MissionTree b = MissionTree::Encode(other);
  Hasher h(other.hash);
  for (uint64_t i = 0; i < 8; ++i) {
    const OperationProof p = b.Prove(i, HashOperation(h, other.operations[i]));
    EXPECT_TRUE(b.Verify(a.th, p).ok());
    EXPECT_FALSE(a.tree.Verify(a.th, p).ok());
  }
}

}  // namespace
}  // namespace swarmproof
