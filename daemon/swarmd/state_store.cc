#include "daemon/swarmd/state_store.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "platform/file_io.h"

namespace swarmproof {
namespace {

constexpr char kAnnouncement[] = "mission.ann";
constexpr char kState[] = "state.bin";
constexpr size_t kMaxFile = size_t{64} << 20;

}  // namespace

Result<StateStore> StateStore::Open(const std::string& dir) {
  if (dir.empty()) return StateStore("");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return Error{dir + ": cannot create the state directory: " + ec.message()};
  return StateStore(dir);
}

void StateStore::Quarantine(const std::string& name) {
  std::error_code ec;
  std::filesystem::rename(Path(name), Path(name) + ".corrupt", ec);
}

Result<std::optional<MissionAnnouncement>> StateStore::LoadAnnouncement() {
  if (!enabled() || !std::filesystem::exists(Path(kAnnouncement))) return std::optional<MissionAnnouncement>();
  auto bytes = ReadFileBytes(Path(kAnnouncement), kMaxFile);
  if (!bytes.ok()) return Error{Path(kAnnouncement) + ": " + bytes.error()};
  auto a = DecodeAnnouncement(*bytes);
  if (!a.ok()) {
    Quarantine(kAnnouncement);
    return Error{Path(kAnnouncement) + ": " + a.error() + " (moved aside)"};
  }
  return std::optional<MissionAnnouncement>(std::move(a).value());
}

Result<std::optional<MissionState>> StateStore::LoadState(std::shared_ptr<const MissionTree> tree) {
  if (!enabled() || !std::filesystem::exists(Path(kState))) return std::optional<MissionState>();
  auto bytes = ReadFileBytes(Path(kState), kMaxFile);
  if (!bytes.ok()) return Error{Path(kState) + ": " + bytes.error()};
  auto s = DecodeMissionState(std::move(tree), *bytes);
  if (!s.ok()) {
    Quarantine(kState);
    return Error{Path(kState) + ": " + s.error() + " (moved aside)"};
  }
  return std::optional<MissionState>(std::move(s).value());
}

Status StateStore::SaveAnnouncement(const MissionAnnouncement& a) {
  if (!enabled()) return OkStatus();
  return WriteFileAtomic(Path(kAnnouncement), EncodeAnnouncement(a));
}

Status StateStore::SaveState(const MissionState& s) {
  if (!enabled()) return OkStatus();
  return WriteFileAtomic(Path(kState), EncodeMissionState(s));
}

}  // namespace swarmproof
