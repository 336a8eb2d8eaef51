// Performance records and job receipts: an honest receipt passes, and each
// way of cheating the customer is refused with its reason, with real
// forgeries (re-signed records, an unenrolled key, another mission's root).
#include "receipt/receipt.h"

#include <gtest/gtest.h>

#include <algorithm>

#include <nlohmann/json.hpp>

#include "mission/announcement.h"
#include "mission/tree_file.h"
#include "trust/test_identities.h"

namespace swarmproof {
namespace {

using test_support::TestOperator;

Mission Job(size_t n, const std::string& salt = "") {
  Mission m;
  for (size_t i = 0; i < n; ++i) m.operations.push_back({"block " + salt + std::to_string(i), "push", std::nullopt});
  return m;
}

bool Mentions(const ReceiptReport& r, const std::string& what) {
  return std::any_of(r.problems.begin(), r.problems.end(),
                     [&](const std::string& p) { return p.find(what) != std::string::npos; });
}

std::string Problems(const ReceiptReport& r) {
  std::string out;
  for (const auto& p : r.problems) out += p + "\n";
  return out;
}

class ReceiptTest : public ::testing::Test {
 protected:
  ReceiptTest()
      : mission_(Job(5)),
        tree_(MissionTree::Encode(mission_)),
        tree_file_(EncodeTreeFile(tree_)),
        robot1_(op_.Enroll(Role::kRobot, 1, 11)),
        robot2_(op_.Enroll(Role::kRobot, 2, 12)) {
    announcement_ = *SignAnnouncement(3, tree_, op_.key);
  }

  PerformanceRecord Record(uint64_t k, const Identity& by, uint64_t at_ms = 1000) {
    Hasher h(mission_.hash);
    PerformanceRecord r;
    r.root = tree_.root();
    r.size = tree_.size();
    r.index = k;
    r.robot = by.credential.id;
    r.serial = by.credential.serial;
    r.at_ms = at_ms + k;
    r.evidence = HashOperation(h, mission_.operations[k]);
    return *SignPerformanceRecord(r, by.signing_key);
  }

  // Robot 1 did operations 0-2, robot 2 did 3-4.
  std::vector<PerformanceRecord> HonestRecords() {
    std::vector<PerformanceRecord> out;
    for (uint64_t k = 0; k < tree_.size(); ++k) out.push_back(Record(k, k < 3 ? robot1_ : robot2_));
    return out;
  }
  std::vector<Credential> Credentials() { return {robot1_.credential, robot2_.credential}; }

  Receipt Honest() {
    auto a = AssembleReceipt(tree_, announcement_, HonestRecords(), Credentials(), op_.public_key());
    EXPECT_TRUE(a.missing.empty());
    EXPECT_EQ(a.refused, 0u);
    return a.receipt;
  }
  ReceiptReport Verify(const Receipt& r, bool with_mission = true) {
    // Through the JSON form, as the customer receives it.
    auto parsed = ParseReceipt(ReceiptToJson(r));
    EXPECT_TRUE(parsed.ok()) << parsed.error();
    return VerifyReceipt(*parsed, tree_, tree_file_, op_.public_key(), with_mission ? &mission_ : nullptr);
  }

