#include "mission/announcement.h"

#include <gtest/gtest.h>

#include <cstring>

#include "mission/tree_file.h"

namespace swarmproof {
namespace {

Ed25519PrivateKey Key(uint8_t seed) {
  Ed25519PrivateKey k{};
  for (size_t i = 0; i < k.size(); ++i) k[i] = static_cast<uint8_t>(seed * 31 + i);
  return k;
}

MissionTree Tree(size_t n, const std::string& salt = "") {
  Mission m;
  for (size_t i = 0; i < n; ++i) m.operations.push_back({salt + std::to_string(i), "stop", std::nullopt});
  return MissionTree::Encode(m);
}

TEST(Ed25519Test, Rfc8032TestVector1) {
  // RFC 8032 section 7.1, TEST 1: empty message.
  auto seed = FromHexString("9d61b19deffd5a60ba844af492ec2cc44449c5697b326919703bac031cae7f60");
  Ed25519PrivateKey key{};
  std::memcpy(key.data(), seed->data(), 32);
  auto pub = Ed25519PublicKeyOf(key);
  ASSERT_TRUE(pub.ok());
  EXPECT_EQ(ToHex(*pub), "d75a980182b10ab7d54bfed3c964073a0ee172f3daa62325af021a68f707511a");
  auto sig = Ed25519Sign(key, {});
  ASSERT_TRUE(sig.ok());
  EXPECT_EQ(ToHex(*sig),
            "e5564300c360ac729086e2cc806e828a84877f1eb8e5d974d873e065224901555fb8821590a33bacc61e39701cf9b46bd25bf5f0595bbe"
            "24655141438e7a100b");
  EXPECT_TRUE(Ed25519Verify(*pub, {}, *sig));
  const uint8_t one = 1;
  EXPECT_FALSE(Ed25519Verify(*pub, {&one, 1}, *sig));
}

struct Fixture {
  Ed25519PrivateKey key = Key(1);
  Ed25519PublicKey pub = *Ed25519PublicKeyOf(Key(1));
  MissionTree tree = Tree(10);
  MissionAnnouncement ann = *SignAnnouncement(3, tree, key);
};

TEST(AnnouncementTest, AcceptsTheOperatorsSignedMission) {
  Fixture f;
  auto v = CheckAnnouncement(f.ann, f.pub, std::nullopt);
  ASSERT_TRUE(v.ok()) << v.error();
  EXPECT_EQ(v->kind, AnnouncementVerdict::Kind::kNew);
  EXPECT_EQ(v->tree->root(), f.tree.root());
  auto again = CheckAnnouncement(f.ann, f.pub, HeldMission{3, f.tree.root(), nullptr});
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->kind, AnnouncementVerdict::Kind::kAlreadyHeld);
  auto newer = CheckAnnouncement(*SignAnnouncement(4, Tree(5, "x"), f.key), f.pub, HeldMission{3, f.tree.root(), nullptr});
  ASSERT_TRUE(newer.ok()) << newer.error();
  EXPECT_EQ(newer->kind, AnnouncementVerdict::Kind::kNew);
}

TEST(AnnouncementTest, VersionsAreBoundedAndATooHighHeldVersionIsLeftBySigning) {
  Fixture f;
  const Digest held_root = Tree(4, "held").root();
  auto above = CheckAnnouncement(*SignAnnouncement(kMaxAnnouncementVersion + 1, f.tree, f.key), f.pub, std::nullopt);
  ASSERT_FALSE(above.ok());
  EXPECT_NE(above.error().find("above the bound"), std::string::npos) << above.error();
  auto at_bound = CheckAnnouncement(*SignAnnouncement(kMaxAnnouncementVersion, f.tree, f.key), f.pub, std::nullopt);
  EXPECT_TRUE(at_bound.ok()) << at_bound.error();
  // A robot that persisted 2^64 - 1 before the bound takes the operator's
  // version 3, and only the operator's.
  const HeldMission stuck{UINT64_MAX, held_root, nullptr};
  auto out = CheckAnnouncement(f.ann, f.pub, stuck);
  ASSERT_TRUE(out.ok()) << out.error();
  EXPECT_EQ(out->kind, AnnouncementVerdict::Kind::kNew);
  EXPECT_FALSE(CheckAnnouncement(*SignAnnouncement(3, f.tree, Key(2)), f.pub, stuck).ok());
  // Within the bound, older is still older.
  EXPECT_FALSE(CheckAnnouncement(f.ann, f.pub, HeldMission{kMaxAnnouncementVersion, held_root, nullptr}).ok());
}

TEST(AnnouncementTest, RefusesEveryForgery) {
  Fixture f;
  auto refused = [&](MissionAnnouncement a, std::optional<HeldMission> held, const char* why,
                     ErrorCode code = ErrorCode::kMismatch) {
    auto v = CheckAnnouncement(a, f.pub, held);
    ASSERT_FALSE(v.ok()) << why;
    EXPECT_EQ(v.error().find('\n'), std::string::npos);
    EXPECT_EQ(v.code(), code) << why << ": " << v.error();
  };
  MissionAnnouncement a = f.ann;
  a.signature.clear();
  refused(a, std::nullopt, "unsigned");
  refused(*SignAnnouncement(3, f.tree, Key(2)), std::nullopt, "signed by another key");
  for (size_t bit = 0; bit < 512; bit += 7) {
    a = f.ann;
    a.signature[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
    refused(a, std::nullopt, "signature bit flipped");
  }
  a = f.ann;
  a.version = 4;
  refused(a, std::nullopt, "version raised after signing");
  a = f.ann;
  a.root.mutable_data()[0] ^= 1;
  refused(a, std::nullopt, "root changed");
  a = f.ann;
  a.tree_file = EncodeTreeFile(Tree(10, "evil"));
  refused(a, std::nullopt, "tree swapped");
  refused(f.ann, HeldMission{5, f.tree.root(), nullptr}, "older than held", ErrorCode::kInvalidArgument);
  refused(*SignAnnouncement(3, Tree(4, "y"), f.key), HeldMission{3, f.tree.root(), nullptr}, "same version, other root");
  // Signed by the operator, but root and tree disagree.
  MissionAnnouncement inconsistent;
  inconsistent.version = 9;
  inconsistent.root = Tree(3, "z").root();
  inconsistent.tree_file = EncodeTreeFile(f.tree);
  inconsistent.signature = *Ed25519Sign(f.key, AnnouncementSignedBytes(9, inconsistent.root, inconsistent.tree_file));
  refused(inconsistent, std::nullopt, "tree does not hash to root");
}

TEST(AnnouncementTest, FileRoundTripsAndTruncationsAreRefused) {
  Fixture f;
  const auto bytes = EncodeAnnouncement(f.ann);
  auto back = DecodeAnnouncement(bytes);
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_TRUE(CheckAnnouncement(*back, f.pub, std::nullopt).ok());
  for (size_t len = 0; len < bytes.size(); ++len) {
    auto r = DecodeAnnouncement(std::span<const uint8_t>(bytes.data(), len));
    if (!r.ok()) {
      EXPECT_EQ(r.code(), ErrorCode::kCorruption) << len << ": " << r.error();
      continue;
    }
    // What the format cannot tell (a shorter signature), the signature does.
    EXPECT_TRUE(CheckAnnouncement(*r, f.pub, std::nullopt).Is(ErrorCode::kMismatch)) << len;
  }
}

// The head form (v3): what a robot checks before fetching a tree in chunks.
TEST(HeadAnnouncementTest, AcceptsTheOperatorsSignedHeadAndTheTreeItNames) {
  Fixture f;
  const HeadAnnouncement h = *SignHeadAnnouncement(3, f.tree, f.key);
  EXPECT_EQ(h.head, HeadOf(f.tree));
  EXPECT_EQ(h.head.size, 10u);
  auto kind = CheckHeadAnnouncement(h, f.pub, std::nullopt);
  ASSERT_TRUE(kind.ok()) << kind.error();
  EXPECT_EQ(*kind, AnnouncementVerdict::Kind::kNew);
  auto v = AcceptFetchedTree(h, std::make_shared<const MissionTree>(f.tree), std::nullopt);
  ASSERT_TRUE(v.ok()) << v.error();
  EXPECT_EQ(v->tree->root(), f.tree.root());
  EXPECT_EQ(v->carried, 0u);
  auto again = CheckHeadAnnouncement(h, f.pub, HeldMission{3, f.tree.root(), nullptr});
  ASSERT_TRUE(again.ok()) << again.error();
  EXPECT_EQ(*again, AnnouncementVerdict::Kind::kAlreadyHeld);
  // Another tree than the head names is not taken, even whole.
  EXPECT_TRUE(AcceptFetchedTree(h, std::make_shared<const MissionTree>(Tree(10, "other")), std::nullopt)
                  .Is(ErrorCode::kMismatch));
}

TEST(HeadAnnouncementTest, RefusesEveryFieldAlteredAfterSigningAndEverySignatureOfAnotherForm) {
  Fixture f;
  const HeadAnnouncement h = *SignHeadAnnouncement(3, f.tree, f.key);
  auto refused = [&](const HeadAnnouncement& a, const char* why) {
    auto v = CheckHeadAnnouncement(a, f.pub, std::nullopt);
    ASSERT_FALSE(v.ok()) << why;
    EXPECT_EQ(v.code(), ErrorCode::kMismatch) << why << ": " << v.error();
  };
  HeadAnnouncement a = h;
  a.signature.clear();
  refused(a, "unsigned");
  refused(*SignHeadAnnouncement(3, f.tree, Key(2)), "signed by another key");
  for (size_t bit = 0; bit < 512; bit += 5) {
    a = h;
    a.signature[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
    refused(a, "signature bit flipped");
  }
  a = h, a.version = 4;
  refused(a, "version raised");
  a = h, a.head.size = 11;
  refused(a, "size raised");
  a = h, a.head.size = 9;
  refused(a, "size lowered");
  a = h, a.head.scheme = TreeScheme::kPaper;
  refused(a, "scheme changed");
  a = h, a.head.algorithm = HashAlgorithm::kSha3_256;
  refused(a, "hash changed (same digest size)");
  for (size_t bit = 0; bit < 256; bit += 3) {
    a = h;
    a.head.root.mutable_data()[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
    refused(a, "root bit flipped");
  }
  a = h, a.update = MissionUpdate{UpdateKind::kEdit, 2, 4, Tree(4, "old").root(), 0, {}};
  refused(a, "an update added");
  // The v2 signature of the same mission, version and root, and the v1 one,
  // do not pass for a head's: other context strings, other bytes.
  a = h, a.signature = f.ann.signature;
  refused(a, "the v2 signature of the same announcement");
  a = h, a.signature = *Ed25519Sign(f.key, AnnouncementSignedBytesV1(3, f.tree.root(), f.ann.tree_file));
  refused(a, "a v1 signature");
  // And the head's signature does not pass for a v2 announcement's.
  MissionAnnouncement whole = f.ann;
  whole.signature = h.signature;
  EXPECT_TRUE(CheckAnnouncement(whole, f.pub, std::nullopt).Is(ErrorCode::kMismatch));
}

TEST(HeadAnnouncementTest, TheOperatorsHeadIsStillBoundedAndVersioned) {
  Fixture f;
  auto signed_head = [&](uint64_t version, TreeHead head) {
    HeadAnnouncement a{version, head, std::nullopt, {}};
    a.signature = *Ed25519Sign(f.key, AnnouncementSignedBytesV3(version, a.head, a.update));
    return a;
  };
  TreeHead head = HeadOf(f.tree);
  head.size = 0;
  EXPECT_TRUE(CheckHeadAnnouncement(signed_head(3, head), f.pub, std::nullopt).Is(ErrorCode::kInvalidArgument));
  head.size = kMaxTreeFileOperations + 1;
  EXPECT_TRUE(CheckHeadAnnouncement(signed_head(3, head), f.pub, std::nullopt).Is(ErrorCode::kInvalidArgument));
  head = HeadOf(f.tree);
  head.algorithm = HashAlgorithm::kSha512;  // a 32-byte root is no SHA-512 digest
  EXPECT_TRUE(CheckHeadAnnouncement(signed_head(3, head), f.pub, std::nullopt).Is(ErrorCode::kInvalidArgument));
  EXPECT_TRUE(CheckHeadAnnouncement(signed_head(kMaxAnnouncementVersion + 1, HeadOf(f.tree)), f.pub, std::nullopt)
                  .Is(ErrorCode::kInvalidArgument));
  const HeldMission held{5, Tree(4, "held").root(), nullptr};
  EXPECT_TRUE(CheckHeadAnnouncement(signed_head(4, HeadOf(f.tree)), f.pub, held).Is(ErrorCode::kInvalidArgument));
  EXPECT_TRUE(CheckHeadAnnouncement(signed_head(5, HeadOf(f.tree)), f.pub, held).Is(ErrorCode::kMismatch));
}

// An append announced by its head: the robot holding the old version keeps
// what it holds once the fetched tree checks against the signed proof; a
// proof that does not lead there is refused after the fetch, as the whole
// announcement's is.
TEST(HeadAnnouncementTest, AnUpdateChainsOnceTheTreeIsFetched) {
  Fixture f;
  Mission old_m, new_m;
  for (int i = 0; i < 6; ++i) old_m.operations.push_back({std::to_string(i), "stop", std::nullopt});
  new_m = old_m;
  for (int i = 6; i < 9; ++i) new_m.operations.push_back({std::to_string(i), "stop", std::nullopt});
  const auto old_tree = std::make_shared<const MissionTree>(MissionTree::Encode(old_m));
  const auto new_tree = std::make_shared<const MissionTree>(MissionTree::Encode(new_m));
  const MissionUpdate u = *MakeUpdate(*old_tree, *new_tree, 1);
  const HeldMission held{1, old_tree->root(), old_tree};
  const HeadAnnouncement h = *SignHeadAnnouncement(2, *new_tree, f.key, u);
  ASSERT_EQ(*CheckHeadAnnouncement(h, f.pub, held), AnnouncementVerdict::Kind::kNew);
  auto v = AcceptFetchedTree(h, new_tree, held);
  ASSERT_TRUE(v.ok()) << v.error();
  EXPECT_EQ(v->carried, 6u);
  MissionUpdate bad = u;
  bad.consistency[0].mutable_data()[3] ^= 1;
  const HeadAnnouncement hb = *SignHeadAnnouncement(2, *new_tree, f.key, bad);
  ASSERT_TRUE(CheckHeadAnnouncement(hb, f.pub, held).ok());
  auto refused = AcceptFetchedTree(hb, new_tree, held);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().find("append refused"), std::string::npos) << refused.error();
}

// swarmd's mission.head: the head (with its update) and the leaves come
// back as written; every truncation and any padding is refused as corrupt,
// never read past.
TEST(HeadAnnouncementTest, HeldHeadFileRoundTripsAndTruncationsAreRefused) {
  Fixture f;
  Mission old_m, new_m;
  for (int i = 0; i < 4; ++i) old_m.operations.push_back({std::to_string(i), "stop", std::nullopt});
  new_m = old_m;
  new_m.operations.push_back({"4", "stop", std::nullopt});
  const MissionTree old_tree = MissionTree::Encode(old_m), new_tree = MissionTree::Encode(new_m);
  const HeadAnnouncement h = *SignHeadAnnouncement(2, new_tree, f.key, *MakeUpdate(old_tree, new_tree, 1));
  std::vector<uint8_t> leaves(new_tree.size() * 32);
  std::memcpy(leaves.data(), new_tree.tree().Node(0, 0), leaves.size());
  std::vector<uint8_t> bytes = EncodeHeldHeadPrefix(h, leaves.size());
  bytes.insert(bytes.end(), leaves.begin(), leaves.end());
  std::span<const uint8_t> got;
  auto back = DecodeHeldHead(bytes, &got);
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_EQ(back->version, 2u);
  EXPECT_EQ(back->head, h.head);
  EXPECT_EQ(back->signature, h.signature);
  ASSERT_TRUE(back->update.has_value());
  EXPECT_EQ(back->update->old_root, old_tree.root());
  EXPECT_TRUE(std::equal(got.begin(), got.end(), leaves.begin(), leaves.end()));
  EXPECT_EQ(MissionTree::FromLeafHashes(h.head.scheme, h.head.algorithm, got).root(), new_tree.root());
  EXPECT_EQ(*CheckHeadAnnouncement(*back, f.pub, std::nullopt), AnnouncementVerdict::Kind::kNew);
  for (size_t len = 0; len < bytes.size(); ++len) {
    auto r = DecodeHeldHead(std::span<const uint8_t>(bytes.data(), len), &got);
    EXPECT_TRUE(r.Is(ErrorCode::kCorruption)) << len;
  }
  std::vector<uint8_t> padded = bytes;
  padded.push_back(0);
  EXPECT_TRUE(DecodeHeldHead(padded, &got).Is(ErrorCode::kCorruption));
  std::vector<uint8_t> other = bytes;
  other[3] ^= 1;
  EXPECT_TRUE(DecodeHeldHead(other, &got).Is(ErrorCode::kCorruption));
}

}  // namespace
}  // namespace swarmproof
