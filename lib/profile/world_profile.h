// WorldProfile: every setting that shapes a simulated run, read from one
// JSON file (missions/profiles/*.json): the arena, where robots start, the
// robots' body and sensing, communication range and loss, the controller's
// constants, the tick and the Time Cap. `swarmctl experiment --profile`
// (in process) and `swarmctl run --profile` (sim-bridge and every swarmd)
// read the same file, so both runners use the same settings.
//
// The format is strict: every setting must be present (a profile says all of
// what it sets; nothing is filled in silently), unknown and repeated fields
// are refused, and every refusal is one line naming the field. Each section
// may carry a free-text "comment" (where a value comes from). The shipped
// paper-text.json parses to exactly the defaults of the config structs,
// which is what a run without --profile uses (tests/profile/ checks it).
//
// Pure: the caller reads the file; this parses its text.
#ifndef SWARMPROOF_PROFILE_WORLD_PROFILE_H_
#define SWARMPROOF_PROFILE_WORLD_PROFILE_H_

#include <string>
#include <string_view>

#include "robot/controller.h"
#include "sync/sync_engine.h"
#include "util/result.h"
#include "world/world_config.h"

namespace swarmproof {

struct WorldProfile {
  std::string name;             // "profile": e.g. paper-text, authors-code
  world::WorldConfig world;     // arena, start, body, sensing, tick, time cap
  SyncConfig sync;              // comm range and the protocol's timing
  ControllerConfig control;     // the controllers' constants
  double loss = 0;              // probability that a delivery is lost
  bool loss_beacons_only = false;  // ... of a beacon only (queries and proofs arrive)
};

// The built-in defaults: what runs use without a profile. Equal to
// missions/profiles/paper-text.json.
WorldProfile DefaultWorldProfile();

// Parses a profile's JSON text. Errors are one line, naming the field
// ("field \"communication.loss\": must be a number in [0, 1]").
Result<WorldProfile> ParseWorldProfile(std::string_view json_text);

// Whether two profiles hold the same settings (names and comments aside).
bool SameSettings(const WorldProfile& a, const WorldProfile& b);

}  // namespace swarmproof

#endif  // SWARMPROOF_PROFILE_WORLD_PROFILE_H_
