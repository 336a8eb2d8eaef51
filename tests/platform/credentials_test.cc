// LoadRoster: every participant's credential directory is read, and each
// credential must be the operator's and valid; anything else is refused
// naming the file, and nothing is believed from a roster that fails.
#include "platform/credentials.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "crypto/ed25519.h"
#include "platform/file_io.h"
#include "platform/keys.h"

namespace swarmproof {
namespace {

namespace fs = std::filesystem;

class RosterTest : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("roster-test-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    key_ = *GenerateEd25519Key();
    pub_ = *Ed25519PublicKeyOf(key_);
    now_ = UnixNowMs();
  }
  void TearDown() override { fs::remove_all(dir_); }

  Credential EnrollInto(const std::string& name, Role role, uint32_t id, uint64_t serial,
                        const Ed25519PrivateKey& by) {
    auto c = Enroll((dir_ / name).string(), EnrollRequest{role, id, serial, now_ - 60'000, now_ + 3'600'000}, by);
    EXPECT_TRUE(c.ok()) << c.error();
    return *c;
  }

  fs::path dir_;
  Ed25519PrivateKey key_{};
  Ed25519PublicKey pub_{};
  uint64_t now_ = 0;
};

TEST_F(RosterTest, EveryParticipantsCredentialIsLoadedInNameOrder) {
  const Credential bridge = EnrollInto("bridge", Role::kBridge, 0, 3, key_);
  const Credential r1 = EnrollInto("robot-1", Role::kRobot, 1, 1, key_);
  const Credential r2 = EnrollInto("robot-2", Role::kRobot, 2, 2, key_);
  fs::create_directories(dir_ / "not-a-participant");  // no credential file: not part of the roster
  auto roster = LoadRoster(dir_.string(), pub_, now_);
  ASSERT_TRUE(roster.ok()) << roster.error();
  ASSERT_EQ(roster->size(), 3u);
  EXPECT_EQ((*roster)[0].serial, bridge.serial);
  EXPECT_EQ((*roster)[1].serial, r1.serial);
  EXPECT_EQ((*roster)[2].serial, r2.serial);
  EXPECT_EQ((*roster)[2].id, 2u);
}

TEST_F(RosterTest, ACredentialOfAnotherOperatorIsRefusedNamingItsFile) {
  EnrollInto("robot-1", Role::kRobot, 1, 1, key_);
  const Ed25519PrivateKey other = *GenerateEd25519Key();
  EnrollInto("robot-2", Role::kRobot, 2, 2, other);
  auto roster = LoadRoster(dir_.string(), pub_, now_);
  ASSERT_FALSE(roster.ok());
  EXPECT_NE(roster.error().find("robot-2/credential"), std::string::npos) << roster.error();
}

TEST_F(RosterTest, EveryFlippedBitOfACredentialFileIsRefused) {
  EnrollInto("robot-1", Role::kRobot, 1, 1, key_);
  const std::string file = (dir_ / "robot-1" / "credential").string();
  const std::vector<uint8_t> good = *ReadFileBytes(file);
  for (size_t bit = 0; bit < good.size() * 8; ++bit) {
    std::vector<uint8_t> bad = good;
    bad[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
    ASSERT_TRUE(WriteFileAtomic(file, bad).ok());
    EXPECT_FALSE(LoadRoster(dir_.string(), pub_, now_).ok()) << "bit " << bit;
  }
  const std::vector<uint8_t> cut(good.begin(), good.end() - 1);
  ASSERT_TRUE(WriteFileAtomic(file, cut).ok());
  EXPECT_FALSE(LoadRoster(dir_.string(), pub_, now_).ok()) << "truncated";
  ASSERT_TRUE(WriteFileAtomic(file, good).ok());
  EXPECT_TRUE(LoadRoster(dir_.string(), pub_, now_).ok());
}

TEST_F(RosterTest, AnExpiredCredentialIsRefused) {
  EnrollInto("robot-1", Role::kRobot, 1, 1, key_);
  EXPECT_FALSE(LoadRoster(dir_.string(), pub_, now_ + 7'200'000).ok());
}

TEST_F(RosterTest, AnEmptyOrMissingRosterIsAnError) {
  EXPECT_FALSE(LoadRoster(dir_.string(), pub_, now_).ok());
  EXPECT_FALSE(LoadRoster((dir_ / "missing").string(), pub_, now_).ok());
}

}  // namespace
}  // namespace swarmproof
