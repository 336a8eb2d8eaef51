// A daemon's answer to a Perception is its MotionCommand, written on a
// volatile topic: written before any reader of it is matched, it is lost,
// and in lockstep the bridge then waits out its whole answer timeout for it.
// With a hundred processes discovering each other at once the bridge's
// command reader is matched seconds after its Perception writer. A real
// swarmd process, on real DDS on loopback, holds the answer until a reader
// is matched: the test plays the bridge, and makes its command reader only
// once the daemon has logged that it holds an answer.
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "platform/credentials.h"
#include "platform/dds/contract.h"
#include "platform/dds/sealed_codec.h"
#include "support/test_domain.h"
#include "tests/support/child_process.h"
#include "tests/support/must.h"
#include "tests/support/test_authority.h"

namespace swarmproof {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

template <typename Pred>
bool Until(Pred pred, milliseconds timeout, milliseconds every = milliseconds(10)) {
  const auto deadline = Clock::now() + timeout;
  while (Clock::now() < deadline) {
    if (pred()) return true;
    std::this_thread::sleep_for(every);
  }
  return pred();
}

TEST(AnswerHoldTest, AnAnswerReadyBeforeAnyReaderOfCommandsIsWrittenOnceOneMatches) {
  constexpr uint32_t kDomain = TestDomain(0);
  auto& authority = test_support::TestAuthority::Get();
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("answer-hold-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  test_support::ChildProcess swarmd({SWARMPROOF_SWARMD, "--id", "1", "--domain", std::to_string(kDomain), "--credential", authority.RobotDir(1),
                        "--state-dir", (dir / "state").string(), "--log-level", "debug"},
                              (dir / "swarmd.log").string());
  auto logged = [&](const std::string& what) { return swarmd.Log().find(what) != std::string::npos; };
  ASSERT_TRUE(swarmd.started());

  // The bridge, played by this test: its credential out, robot 1's heard.
  const Identity bridge = authority.Enroll(Role::kBridge, 0, 1000);
  Keyring keyring(authority.public_key(), kDomain, bridge);
  Sealer sealer(bridge, kDomain, NewSession());
  auto domain = Must(dds::Domain::Create(kDomain));
  auto credentials = Must(dds::Topic<swarmproof_wire_Credential>::Create(domain.participant()));
  auto perceptions = Must(dds::Topic<swarmproof_wire_Perception>::Create(domain.participant()));
  auto commands = Must(dds::Topic<swarmproof_wire_MotionCommand>::Create(domain.participant()));
  auto credential_writer = Must(dds::ContractWriter(credentials));
  auto credential_reader = Must(dds::ContractReader(credentials));
  auto perception_writer = Must(dds::ContractWriter(perceptions, dds::Place{.robot = 1}));
  ASSERT_TRUE(dds::WriteCredential(credential_writer, bridge.credential).ok());
  const Credential* robot = nullptr;
  ASSERT_TRUE(Until(
      [&] {
        (void)credential_reader.TakeEach(16, [&](const swarmproof_wire_Credential& s) {
          if (auto c = dds::Decode(s); c.ok()) (void)keyring.Admit(*c, UnixNowMs());
        });
        robot = keyring.Find(Role::kRobot, 1);
        auto matched = perception_writer.MatchedCount();
        return robot != nullptr && matched.ok() && *matched >= 1;
      },
      milliseconds(30000)))
      << "the daemon's credential and Perception reader: " << swarmd.Log();

  // Perception(0), again until the daemon says it holds its answer: nobody
  // reads commands yet.
  dds::PerceptionReport p;
  p.robot = 1;
  p.tick = 0;
  p.time_ms = 0;
  ASSERT_TRUE(Until(
      [&] {
        EXPECT_TRUE(dds::WriteSealed(perception_writer, p, sealer, *robot).ok());
        return Until([&] { return logged("no reader of our commands matched yet: holding the answer"); },
                     milliseconds(300), milliseconds(20));
      },
      milliseconds(30000), milliseconds(0)))
      << "the daemon never answered Perception(0): " << swarmd.Log();

  // Now a reader: the held answer comes to it.
  auto command_reader = Must(dds::ContractReader(commands, dds::Place{.robot = 1}));
  std::optional<dds::MotionCommand> answer;
  ASSERT_TRUE(Until(
      [&] {
        auto batch =
            dds::TakeOpened(command_reader, 16, keyring, dds::Receiver{0, bridge.credential.serial, UnixNowMs()});
        if (batch.ok()) {
          for (auto& m : batch->messages) {
            EXPECT_EQ(m.sender.serial, 1u);
            answer = m.message;
          }
        }
        return answer.has_value();
      },
      milliseconds(30000)))
      << "the answer written before any reader matched was lost: " << swarmd.Log();
  EXPECT_EQ(answer->robot, 1u);
  EXPECT_EQ(answer->tick, 0u);
  EXPECT_TRUE(logged("tick 0: answered once a reader of our commands was matched")) << swarmd.Log();
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);  // ours: made above
}

}  // namespace
}  // namespace swarmproof
