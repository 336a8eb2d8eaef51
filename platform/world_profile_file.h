// Reading a world profile (lib/profile) from its file: the one way swarmctl,
// sim-bridge and swarmd get one, so that a DDS run and an in-process run with
// the same file use the same settings.
#ifndef SWARMPROOF_PLATFORM_WORLD_PROFILE_FILE_H_
#define SWARMPROOF_PLATFORM_WORLD_PROFILE_FILE_H_

#include <string>

#include "profile/world_profile.h"
#include "util/result.h"

namespace swarmproof {

// The profile in `path`; an empty path gives DefaultWorldProfile(). Errors
// are one line starting with the path.
Result<WorldProfile> LoadWorldProfile(const std::string& path);

}  // namespace swarmproof

#endif  // SWARMPROOF_PLATFORM_WORLD_PROFILE_FILE_H_
