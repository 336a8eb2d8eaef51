#include "tools/swarmctl/mission_io.h"

#include <unistd.h>

#include <cstring>
#include <iostream>

#include "platform/file_io.h"
#include "platform/process.h"
#include "mission/tree_file.h"

namespace swarmproof::swarmctl {

Result<std::string> ShippedMission(const std::string& name) {
  const std::string installed = ExecutableDir() + "/" + SWARMPROOF_INSTALLED_MISSIONS + "/" + name;
  const std::string source = std::string(SWARMPROOF_SOURCE_MISSIONS) + "/" + name;
  for (const std::string& path : {installed, source}) {
    if (::access(path.c_str(), R_OK) == 0) return path;
  }
  return Error::NotFound("the shipped mission " + name + " is in neither " + installed + " nor " + source +
                         "; name one with --mission");
}

void PrintError(const std::string& message) { std::cerr << "swarmctl: " << message << "\n"; }

void WarnIfPaperScheme(TreeScheme scheme) {
  if (scheme != TreeScheme::kPaper) return;
  std::cerr << "swarmctl: warning: scheme \"paper\" has no leaf/node domain separation; an interior node can be "
               "passed off as a leaf to a verifier that does not know the tree size. Use it only to check missions "
               "encoded with the paper authors' tools.\n";
}

Result<Mission> LoadMission(const std::string& path) {
  auto text = ReadFileText(path, size_t{256} << 20);
  if (!text.ok()) return text.failure().Wrapped(path + ": ");
  auto mission = ParseMission(*text);
  if (!mission.ok()) return mission.failure().Wrapped(path + ": ");
  return mission;
}

Result<LoadedMission> LoadTreeOrMission(const std::string& path) {
  auto bytes = ReadFileBytes(path);
  if (!bytes.ok()) return bytes.failure().Wrapped(path + ": ");
  if (bytes->size() >= 8 && std::memcmp(bytes->data(), "SWPTREE\n", 8) == 0) {
    auto tree = DecodeTreeFile(*bytes, 0);
    if (!tree.ok()) return tree.failure().Wrapped(path + ": ");
    return LoadedMission{std::nullopt, std::move(tree).value()};
  }
  auto mission = ParseMission(std::string(bytes->begin(), bytes->end()));
  if (!mission.ok()) return mission.failure().Wrapped(path + ": ");
  MissionTree tree = MissionTree::Encode(*mission, 0);
  return LoadedMission{std::move(mission).value(), std::move(tree)};
}

}  // namespace swarmproof::swarmctl
