// swarmd's command line: its options, their checks, logging and the signal
// handling around Daemon::Run. Shared by swarmd (daemon/swarmd/main.cc) and
// the test-only tampered daemon (tests/tampered-robot), which adds options of
// its own to the same CLI11 app, so the two take exactly the same options.
#ifndef SWARMPROOF_DAEMON_SWARMD_COMMAND_LINE_H_
#define SWARMPROOF_DAEMON_SWARMD_COMMAND_LINE_H_

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "daemon/swarmd/daemon.h"
#include "util/result.h"

namespace swarmproof {

// The options as parsed, before FinishDaemonOptions checks and completes them.
struct DaemonCommandLine {
  DaemonOptions options;
  std::string key_path;
  std::string credential_dir;
  std::string roster_dir;  // --roster: peers' credentials believed from the start
  std::string position = "0,0";
  std::string actions = "stop,carry to target";
  std::string log_level = "info";
  std::string controller = "none";
  std::string radio = "dds";  // --radio: how beacons travel (DaemonOptions::beacons_via_bridge)
  std::string protocol = "current";
  std::vector<std::string> peers;
  bool multicast = false;
  int lease_ms = 0;
  int heartbeat_ms = 0;
  CLI::Option* delay_max = nullptr;
  CLI::Option* fault_seed = nullptr;
  std::string profile_path;  // --profile: a world profile's range, loss and controller constants
};

// The help text of swarmd's app.
std::string DaemonDescription();

// Adds swarmd's options to `app`, bound to `cl`.
// REQUIRES: cl outlives app's parsing.
void AddDaemonOptions(CLI::App& app, DaemonCommandLine* cl);

// After parsing: sets up the log, reads the operator's key, and turns the
// textual options into DaemonOptions. Fails with a one-line reason.
Result<DaemonOptions> FinishDaemonOptions(DaemonCommandLine& cl);

// Creates the daemon, stops it on SIGINT or SIGTERM, runs it. Returns the
// process's exit code (2 when it cannot start).
int RunDaemon(DaemonOptions options);

}  // namespace swarmproof

#endif  // SWARMPROOF_DAEMON_SWARMD_COMMAND_LINE_H_
