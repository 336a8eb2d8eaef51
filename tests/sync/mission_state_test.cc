#include "sync/mission_state.h"

#include <gtest/gtest.h>

namespace swarmproof {
namespace {

struct Fixture {
  explicit Fixture(size_t n, bool with_location = false) {
    Mission m;
    for (size_t i = 0; i < n; ++i) {
      m.operations.push_back({"s" + std::to_string(i), "a",
                              with_location && i % 2 ? std::optional<std::string>("(1," + std::to_string(i) + ")") : std::nullopt});
    }
    tree = std::make_shared<const MissionTree>(MissionTree::Encode(m));
    Hasher h(m.hash);
    for (const auto& op : m.operations) ev.push_back(HashOperation(h, op));
  }
  std::shared_ptr<const MissionTree> tree;
  std::vector<OperationHashes> ev;
  TreeHasher th{TreeScheme::kRfc9162, HashAlgorithm::kSha256};
};

TEST(MissionStateTest, CompletesOnlyTheWorkingOperationInOrder) {
  Fixture f(4);
  MissionState s(f.tree);
  EXPECT_FALSE(s.Complete(f.th, f.ev[1], Origin::kPerformed, 1).ok());  // not operation 0
  ASSERT_TRUE(s.Complete(f.th, f.ev[0], Origin::kPerformed, 1).ok());
  ASSERT_TRUE(s.Complete(f.th, f.ev[1], Origin::kLearned, 7).ok());
  EXPECT_FALSE(s.Complete(f.th, f.ev[1], Origin::kLearned, 7).ok());  // already done
  EXPECT_EQ(s.index(), 2u);
  EXPECT_EQ(s.performed(), 1u);
  EXPECT_EQ(s.records()[1].from, 7u);
  EXPECT_TRUE(s.tree().Verify(f.th, s.Prove(1)).ok());
  ASSERT_TRUE(s.Complete(f.th, f.ev[2], Origin::kLearned, 7).ok());
  ASSERT_TRUE(s.Complete(f.th, f.ev[3], Origin::kLearned, 7).ok());
  EXPECT_TRUE(s.done());
  EXPECT_FALSE(s.Complete(f.th, f.ev[3], Origin::kLearned, 7).ok());
}

MissionState Filled(Fixture& f, uint64_t k) {
  MissionState s(f.tree);
  for (uint64_t i = 0; i < k; ++i) EXPECT_TRUE(s.Complete(f.th, f.ev[i], i % 2 ? Origin::kLearned : Origin::kPerformed, 3 + i).ok());
  return s;
}

TEST(MissionStateTest, StateFileRoundTrips) {
  for (bool loc : {false, true}) {
    Fixture f(9, loc);
    for (uint64_t k : {0, 1, 5, 9}) {
      const MissionState s = Filled(f, k);
      auto back = DecodeMissionState(f.tree, EncodeMissionState(s));
      ASSERT_TRUE(back.ok()) << back.error();
      EXPECT_EQ(back->index(), k);
      EXPECT_EQ(back->performed(), s.performed());
      for (uint64_t i = 0; i < k; ++i) {
        EXPECT_EQ(back->records()[i].evidence, s.records()[i].evidence);
        EXPECT_EQ(back->records()[i].origin, s.records()[i].origin);
        EXPECT_EQ(back->records()[i].from, s.records()[i].from);
      }
    }
  }
}

TEST(MissionStateTest, EveryTruncationAndBitFlipIsRefused) {
  Fixture f(6, true);
  const auto bytes = EncodeMissionState(Filled(f, 4));
  for (size_t len = 0; len < bytes.size(); ++len) {
    auto r = DecodeMissionState(f.tree, std::span<const uint8_t>(bytes.data(), len));
    ASSERT_FALSE(r.ok()) << len;
    EXPECT_EQ(r.code(), ErrorCode::kCorruption) << len << ": " << r.error();
  }
  for (size_t bit = 0; bit < bytes.size() * 8; ++bit) {
    auto bad = bytes;
    bad[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
    auto r = DecodeMissionState(f.tree, bad);
    ASSERT_FALSE(r.ok()) << bit;
    EXPECT_EQ(r.code(), ErrorCode::kCorruption) << bit << ": " << r.error();
  }
}

// A file rewritten with a valid checksum but false evidence (a tampered
// robot's disk) is refused: evidence is checked against the tree.
TEST(MissionStateTest, TamperedEvidenceWithValidChecksumIsRefused) {
  Fixture f(6);
  auto bytes = EncodeMissionState(Filled(f, 3));
  const size_t first_h_s = 8 + 1 + 1 + 6 + 32 + 8 + 6;
  bytes[first_h_s] ^= 0x40;
  Hasher sha(HashAlgorithm::kSha256);
  sha.Hash({std::span<const uint8_t>(bytes.data(), bytes.size() - 32)}, bytes.data() + bytes.size() - 32);
  auto r = DecodeMissionState(f.tree, bytes);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("does not match the mission"), std::string::npos) << r.error();
}

// Found by tests/fuzz (state_file): the six reserved header bytes were not
// checked, so with a consistent checksum several files decoded to one state.
TEST(MissionStateTest, NonZeroReservedBytesAreRefusedEvenWithAConsistentChecksum) {
  Fixture f(6);
  for (size_t offset = 10; offset < 16; ++offset) {
    auto bytes = EncodeMissionState(Filled(f, 2));
    bytes[offset] = 0x78;
    Hasher sha(HashAlgorithm::kSha256);
    sha.Hash({std::span<const uint8_t>(bytes.data(), bytes.size() - 32)}, bytes.data() + bytes.size() - 32);
    auto r = DecodeMissionState(f.tree, bytes);
    ASSERT_FALSE(r.ok()) << offset;
    EXPECT_NE(r.error().find("reserved"), std::string::npos) << r.error();
  }
}

TEST(MissionStateTest, StateOfAnotherMissionIsRefused) {
  Fixture f(6), g(7);
  auto r = DecodeMissionState(g.tree, EncodeMissionState(Filled(f, 2)));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("another mission"), std::string::npos) << r.error();
  // Refused like any other bad file: swarmd moves it aside and rebuilds.
  EXPECT_EQ(r.code(), ErrorCode::kCorruption);
}

// Moving to the next version: the kept records are re-checked against the
// new tree, and their proofs are derived from it, not carried over.
TEST(MissionStateTest, CarryKeepsThePrefixAndProvesAgainstTheNewTree) {
  Fixture f(8);
  Mission four;
  for (size_t i = 0; i < 4; ++i) four.operations.push_back({"s" + std::to_string(i), "a", std::nullopt});
  auto old_tree = std::make_shared<const MissionTree>(MissionTree::Encode(four));
  MissionState s(old_tree);
  ASSERT_TRUE(s.Complete(f.th, f.ev[0], Origin::kPerformed, 1).ok());
  ASSERT_TRUE(s.Complete(f.th, f.ev[1], Origin::kLearned, 3).ok());
  ASSERT_TRUE(s.Complete(f.th, f.ev[2], Origin::kLearned, 3).ok());

  auto all = MissionState::Carry(f.tree, s, 4);  // an append of 4: keeps the 3 held
  ASSERT_TRUE(all.ok()) << all.error();
  EXPECT_EQ(all->index(), 3u);
  EXPECT_EQ(all->performed(), 1u);
  EXPECT_EQ(all->records()[1].from, 3u);
  for (uint64_t k = 0; k < 3; ++k) {
    const OperationProof p = all->Prove(k);
    EXPECT_EQ(p.inclusion.size, 8u);
    EXPECT_TRUE(f.tree->Verify(f.th, p).ok());
    EXPECT_FALSE(old_tree->Verify(f.th, p).ok());
  }
  auto two = MissionState::Carry(f.tree, s, 2);  // an edit carrying 2
  ASSERT_TRUE(two.ok());
  EXPECT_EQ(two->index(), 2u);

  // A record that is not the new tree's operation is refused, not kept.
  Mission other = four;
  other.operations[1].sensor = "changed";
  auto edited = std::make_shared<const MissionTree>(MissionTree::Encode(other));
  auto refused = MissionState::Carry(edited, s, 3);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().find("operation 1"), std::string::npos) << refused.error();
}

}  // namespace
}  // namespace swarmproof
