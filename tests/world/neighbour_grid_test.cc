#include "world/neighbour_grid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace swarmproof::world {
namespace {

struct Point {
  double x, y;
};

// What the grid must never miss: every point within the box, by the plain
// scan it replaces.
std::vector<uint32_t> InBox(const std::vector<Point>& pts, double x, double y, double reach) {
  std::vector<uint32_t> out;
  for (uint32_t i = 0; i < pts.size(); ++i) {
    if (std::abs(pts[i].x - x) <= reach && std::abs(pts[i].y - y) <= reach) out.push_back(i);
  }
  return out;
}

TEST(NeighbourGridTest, CandidatesAreASortedSupersetOfTheBoxAfterRandomMoves) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coord(-0.2, 5.2);  // some outside the square
  const double side = 5.0, cell = 0.17;
  std::vector<Point> pts(300);
  NeighbourGrid grid;
  grid.Reset(side, cell, pts.size());
  for (size_t i = 0; i < pts.size(); ++i) {
    pts[i] = {coord(rng), coord(rng)};
    grid.Move(i, pts[i].x, pts[i].y);
  }
  std::vector<uint32_t> near;
  for (int round = 0; round < 2000; ++round) {
    const size_t i = rng() % pts.size();
    pts[i] = {coord(rng), coord(rng)};
    grid.Move(i, pts[i].x, pts[i].y);
    const double x = coord(rng), y = coord(rng);
    const double reach = std::uniform_real_distribution<double>(0, 0.6)(rng);
    grid.Near(x, y, reach, &near);
    ASSERT_TRUE(std::is_sorted(near.begin(), near.end()));
    ASSERT_EQ(std::adjacent_find(near.begin(), near.end()), near.end()) << "a point listed twice";
    for (const uint32_t want : InBox(pts, x, y, reach)) {
      ASSERT_TRUE(std::binary_search(near.begin(), near.end(), want))
          << "point " << want << " at (" << pts[want].x << ", " << pts[want].y << ") missed for (" << x << ", " << y
          << ") reach " << reach;
    }
    // Only points of the cells the box meets: a small box in a big grid
    // never returns everything.
    if (reach < 0.2) {
      ASSERT_LT(near.size(), pts.size() / 4);
    }
  }
}

TEST(NeighbourGridTest, EveryPointIsInExactlyOneCell) {
  NeighbourGrid grid;
  grid.Reset(1.0, 0.25, 5);
  for (size_t i = 0; i < 5; ++i) grid.Move(i, 0.1 + 0.2 * static_cast<double>(i), 0.5);
  grid.Move(2, 0.9, 0.9);  // moved twice: listed once
  grid.Move(2, 0.9, 0.9);
  grid.Move(0, 0.95, 0.95);  // the head of its cell moves away
  std::vector<uint32_t> all;
  grid.Near(0.5, 0.5, 10.0, &all);
  EXPECT_EQ(all, (std::vector<uint32_t>{0, 1, 2, 3, 4}));
  std::vector<uint32_t> corner;
  grid.Near(0.9, 0.9, 0.01, &corner);
  EXPECT_EQ(corner, (std::vector<uint32_t>{0, 2}));
}

TEST(NeighbourGridTest, PointsOutsideTheSquareAndNaNLandInBorderCells) {
  NeighbourGrid grid;
  grid.Reset(1.0, 0.25, 3);
  grid.Move(0, -3.0, 0.5);
  grid.Move(1, 1e300, 1e300);
  grid.Move(2, std::numeric_limits<double>::quiet_NaN(), 0.1);
  std::vector<uint32_t> out;
  grid.Near(0.0, 0.5, 0.01, &out);
  EXPECT_EQ(out, (std::vector<uint32_t>{0}));
  grid.Near(1.0, 1.0, 0.01, &out);
  EXPECT_EQ(out, (std::vector<uint32_t>{1}));
  grid.Near(0.0, 0.1, 0.01, &out);
  EXPECT_EQ(out, (std::vector<uint32_t>{2}));
}

TEST(NeighbourGridTest, AFullBufferReportsTheTrueCount) {
  NeighbourGrid grid;
  grid.Reset(1.0, 0.5, 6);
  for (size_t i = 0; i < 6; ++i) grid.Move(i, 0.1, 0.1);
  std::array<uint32_t, 4> small{};
  EXPECT_EQ(grid.Near(0.1, 0.1, 0.01, small), 6u);  // the caller falls back to a scan
  std::array<uint32_t, 8> big{};
  ASSERT_EQ(grid.Near(0.1, 0.1, 0.01, big), 6u);
  EXPECT_TRUE(std::is_sorted(big.begin(), big.begin() + 6));
}

TEST(NeighbourGridTest, APointOnTheBoxEdgeIsFound) {
  // 0.1 + 0.2 rounds just above 0.3, on a cell border: still in the box.
  NeighbourGrid grid;
  grid.Reset(1.0, 0.3, 1);
  grid.Move(0, 0.1 + 0.2, 0.5);
  std::vector<uint32_t> out;
  grid.Near(0.0, 0.5, 0.3, &out);
  EXPECT_EQ(out, (std::vector<uint32_t>{0}));
}

}  // namespace
}  // namespace swarmproof::world
