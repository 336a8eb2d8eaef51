// Bridge::Create's resume (sim-bridge/bridge.h) in-process, over the
// fault-injecting file system and real DDS on loopback: a checkpoint that
// fails its checks is moved aside and the bridge starts fresh
// (Resume::kOrFresh); one that cannot be read fails the start with the I/O
// error and stays where it is, even with kOrFresh; a missing one that is
// required is kNotFound.
#include <gtest/gtest.h>

#include "platform/file_io.h"
#include "sim-bridge/bridge.h"
#include "support/test_domain.h"
#include "tests/support/test_authority.h"
#include "tests/support/fault_injecting_file_system.h"

namespace swarmproof::bridge {
namespace {

using test_support::FaultInjectingFileSystem;

BridgeOptions Options(FaultInjectingFileSystem& fs, Resume resume) {
  BridgeOptions o;
  o.identity = swarmproof::test_support::TestAuthority::Get().Enroll(Role::kBridge, 0, 1000);
  o.operator_key = swarmproof::test_support::TestAuthority::Get().public_key();
  o.domain = TestDomain(0);
  o.world.robots = 2;
  o.world.tasks = {{"red", {0, 0}}, {"green", {4, 4}}};
  o.checkpoint_path = "run/c.ckpt";
  o.resume = resume;
  o.fs = &fs;
  return o;
}

void Put(FaultInjectingFileSystem& fs, const std::string& text) {
  ASSERT_TRUE(CreateDirDurably(fs, "run").ok());
  ASSERT_TRUE(WriteFileAtomic(fs, "run/c.ckpt", {reinterpret_cast<const uint8_t*>(text.data()), text.size()}).ok());
  fs.Settle();
}

TEST(BridgeResumeTest, ACorruptCheckpointIsMovedAsideAndTheBridgeStartsFresh) {
  FaultInjectingFileSystem fs;
  Put(fs, "not a checkpoint at all, long enough to be looked at");
  auto b = Bridge::Create(Options(fs, Resume::kOrFresh));
  ASSERT_TRUE(b.ok()) << b.error();
  EXPECT_EQ(fs.List("run"), (std::vector<std::string>{"c.ckpt.corrupt"}));
}

TEST(BridgeResumeTest, AnUnreadableCheckpointFailsTheStartAndStaysWhereItIs) {
  for (Resume resume : {Resume::kOrFresh, Resume::kRequired}) {
    FaultInjectingFileSystem fs;
    Put(fs, "whatever is on the bad sector");
    fs.FailReadsOf("run/c.ckpt");
    auto b = Bridge::Create(Options(fs, resume));
    ASSERT_FALSE(b.ok());
    EXPECT_EQ(b.code(), ErrorCode::kIoError);
    EXPECT_EQ(b.error(), "cannot resume from run/c.ckpt: cannot read: Input/output error (injected)");
    EXPECT_EQ(fs.List("run"), (std::vector<std::string>{"c.ckpt"}));
    EXPECT_EQ(fs.steps(), 0u) << "nothing was renamed or written";
  }
}

TEST(BridgeResumeTest, AMissingRequiredCheckpointIsNotFound) {
  FaultInjectingFileSystem fs;
  auto b = Bridge::Create(Options(fs, Resume::kRequired));
  ASSERT_FALSE(b.ok());
  EXPECT_EQ(b.code(), ErrorCode::kNotFound);
  EXPECT_EQ(b.error(), "cannot resume: no checkpoint at run/c.ckpt");
  auto fresh = Bridge::Create(Options(fs, Resume::kOrFresh));
  EXPECT_TRUE(fresh.ok()) << fresh.error();
}

}  // namespace
}  // namespace swarmproof::bridge
