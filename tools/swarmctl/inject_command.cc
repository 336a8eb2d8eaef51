// swarmctl inject: a robot's daemon fed sensor readings or poses by hand, in
// place of the bridge, under the bridge's credential.
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <thread>

#include <nlohmann/json.hpp>

#include "platform/file_io.h"
#include "platform/keys.h"
#include "platform/dds/codec.h"
#include "platform/dds/contract.h"
#include "platform/dds/entities.h"
#include "mission/announcement.h"
#include "mission/mission_update.h"
#include "mission/tree_file.h"
#include "tools/swarmctl/commands.h"
#include "tools/swarmctl/mission_io.h"
#include "tools/swarmctl/network_options.h"
#include "tools/swarmctl/trust_io.h"
#include "tools/swarmctl/tree_server.h"
#include "platform/credentials.h"

namespace swarmproof::swarmctl {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

struct InjectOptions {
  NetworkOptions net;
  std::string credential_dir;
  RobotId robot = 0;
  std::vector<std::string> readings;
  double x = 0, y = 0, theta = 0;
  int timeout_ms = 10000;
};

template <typename Wire, typename Message>
int InjectAll(const InjectOptions& o, const std::vector<Message>& messages) {
  // Robots believe poses and sensor readings only from the enrolled bridge.
  auto me = LoadIdentity(o.credential_dir, UnixNowMs(), Role::kBridge);
  if (!me.ok()) {
    PrintError(me.error());
    return 2;
  }
  auto domain = o.net.Open();
  if (!domain.ok()) {
    PrintError(domain.error());
    return kExitUsage;
  }
  // Ours published: the robot opens nothing from a sender it cannot find.
  auto trust = SwarmTrust::Open(domain->participant(), me->operator_key, o.net.domain, me->identity, true);
  if (!trust.ok()) {
    PrintError("cannot publish the bridge's credential: " + trust.error());
    return 1;
  }
  auto topic = dds::Topic<Wire>::Create(domain->participant());
  if (!topic.ok()) {
    PrintError(topic.error());
    return kExitUsage;
  }
  // In the robot's own partition, as the bridge would write.
  auto writer = dds::ContractWriter(*topic, dds::Place{.robot = o.robot});
  if (!writer.ok()) {
    PrintError(writer.error());
    return kExitUsage;
  }
  // A sample written before the robot's reader matches may be lost.
  if (!dds::WaitForMatched(*writer, 1, milliseconds(o.timeout_ms))) {
    PrintError("robot " + std::to_string(o.robot) + " is not listening on domain " + std::to_string(o.net.domain));
    return kExitNegative;
  }
  // The robot's credential, to seal to; and time for it to believe ours.
  const auto deadline = Clock::now() + milliseconds(o.timeout_ms);
  const Credential* robot = nullptr;
  while ((robot = trust->keyring().Find(Role::kRobot, o.robot)) == nullptr && Clock::now() < deadline) {
    trust->Poll();
    std::this_thread::sleep_for(milliseconds(20));
  }
  if (robot == nullptr) {
    PrintError("robot " + std::to_string(o.robot) + " has published no credential the operator signed");
    return 1;
  }
  std::this_thread::sleep_for(milliseconds(300));
  Sealer sealer(me->identity, o.net.domain, NewSession());
  for (const Message& m : messages) {
    if (auto s = dds::WriteSealed(*writer, m, sealer, *robot); !s.ok()) {
      PrintError(s.error());
      return kExitUsage;
    }
  }
  (void)dds_wait_for_acks(writer->handle(), DDS_MSECS(o.timeout_ms));
  return 0;
}

}  // namespace

void RegisterInjectCommand(CLI::App& app) {
  CLI::App* inject = app.add_subcommand("inject", "Feed a robot's daemon inputs by hand, in place of the bridge");
  inject->require_subcommand(1);
  auto io = std::make_shared<InjectOptions>();
  CLI::App* sensor = inject->add_subcommand("sensor", "Send sensor readings (e.g. a colour, or \"(x,y)\") to a robot");
  sensor->add_option("--robot", io->robot, "Robot id")->required()->check(UnsignedRange(1, 100000));
  sensor->add_option("READING", io->readings, "Readings, in order")->required();
  sensor->add_option("--timeout-ms", io->timeout_ms, "How long to wait for the robot")
      ->capture_default_str()
      ->check(CLI::Range(1, 3600000));
  sensor->add_option("--credential", io->credential_dir, "The bridge's credential directory (robots believe only it)")
      ->required();
  io->net.Add(sensor);
  OnRun(sensor, [io] {
    std::vector<dds::SensorEvent> events;
    for (const auto& r : io->readings) events.push_back({io->robot, 0, r});
    return InjectAll<swarmproof_wire_SensorEvent>(*io, events);
  });
  auto ipo = std::make_shared<InjectOptions>();
  CLI::App* pose = inject->add_subcommand("pose", "Send a robot its pose");
  pose->add_option("--robot", ipo->robot, "Robot id")->required()->check(UnsignedRange(1, 100000));
  pose->add_option("--x", ipo->x, "x (m)")->required()->check(RealRange(-1e6, 1e6));
  pose->add_option("--y", ipo->y, "y (m)")->required()->check(RealRange(-1e6, 1e6));
  pose->add_option("--theta", ipo->theta, "heading (rad)")->check(RealRange(-1e3, 1e3));
  pose->add_option("--timeout-ms", ipo->timeout_ms, "How long to wait for the robot")
      ->capture_default_str()
      ->check(CLI::Range(1, 3600000));
  pose->add_option("--credential", ipo->credential_dir, "The bridge's credential directory (robots believe only it)")
      ->required();
  ipo->net.Add(pose);
  OnRun(pose, [ipo] {
    const dds::Pose p{ipo->robot, 0, {ipo->x, ipo->y}, ipo->theta};
    return InjectAll<swarmproof_wire_Pose>(*ipo, std::vector<dds::Pose>(3, p));
  });
}

}  // namespace swarmproof::swarmctl
