// The subcommands of swarmctl, the operator's tool. Each Register* adds its
// subcommands to the CLI11 app; each command's handler returns the process
// exit code.
#ifndef SWARMPROOF_TOOLS_SWARMCTL_COMMANDS_H_
#define SWARMPROOF_TOOLS_SWARMCTL_COMMANDS_H_

#include <CLI/CLI.hpp>
#include <functional>

#include "platform/command_line.h"

namespace swarmproof::swarmctl {

// A command: it runs once the whole command line is parsed, and returns the
// process's exit code (platform/command_line.h's scheme) to main.
using Handler = std::function<int()>;
// Makes `handler` what runs when `sub` is the command given.
void OnRun(CLI::App* sub, Handler handler);
// The handler of the command given, or empty (main returns 0).
Handler& Chosen();

void RegisterMissionCommands(CLI::App& app);
void RegisterBenchCommands(CLI::App& app);
void RegisterKeyCommands(CLI::App& app);
void RegisterTrustCommands(CLI::App& app);
// `receipt collect` and `receipt verify`: job receipts (lib/receipt/receipt.h).
void RegisterReceiptCommands(CLI::App& app);
// Last: it describes every command registered before it.
void RegisterCompletionCommand(CLI::App& app);
// push, status and inject: the commands that talk to a live swarm.
void RegisterSwarmCommands(CLI::App& app);
void RegisterPushCommand(CLI::App& app);
void RegisterStatusCommand(CLI::App& app);
void RegisterInjectCommand(CLI::App& app);
void RegisterRunCommand(CLI::App& app);
void RegisterExperimentCommands(CLI::App& app);
// `experiment attack`, under the `experiment` subcommand.
void RegisterAttackExperiment(CLI::App& experiment);
// `experiment update`: missions updated mid-run.
void RegisterUpdateExperiment(CLI::App& experiment);
// `mission tokens`, added to the "mission" subcommand.
void RegisterMissionTokensCommand(CLI::App& mission);
void RegisterAuditCommand(CLI::App& app);
// `view`: the live view and replays (docs/view.md).
void RegisterViewCommand(CLI::App& app);

}  // namespace swarmproof::swarmctl

#endif  // SWARMPROOF_TOOLS_SWARMCTL_COMMANDS_H_
