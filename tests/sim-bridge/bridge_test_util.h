// Helpers for the sim-bridge process tests: start the real binary with its
// log in a file, stop it, and play robots over DDS in the test process (a
// Perception reader and a MotionCommand writer per robot, in the same
// partitions and QoS as swarmd). Loopback only; every wait is bounded.
#ifndef SWARMPROOF_TESTS_SIM_BRIDGE_BRIDGE_TEST_UTIL_H_
#define SWARMPROOF_TESTS_SIM_BRIDGE_BRIDGE_TEST_UTIL_H_

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "platform/dds/codec.h"
#include "platform/dds/contract.h"
#include "platform/dds/entities.h"
#include "platform/dds/sealed_codec.h"
#include "tests/support/child_process.h"
#include "tests/support/must.h"
#include "tests/support/test_authority.h"

extern char** environ;

namespace swarmproof::bridge::testing {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

// A fresh directory under the system temp dir, removed at the end unless
// the test failed (then its logs are worth keeping).
class TempDir {
 public:
  explicit TempDir(const std::string& name) {
    path_ = std::filesystem::temp_directory_path() /
            ("sim-bridge-test-" + name + "-" + std::to_string(getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    if (!::testing::Test::HasFailure()) {
      std::error_code ec;
      std::filesystem::remove_all(path_, ec);
    } else {
      std::fprintf(stderr, "kept %s for inspection\n", path_.c_str());
    }
  }
  std::string operator/(const std::string& file) const { return (path_ / file).string(); }

 private:
  std::filesystem::path path_;
};

inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The sim-bridge binary running as a child, killed if still running at the
// end of the test. It runs with the test authority's bridge credential
// unless `args` name one.
class BridgeProcess : public swarmproof::test_support::ChildProcess {
 public:
  BridgeProcess(const std::vector<std::string>& args, const std::string& log_path)
      : ChildProcess(Argv(args), log_path) {
    if (!started()) ADD_FAILURE() << "cannot start " << SWARMPROOF_SIM_BRIDGE;
  }

 private:
  static std::vector<std::string> Argv(const std::vector<std::string>& args) {
    std::vector<std::string> argv = {SWARMPROOF_SIM_BRIDGE};
    argv.insert(argv.end(), args.begin(), args.end());
    if (std::find(args.begin(), args.end(), "--credential") == args.end()) {
      argv.insert(argv.end(), {"--credential", swarmproof::test_support::TestAuthority::Get().BridgeDir()});
    }
    return argv;
  }
};

// Robots played by the test: robot ids 1..n on one participant, each
// enrolled by the test authority, sealing what it sends and opening what the
// bridge seals to it.
class RobotPlayers {
 public:
  RobotPlayers(uint32_t domain, size_t robots)
      : domain_id_(domain),
        domain_(Must(dds::Domain::Create(domain))),
        perception_topic_(Must(dds::Topic<swarmproof_wire_Perception>::Create(domain_.participant()))),
        command_topic_(Must(dds::Topic<swarmproof_wire_MotionCommand>::Create(domain_.participant()))),
        status_topic_(Must(dds::Topic<swarmproof_wire_WorldStatus>::Create(domain_.participant()))),
        credential_topic_(Must(dds::Topic<swarmproof_wire_Credential>::Create(domain_.participant()))),
        status_reader_(Must(dds::ContractReader(status_topic_))),
        credential_writer_(Must(dds::ContractWriter(credential_topic_))) {
    auto& authority = swarmproof::test_support::TestAuthority::Get();
    for (size_t i = 1; i <= robots; ++i) {
      const auto id = static_cast<RobotId>(i);
      identities_.push_back(authority.Robot(id));
      keyrings_.emplace_back(authority.public_key(), domain, identities_.back());
      sealers_.emplace_back(identities_.back(), domain, NewSession());
      // One credential reader per robot, as each swarmd has: the bridge waits
      // for as many to acknowledge its credential as it has robots.
      credential_readers_.push_back(
          std::make_unique<dds::Reader<swarmproof_wire_Credential>>(Must(dds::ContractReader(credential_topic_))));
      EXPECT_TRUE(dds::WriteCredential(credential_writer_, identities_.back().credential).ok());
      perceptions_.push_back(std::make_unique<dds::Reader<swarmproof_wire_Perception>>(
          Must(dds::ContractReader(perception_topic_, dds::Place{.robot = id}))));
      commands_.push_back(std::make_unique<dds::Writer<swarmproof_wire_MotionCommand>>(
          Must(dds::ContractWriter(command_topic_, dds::Place{.robot = id}))));
    }
  }

  size_t robots() const { return perceptions_.size(); }

  // Every reader and writer matched with the bridge's.
  bool WaitMatched(milliseconds timeout) {
    for (size_t i = 0; i < robots(); ++i) {
      if (!dds::WaitForMatched(*perceptions_[i], 1, timeout)) return false;
      if (!dds::WaitForMatched(*commands_[i], 1, timeout)) return false;
    }
    return true;
  }

  std::vector<dds::PerceptionReport> Take(RobotId robot) {
    PollCredentials();
    const dds::Receiver me{robot, identities_[robot - 1].credential.serial, UnixNowMs()};
    auto batch = Must(dds::TakeOpened(*perceptions_[robot - 1], 64, keyrings_[robot - 1], me));
    EXPECT_EQ(batch.refused + batch.garbled, 0u) << batch.last_refusal << batch.last_garbled;
    std::vector<dds::PerceptionReport> out;
    for (auto& o : batch.messages) {
      bridge_serial_ = o.sender.serial;
      out.push_back(std::move(o.message));
    }
    return out;
  }

  std::vector<dds::WorldStatusReport> TakeStatus() {
    PollCredentials();
    auto batch = Must(dds::TakeOpened(status_reader_, 64, keyrings_[0], dds::Receiver{1, 1, UnixNowMs()}));
    std::vector<dds::WorldStatusReport> out;
    for (auto& o : batch.messages) out.push_back(o.message);
    return out;
  }

  void Answer(const dds::MotionCommand& command) { AnswerIn(command.robot, command); }
  // Writes `command` in robot `partition_robot`'s partition, whatever its id
  // says (to forge one).
  // Sealed by robot `partition_robot`, to the bridge whose perceptions it heard.
  void AnswerIn(RobotId partition_robot, const dds::MotionCommand& command) {
    PollCredentials();
    const Credential* bridge = keyrings_[partition_robot - 1].BySerial(bridge_serial_);
    if (bridge == nullptr) bridge = keyrings_[partition_robot - 1].Find(Role::kBridge, 0);
    ASSERT_NE(bridge, nullptr) << "no bridge credential heard yet";
    Status s = dds::WriteSealed(*commands_[partition_robot - 1], command, sealers_[partition_robot - 1], *bridge);
    EXPECT_TRUE(s.ok()) << s.error();
  }

  // The bridge's radio (sim-bridge --radio-range): each perception that
  // opened, with the beacons it carried (decoded; not opened yet).
  struct Heard {
    dds::PerceptionReport perception;
    dds::Radio radio;
  };
  std::vector<Heard> TakeHeard(RobotId robot) {
    PollCredentials();
    const dds::Receiver me{robot, identities_[robot - 1].credential.serial, UnixNowMs()};
    std::vector<Heard> out;
    (void)perceptions_[robot - 1]->TakeEach(64, [&](const swarmproof_wire_Perception& s) {
      auto o = dds::Open(s, keyrings_[robot - 1], me);
      if (!o.ok()) {
        ADD_FAILURE() << o.error();
        return;
      }
      bridge_serial_ = o->sender.serial;
      dds::RadioBatch r = dds::RadioOf(s);
      EXPECT_EQ(r.garbled, 0u) << r.last_garbled;
      out.push_back({std::move(o->message), std::move(static_cast<dds::Radio&>(r))});
    });
    return out;
  }
  // Opens a heard beacon as robot `robot`'s swarmd would.
  Result<dds::Opened<Beacon>> OpenBeacon(RobotId robot, const dds::SealedBeacon& b) {
    return dds::Open(b, keyrings_[robot - 1], dds::Receiver{robot, identities_[robot - 1].credential.serial, UnixNowMs()});
  }
  Result<dds::Opened<ProofQuery>> OpenQuery(RobotId robot, const dds::SealedQuery& q) {
    return dds::Open(q, keyrings_[robot - 1], dds::Receiver{robot, identities_[robot - 1].credential.serial, UnixNowMs()});
  }
  // `b` signed by robot `signer` (whatever b.from says).
  dds::SealedBeacon SealBeaconAs(RobotId signer, const Beacon& b) { return Must(dds::SealBeacon(b, sealers_[signer - 1])); }
  // `q` MACed by robot `signer` to robot q.to.
  dds::SealedQuery SealQueryAs(RobotId signer, const ProofQuery& q) {
    return Must(dds::SealQuery(q, sealers_[signer - 1], identities_[q.to - 1].credential));
  }
  // Answers as Answer does, with `radio` riding in the command.
  void AnswerWithRadio(const dds::MotionCommand& command, const dds::Radio& radio) {
    PollCredentials();
    const RobotId r = command.robot;
    const Credential* bridge = keyrings_[r - 1].BySerial(bridge_serial_);
    ASSERT_NE(bridge, nullptr) << "no bridge credential heard yet";
    Status s = dds::WriteSealed(*commands_[r - 1], command, sealers_[r - 1], *bridge, radio);
    EXPECT_TRUE(s.ok()) << s.error();
  }

  static dds::MotionCommand Forward(RobotId robot, uint64_t tick, double v = 0.1, double omega = 0.5) {
    dds::MotionCommand c;
    c.robot = robot;
    c.tick = tick;
    c.v = v;
    c.omega = omega;
    return c;
  }

 private:
  void PollCredentials() {
    std::vector<Credential> heard;
    for (auto& reader : credential_readers_) {
      (void)reader->TakeEach(64, [&](const swarmproof_wire_Credential& s) {
        if (auto c = dds::Decode(s); c.ok()) heard.push_back(*c);
      });
    }
    for (const Credential& c : heard) {
      for (Keyring& k : keyrings_) (void)k.Admit(c, UnixNowMs());
    }
  }

  uint32_t domain_id_;
  dds::Domain domain_;
  dds::Topic<swarmproof_wire_Perception> perception_topic_;
  dds::Topic<swarmproof_wire_MotionCommand> command_topic_;
  dds::Topic<swarmproof_wire_WorldStatus> status_topic_;
  dds::Topic<swarmproof_wire_Credential> credential_topic_;
  dds::Reader<swarmproof_wire_WorldStatus> status_reader_;
  dds::Writer<swarmproof_wire_Credential> credential_writer_;
  std::vector<std::unique_ptr<dds::Reader<swarmproof_wire_Credential>>> credential_readers_;
  std::vector<Identity> identities_;
  std::vector<Keyring> keyrings_;
  std::vector<Sealer> sealers_;
  uint64_t bridge_serial_ = 0;
  std::vector<std::unique_ptr<dds::Reader<swarmproof_wire_Perception>>> perceptions_;
  std::vector<std::unique_ptr<dds::Writer<swarmproof_wire_MotionCommand>>> commands_;
};

// Parses the record file, failing the test if it is not one JSON object.
inline nlohmann::json ReadRecord(const std::string& path) {
  const std::string text = ReadFile(path);
  nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  EXPECT_FALSE(j.is_discarded()) << path << " is not JSON: " << text.substr(0, 200);
  EXPECT_TRUE(j.is_object()) << path;
  return j;
}

}  // namespace swarmproof::bridge::testing

#endif  // SWARMPROOF_TESTS_SIM_BRIDGE_BRIDGE_TEST_UTIL_H_
