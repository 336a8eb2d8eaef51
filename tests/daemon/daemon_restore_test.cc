// Daemon::Create's restore (daemon/swarmd/daemon.h) over the fault-injecting
// file system, on real DDS on loopback: a corrupt state file is moved aside
// and the daemon starts (peers rebuild it); a held file that cannot be read
// fails the start with the I/O error and leaves the state directory exactly
// as it was, since a daemon running on would overwrite it. The same for the
// performance records file.
#include "daemon/swarmd/daemon.h"

#include <gtest/gtest.h>


#include "daemon/swarmd/state_store.h"
#include "platform/file_io.h"
#include "support/test_domain.h"
#include "platform/credentials.h"
#include "platform/keys.h"
#include "tests/support/must.h"
#include "tests/support/fault_injecting_file_system.h"

namespace swarmproof {
namespace {

using test_support::FaultInjectingFileSystem;

constexpr char kDir[] = "state/robot1";

Ed25519PrivateKey Key() {
  Ed25519PrivateKey k{};
  for (size_t i = 0; i < k.size(); ++i) k[i] = static_cast<uint8_t>(3 * i + 5);
  return k;
}

// A robot directory holding a mission and a state of 2 operations, durably.
void Prepare(FaultInjectingFileSystem& fs) {
  Mission m;
  for (size_t i = 0; i < 4; ++i) m.operations.push_back({"s" + std::to_string(i), "a", std::nullopt});
  auto tree = std::make_shared<const MissionTree>(MissionTree::Encode(m));
  MissionState state(tree);
  Hasher h(m.hash);
  TreeHasher th(tree->scheme(), tree->algorithm());
  for (size_t k = 0; k < 2; ++k) ASSERT_TRUE(state.Complete(th, HashOperation(h, m.operations[k]), Origin::kPerformed, 1).ok());
  auto store = StateStore::Open(kDir, &fs);
  ASSERT_TRUE(store.ok()) << store.error();
  ASSERT_TRUE(store->SaveAnnouncement(*SignAnnouncement(1, *tree, Key())).ok());
  ASSERT_TRUE(store->SaveState(state).ok());
  fs.Settle();
}

DaemonOptions Options(FaultInjectingFileSystem& fs) {
  DaemonOptions o;
  o.id = 1;
  o.domain = TestDomain(0);
  o.operator_key = *Ed25519PublicKeyOf(Key());
  // Robot 1, enrolled by the same operator.
  o.identity.signing_key = Must(GenerateEd25519Key());
  o.identity.agreement_key = Must(GenerateX25519Key());
  Credential c;
  c.role = Role::kRobot;
  c.id = 1;
  c.serial = 1;
  c.signing_key = *Ed25519PublicKeyOf(o.identity.signing_key);
  c.agreement_key = *X25519PublicKeyOf(o.identity.agreement_key);
  c.not_before_ms = UnixNowMs() - 60'000;
  c.not_after_ms = UnixNowMs() + 86'400'000;
  o.identity.credential = Must(IssueCredential(c, Key()));
  o.state_dir = kDir;
  o.fs = &fs;
  return o;
}

std::vector<uint8_t> Contents(FaultInjectingFileSystem& fs, const std::string& name) {
  auto bytes = fs.ReadFile(std::string(kDir) + "/" + name, 1 << 20);
  EXPECT_TRUE(bytes.ok()) << bytes.error();
  return bytes.ok() ? *bytes : std::vector<uint8_t>();
}

TEST(DaemonRestoreTest, AHeldStateIsTakenBackAndNothingIsWritten) {
  FaultInjectingFileSystem fs;
  Prepare(fs);
  auto d = Daemon::Create(Options(fs));
  ASSERT_TRUE(d.ok()) << d.error();
  EXPECT_EQ(fs.List(kDir), (std::vector<std::string>{"mission.ann", "state.bin"}));
  EXPECT_EQ(fs.steps(), 0u);
}

TEST(DaemonRestoreTest, ACorruptStateFileIsMovedAsideAndTheDaemonStarts) {
  FaultInjectingFileSystem fs;
  Prepare(fs);
  std::vector<uint8_t> bytes = Contents(fs, "state.bin");
  bytes[bytes.size() / 2] ^= 1;
  ASSERT_TRUE(WriteFileAtomic(fs, std::string(kDir) + "/state.bin", bytes).ok());
  auto d = Daemon::Create(Options(fs));
  ASSERT_TRUE(d.ok()) << d.error();
  EXPECT_EQ(fs.List(kDir), (std::vector<std::string>{"mission.ann", "state.bin.corrupt"}));
  EXPECT_EQ(Contents(fs, "state.bin.corrupt"), bytes) << "moved aside as it was, for a post-mortem";
}

TEST(DaemonRestoreTest, AnUnreadableStateFileFailsTheStartAndIsLeftAlone) {
  FaultInjectingFileSystem fs;
  Prepare(fs);
  const std::vector<uint8_t> before = Contents(fs, "state.bin");
  fs.FailReadsOf(std::string(kDir) + "/state.bin");
  auto d = Daemon::Create(Options(fs));
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.code(), ErrorCode::kIoError);
  EXPECT_EQ(d.error(), std::string(kDir) +
                           "/state.bin: cannot read: Input/output error (injected) (I/O error): not starting, so as "
                           "to overwrite nothing in the state directory");
  EXPECT_EQ(fs.List(kDir), (std::vector<std::string>{"mission.ann", "state.bin"}));
  EXPECT_EQ(fs.steps(), 0u) << "nothing was written, renamed or removed";
}

TEST(DaemonRestoreTest, AnUnreadableAnnouncementFailsTheStartAndIsLeftAlone) {
  FaultInjectingFileSystem fs;
  Prepare(fs);
  fs.FailReadsOf(std::string(kDir) + "/mission.ann");
  auto d = Daemon::Create(Options(fs));
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.code(), ErrorCode::kIoError);
  EXPECT_NE(d.error().find("mission.ann: cannot read"), std::string::npos) << d.error();
  EXPECT_EQ(fs.List(kDir), (std::vector<std::string>{"mission.ann", "state.bin"}));
  EXPECT_EQ(fs.steps(), 0u);
}

