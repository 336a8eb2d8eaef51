// The picture of a run: the arena, its grid and target, the mission's cells
// (foraging task colours, maze walls), every robot's trajectory and where
// robots stopped, as an SVG a person can open in any browser.
#ifndef SWARMPROOF_TOOLS_SWARMCTL_RUN_PICTURE_H_
#define SWARMPROOF_TOOLS_SWARMCTL_RUN_PICTURE_H_

#include <string>

#include <nlohmann/json.hpp>

#include "mission/mission.h"
#include "util/result.h"

namespace swarmproof::swarmctl {

// world_record: the sim-bridge's record (tasks, stops, trajectories); run:
// swarmctl run's record (for the caption). Missing parts are left out.
Result<std::string> RenderRunSvg(const Mission& mission, const nlohmann::json& world_record, const nlohmann::json& run);

}  // namespace swarmproof::swarmctl

#endif  // SWARMPROOF_TOOLS_SWARMCTL_RUN_PICTURE_H_
