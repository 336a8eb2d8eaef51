// Cells: how the arena is cut up so that DDS partitions approximate the
// communication range. A robot publishes in its own cell's partition and
// subscribes to the 3x3 block around it (the partition names are in
// platform/dds/topics.h); with cells no smaller than C_range, every robot within
// C_range is in that block. The exact distance check in SyncEngine then drops
// what the block lets through from farther away.
#ifndef SWARMPROOF_SYNC_CELLS_H_
#define SWARMPROOF_SYNC_CELLS_H_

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

}  // namespace swarmproof

#endif  // SWARMPROOF_SYNC_CELLS_H_
