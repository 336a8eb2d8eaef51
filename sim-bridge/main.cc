// sim-bridge: the process that owns the WORLD of a swarmproof swarm (and
// nothing else: it never sees the mission). It tells every swarmd what its
// robot senses and applies what the robot does, over DDS, stepping the
// kinematic world (lockstep or real time) or taking poses from a motion
// tracker. All the logic is in bridge.h; the command line is command_line.h.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>

#include "platform/command_line.h"
#include "sim-bridge/command_line.h"

int main(int argc, char** argv) {
  swarmproof::bridge::BridgeCommandLine cl;
  CLI::App app{swarmproof::bridge::BridgeDescription()};
  swarmproof::bridge::AddBridgeOptions(app, &cl);
  if (auto rc = swarmproof::ParseCommandLine(app, "sim-bridge", argc, argv)) return *rc;
  auto options = swarmproof::bridge::FinishBridgeOptions(cl, app);
  if (!options.ok()) {
    spdlog::critical("{}", options.error());
    return swarmproof::kExitUsage;
  }
  return swarmproof::bridge::RunBridge(*options);
}
