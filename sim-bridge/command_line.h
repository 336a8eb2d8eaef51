// sim-bridge's command line: its options, their checks, the log, and the
// signal handling around Bridge::Run (sim-bridge/main.cc is only the call).
// As swarmd's (daemon/swarmd/command_line.h): options are parsed into a
// BridgeCommandLine, then checked and completed into BridgeOptions.
#ifndef SWARMPROOF_SIM_BRIDGE_COMMAND_LINE_H_
#define SWARMPROOF_SIM_BRIDGE_COMMAND_LINE_H_

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "sim-bridge/bridge.h"
#include "util/result.h"

namespace swarmproof::bridge {

// The options as parsed, before FinishBridgeOptions checks and completes them.
struct BridgeCommandLine {
  BridgeOptions options;
  std::string colours, tasks, mission_kind = "foraging", target, log_level = "info", profile_path;
  std::string tracker_listen = options.tracker_listen.ToString(), command_to = options.command_to.ToString();
  std::string credential_dir, roster_dir;
  std::vector<std::string> peers;
  bool multicast = false, lockstep = false, tracker = false, resume = false, resume_or_fresh = false;
  int lease_ms = 0;
  int heartbeat_ms = 0;
  double speed = 0, time_cap_s = static_cast<double>(options.world.config.time_cap_s);
  uint64_t max_ticks = 0;
  size_t robots = 0;
  std::vector<CLI::Option*> world_opts;  // what --profile excludes
};

// The help text of sim-bridge's app.
std::string BridgeDescription();

// Adds sim-bridge's options to `app`, bound to `cl`.
// REQUIRES: cl outlives app's parsing.
void AddBridgeOptions(CLI::App& app, BridgeCommandLine* cl);

// After parsing: sets up the log, reads the credential, roster and profile,
// and turns the textual options into BridgeOptions. Fails with a one-line
// reason naming the option.
Result<BridgeOptions> FinishBridgeOptions(BridgeCommandLine& cl, const CLI::App& app);

// Creates the bridge, stops it on SIGINT or SIGTERM, runs it. Returns the
// process's exit code (2 when it cannot start).
int RunBridge(const BridgeOptions& options);

}  // namespace swarmproof::bridge

#endif  // SWARMPROOF_SIM_BRIDGE_COMMAND_LINE_H_
