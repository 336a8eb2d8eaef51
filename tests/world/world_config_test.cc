#include "world/world_config.h"

#include <gtest/gtest.h>

#include <limits>

namespace swarmproof::world {
namespace {

TEST(WorldConfigTest, DefaultsAreThePapersSetup) {
  const WorldConfig c;
  ASSERT_TRUE(ValidateWorldConfig(c).ok());
  EXPECT_EQ(c.arena.side_m, 2.5);
  EXPECT_EQ(c.robot_diameter_m, 0.07);
  EXPECT_EQ(c.robot_radius_m(), 0.035);
  EXPECT_EQ(c.max_speed_mps, 0.15);
  EXPECT_NEAR(c.max_omega_radps(), 5.660377358490566, 1e-12);  // 2 * 0.15 / 0.053
  EXPECT_EQ(c.tick_ms, 100u);
  EXPECT_EQ(c.tick_s(), 0.1);
  EXPECT_EQ(c.time_cap_s, 5100u);
  EXPECT_EQ(c.time_cap_ms(), 5100000u);
  EXPECT_EQ(c.obstacle_range_m, 0.10);
  EXPECT_EQ(c.vision_range_m, 0.35);
}

TEST(WorldConfigTest, ValidationRejectsEachBadBound) {
  auto bad = [](auto mutate) {
    WorldConfig c;
    mutate(c);
    return !ValidateWorldConfig(c).ok();
  };
  EXPECT_TRUE(bad([](WorldConfig& c) { c.arena.cells_per_side = 0; }));
  EXPECT_TRUE(bad([](WorldConfig& c) { c.robot_diameter_m = 0; }));
  EXPECT_TRUE(bad([](WorldConfig& c) { c.robot_diameter_m = 3.0; }));
  EXPECT_TRUE(bad([](WorldConfig& c) { c.max_speed_mps = -0.1; }));
  EXPECT_TRUE(bad([](WorldConfig& c) { c.max_speed_mps = std::numeric_limits<double>::quiet_NaN(); }));
  EXPECT_TRUE(bad([](WorldConfig& c) { c.wheel_base_m = 0; }));
  EXPECT_TRUE(bad([](WorldConfig& c) { c.tick_ms = 0; }));
  // 0.15 m/s for 250 ms: closing at 2 x 0.0375 = 0.075 m per tick > 0.07 m, robots could tunnel.
  EXPECT_TRUE(bad([](WorldConfig& c) { c.tick_ms = 250; }));
  EXPECT_FALSE(bad([](WorldConfig& c) { c.tick_ms = 200; }));  // 0.06 m per tick: fine
  EXPECT_TRUE(bad([](WorldConfig& c) { c.time_cap_s = std::numeric_limits<uint64_t>::max(); }));
  EXPECT_TRUE(bad([](WorldConfig& c) { c.obstacle_range_m = -0.01; }));
  EXPECT_TRUE(bad([](WorldConfig& c) { c.vision_range_m = std::numeric_limits<double>::infinity(); }));
  EXPECT_TRUE(bad([](WorldConfig& c) { c.max_sensed_obstacles = kObstacleCapacity + 1; }));
  EXPECT_TRUE(bad([](WorldConfig& c) { c.max_visible_tasks = kVisibleTaskCapacity + 1; }));
  EXPECT_TRUE(bad([](WorldConfig& c) { c.collision_iterations = 0; }));
  EXPECT_TRUE(bad([](WorldConfig& c) { c.collision_slop_m = 0.01; }));
  EXPECT_TRUE(bad([](WorldConfig& c) { c.placement_attempts = 0; }));
}

}  // namespace
}  // namespace swarmproof::world
