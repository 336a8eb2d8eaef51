// Arena: the geometry of the paper's arena (S2, S3): a square with walls on its
// border, cut into a grid of square cells, one of which is the target (the
// foraging drop-off; the maze's cells are the same grid). Origin at the
// bottom-left corner, x to the right, y up; cell (x, y) has x the column from
// the left and y the row from the bottom, both from 0, as in missions/*.json.
//
// Invariants (for a config that passes ValidateArena): side_m() > 0,
// cells_per_side() >= 1, the target is a cell of the grid; every point of the
// closed square [0, side]^2 belongs to exactly one cell (points on the far
// border x == side or y == side belong to the last column or row).
//
// Thread-safety: a const value type; share freely.
#ifndef SWARMPROOF_WORLD_ARENA_H_
#define SWARMPROOF_WORLD_ARENA_H_

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <string>

#include "util/result.h"

namespace swarmproof::world {

struct Cell {
  int x = 0;
  int y = 0;
  friend bool operator==(const Cell&, const Cell&) = default;
};

// "(x,y)", as missions write cells. Built by appending: GCC 12 at -O3 reports a
// bogus -Wrestrict for "(" + std::to_string(...) (GCC bug 105651).
inline std::string ToString(Cell c) {
  std::string s = "(";
  s.append(std::to_string(c.x)).append(",").append(std::to_string(c.y)).append(")");
  return s;
}

struct ArenaConfig {
  // Paper S2/S3: a 2.5 x 2.5 m^2 arena ...
  double side_m = 2.5;
  // ... divided into a 5 x 5 grid, so a cell is side_m / cells_per_side = 0.5 m
  // across (derived, not stored, so the two can never disagree).
  int cells_per_side = 5;
  // The 0.5 x 0.5 m^2 target area "located at the center": cell (2, 2).
  Cell target{2, 2};
};

inline Status ValidateArena(const ArenaConfig& c) {
  if (!(c.side_m > 0) || !std::isfinite(c.side_m)) return Error{"arena side must be positive and finite"};
  if (c.cells_per_side < 1) return Error{"arena needs at least one cell per side"};
  if (c.target.x < 0 || c.target.y < 0 || c.target.x >= c.cells_per_side || c.target.y >= c.cells_per_side) {
    return Error{"target cell " + ToString(c.target) + " is outside the grid"};
  }
  return OkStatus();
}

class Arena {
 public:
  // REQUIRES: ValidateArena(config).ok()
  explicit Arena(const ArenaConfig& config)
      : side_(config.side_m), n_(config.cells_per_side), cell_(config.side_m / config.cells_per_side),
        target_(config.target) {}

  double side_m() const { return side_; }
  int cells_per_side() const { return n_; }
  int cell_count() const { return n_ * n_; }
  double cell_side_m() const { return cell_; }
  Cell target() const { return target_; }

  bool Contains(Cell c) const { return c.x >= 0 && c.y >= 0 && c.x < n_ && c.y < n_; }
  bool IsTarget(Cell c) const { return c == target_; }

  // The cell of a point: (floor(x / cell), floor(y / cell)), clamped to the
  // grid so that points on (or numerically just past) the border still get a
  // cell; the world never lets a robot centre leave the square anyway.
  Cell CellOf(double x, double y) const { return Cell{Coordinate(x), Coordinate(y)}; }
  Cell CellOf(const Eigen::Vector2d& p) const { return CellOf(p.x(), p.y()); }

  // The centre of a cell, e.g. where a maze robot stops. REQUIRES: Contains(c)
  Eigen::Vector2d CellCentre(Cell c) const { return {(c.x + 0.5) * cell_, (c.y + 0.5) * cell_}; }

  // Row-major index, bottom row first: a dense key for per-cell arrays.
  // REQUIRES: Contains(c) (resp. 0 <= index < cell_count())
  int IndexOf(Cell c) const { return c.y * n_ + c.x; }
  Cell CellAt(int index) const { return Cell{index % n_, index / n_}; }

 private:
  int Coordinate(double v) const {
    // Compare before converting: a NaN or huge value must not reach the int cast.
    const double k = std::floor(v / cell_);
    if (!(k >= 0)) return 0;
    if (k >= n_ - 1) return n_ - 1;
    return static_cast<int>(k);
  }

  double side_;
  int n_;
  double cell_;
  Cell target_;
};

}  // namespace swarmproof::world

#endif  // SWARMPROOF_WORLD_ARENA_H_
