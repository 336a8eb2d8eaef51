// WorldConfig: every number of the kinematic world, with the paper's values
// (S2, S3) or, where the paper is silent, ours, as defaults. Each field says
// which.
//
// Invariant: a World is only ever built from a config that passes
// ValidateWorldConfig, so the world's code may rely on every bound below.
#ifndef SWARMPROOF_WORLD_WORLD_CONFIG_H_
#define SWARMPROOF_WORLD_WORLD_CONFIG_H_

#include <cstddef>
#include <cstdint>

#include "util/result.h"
#include "world/arena.h"

namespace swarmproof::world {

// Fixed capacities of the lists in a Perception (they live inside it, so
// sensing needs no heap). The config's max_* fields may lower, not raise them.
inline constexpr size_t kObstacleCapacity = 16;
inline constexpr size_t kVisibleTaskCapacity = 8;

struct WorldConfig {
  // Size, grid and target cell (paper: 2.5 m, 5 x 5 cells of 0.5 m, centre).
  ArenaConfig arena;

  // e-puck body: a disc 7 cm in diameter (paper, Fig. 1b).
  double robot_diameter_m = 0.07;
  // e-puck top wheel speed, 0.15 m/s; also the top reverse speed.
  double max_speed_mps = 0.15;
  // e-puck distance between the wheels, 5.3 cm. Only used for the top turn
  // rate: both wheels at top speed in opposite directions, see max_omega_radps.
  double wheel_base_m = 0.053;

  // One tick of simulated time. 100 ms: ARGoS' usual 10 ticks per second, and
  // the 10 Hz of the real setup's tracker (S2.1). Integer milliseconds so that
  // time is exact: time_ms = tick * tick_ms.
  uint32_t tick_ms = 100;
  // Time Cap (S3): 5,100 s, the e-puck's battery life. The world does not stop
  // by itself; the caller checks World::reached_time_cap().
  uint64_t time_cap_s = 5100;

  // O_range (S3): obstacles (walls, robots) are sensed when the gap between
  // this robot's edge and the obstacle's surface is <= 0.10 m.
  double obstacle_range_m = 0.10;
  // How many obstacles one Sense reports, nearest first (ours: 8, the number
  // of e-puck proximity sensors). <= kObstacleCapacity.
  size_t max_sensed_obstacles = 8;
  // V_range (S3): a task (an LED-marked cell) is visible when the robot's
  // centre is within 0.35 m of the cell's centre.
  double vision_range_m = 0.35;
  // How many visible tasks one Sense reports, nearest first (ours: 8, the
  // number of paper colours; with V_range 0.35 m at most 4 cell centres can be
  // in range anyway). <= kVisibleTaskCapacity.
  size_t max_visible_tasks = 8;

  // Contact resolution (ours): after moving, up to this many Gauss-Seidel
  // passes over all robot pairs (each push followed by pushing the robot back
  // inside the walls); stops early after a pass that found no overlap. A jam
  // the passes cannot clear is settled by undoing the moves involved (see
  // World::Step). 16: in a deliberately brutal test (64 robots, 10 stopped,
  // commands far beyond the limits) 0.007% of moves were undone; 8 passes
  // undid 0.14%, 32 none. Passes cost nothing where robots do not touch.
  int collision_iterations = 16;
  // Overlaps of at most this depth count as contact, not penetration, so that
  // rounding and the last geometric tail of a chain of contacts (each pass
  // closes a fraction of it) do not cost passes. 0.1 um: four orders of
  // magnitude below the real setup's tracking error, far below anything
  // physical. Separation always pushes to exact contact, not to the slop.
  double collision_slop_m = 1e-7;

  // Initial placement (ours): uniform over the arena, or with every robot's
  // centre outside the target cell when this is set.
  bool place_outside_target = false;
  // Initial placement on a circle instead (the authors' published code, a
  // world profile's `start`): when start_circle_radius_m > 0, robot i of N
  // starts at centre + r (cos 2 pi i / N, sin 2 pi i / N), heading drawn
  // uniformly. A slot that would overlap a robot placed before it (the circle
  // is too small for N discs) falls back to the uniform placement above, as a
  // simulator's refused move leaves the robot where it was first put.
  double start_circle_radius_m = 0;
  double start_circle_x_m = 1.25;
  double start_circle_y_m = 1.25;
  // Rejection-sampling attempts per robot before World::Create gives up (the
  // arena holds 64 e-pucks with room to spare; this only bounds absurd asks).
  uint32_t placement_attempts = 100000;

  double robot_radius_m() const { return 0.5 * robot_diameter_m; }
  // 2 * 0.15 / 0.053 = 5.66 rad/s with the defaults.
  double max_omega_radps() const { return 2 * max_speed_mps / wheel_base_m; }
  double tick_s() const { return tick_ms * 1e-3; }
  uint64_t time_cap_ms() const { return time_cap_s * 1000; }
};

// Checks every bound the world relies on, including no tunnelling: two robots
// approaching head-on at top speed close at most 2 * max_speed * tick per
// tick, which must be less than a diameter or they could pass through each
// other between ticks.
Status ValidateWorldConfig(const WorldConfig& config);

}  // namespace swarmproof::world

#endif  // SWARMPROOF_WORLD_WORLD_CONFIG_H_
