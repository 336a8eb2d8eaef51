// NeighbourGrid: robot centres bucketed into square cells, so that "which
// robots could be within d of this point" visits the cells a 2d-wide box
// touches instead of every robot. It is what keeps the world's sensing and
// contacts, and the in-process bus's range filter, proportional to the robots
// nearby rather than to the swarm (10,000 robots at the paper's density run
// in process).
//
// The grid answers with candidates only: a superset of the robots within the
// box, which the caller then tests exactly as it would have tested every
// robot. Candidates come in ascending index order, the order of the all-pairs
// loops they replace, so a caller that visits them in that order computes
// bit for bit what the loop over every robot computed.
//
// Invariants: every point 0..size()-1 is in exactly one cell's list, the cell
// of its last Place/Move position (coordinates are clamped to the grid, so a
// point outside the square sits in the nearest border cell and a box query,
// clamped the same way, still finds it). Storage is fixed at Reset: intrusive
// lists (a head per cell, a next and previous per point), so Place, Move and
// queries never allocate.
//
// Thread-safety: none for Reset/Place/Move; queries are const and may run
// concurrently.
#ifndef SWARMPROOF_WORLD_NEIGHBOUR_GRID_H_
#define SWARMPROOF_WORLD_NEIGHBOUR_GRID_H_

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace swarmproof::world {

class NeighbourGrid {
 public:
  // A grid of ceil(side_m / cell_m) cells per side for `points` points, none
  // placed yet. REQUIRES: side_m > 0, cell_m > 0, both finite.
  void Reset(double side_m, double cell_m, size_t points);

  size_t size() const { return cell_of_.size(); }

  // Puts point i at (x, y), wherever it was. REQUIRES: i < size()
  void Move(size_t i, double x, double y);

  // Writes into `out` every point whose cell meets the box
  // [x - reach, x + reach] x [y - reach, y + reach] (widened by a nanometre
  // against rounding), in ascending order, and
  // returns how many there are. When there are more than out.size(), writes
  // the first out.size() (unsorted) and returns the true count: the caller
  // then falls back to looking at every point. REQUIRES: reach >= 0
  size_t Near(double x, double y, double reach, std::span<uint32_t> out) const;

  // The same into a vector (cleared first), for callers that may allocate.
  void Near(double x, double y, double reach, std::vector<uint32_t>* out) const;

 private:
  static constexpr uint32_t kNone = UINT32_MAX;

  uint32_t CellIndex(double x, double y) const;
  int Column(double v) const;
  template <typename Emit>
  void ForEachNear(double x, double y, double reach, Emit emit) const;

  double cell_m_ = 1.0;
  int cells_ = 1;  // per side
  std::vector<uint32_t> head_;     // per cell: first point, or kNone
  std::vector<uint32_t> next_;     // per point
  std::vector<uint32_t> prev_;     // per point (kNone: it is its cell's head)
  std::vector<uint32_t> cell_of_;  // per point, kNone until placed
};

}  // namespace swarmproof::world

#endif  // SWARMPROOF_WORLD_NEIGHBOUR_GRID_H_
