// The start circle (a world profile's start.placement = circle).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "world/world.h"

namespace swarmproof::world {
namespace {

WorldConfig Circle(double r) {
  WorldConfig c;
  c.start_circle_radius_m = r;
  c.start_circle_x_m = 1.25;
  c.start_circle_y_m = 1.25;
  return c;
}

TEST(StartCircleTest, RobotIStartsAtSlotIOfTheCircle) {
  for (size_t n : {1u, 2u, 8u, 16u, 26u}) {
    auto w = World::Create(Circle(0.30), n, {}, 7);
    ASSERT_TRUE(w.ok()) << w.error();
    for (size_t i = 0; i < n; ++i) {
      const double a = 2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
      EXPECT_NEAR(w->pose(i).x, 1.25 + 0.30 * std::cos(a), 1e-12) << n << " robots, robot " << i;
      EXPECT_NEAR(w->pose(i).y, 1.25 + 0.30 * std::sin(a), 1e-12) << n << " robots, robot " << i;
      EXPECT_NEAR(std::hypot(w->pose(i).x - 1.25, w->pose(i).y - 1.25), 0.30, 1e-12);
    }
  }
}

TEST(StartCircleTest, HeadingsStillComeFromTheSeed) {
  auto a = World::Create(Circle(0.30), 8, {}, 1);
  auto b = World::Create(Circle(0.30), 8, {}, 2);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->pose(3).x, b->pose(3).x);
  EXPECT_NE(a->pose(3).theta, b->pose(3).theta);
}

TEST(StartCircleTest, SlotsThatWouldOverlapFallBackToUniformPlacement) {
  // 28 e-pucks (7 cm) do not fit a 0.30 m circle: slots 0.067 m apart.
  auto w = World::Create(Circle(0.30), 28, {}, 3);
  ASSERT_TRUE(w.ok()) << w.error();
  size_t on_circle = 0;
  for (size_t i = 0; i < 28; ++i) {
    on_circle += std::abs(std::hypot(w->pose(i).x - 1.25, w->pose(i).y - 1.25) - 0.30) < 1e-9 ? 1 : 0;
    for (size_t j = 0; j < i; ++j) EXPECT_GE(w->Distance(i, j), 0.07 - 1e-12) << i << " overlaps " << j;
  }
  EXPECT_EQ(on_circle, 14u) << "every other slot is refused";
}

TEST(StartCircleTest, ZeroRadiusIsTheUniformPlacementUnchanged) {
  WorldConfig plain;
  auto a = World::Create(plain, 12, {"green", "red"}, 5);
  auto b = World::Create(Circle(0), 12, {"green", "red"}, 5);
  ASSERT_TRUE(a.ok() && b.ok());
  for (size_t i = 0; i < 12; ++i) {
    EXPECT_EQ(a->pose(i).x, b->pose(i).x);
    EXPECT_EQ(a->pose(i).theta, b->pose(i).theta);
  }
}

TEST(StartCircleTest, ValidationRefusesACircleOutsideTheWalls) {
  EXPECT_TRUE(ValidateWorldConfig(Circle(0.30)).ok());
  EXPECT_FALSE(ValidateWorldConfig(Circle(1.3)).ok());
  EXPECT_FALSE(ValidateWorldConfig(Circle(-0.1)).ok());
}

}  // namespace
}  // namespace swarmproof::world
