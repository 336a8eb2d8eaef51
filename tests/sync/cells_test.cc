// Cells with slack: the 3 x 3 block of a robot's cell still holds every
// robot within C_range, and the slack spares a robot on a boundary most of
// its cell changes.
#include "sync/cells.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <vector>

#include "util/rng.h"

namespace swarmproof {
namespace {

constexpr double kRange = 0.7;

// Two robots on random walks (and a few jumps) in a 6 m arena, each
// following its cell with the largest slack allowed: whenever they are
// within C_range, their cells are neighbours (the partition invariant).
TEST(CellsTest, RobotsWithinRangeAreAlwaysInNeighbouringCells) {
  for (double side : {0.7, 1.0, 1.5}) {
    const double slack = CellKeepingSlack(side, kRange);
    world::Rng rng(7);
    std::vector<Position> p(6);
    std::vector<Cell> c(p.size());
    for (size_t i = 0; i < p.size(); ++i) {
      p[i] = {rng.UniformDouble() * 6, rng.UniformDouble() * 6};
      c[i] = CellOf(p[i], side);
    }
    size_t close_pairs = 0;
    for (int step = 0; step < 200000; ++step) {
      for (size_t i = 0; i < p.size(); ++i) {
        const bool jump = rng.UniformDouble() < 0.001;
        const double d = jump ? 1.0 : 0.05;
        p[i].x = std::fmin(6, std::fmax(0, p[i].x + (rng.UniformDouble() - 0.5) * d));
        p[i].y = std::fmin(6, std::fmax(0, p[i].y + (rng.UniformDouble() - 0.5) * d));
        c[i] = FollowCell(c[i], p[i], side, slack);
      }
      for (size_t i = 0; i < p.size(); ++i) {
        for (size_t j = i + 1; j < p.size(); ++j) {
          if (std::hypot(p[i].x - p[j].x, p[i].y - p[j].y) > kRange) continue;
          ++close_pairs;
          ASSERT_LE(std::labs(c[i].x - c[j].x), 1) << "side " << side << " step " << step;
          ASSERT_LE(std::labs(c[i].y - c[j].y), 1) << "side " << side << " step " << step;
        }
      }
    }
    EXPECT_GT(close_pairs, 1000u) << "the walk must bring robots close often enough to test anything";
  }
}

// A robot wobbling 5 cm either side of a boundary changes cells at every
// crossing without slack, and never with 1 m cells' slack (13.5 cm); one
// that walks on, across the cell, still changes.
TEST(CellsTest, SlackSparesARobotWobblingOnABoundary) {
  const double side = 1.0;
  int without = 0, with = 0;
  Cell a = CellOf({0.95, 0.5}, side), b = a;
  for (int k = 0; k < 100; ++k) {
    const Position p{k % 2 == 0 ? 1.05 : 0.95, 0.5};
    const Cell na = FollowCell(a, p, side, 0.0), nb = FollowCell(b, p, side, CellKeepingSlack(side, kRange));
    without += na == a ? 0 : 1;
    with += nb == b ? 0 : 1;
    a = na;
    b = nb;
  }
  EXPECT_EQ(without, 100);
  EXPECT_EQ(with, 0);
  EXPECT_EQ(FollowCell(Cell{0, 0}, {1.2, 0.5}, side, CellKeepingSlack(side, kRange)), (Cell{1, 0}));
  EXPECT_EQ(FollowCell(Cell{0, 0}, {-0.2, -0.2}, side, CellKeepingSlack(side, kRange)), (Cell{-1, -1}));
}

// A single cell for the arena: robots anywhere in it, from any start in it,
// stay in cell (0, 0), however they follow it; and it is never smaller than
// C_range (the contract's REQUIRES).
TEST(CellsTest, ASingleCellHoldsTheWholeArena) {
  world::Rng rng(7);
  for (double arena : {0.5, 2.5, 6.25, 25.0}) {
    const double s = SingleCellSide(arena, kRange);
    ASSERT_GE(s, kRange);
    Cell c = CellOf({rng.UniformDouble() * arena, rng.UniformDouble() * arena}, s);
    EXPECT_EQ(c, (Cell{0, 0}));
    for (int k = 0; k < 1000; ++k) {
      const Position p{rng.UniformDouble() * arena, rng.UniformDouble() * arena};
      c = FollowCell(c, p, s, CellKeepingSlack(s, kRange));
      ASSERT_EQ(c, (Cell{0, 0})) << "arena " << arena << " at (" << p.x << ", " << p.y << ")";
    }
    for (const Position corner : {Position{0, 0}, Position{arena, 0}, Position{0, arena}, Position{arena, arena}}) {
      EXPECT_EQ(CellOf(corner, s), (Cell{0, 0}));
    }
  }
  // A range wider than twice the arena: the cell is C_range.
  EXPECT_EQ(SingleCellSide(0.2, kRange), kRange);
}

}  // namespace
}  // namespace swarmproof
