// Loading missions and trees for swarmctl: reads the file, tells a tree file
// from a mission file, and turns any failure into one line naming the file.
#ifndef SWARMPROOF_TOOLS_SWARMCTL_MISSION_IO_H_
#define SWARMPROOF_TOOLS_SWARMCTL_MISSION_IO_H_

#include <optional>
#include <string>

#include "mission/mission.h"
#include "mission/mission_tree.h"
#include "util/result.h"

namespace swarmproof::swarmctl {

struct LoadedMission {
  std::optional<Mission> mission;  // absent when the file was a tree file
  MissionTree tree;
};

// Errors read "PATH: problem".
Result<Mission> LoadMission(const std::string& path);
// Accepts a tree file or a mission file (which it encodes).
Result<LoadedMission> LoadTreeOrMission(const std::string& path);

// A mission the tools ship (the paper's, e.g. "maze.json"), for a default:
// from the installed data beside the program (BIN/../share/swarmproof/
// missions), else from the source tree it was built from; never from the
// working directory. A mission the operator names is a path like any other.
Result<std::string> ShippedMission(const std::string& name);

// Prints "swarmctl: message" to stderr.
void PrintError(const std::string& message);
// The warning every command prints when a mission uses the `paper` scheme.
void WarnIfPaperScheme(TreeScheme scheme);

}  // namespace swarmproof::swarmctl

#endif  // SWARMPROOF_TOOLS_SWARMCTL_MISSION_IO_H_
