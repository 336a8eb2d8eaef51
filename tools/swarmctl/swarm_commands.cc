// swarmctl push | status | inject: the operator's commands that talk to a
// live swarm over DDS (pinned to loopback unless --interface says otherwise),
// one file each.
#include "tools/swarmctl/commands.h"

namespace swarmproof::swarmctl {

void RegisterSwarmCommands(CLI::App& app) {
  RegisterPushCommand(app);
  RegisterStatusCommand(app);
  RegisterInjectCommand(app);
}

}  // namespace swarmproof::swarmctl
