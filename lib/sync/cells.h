// Cells: how the arena is cut up so that DDS partitions approximate the
// communication range. A robot publishes in its own cell's partition and
// subscribes to the 3x3 block around it (the partition names are in
// platform/dds/topics.h); with cells no smaller than C_range, every robot within
// C_range is in that block. The exact distance check in SyncEngine then drops
// what the block lets through from farther away.
//
// A robot changes cells with some slack (CellKeepingSlack, FollowCell): it
// keeps its cell until it is more than `slack` beyond it, so that one
// wobbling on a boundary does not change partitions at every step (each
// change makes the DDS endpoints anew, and every participant of the swarm
// hears of it). The invariant still holds: with slack h <= (s - C_range) / 2
// for cells of side s, two robots within C_range have cells at most one
// apart on each axis. (A robot is in [c s - h, (c + 1) s + h) of its cell c
// on each axis; cells two apart put the robots more than s - 2h >= C_range
// apart.)
#ifndef SWARMPROOF_SYNC_CELLS_H_
#define SWARMPROOF_SYNC_CELLS_H_

#include <algorithm>
#include <cmath>

#include "sync/messages.h"

namespace swarmproof {

struct Cell {
  long x = 0;
  long y = 0;
  friend bool operator==(const Cell&, const Cell&) = default;
};

// REQUIRES: cell_size_m > 0
inline Cell CellOf(const Position& p, double cell_size_m) {
  return Cell{static_cast<long>(std::floor(p.x / cell_size_m)), static_cast<long>(std::floor(p.y / cell_size_m))};
}

// The slack a robot keeps its cell with: 0.45 (s - C_range), inside the
// invariant's (s - C_range) / 2 with room for rounding.
// REQUIRES: cell_size_m >= comm_range_m
inline double CellKeepingSlack(double cell_size_m, double comm_range_m) {
  return 0.45 * (cell_size_m - comm_range_m);
}

// The cell a robot at `p` is in, given the one it was in: `current` while p
// is less than `slack_m` beyond it on both axes (within [c s - h,
// (c + 1) s + h)), otherwise the cell p is in.
// REQUIRES: cell_size_m > 0, 0 <= slack_m <= (cell_size_m - C_range) / 2
inline Cell FollowCell(const Cell& current, const Position& p, double cell_size_m, double slack_m) {
  auto keeps = [&](long c, double v) {
    const double lo = static_cast<double>(c) * cell_size_m - slack_m;
    return v >= lo && v < lo + cell_size_m + 2 * slack_m;
  };
  if (keeps(current.x, p.x) && keeps(current.y, p.y)) return current;
  return CellOf(p, cell_size_m);
}

// The side of a cell that holds a whole square arena, [0, side]^2: every
// robot in it is in cell (0, 0), so no robot ever changes cells and every
// robot hears every other (the sync engine's distance check still applies).
// It is the cheaper choice while a cell change costs more than the beacons
// the cells keep out: Cyclone's discovery is all-to-all, so each change
// costs every participant of the swarm (measured in docs/scale.md).
// REQUIRES: arena_side_m > 0, comm_range_m > 0
inline double SingleCellSide(double arena_side_m, double comm_range_m) {
  return std::max(comm_range_m, 2.0 * arena_side_m);
}

}  // namespace swarmproof

#endif  // SWARMPROOF_SYNC_CELLS_H_
