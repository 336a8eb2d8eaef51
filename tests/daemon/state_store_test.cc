// swarmd's StateStore (daemon/swarmd/state_store.h) on the fault-injecting
// file system: what each kind of bad file comes back as (a corrupt one is
// kCorruption and moved aside; one that cannot be read is kIoError and left
// exactly as it was), and, crashed at every step of a save and brought back
// in every state a power loss allows, a reopened store reads the old or the
// new announcement and state, never a torn one, never a refusal, and the new
// ones whenever the save had returned OK.
#include "daemon/swarmd/state_store.h"

#include <gtest/gtest.h>

#include "tests/support/crash_sweep.h"
#include "tests/support/fault_injecting_file_system.h"

namespace swarmproof {
namespace {

using test_support::CrashPoint;
using test_support::FaultInjectingFileSystem;
using test_support::SweepCrashes;

constexpr char kDir[] = "/var/swarmd/robot1";

Ed25519PrivateKey Key() {
  Ed25519PrivateKey k{};
  for (size_t i = 0; i < k.size(); ++i) k[i] = static_cast<uint8_t>(7 * i + 1);
  return k;
}

struct Fixture {
  Fixture() {
    Mission m;
    for (size_t i = 0; i < 6; ++i) m.operations.push_back({"s" + std::to_string(i), "a", std::nullopt});
    tree = std::make_shared<const MissionTree>(MissionTree::Encode(m));
    Hasher h(m.hash);
    for (const auto& op : m.operations) evidence.push_back(HashOperation(h, op));
    ann = *SignAnnouncement(2, *tree, Key());
  }
  // The state after the first n operations.
  MissionState State(size_t n) const {
    MissionState s(tree);
    TreeHasher th(tree->scheme(), tree->algorithm());
    for (size_t k = 0; k < n; ++k) EXPECT_TRUE(s.Complete(th, evidence[k], Origin::kPerformed, 1).ok());
    return s;
  }
  std::shared_ptr<const MissionTree> tree;
  std::vector<OperationHashes> evidence;
  MissionAnnouncement ann;
};

StateStore Open(FileSystem& fs) {
  auto store = StateStore::Open(kDir, &fs);
  EXPECT_TRUE(store.ok()) << store.error();
  return std::move(store).value();
}

void Put(FaultInjectingFileSystem& fs, const std::string& name, const std::string& bytes) {
  auto f = fs.NewWritableFile(std::string(kDir) + "/" + name);
  ASSERT_TRUE(f.ok());
  ASSERT_TRUE((*f)->Append({reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()}).ok());
  fs.Settle();
}

TEST(StateStoreTest, NothingHeldIsNotAnError) {
  FaultInjectingFileSystem fs;
  StateStore store = Open(fs);
  Fixture f;
  auto a = store.LoadAnnouncement();
  ASSERT_TRUE(a.ok()) << a.error();
  EXPECT_FALSE(a->has_value());
  auto s = store.LoadState(f.tree);
  ASSERT_TRUE(s.ok()) << s.error();
  EXPECT_FALSE(s->has_value());
}

TEST(StateStoreTest, ACorruptFileIsCorruptionAndMovedAside) {
  FaultInjectingFileSystem fs;
  StateStore store = Open(fs);
  Fixture f;
  Put(fs, "mission.ann", "garbage");
  Put(fs, "state.bin", "garbage");
  auto a = store.LoadAnnouncement();
  EXPECT_EQ(a.code(), ErrorCode::kCorruption);
  EXPECT_EQ(a.error(), std::string(kDir) + "/mission.ann: not a swarmproof announcement file (moved aside)");
  auto s = store.LoadState(f.tree);
  EXPECT_EQ(s.code(), ErrorCode::kCorruption);
  EXPECT_EQ(s.error(), std::string(kDir) + "/state.bin: not a swarmproof state file (bad magic or too short) (moved aside)");
  EXPECT_EQ(fs.List(kDir), (std::vector<std::string>{"mission.ann.corrupt", "state.bin.corrupt"}));
}

// A mission fetched in chunks is kept as its head and the tree's leaves;
// saving it removes the whole-tree announcement this store wrote, and saving
// an announcement removes the head, so one mission is held. A garbled head
// file is moved aside.
TEST(StateStoreTest, AFetchedMissionIsKeptAsItsHeadAndLeavesAndReplacesTheAnnouncement) {
  FaultInjectingFileSystem fs;
  StateStore store = Open(fs);
  Fixture f;
  ASSERT_TRUE(store.SaveAnnouncement(f.ann).ok());
  const HeadAnnouncement head = *SignHeadAnnouncement(3, *f.tree, Key());
  ASSERT_TRUE(store.SaveHead(head, *f.tree).ok());
  EXPECT_EQ(fs.List(kDir), (std::vector<std::string>{"mission.head"}));
  auto got = store.LoadHead();
  ASSERT_TRUE(got.ok()) << got.error();
  ASSERT_TRUE(got->has_value());
  EXPECT_EQ((*got)->head.head, head.head);
  EXPECT_EQ((*got)->head.signature, head.signature);
  const MissionTree back =
      MissionTree::FromLeafHashes(head.head.scheme, head.head.algorithm, (*got)->leaves);
  EXPECT_EQ(back.root(), f.tree->root());
  ASSERT_TRUE(store.SaveAnnouncement(f.ann).ok());
  EXPECT_EQ(fs.List(kDir), (std::vector<std::string>{"mission.ann"}));
  auto none = store.LoadHead();
  ASSERT_TRUE(none.ok()) << none.error();
  EXPECT_FALSE(none->has_value());
  Put(fs, "mission.head", "SWPHEAD1garbage");
  EXPECT_EQ(store.LoadHead().code(), ErrorCode::kCorruption);
  EXPECT_EQ(fs.List(kDir), (std::vector<std::string>{"mission.ann", "mission.head.corrupt"}));
}

TEST(StateStoreTest, TheRevocationListIsKeptAndAGarbledOneMovedAside) {
  FaultInjectingFileSystem fs;
  StateStore store = Open(fs);
  auto none = store.LoadRevocation();
  ASSERT_TRUE(none.ok()) << none.error();
  EXPECT_FALSE(none->has_value());
  const Revocation r = *SignRevocation(4, {12, 99}, Key());
  ASSERT_TRUE(store.SaveRevocation(r).ok());
  fs.Settle();
  StateStore reopened = Open(fs);
  auto back = reopened.LoadRevocation();
  ASSERT_TRUE(back.ok()) << back.error();
  ASSERT_TRUE(back->has_value());
  EXPECT_EQ((*back)->version, 4u);
  EXPECT_EQ((*back)->serials, (std::vector<uint64_t>{12, 99}));
  EXPECT_TRUE(CheckRevocation(**back, *Ed25519PublicKeyOf(Key())).ok());
  Put(fs, "revoked.bin", "garbage");
  auto garbled = reopened.LoadRevocation();
  EXPECT_EQ(garbled.code(), ErrorCode::kCorruption);
  EXPECT_NE(std::find(fs.List(kDir).begin(), fs.List(kDir).end(), "revoked.bin.corrupt"), fs.List(kDir).end());
}

TEST(StateStoreTest, RecordsAreKeptAndADirectoryFromBeforeRecordsHoldsNone) {
  FaultInjectingFileSystem fs;
  StateStore store = Open(fs);
  Fixture f;
  // A state directory from before receipts: an announcement and a state, no
  // records.bin.
  ASSERT_TRUE(store.SaveAnnouncement(f.ann).ok());
  ASSERT_TRUE(store.SaveState(f.State(2)).ok());
  auto none = store.LoadRecords();
  ASSERT_TRUE(none.ok()) << none.error();
  EXPECT_TRUE(none->empty());
  Credential signer;
  signer.id = 1;
  signer.serial = 1;
  signer.signature.assign(kEd25519SignatureSize, 5);
  PerformanceRecord r;
  r.root = f.tree->root();
  r.size = f.tree->size();
  r.index = 1;
  r.robot = 1;
  r.serial = 1;
  r.evidence = f.evidence[1];
  const SignedRecord held = {*SignPerformanceRecord(r, Key()), signer};
  ASSERT_TRUE(store.SaveRecords(std::vector<SignedRecord>{held}).ok());
  fs.Settle();
  StateStore reopened = Open(fs);
  auto back = reopened.LoadRecords();
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_EQ(*back, std::vector<SignedRecord>{held});
  auto state = reopened.LoadState(f.tree);
  ASSERT_TRUE(state.ok() && state->has_value());
  EXPECT_EQ((*state)->index(), 2u);
  Put(fs, "records.bin", "garbage");
  auto garbled = reopened.LoadRecords();
  EXPECT_EQ(garbled.code(), ErrorCode::kCorruption);
  EXPECT_NE(std::find(fs.List(kDir).begin(), fs.List(kDir).end(), "records.bin.corrupt"), fs.List(kDir).end());
}

TEST(StateStoreTest, AFileThatCannotBeReadIsAnIoErrorAndLeftAsItWas) {
  FaultInjectingFileSystem fs;
  StateStore store = Open(fs);
  Fixture f;
  ASSERT_TRUE(store.SaveAnnouncement(f.ann).ok());
  ASSERT_TRUE(store.SaveState(f.State(3)).ok());
  fs.Settle();
  fs.FailReadsOf(std::string(kDir) + "/mission.ann");
  fs.FailReadsOf(std::string(kDir) + "/state.bin");
  auto a = store.LoadAnnouncement();
  EXPECT_EQ(a.code(), ErrorCode::kIoError);
  EXPECT_EQ(a.error(), std::string(kDir) + "/mission.ann: cannot read: Input/output error (injected)");
  auto s = store.LoadState(f.tree);
  EXPECT_EQ(s.code(), ErrorCode::kIoError);
  EXPECT_EQ(fs.List(kDir), (std::vector<std::string>{"mission.ann", "state.bin"}));
  EXPECT_EQ(fs.steps(), 0u) << "loading changed nothing on disk";
}

TEST(StateStoreTest, AStateOfAnotherMissionIsCorruptionAndMovedAside) {
  FaultInjectingFileSystem fs;
  StateStore store = Open(fs);
  Fixture f;
  ASSERT_TRUE(store.SaveState(f.State(2)).ok());
  Mission other;
  other.operations.push_back({"x", "y", std::nullopt});
  auto s = store.LoadState(std::make_shared<const MissionTree>(MissionTree::Encode(other)));
  EXPECT_EQ(s.code(), ErrorCode::kCorruption) << s.error();
  EXPECT_EQ(fs.List(kDir), (std::vector<std::string>{"state.bin.corrupt"}));
}

// What a reopened store reads after a power loss, as bytes (nullopt: no file).
struct Read {
  std::optional<std::vector<uint8_t>> ann, state;
};

Read Reopen(FaultInjectingFileSystem& fs, const Fixture& f, const CrashPoint& at) {
  Read r;
  auto store = StateStore::Open(kDir, &fs);
  EXPECT_TRUE(store.ok()) << store.error() << ": " << at.Describe();
  if (!store.ok()) return r;
  auto a = store->LoadAnnouncement();
  EXPECT_TRUE(a.ok()) << a.error() << ": " << at.Describe();
  if (a.ok() && a->has_value()) r.ann = EncodeAnnouncement(**a);
  auto s = store->LoadState(f.tree);
  EXPECT_TRUE(s.ok()) << s.error() << ": " << at.Describe();
  if (s.ok() && s->has_value()) r.state = EncodeMissionState(**s);
  return r;
}

// The daemon accepting its first mission: the directory made, then the
// announcement and the state saved, in that order (Daemon::AcceptMission).
TEST(StateStoreCrashTest, AcceptingAMissionIsAllOrAPrefixAfterAPowerLossAtAnyStep) {
  Fixture f;
  const std::vector<uint8_t> ann = EncodeAnnouncement(f.ann);
  const std::vector<uint8_t> state = EncodeMissionState(f.State(0));
  auto counts = SweepCrashes(
      [](FaultInjectingFileSystem& fs) { ASSERT_TRUE(fs.CreateDir("/var").ok()); },
      [&](FaultInjectingFileSystem& fs) {
        auto store = StateStore::Open(kDir, &fs);
        if (!store.ok()) return Status(store.failure());
        if (Status s = store->SaveAnnouncement(f.ann); !s.ok()) return s;
        return store->SaveState(f.State(0));
      },
      [&](FaultInjectingFileSystem& fs, const CrashPoint& at) {
        const Read r = Reopen(fs, f, at);
        if (r.ann) {
          EXPECT_EQ(*r.ann, ann) << at.Describe();
        }
        if (r.state) {
          EXPECT_EQ(*r.state, state) << at.Describe();
        }
        EXPECT_TRUE(r.ann || !r.state) << "a state without its announcement: " << at.Describe();
        if (at.write_succeeded) {
          EXPECT_TRUE(r.ann && r.state) << "a save that returned OK was lost: " << at.Describe();
        }
      });
  // two directories (each made and its parent fsynced), two atomic writes of 5 steps
  EXPECT_EQ(counts.steps, 4u + 5u + 5u);
}

// A robot's state saved after each operation (Daemon::Iterate): the old or
// the new, the announcement untouched.
TEST(StateStoreCrashTest, AStateUpdateIsTheOldOrTheNewAfterAPowerLossAtAnyStep) {
  Fixture f;
  const std::vector<uint8_t> ann = EncodeAnnouncement(f.ann);
  const std::vector<uint8_t> old_state = EncodeMissionState(f.State(3));
  const std::vector<uint8_t> new_state = EncodeMissionState(f.State(4));
  auto counts = SweepCrashes(
      [&](FaultInjectingFileSystem& fs) {
        StateStore store = Open(fs);
        ASSERT_TRUE(store.SaveAnnouncement(f.ann).ok());
        ASSERT_TRUE(store.SaveState(f.State(3)).ok());
      },
      [&](FaultInjectingFileSystem& fs) { return Open(fs).SaveState(f.State(4)); },
      [&](FaultInjectingFileSystem& fs, const CrashPoint& at) {
        const Read r = Reopen(fs, f, at);
        ASSERT_TRUE(r.ann && r.state) << "a file saved before was lost: " << at.Describe();
        EXPECT_EQ(*r.ann, ann) << at.Describe();
        if (at.write_succeeded) {
          EXPECT_EQ(*r.state, new_state) << "a save that returned OK was lost: " << at.Describe();
        } else {
          EXPECT_TRUE(*r.state == old_state || *r.state == new_state) << at.Describe();
        }
      });
  EXPECT_EQ(counts.steps, 5u);
}

}  // namespace
}  // namespace swarmproof
