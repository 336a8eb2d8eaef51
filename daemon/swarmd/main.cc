// swarmd: one robot's daemon. It holds the robot's copy of the mission tree,
// beacons how far the robot has got, proves completed operations to peers in
// range and checks theirs, over Cyclone DDS, pinned to loopback by default.
#include <spdlog/spdlog.h>

#include "daemon/swarmd/command_line.h"
#include "platform/command_line.h"

int main(int argc, char** argv) {
  CLI::App app{swarmproof::DaemonDescription()};
  swarmproof::DaemonCommandLine cl;
  swarmproof::AddDaemonOptions(app, &cl);
  if (auto rc = swarmproof::ParseCommandLine(app, "swarmd", argc, argv)) return *rc;
  auto options = swarmproof::FinishDaemonOptions(cl);
  if (!options.ok()) {
    spdlog::critical("{}", options.error());
    return swarmproof::kExitUsage;
  }
  return swarmproof::RunDaemon(std::move(options).value());
}
