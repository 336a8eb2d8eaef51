// swarmctl: the operator's command-line tool for swarmproof missions.
#include <CLI/CLI.hpp>

#include "platform/command_line.h"
#include "tools/swarmctl/commands.h"

namespace swarmproof::swarmctl {

Handler& Chosen() {
  static Handler chosen;
  return chosen;
}

void OnRun(CLI::App* sub, Handler handler) {
  sub->callback([handler = std::move(handler)] { Chosen() = handler; });
}

}  // namespace swarmproof::swarmctl

int main(int argc, char** argv) {
  CLI::App app{
      "swarmctl: the operator's tool for swarmproof, where a robot swarm carries out a mission encoded as a Merkle "
      "tree.\nEncode a mission, inspect it, prove and verify its operations, and measure the costs the paper reports."};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Print help for every subcommand");
  swarmproof::swarmctl::RegisterMissionCommands(app);
  swarmproof::swarmctl::RegisterBenchCommands(app);
  swarmproof::swarmctl::RegisterKeyCommands(app);
  swarmproof::swarmctl::RegisterTrustCommands(app);
  swarmproof::swarmctl::RegisterSwarmCommands(app);
  swarmproof::swarmctl::RegisterRunCommand(app);
  swarmproof::swarmctl::RegisterExperimentCommands(app);
  swarmproof::swarmctl::RegisterMissionTokensCommand(*app.get_subcommand("mission"));
  swarmproof::swarmctl::RegisterAuditCommand(app);
  swarmproof::swarmctl::RegisterViewCommand(app);
  swarmproof::swarmctl::RegisterReceiptCommands(app);
  swarmproof::swarmctl::RegisterCompletionCommand(app);
  if (auto rc = swarmproof::ParseCommandLine(app, "swarmctl", argc, argv)) return *rc;
  // The command runs once the whole line is parsed, and its exit code is
  // the process's.
  const swarmproof::swarmctl::Handler& chosen = swarmproof::swarmctl::Chosen();
  return chosen ? chosen() : swarmproof::kExitOk;
}
