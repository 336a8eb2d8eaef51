#include "platform/world_profile_file.h"

#include "platform/file_io.h"

namespace swarmproof {

Result<WorldProfile> LoadWorldProfile(const std::string& path) {
  if (path.empty()) return DefaultWorldProfile();
  auto text = ReadFileText(path, size_t{1} << 20);
  if (!text.ok()) return Error::InvalidArgument(path + ": " + text.error());
  auto profile = ParseWorldProfile(*text);
  if (!profile.ok()) return Error::InvalidArgument(path + ": " + profile.error());
  return profile;
}

}  // namespace swarmproof