// records.bin is read as the other files are: a garbled one is moved aside
// and the daemon starts (the records it relayed come back from peers); one
// that cannot be read fails the start and is left alone. (That held records
// are republished after a restart is receipt_workflow_test's: it needs a
// second process on the domain.)
TEST(DaemonRestoreTest, AGarbledRecordsFileIsMovedAsideAndAnUnreadableOneFailsTheStart) {
  FaultInjectingFileSystem fs;
  Prepare(fs);
  ASSERT_TRUE(WriteFileAtomic(fs, std::string(kDir) + "/records.bin", std::vector<uint8_t>(40, 7)).ok());
  fs.Settle();
  {
    auto d = Daemon::Create(Options(fs));
    ASSERT_TRUE(d.ok()) << d.error();
    EXPECT_EQ(fs.List(kDir), (std::vector<std::string>{"mission.ann", "records.bin.corrupt", "state.bin"}));
  }
  ASSERT_TRUE(WriteFileAtomic(fs, std::string(kDir) + "/records.bin", std::vector<uint8_t>(40, 7)).ok());
  fs.Settle();
  const uint64_t steps = fs.steps();
  fs.FailReadsOf(std::string(kDir) + "/records.bin");
  auto failed = Daemon::Create(Options(fs));
  ASSERT_FALSE(failed.ok());
  EXPECT_EQ(failed.code(), ErrorCode::kIoError);
  EXPECT_NE(failed.error().find("records.bin: cannot read"), std::string::npos) << failed.error();
  EXPECT_EQ(fs.steps(), steps) << "nothing was written, renamed or removed";
}

}  // namespace
}  // namespace swarmproof
