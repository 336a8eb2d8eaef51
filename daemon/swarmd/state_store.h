// StateStore: swarmd's durable state, one directory per robot:
//   mission.ann  the operator's signed announcement the robot accepted
//   state.bin    the robot's MissionState (sync/mission_state.h)
// Both are replaced atomically (write, fsync, rename, fsync the directory),
// state.bin on every change, so a robot killed at any moment restarts with
// every operation it had. A file that fails its checks is moved aside (to
// NAME.corrupt) and reported, never trusted and never fatal.
#ifndef SWARMPROOF_DAEMON_SWARMD_STATE_STORE_H_
#define SWARMPROOF_DAEMON_SWARMD_STATE_STORE_H_

#include <memory>
#include <optional>
#include <string>

#include "mission/announcement.h"
#include "sync/mission_state.h"
#include "util/result.h"

namespace swarmproof {

class StateStore {
 public:
  // Creates the directory if needed. An empty dir means: keep nothing.
  static Result<StateStore> Open(const std::string& dir);

  bool enabled() const { return !dir_.empty(); }
  const std::string& dir() const { return dir_; }

  // nullopt when there is none. Errors say why a file was refused (it has
  // then been moved aside).
  Result<std::optional<MissionAnnouncement>> LoadAnnouncement();
  Result<std::optional<MissionState>> LoadState(std::shared_ptr<const MissionTree> tree);

  Status SaveAnnouncement(const MissionAnnouncement& a);
  Status SaveState(const MissionState& s);
  // Moves a refused file aside so the next start does not trip over it.
  void Quarantine(const std::string& name);

 private:
  explicit StateStore(std::string dir) : dir_(std::move(dir)) {}
  std::string Path(const std::string& name) const { return dir_ + "/" + name; }
  std::string dir_;
};

}  // namespace swarmproof

#endif  // SWARMPROOF_DAEMON_SWARMD_STATE_STORE_H_