  TestOperator op_;
  Mission mission_;
  MissionTree tree_;
  std::vector<uint8_t> tree_file_;
  Identity robot1_, robot2_;
  MissionAnnouncement announcement_;
};

TEST_F(ReceiptTest, RecordsRoundTripAndCheckOnlyAgainstTheirSigner) {
  const PerformanceRecord r = Record(2, robot1_);
  auto back = DecodePerformanceRecord(EncodePerformanceRecord(r));
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_EQ(*back, r);
  EXPECT_TRUE(CheckPerformanceRecord(r, robot1_.credential).ok());
  EXPECT_TRUE(CheckPerformanceRecord(r, robot2_.credential).Is(ErrorCode::kMismatch));
  PerformanceRecord later = r;
  later.at_ms += 1;  // every field is signed, the time too
  EXPECT_TRUE(CheckPerformanceRecord(later, robot1_.credential).Is(ErrorCode::kMismatch));
  // A bridge's key is no robot's, even when it signed the bytes.
  const Identity bridge = op_.Enroll(Role::kBridge, 1, 11);
  EXPECT_TRUE(CheckPerformanceRecord(*SignPerformanceRecord(r, bridge.signing_key), bridge.credential)
                  .Is(ErrorCode::kMismatch));
}

TEST_F(ReceiptTest, RecordFilesRoundTripAndRefuseAnyDamage) {
  std::vector<SignedRecord> records;
  for (const PerformanceRecord& r : HonestRecords()) records.push_back({r, r.robot == 1 ? robot1_.credential : robot2_.credential});
  const std::vector<uint8_t> file = EncodeRecordFile(records);
  auto back = DecodeRecordFile(file);
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_EQ(*back, records);
  EXPECT_TRUE(DecodeRecordFile(EncodeRecordFile({})).ok());
  for (size_t cut : {size_t{0}, size_t{7}, file.size() / 2, file.size() - 1}) {
    EXPECT_TRUE(DecodeRecordFile(std::span(file).first(cut)).Is(ErrorCode::kCorruption)) << cut;
  }
  std::vector<uint8_t> flipped = file;
  flipped[40] ^= 1;
  EXPECT_TRUE(DecodeRecordFile(flipped).Is(ErrorCode::kCorruption));
}

TEST_F(ReceiptTest, AnHonestReceiptPassesWithAndWithoutTheMission) {
  const Receipt r = Honest();
  ASSERT_EQ(r.entries.size(), 5u);
  EXPECT_EQ(r.credentials.size(), 2u);
  for (bool with_mission : {false, true}) {
    const ReceiptReport report = Verify(r, with_mission);
    EXPECT_TRUE(report.valid()) << Problems(report);
    EXPECT_EQ(report.proven, 5u);
    EXPECT_EQ(report.mission_checked, with_mission);
    EXPECT_EQ(report.by_robot.at(1), 3u);
    EXPECT_EQ(report.by_robot.at(2), 2u);
  }
}

TEST_F(ReceiptTest, AMissionNotCompletedIsRefusedNamingTheMissingOperations) {
  std::vector<PerformanceRecord> records = HonestRecords();
  records.erase(records.begin() + 3);
  auto a = AssembleReceipt(tree_, announcement_, records, Credentials(), op_.public_key());
  EXPECT_EQ(a.missing, std::vector<uint64_t>{3});
  const ReceiptReport report = Verify(a.receipt);
  EXPECT_FALSE(report.valid());
  EXPECT_EQ(report.missing, std::vector<uint64_t>{3});
  EXPECT_TRUE(Mentions(report, "missing")) << Problems(report);
}

TEST_F(ReceiptTest, AnOperationDoubledIsRefused) {
  Receipt r = Honest();
  r.entries.push_back(r.entries[1]);
  const ReceiptReport report = Verify(r);
  EXPECT_EQ(report.doubled, std::vector<uint64_t>{1});
  EXPECT_TRUE(Mentions(report, "more than one record")) << Problems(report);
  // Even two different records of one operation, both genuine, are one too many.
  Receipt two = Honest();
  two.entries.push_back({Record(1, robot2_, 5000), two.entries[1].proof});
  two.credentials = Credentials();
  EXPECT_EQ(Verify(two).doubled, std::vector<uint64_t>{1});
}

TEST_F(ReceiptTest, AForgedHsFailsTheLeafAndWithTheMissionTheHashOfTheInput) {
  Receipt r = Honest();
  PerformanceRecord& rec = r.entries[2].record;
  Hasher h(mission_.hash);
  rec.evidence.h_s = h.Hash(std::string_view("block 2 (not really)"));
  // Re-signed by its robot, so only the evidence is wrong: a robot's
  // signature does not make work done.
  rec = *SignPerformanceRecord(rec, robot1_.signing_key);
  const ReceiptReport without = Verify(r, false);
  EXPECT_TRUE(Mentions(without, "operation 2 (robot 1): its leaf")) << Problems(without);
  const ReceiptReport with = Verify(r, true);
  EXPECT_TRUE(Mentions(with, "h_s is not the hash of its sensor input")) << Problems(with);
  // Not re-signed: the signature fails too.
  Receipt tampered = Honest();
  tampered.entries[2].record.evidence.h_s = rec.evidence.h_s;
  EXPECT_TRUE(Mentions(Verify(tampered), "the signature is not")) << Problems(Verify(tampered));
}

TEST_F(ReceiptTest, ASignatureByAnUnenrolledKeyIsRefused) {
  // Someone with a key of their own and a credential they made themselves.
  TestOperator stranger;
  stranger.key = test_support::KeyFrom(99, 9);
  const Identity fake = stranger.Enroll(Role::kRobot, 1, 77);
  Receipt r = Honest();
  r.entries[0].record = Record(0, fake);
  r.credentials.push_back(fake.credential);
  const ReceiptReport report = Verify(r);
  EXPECT_TRUE(Mentions(report, "not issued by the operator's key")) << Problems(report);
  EXPECT_TRUE(Mentions(report, "an unenrolled key")) << Problems(report);
  // Without its credential in the receipt, the same.
  r.credentials.pop_back();
  EXPECT_TRUE(Mentions(Verify(r), "an unenrolled key"));
  // And the collector never picks it.
  std::vector<PerformanceRecord> records = HonestRecords();
  records[0] = Record(0, fake);
  std::vector<Credential> creds = Credentials();
  creds.push_back(fake.credential);
  auto a = AssembleReceipt(tree_, announcement_, records, creds, op_.public_key());
  EXPECT_EQ(a.missing, std::vector<uint64_t>{0});
  EXPECT_EQ(a.refused, 1u);
}

TEST_F(ReceiptTest, ARecordReSignedByAnotherEnrolledRobotThanTheOneNamedIsRefused) {
  Receipt r = Honest();
  // Robot 2 claims robot 1's work for robot 1... signing it itself.
  r.entries[0].record = *SignPerformanceRecord(r.entries[0].record, robot2_.signing_key);
  const ReceiptReport report = Verify(r);
  EXPECT_TRUE(Mentions(report, "operation 0 (robot 1): the signature is not by robot 1")) << Problems(report);
  // Naming robot 1 but the serial of robot 2's credential.
  Receipt s = Honest();
  s.entries[0].record.serial = robot2_.credential.serial;
  s.entries[0].record = *SignPerformanceRecord(s.entries[0].record, robot2_.signing_key);
  EXPECT_TRUE(Mentions(Verify(s), "names robot 1 (serial 12) but is checked against robot 2")) << Problems(Verify(s));
}

TEST_F(ReceiptTest, AReceiptForAnotherRootIsRefused) {
  // A genuine receipt of another job, by the same swarm and operator.
  const Mission other = Job(5, "other ");
  const MissionTree other_tree = MissionTree::Encode(other);
  Hasher h(other.hash);
  std::vector<PerformanceRecord> records;
  for (uint64_t k = 0; k < 5; ++k) {
    PerformanceRecord r;
    r.root = other_tree.root();
    r.size = 5;
    r.index = k;
    r.robot = 1;
    r.serial = 11;
    r.evidence = HashOperation(h, other.operations[k]);
    records.push_back(*SignPerformanceRecord(r, robot1_.signing_key));
  }
  auto a = AssembleReceipt(other_tree, *SignAnnouncement(1, other_tree, op_.key), records, Credentials(),
                           op_.public_key());
  ASSERT_TRUE(a.missing.empty());
  const ReceiptReport report = Verify(a.receipt);
  EXPECT_TRUE(Mentions(report, "the receipt is for root " + other_tree.root().hex())) << Problems(report);
  EXPECT_TRUE(Mentions(report, "the announcement")) << Problems(report);
  EXPECT_TRUE(Mentions(report, "is a record for root")) << Problems(report);
  // Another job's records spliced into this receipt, one by one, too.
  Receipt spliced = Honest();
  spliced.entries[4] = a.receipt.entries[4];
  EXPECT_TRUE(Mentions(Verify(spliced), "operation 4 (robot 1): is a record for root"));
  // And the collector never takes them for this tree.
  EXPECT_EQ(AssembleReceipt(tree_, announcement_, records, Credentials(), op_.public_key()).missing.size(), 5u);
}

TEST_F(ReceiptTest, ATamperedAnnouncementIsRefused) {
  Receipt r = Honest();
  r.announcement_version += 1;  // the operator signed version 3
  EXPECT_TRUE(Mentions(Verify(r), "the announcement (version 4, by tree file) is not signed"));
  Receipt s = Honest();
  s.announcement_signature[5] ^= 1;
  EXPECT_TRUE(Mentions(Verify(s), "the announcement"));
  // Signed by another key: an operator the customer did not hire.
  Receipt t = Honest();
  t.announcement_signature = SignAnnouncement(3, tree_, test_support::KeyFrom(7, 7))->signature;
  EXPECT_TRUE(Mentions(Verify(t), "the announcement"));
}

// A tree handed over in chunks is announced by its head (v3): the receipt
// carries that signature, and is checked against the head of the
// customer's tree, never passed off as a signature of the other form.
TEST_F(ReceiptTest, AReceiptOfAMissionAnnouncedByItsHeadPassesAndItsSignatureStaysOfItsForm) {
  const HeadAnnouncement head = *SignHeadAnnouncement(3, tree_, op_.key);
  auto a = AssembleReceipt(tree_, head, HonestRecords(), Credentials(), op_.public_key());
  ASSERT_TRUE(a.missing.empty());
  EXPECT_EQ(a.receipt.announcement_form, AnnouncementForm::kHead);
  EXPECT_NE(ReceiptToJson(a.receipt).find("\"form\": \"head\""), std::string::npos);
  const ReceiptReport good = Verify(a.receipt);
  EXPECT_TRUE(good.valid()) << Problems(good);
  EXPECT_EQ(good.proven, 5u);
  // The head's signature under the tree-file form, and the tree file's under
  // the head form: each signs other bytes.
  Receipt as_tree = a.receipt;
  as_tree.announcement_form = AnnouncementForm::kTreeFile;
  EXPECT_TRUE(Mentions(Verify(as_tree), "the announcement (version 3, by tree file) is not signed"));
  Receipt as_head = Honest();
  as_head.announcement_form = AnnouncementForm::kHead;
  EXPECT_TRUE(Mentions(Verify(as_head), "the announcement (version 3, by head) is not signed"));
  // Another version, another key.
  Receipt later = a.receipt;
  later.announcement_version = 4;
  EXPECT_TRUE(Mentions(Verify(later), "the announcement (version 4, by head) is not signed"));
  Receipt stranger = a.receipt;
  stranger.announcement_signature = SignHeadAnnouncement(3, tree_, test_support::KeyFrom(7, 7))->signature;
  EXPECT_TRUE(Mentions(Verify(stranger), "is not signed by the operator's key"));
  // The head of another tree under the same signature: the customer's tree
  // is another, so its head is too.
  const MissionTree other = MissionTree::Encode(Job(6));
  const HeadAnnouncement other_head = *SignHeadAnnouncement(3, other, op_.key);
  Receipt swapped = a.receipt;
  swapped.announcement_signature = other_head.signature;
  EXPECT_TRUE(Mentions(Verify(swapped), "the announcement"));
}

// An update's announcement signs the update too, so the receipt carries it
// (of either form), and a receipt that drops or alters it is refused.
TEST_F(ReceiptTest, AnUpdatedMissionsReceiptCarriesTheUpdateItsAnnouncementSigned) {
  Mission longer = mission_;
  longer.operations.push_back({"block extra", "push", std::nullopt});
  const MissionTree old_tree = tree_;
  const MissionUpdate update = *MakeUpdate(old_tree, MissionTree::Encode(longer), 3);
  mission_ = longer;
  tree_ = MissionTree::Encode(longer);
  tree_file_ = EncodeTreeFile(tree_);
  std::vector<PerformanceRecord> records;
  for (uint64_t k = 0; k < tree_.size(); ++k) records.push_back(Record(k, robot1_));
  const MissionAnnouncement by_file = *SignAnnouncement(4, tree_, op_.key, update);
  const HeadAnnouncement by_head = *SignHeadAnnouncement(4, tree_, op_.key, update);
  for (const Receipt& r : {AssembleReceipt(tree_, by_file, records, Credentials(), op_.public_key()).receipt,
                           AssembleReceipt(tree_, by_head, records, Credentials(), op_.public_key()).receipt}) {
    ASSERT_TRUE(r.announcement_update.has_value());
    const ReceiptReport good = Verify(r);
    EXPECT_TRUE(good.valid()) << Problems(good);
    EXPECT_EQ(good.proven, 6u);
    Receipt dropped = r;
    dropped.announcement_update.reset();
    EXPECT_TRUE(Mentions(Verify(dropped), "the announcement (version 4")) << Problems(Verify(dropped));
    Receipt altered = r;
    altered.announcement_update->carried -= 1;
    EXPECT_TRUE(Mentions(Verify(altered), "with an update) is not signed"));
  }
}

// Receipts written before heads existed have no "form": they are of the
// tree-file form, and still verify.
TEST_F(ReceiptTest, AReceiptWithoutAFormIsOfTheTreeFileForm) {
  auto j = nlohmann::json::parse(ReceiptToJson(Honest()));
  ASSERT_EQ(j["announcement"]["form"], "tree");
  j["announcement"].erase("form");
  auto parsed = ParseReceipt(j.dump());
  ASSERT_TRUE(parsed.ok()) << parsed.error();
  EXPECT_EQ(parsed->announcement_form, AnnouncementForm::kTreeFile);
  EXPECT_TRUE(VerifyReceipt(*parsed, tree_, tree_file_, op_.public_key(), &mission_).valid());
  j["announcement"]["form"] = "leaf";
  EXPECT_NE(ParseReceipt(j.dump()).error().find("\"form\" must be \"tree\" or \"head\""), std::string::npos);
  j["announcement"]["form"] = "head";
  j["announcement"]["update"] = "00ff";
  EXPECT_NE(ParseReceipt(j.dump()).error().find("\"update\""), std::string::npos);
  j["announcement"]["update"] = "not hex";
  EXPECT_NE(ParseReceipt(j.dump()).error().find("\"update\" must be hex bytes"), std::string::npos);
}

TEST_F(ReceiptTest, AMissionFileOfAnotherTreeIsRefused) {
  const Mission other = Job(5, "x");
  const Receipt r = Honest();
  auto parsed = ParseReceipt(ReceiptToJson(r));
  const ReceiptReport report = VerifyReceipt(*parsed, tree_, tree_file_, op_.public_key(), &other);
  EXPECT_TRUE(Mentions(report, "does not encode to this tree")) << Problems(report);
}

TEST_F(ReceiptTest, MalformedReceiptsAreRefusedWithTheField) {
  const std::string good = ReceiptToJson(Honest());
  EXPECT_TRUE(ParseReceipt(good).ok());
  for (const auto& [bad, what] : std::vector<std::pair<std::string, std::string>>{
           {"", "receipt"},
           {"[]", "must be an object"},
           {"{\"format\": \"x\"}", "format"},
       }) {
    auto p = ParseReceipt(bad);
    ASSERT_FALSE(p.ok()) << bad;
    EXPECT_NE(p.error().find(what), std::string::npos) << p.error();
  }
  std::string extra = good;
  extra.insert(1, "\"rot\": 1,");
  EXPECT_NE(ParseReceipt(extra).error().find("unknown field \"rot\""), std::string::npos);
  std::string short_hash = good;
  const size_t at = short_hash.find("\"h_s\": \"") + 8;
  short_hash.erase(at, 2);
  EXPECT_NE(ParseReceipt(short_hash).error().find("\"h_s\" is not a 32-byte hash"), std::string::npos);
}

}  // namespace
}  // namespace swarmproof
