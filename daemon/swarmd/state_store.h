// StateStore: swarmd's durable state, one directory per robot:
//   mission.ann  the operator's signed announcement the robot accepted
//   mission.head or, for a mission fetched in chunks, the operator's signed
//                head with the tree's leaves (mission/announcement.h,
//                EncodeHeldHeadPrefix); saving either removes the other,
//                which this store wrote, so one mission is held
//   state.bin    the robot's MissionState (sync/mission_state.h)
//   revoked.bin  the operator's newest revocation list the robot applied
//                (trust/revocation.h), so that a restart keeps refusing
//                whom the operator revoked even if nobody republishes it
//   records.bin  the performance records (receipt/performance_record.h)
//                this robot signed, and those of others it checked and
//                relays; a directory without one (from before receipts)
//                holds none
// Each is replaced atomically (write, fsync, rename, fsync the directory),
// state.bin on every change, so a robot killed at any moment restarts with
// every operation it had. A file that fails its checks (kCorruption) is moved
// aside (to NAME.corrupt) and reported, never trusted and never fatal. A file
// that cannot be read (kIoError) is left exactly where it is: the fault may
// be the disk's, not the file's, and the caller must not overwrite it.
//
// All file access goes through a FileSystem (platform/file_system.h), the
// operating system's unless a test passes another.
#ifndef SWARMPROOF_DAEMON_SWARMD_STATE_STORE_H_
#define SWARMPROOF_DAEMON_SWARMD_STATE_STORE_H_

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "mission/announcement.h"
#include "receipt/performance_record.h"
#include "trust/revocation.h"
#include "platform/file_system.h"
#include "sync/mission_state.h"
#include "util/result.h"

namespace swarmproof {

class StateStore {
 public:
  // Creates the directory (durably) if needed. An empty dir means: keep
  // nothing. REQUIRES: fs outlives the store.
  static Result<StateStore> Open(const std::string& dir, FileSystem* fs = FileSystem::Default());

  bool enabled() const { return !dir_.empty(); }
  const std::string& dir() const { return dir_; }

  // nullopt when there is none. Errors say why a file was refused: with
  // kCorruption it has been moved aside; with any other code (kIoError) it
  // could not be read and has not been touched.
  Result<std::optional<MissionAnnouncement>> LoadAnnouncement();
  Result<std::optional<MissionState>> LoadState(std::shared_ptr<const MissionTree> tree);

  Result<std::optional<Revocation>> LoadRevocation();
  Status SaveAnnouncement(const MissionAnnouncement& a);
  // The held head and its tree's leaves, as LoadAnnouncement's.
  struct HeldHeadFile {
    HeadAnnouncement head;
    std::vector<uint8_t> bytes;       // the whole file
    std::span<const uint8_t> leaves;  // within bytes
  };
  Result<std::optional<HeldHeadFile>> LoadHead();
  // REQUIRES: tree is a.head's
  Status SaveHead(const HeadAnnouncement& a, const MissionTree& tree);
  Status SaveRevocation(const Revocation& r);
  Status SaveState(const MissionState& s);
  // Empty when there is no records.bin; errors as LoadAnnouncement's.
  Result<std::vector<SignedRecord>> LoadRecords();
  Status SaveRecords(std::span<const SignedRecord> records);
  // Moves a refused file aside so the next start does not trip over it.
  void Quarantine(const std::string& name);

 private:
  StateStore(std::string dir, FileSystem* fs) : dir_(std::move(dir)), fs_(fs) {}
  Result<std::optional<std::vector<uint8_t>>> Read(const std::string& name);
  // Removes `name` (one of this store's files) if it is there.
  Status RemoveOwn(const std::string& name);
  std::string Path(const std::string& name) const { return dir_ + "/" + name; }
  std::string dir_;
  FileSystem* fs_;
};

}  // namespace swarmproof

#endif  // SWARMPROOF_DAEMON_SWARMD_STATE_STORE_H_
