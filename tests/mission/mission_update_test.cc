#include "mission/mission_update.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "mission/announcement.h"
#include "mission/tree_file.h"

namespace swarmproof {
namespace {

// The operator's key: any fixed 32 bytes will do for a test.
Ed25519PrivateKey OperatorKey() {
  Ed25519PrivateKey k{};
  k.fill(0x5a);
  return k;
}

// Operations named by the strings: the same name is the same leaf.
std::shared_ptr<const MissionTree> Tree(const std::vector<std::string>& names) {
  Mission m;
  for (const std::string& s : names) m.operations.push_back({s, "act", std::nullopt});
  return std::make_shared<const MissionTree>(MissionTree::Encode(m));
}
std::shared_ptr<const MissionTree> Counting(size_t n) {
  std::vector<std::string> names;
  for (size_t i = 0; i < n; ++i) names.push_back("op" + std::to_string(i));
  return Tree(names);
}

TEST(MissionUpdateTest, DiffTellsAppendEditAndIdentical) {
  const auto four = Counting(4), eight = Counting(8);
  TreeDiff d = DiffTrees(*four, *eight);
  EXPECT_EQ(d.kind, TreeDiff::Kind::kAppend);
  EXPECT_EQ(d.common_prefix, 4u);
  d = DiffTrees(*eight, *four);  // removing from the end is an edit
  EXPECT_EQ(d.kind, TreeDiff::Kind::kEdit);
  EXPECT_EQ(d.common_prefix, 4u);
  d = DiffTrees(*four, *Tree({"op0", "op1", "op3", "op2"}));
  EXPECT_EQ(d.kind, TreeDiff::Kind::kEdit);
  EXPECT_EQ(d.common_prefix, 2u);
  EXPECT_EQ(DiffTrees(*four, *Counting(4)).kind, TreeDiff::Kind::kIdentical);
  Mission paper;
  paper.scheme = TreeScheme::kPaper;
  for (int i = 0; i < 4; ++i) paper.operations.push_back({"op" + std::to_string(i), "act", std::nullopt});
  d = DiffTrees(*four, MissionTree::Encode(paper));
  EXPECT_FALSE(d.same_encoding);
  EXPECT_EQ(d.common_prefix, 0u);
}

TEST(MissionUpdateTest, MakeUpdateProvesAppendsAndBoundsEdits) {
  const auto four = Counting(4), eight = Counting(8);
  auto u = MakeUpdate(*four, *eight, 1);
  ASSERT_TRUE(u.ok()) << u.error();
  EXPECT_EQ(u->kind, UpdateKind::kAppend);
  EXPECT_EQ(u->carried, 4u);
  EXPECT_EQ(u->consistency, ProveConsistency(eight->tree(), 4).path);
  EXPECT_TRUE(CheckUpdate(*u, 1, *four, *eight).ok());
  EXPECT_FALSE(MakeUpdate(*four, *eight, 1, 3).ok());  // an append carries all
  EXPECT_FALSE(MakeUpdate(*four, *Counting(4), 1).ok());  // identical

  const auto reordered = Tree({"op0", "op1", "op3", "op2", "op4"});
  auto e = MakeUpdate(*four, *reordered, 1);
  ASSERT_TRUE(e.ok()) << e.error();
  EXPECT_EQ(e->kind, UpdateKind::kEdit);
  EXPECT_EQ(e->carried, 2u);
  EXPECT_TRUE(e->consistency.empty());
  EXPECT_TRUE(MakeUpdate(*four, *reordered, 1, 1).ok());
  EXPECT_FALSE(MakeUpdate(*four, *reordered, 1, 3).ok());
}

TEST(MissionUpdateTest, EncodingRoundTripsAndRefusesDamage) {
  const auto u = *MakeUpdate(*Counting(5), *Counting(13), 7);
  const std::vector<uint8_t> bytes = EncodeUpdate(u);
  auto back = DecodeUpdate(bytes);
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_EQ(*back, u);
  for (size_t len = 0; len < bytes.size(); ++len) {
    EXPECT_FALSE(DecodeUpdate(std::span<const uint8_t>(bytes).first(len)).ok()) << len;
  }
  std::vector<uint8_t> padded = bytes;
  padded.push_back(0);
  EXPECT_FALSE(DecodeUpdate(padded).ok());
  std::vector<uint8_t> kind = bytes;
  kind[0] = 3;
  EXPECT_FALSE(DecodeUpdate(kind).ok());
}

// The robot's side: CheckAnnouncement with the tree it holds.
struct Swarm {
  Ed25519PrivateKey key = OperatorKey();
  Ed25519PublicKey pub = *Ed25519PublicKeyOf(OperatorKey());
  std::shared_ptr<const MissionTree> v1 = Counting(4);
  HeldMission held{1, v1->root(), v1};

