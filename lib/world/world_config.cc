#include "world/world_config.h"

#include <cmath>

namespace swarmproof::world {

namespace {
bool Positive(double v) { return v > 0 && std::isfinite(v); }
bool NonNegative(double v) { return v >= 0 && std::isfinite(v); }
}  // namespace

Status ValidateWorldConfig(const WorldConfig& c) {
  if (auto s = ValidateArena(c.arena); !s.ok()) return s;
  if (!Positive(c.robot_diameter_m)) return Error{"robot diameter must be positive"};
  if (c.robot_diameter_m >= c.arena.side_m) return Error{"robot diameter must be less than the arena side"};
  if (!Positive(c.max_speed_mps)) return Error{"max speed must be positive"};
  if (!Positive(c.wheel_base_m)) return Error{"wheel base must be positive"};
  if (c.tick_ms == 0) return Error{"tick must be at least 1 ms"};
  if (!(2 * c.max_speed_mps * c.tick_s() < c.robot_diameter_m)) {
    return Error{"tick too long for the top speed: robots could pass through each other in one tick"};
  }
  if (c.time_cap_s > UINT64_MAX / 1000) return Error{"time cap too large"};
  if (!NonNegative(c.obstacle_range_m)) return Error{"obstacle range must be >= 0"};
  if (!NonNegative(c.vision_range_m)) return Error{"vision range must be >= 0"};
  if (c.max_sensed_obstacles > kObstacleCapacity) return Error{"max_sensed_obstacles exceeds kObstacleCapacity"};
  if (c.max_visible_tasks > kVisibleTaskCapacity) return Error{"max_visible_tasks exceeds kVisibleTaskCapacity"};
  if (c.collision_iterations < 1) return Error{"collision_iterations must be >= 1"};
  if (!NonNegative(c.collision_slop_m) || c.collision_slop_m >= 0.01 * c.robot_diameter_m) {
    return Error{"collision slop must be >= 0 and well below the robot diameter"};
  }
  if (!NonNegative(c.start_circle_radius_m)) return Error{"start circle radius must be >= 0"};
  if (c.start_circle_radius_m > 0) {
    const double lo = 0.5 * c.robot_diameter_m, hi = c.arena.side_m - lo;
    for (const double x : {c.start_circle_x_m - c.start_circle_radius_m, c.start_circle_x_m + c.start_circle_radius_m}) {
      if (!(x >= lo && x <= hi)) return Error{"start circle does not fit inside the arena's walls"};
    }
    for (const double y : {c.start_circle_y_m - c.start_circle_radius_m, c.start_circle_y_m + c.start_circle_radius_m}) {
      if (!(y >= lo && y <= hi)) return Error{"start circle does not fit inside the arena's walls"};
    }
  }
  if (c.placement_attempts == 0) return Error{"placement_attempts must be >= 1"};
  return OkStatus();
}

}  // namespace swarmproof::world
