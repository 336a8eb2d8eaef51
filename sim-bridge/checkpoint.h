// The sim-bridge's checkpoint (--checkpoint FILE): everything a bridge that
// died needs to carry on where it was (--resume), as bytes. It holds the
// world (world/world_snapshot.h) and what the bridge keeps besides: the
// driver's memory for the record (stops, trajectories, which robots are
// visible), the per-robot and tracker counters, and the ticks at which
// earlier runs resumed.
//
//   "SWPBRCKP" | format version (u32 LE) = 1 | world snapshot (u64 length +
//   bytes) | robots (u32) | stops (u64 count; tick u64, robot u32, x, y f64) |
//   per robot: trajectory (u64 count; t_ms u64, x, y f64), visible (u8),
//   7 counters (u64) | sampled at (u8 flag, u64 ms) | 6 tracker counters (u64) |
//   resumes (u64 count; tick u64) | SHA-256 of all bytes before it
// (the magic, version and checksum frame it as crypto/framed_file.h says)
//
// Decoding checks the format (magic, version, checksum, lengths, no
// trailing bytes); whether the contents fit the world being resumed is
// WorldDriver::Restore's check.
//
// When it is written (bridge.cc): every checkpoint_every ticks, after every
// tick in which the world accepted an action, and on exit; always after the
// tick's Step and before the next Perception goes out. So a change a robot
// made to the world is on disk before that robot can see it, and, since
// controllers complete an operation only once they see their action done, a
// resumed world never lacks an action a robot has counted; what a resume can
// lose is at most checkpoint_every - 1 ticks of motion, which the robots'
// controllers redo.
#ifndef SWARMPROOF_SIM_BRIDGE_CHECKPOINT_H_
#define SWARMPROOF_SIM_BRIDGE_CHECKPOINT_H_

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "platform/file_system.h"
#include "sim-bridge/bridge.h"
#include "sim-bridge/world_driver.h"
#include "util/result.h"

namespace swarmproof::bridge {

struct Checkpoint {
  std::vector<uint8_t> world;  // EncodeWorldSnapshot
  DriverMemory driver;
  std::vector<RobotCounters> robots;  // by index
  TrackerCounters tracker;
  std::vector<uint64_t> resumed_at_ticks;  // of earlier runs, oldest first
};

std::vector<uint8_t> EncodeCheckpoint(const Checkpoint& c);
// REQUIRES: nothing; refuses (kCorruption), saying why, anything that is
// not a whole, intact checkpoint of this format.
Result<Checkpoint> DecodeCheckpoint(std::span<const uint8_t> bytes);

// The checkpoint file at `path`: written atomically and durably
// (WriteFileAtomic), so that a crash leaves the previous checkpoint or this
// one; read back as nullopt when there is none, else decoded. Errors:
// kCorruption (refused by DecodeCheckpoint, or far too large), kIoError (the
// file could not be read: it may be sound, so it must not be moved aside).
Status WriteCheckpointFile(FileSystem& fs, const std::string& path, const Checkpoint& c);
Result<std::optional<Checkpoint>> ReadCheckpointFile(FileSystem& fs, const std::string& path);

}  // namespace swarmproof::bridge

#endif  // SWARMPROOF_SIM_BRIDGE_CHECKPOINT_H_