  MissionAnnouncement Announce(uint64_t version, const MissionTree& tree, std::optional<MissionUpdate> u) {
    return *SignAnnouncement(version, tree, key, std::move(u));
  }
  // An announcement whose update is altered after the operator signed it.
  MissionAnnouncement Tampered(MissionAnnouncement a, const std::function<void(MissionUpdate&)>& change) {
    change(*a.update);
    return a;
  }
  // One the operator did sign, with what it says (a mistaken or misled
  // operator's tool, or the operator's key in other hands).
  MissionAnnouncement Signed(uint64_t version, const MissionTree& tree, MissionUpdate u) {
    return Announce(version, tree, std::move(u));
  }
};

void ExpectRefused(const Result<AnnouncementVerdict>& v, const std::string& why) {
  ASSERT_FALSE(v.ok()) << "accepted; expected refused: " << why;
  EXPECT_NE(v.error().find(why), std::string::npos) << v.error();
  EXPECT_EQ(v.error().find('\n'), std::string::npos) << v.error();
}

TEST(MissionUpdateTest, AnAppendKeepsEverythingAndAnEditExactlyThePrefix) {
  Swarm s;
  const auto eight = Counting(8);
  auto v = CheckAnnouncement(s.Announce(2, *eight, *MakeUpdate(*s.v1, *eight, 1)), s.pub, s.held);
  ASSERT_TRUE(v.ok()) << v.error();
  EXPECT_EQ(v->kind, AnnouncementVerdict::Kind::kNew);
  EXPECT_EQ(v->carried, 4u);
  const auto edit = Tree({"op0", "op1", "x", "op3"});
  v = CheckAnnouncement(s.Announce(2, *edit, *MakeUpdate(*s.v1, *edit, 1, 1)), s.pub, s.held);
  ASSERT_TRUE(v.ok()) << v.error();
  EXPECT_EQ(v->carried, 1u);
  // Without an update a new version is a new mission, as before updates.
  v = CheckAnnouncement(s.Announce(2, *eight, std::nullopt), s.pub, s.held);
  ASSERT_TRUE(v.ok());
  EXPECT_EQ(v->carried, 0u);
  // A robot that missed a version cannot chain the update to its tree: it
  // starts afresh rather than keep what the operator may have dropped.
  const HeldMission older{0, s.v1->root(), s.v1};
  v = CheckAnnouncement(s.Announce(2, *eight, *MakeUpdate(*s.v1, *eight, 1)), s.pub, older);
  ASSERT_TRUE(v.ok()) << v.error();
  EXPECT_EQ(v->carried, 0u);
}

TEST(MissionUpdateTest, ForgedUpdatesAreRefused) {
  Swarm s;
  const auto eight = Counting(8);
  const MissionUpdate good = *MakeUpdate(*s.v1, *eight, 1);
  const MissionAnnouncement a = s.Announce(2, *eight, good);

  // Altered in transit: the signature covers every field of the update.
  ExpectRefused(CheckAnnouncement(s.Tampered(a, [](MissionUpdate& u) { u.consistency[0].mutable_data()[3] ^= 1; }), s.pub, s.held),
                "signature");
  ExpectRefused(CheckAnnouncement(s.Tampered(a, [](MissionUpdate& u) { u.carried = 3; }), s.pub, s.held), "signature");
  MissionAnnouncement stripped = a;
  stripped.update.reset();
  ExpectRefused(CheckAnnouncement(stripped, s.pub, s.held), "signature");

  // Signed, but false.
  MissionUpdate forged = good;
  forged.consistency[0].mutable_data()[0] ^= 0x80;
  ExpectRefused(CheckAnnouncement(s.Signed(2, *eight, forged), s.pub, s.held), "consistency proof refused");

  // For the wrong old root: an append to a tree this robot does not hold.
  const auto other = Counting(3);
  MissionUpdate wrong_root = *MakeUpdate(*other, *eight, 1);
  ExpectRefused(CheckAnnouncement(s.Signed(2, *eight, wrong_root), s.pub, s.held), "this robot holds");
  wrong_root = good;
  wrong_root.old_root = other->root();
  ExpectRefused(CheckAnnouncement(s.Signed(2, *eight, wrong_root), s.pub, s.held), "this robot holds");

  // Claiming a shorter tree: an "append" whose new tree has fewer operations.
  const auto three = Counting(3);
  MissionUpdate shorter = good;
  shorter.consistency = {};
  ExpectRefused(CheckAnnouncement(s.Signed(2, *three, shorter), s.pub, s.held), "not a longer one");
  // And one that claims the held tree is shorter than it is.
  MissionUpdate smaller_old = *MakeUpdate(*three, *eight, 1);
  smaller_old.old_root = s.v1->root();
  ExpectRefused(CheckAnnouncement(s.Signed(2, *eight, smaller_old), s.pub, s.held), "this robot holds");

  // A rollback: an older version, however well proved.
  const HeldMission at_three{3, s.v1->root(), s.v1};
  MissionUpdate from_three = good;
  from_three.from_version = 3;
  ExpectRefused(CheckAnnouncement(s.Signed(2, *eight, from_three), s.pub, at_three), "older than the held version");

  // An edit whose carried prefix is not the robot's.
  const auto edit = Tree({"op0", "x", "op2", "op3"});
  MissionUpdate bad_edit{UpdateKind::kEdit, 1, 4, s.v1->root(), 3, {}};
  ExpectRefused(CheckAnnouncement(s.Signed(2, *edit, bad_edit), s.pub, s.held), "operation 1 of the new tree is not the held one");
  bad_edit.carried = 5;
  ExpectRefused(CheckAnnouncement(s.Signed(2, *edit, bad_edit), s.pub, s.held), "more than the trees have");
  // An edit that smuggles a proof, and an append that carries less.
  MissionUpdate edit_with_proof{UpdateKind::kEdit, 1, 4, s.v1->root(), 1, good.consistency};
  ExpectRefused(CheckAnnouncement(s.Signed(2, *edit, edit_with_proof), s.pub, s.held), "carries no consistency proof");
  MissionUpdate partial = good;
  partial.carried = 2;
  ExpectRefused(CheckAnnouncement(s.Signed(2, *eight, partial), s.pub, s.held), "must carry over every old operation");
}

TEST(MissionUpdateTest, AnnouncementFilesKeepTheUpdateAndReadTheOldForm) {
  Swarm s;
  const auto eight = Counting(8);
  const MissionAnnouncement a = s.Announce(2, *eight, *MakeUpdate(*s.v1, *eight, 1));
  auto back = DecodeAnnouncement(EncodeAnnouncement(a));
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_EQ(back->update, a.update);
  EXPECT_TRUE(CheckAnnouncement(*back, s.pub, s.held).ok());
  // Truncation anywhere is refused or fails the signature, never accepted.
  const std::vector<uint8_t> bytes = EncodeAnnouncement(a);
  for (size_t len = 0; len < bytes.size(); len += 7) {
    auto r = DecodeAnnouncement(std::span<const uint8_t>(bytes).first(len));
    if (r.ok()) {
      EXPECT_FALSE(CheckAnnouncement(*r, s.pub, s.held).ok()) << len;
    }
  }
  // An announcement signed in the v1 form, as robots persisted them.
  MissionAnnouncement old;
  old.version = 1;
  old.root = s.v1->root();
  old.tree_file = EncodeTreeFile(*s.v1);
  old.signature = *Ed25519Sign(s.key, AnnouncementSignedBytesV1(1, old.root, old.tree_file));
  auto read = DecodeAnnouncement(EncodeAnnouncement(old));
  ASSERT_TRUE(read.ok());
  EXPECT_TRUE(CheckAnnouncement(*read, s.pub, std::nullopt).ok());
  // The v1 form cannot vouch for an update.
  old.update = *MakeUpdate(*s.v1, *eight, 0);
  ExpectRefused(CheckAnnouncement(old, s.pub, std::nullopt), "signature");
}

}  // namespace
}  // namespace swarmproof
