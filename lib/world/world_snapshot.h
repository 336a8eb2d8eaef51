// World snapshots: a World's state as bytes, and back, so that the process
// hosting a world (the sim-bridge) can die and carry on where it was
// (sim-bridge --checkpoint / --resume).
//
// A snapshot holds what Step and the actions change: the tick, every robot's
// pose (doubles as IEEE 754 bit patterns), whether it is stopped and what it
// carries, every task's delivery tick, the takes and deliveries, and the
// blocked-move counter. Everything else follows from what the world was
// built from (config, robot count, tasks), which the snapshot records too, to
// refuse a restore into another world; the seed only placed robots and
// tasks, which the snapshot overwrites or checks. Scratch state (the poses
// at the start of a Step) is not part of it: Step rewrites it before use.
//
//   "SWPWORLD" | format version (u32 LE) = 2 |
//   identity: robots (u64), arena side (f64), cells per side (i32), target
//     x, y (i32), robot diameter, top speed, wheel base (f64), tick ms (u32),
//     O_range, V_range (f64), max sensed obstacles, max visible tasks (u64),
//     collision iterations (i32), collision slop (f64), tasks (u64) and for
//     each: colour (u32 length + bytes), cell x, y (i32) |
//   state: tick, blocked moves (u64); per robot: x, y, theta (f64), stopped
//     (u8), carried task (i32, -1 none); per task: delivered (u8), delivery
//     tick (u64); takes and deliveries (u64 count, then tick, robot, task as
//     u64 each); per robot: its unacknowledged delivery's task (i32, -1
//     none) and tick (u64, 0 with none) |
//   SHA-256 of all bytes before it
// (the magic, version and checksum frame it as crypto/framed_file.h says)
//
// Version 1 (before unacknowledged deliveries) is still read: it is the
// same without the last per-robot list, and restores with no robot owing an
// acknowledgement (a v1 bridge did not tell robots what they delivered).
//
// Guarantee: a world restored from Encode(w) behaves as w bit for bit:
// Sense answers the same and the same calls leave both in the same state
// (tests/world/world_snapshot_test.cc). The time cap and the placement
// settings are not part of the identity (they do not affect a running
// world), so a resumed run may have a longer cap.
#ifndef SWARMPROOF_WORLD_WORLD_SNAPSHOT_H_
#define SWARMPROOF_WORLD_WORLD_SNAPSHOT_H_

#include <cstdint>
#include <span>
#include <vector>

#include "util/result.h"
#include "world/world.h"

namespace swarmproof::world {

std::vector<uint8_t> EncodeWorldSnapshot(const World& world);

// Puts `world` in the state `bytes` describe. `world` must have been built
// from the same config (up to the time cap and placement settings), robot
// count and tasks. Refuses, changing nothing and saying why, a truncated or
// corrupt snapshot (bad magic, version or checksum, trailing bytes), one of
// another world, and one whose contents break the world's invariants (a
// pose outside the walls or not finite, a carried task or an event naming no
// task or robot, events after the snapshot's tick or out of order, a
// delivery that does not match its task, an unacknowledged delivery that is
// not one of that robot's deliveries). REQUIRES: world != nullptr
Status RestoreWorldSnapshot(std::span<const uint8_t> bytes, World* world);

}  // namespace swarmproof::world

#endif  // SWARMPROOF_WORLD_WORLD_SNAPSHOT_H_
