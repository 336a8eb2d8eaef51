#include "world/arena.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace swarmproof::world {
namespace {

TEST(ArenaTest, DefaultsAreThePapersArena) {
  const ArenaConfig config;
  ASSERT_TRUE(ValidateArena(config).ok());
  const Arena a(config);
  EXPECT_EQ(a.side_m(), 2.5);
  EXPECT_EQ(a.cells_per_side(), 5);
  EXPECT_EQ(a.cell_count(), 25);
  EXPECT_EQ(a.cell_side_m(), 0.5);
  EXPECT_EQ(a.target(), (Cell{2, 2}));
}

TEST(ArenaTest, CellOfFloorsAndClampsToTheGrid) {
  const Arena a{ArenaConfig{}};
  EXPECT_EQ(a.CellOf(0.0, 0.0), (Cell{0, 0}));
  EXPECT_EQ(a.CellOf(0.499, 0.501), (Cell{0, 1}));
  EXPECT_EQ(a.CellOf(1.0, 1.0), (Cell{2, 2}));  // a cell owns its lower-left edges
  EXPECT_EQ(a.CellOf(0.999999, 1.25), (Cell{1, 2}));
  EXPECT_EQ(a.CellOf(2.4999, 2.0), (Cell{4, 4}));
  EXPECT_EQ(a.CellOf(2.5, 2.5), (Cell{4, 4}));   // the far border belongs to the last cell
  EXPECT_EQ(a.CellOf(-0.1, 7.0), (Cell{0, 4}));  // clamped, never out of the grid
  EXPECT_EQ(a.CellOf(std::numeric_limits<double>::quiet_NaN(), 1e300), (Cell{0, 4}));
  EXPECT_EQ(a.CellOf(Eigen::Vector2d(1.7, 0.2)), (Cell{3, 0}));
}

TEST(ArenaTest, CentresTargetAndIndices) {
  const Arena a{ArenaConfig{}};
  EXPECT_EQ(a.CellCentre({2, 2}), Eigen::Vector2d(1.25, 1.25));
  EXPECT_EQ(a.CellCentre({0, 4}), Eigen::Vector2d(0.25, 2.25));
  EXPECT_EQ(a.CellCentre({4, 0}), Eigen::Vector2d(2.25, 0.25));
  EXPECT_TRUE(a.IsTarget({2, 2}));
  EXPECT_FALSE(a.IsTarget({2, 3}));
  EXPECT_TRUE(a.Contains({4, 4}));
  EXPECT_FALSE(a.Contains({5, 0}));
  EXPECT_FALSE(a.Contains({0, -1}));
  for (int i = 0; i < a.cell_count(); ++i) {
    const Cell c = a.CellAt(i);
    EXPECT_TRUE(a.Contains(c));
    EXPECT_EQ(a.IndexOf(c), i);
    EXPECT_EQ(a.CellOf(a.CellCentre(c)), c);  // a centre lies in its own cell
  }
  EXPECT_EQ(a.CellAt(7), (Cell{2, 1}));  // row-major, bottom row first
}

TEST(ArenaTest, ValidateRejectsBadConfigs) {
  EXPECT_FALSE(ValidateArena({0.0, 5, {2, 2}}).ok());
  EXPECT_FALSE(ValidateArena({std::numeric_limits<double>::infinity(), 5, {2, 2}}).ok());
  EXPECT_FALSE(ValidateArena({2.5, 0, {0, 0}}).ok());
  EXPECT_FALSE(ValidateArena({2.5, 5, {5, 2}}).ok());
  EXPECT_FALSE(ValidateArena({2.5, 5, {2, -1}}).ok());
  EXPECT_TRUE(ValidateArena({3.0, 6, {0, 5}}).ok());
  EXPECT_EQ(Arena(ArenaConfig{3.0, 6, {0, 5}}).cell_side_m(), 0.5);
}

}  // namespace
}  // namespace swarmproof::world
