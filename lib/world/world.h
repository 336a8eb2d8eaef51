// World: the kinematic world of the paper's experiments (S2-S4) as a system
// stepped by its caller. It moves e-pucks (discs under unicycle kinematics)
// in the walled arena, keeps them from overlapping each other and the walls,
// shows the foraging tasks (colours at cells), answers what each robot senses,
// and records which robot took and delivered which colour, when.
//
// It knows nothing of missions: whether a delivery was the right operation,
// or whether a robot should stop, is the robot's logic (lib/robot); nor of
// communication (who is within C_range is for the caller, with Distance()).
//
// Determinism: a World is a pure function of (config, robot count, tasks,
// seed, and the sequence of calls made on it). The seed is used only in
// Create, tasks first then robots; Step uses no randomness. No clock, no I/O,
// no threads, no globals; robots are always visited in index order. Same
// inputs give the same run bit for bit with the same binary (and, checked,
// with GCC -O0/-O2 and Clang -O2 on one machine). What could break that: a
// different libm (std::sin/cos/atan2 may differ in the last bit), or flags
// that re-associate or fuse floating point (-ffast-math, -ffp-contract=fast
// with FMA hardware). Uniform placement (Create) uses no libm and is the same
// everywhere; placement on a start circle uses std::cos/sin.
//
// Invariants, after Create and after every call:
//  - every robot centre is inside [r, side - r]^2 (r the radius): no robot
//    overlaps a wall;
//  - after Step, no two robots overlap by more than collision_slop_m, unless
//    they already did before it (only SetPose can make robots overlap);
//  - a stopped robot never moves again (Step and collisions leave it alone;
//    only an explicit SetPose can);
//  - a robot carries at most one task; a consumed task stays consumed;
//  - a robot's unacknowledged delivery, if any, is one of deliveries() by
//    that robot (its latest).
//
// Performance: robots are kept in a NeighbourGrid (world/neighbour_grid.h),
// so Step and Sense(robot, out) look only at robots nearby: O(R) and O(1) per
// robot at a fixed density, not O(R^2) and O(R) (a crowd of more than 128
// robots within one sensing box falls back to the scan of every robot). Both
// visit robots in index order, as the all-pairs loops they replaced did, so
// results are bit for bit the same. Neither allocates (Sense reusing `out`;
// colour names fit the small-string buffer, or reuse the slot's). Data is
// kept in flat arrays by robot.
//
// Thread-safety: none for mutation; const methods may run concurrently.
#ifndef SWARMPROOF_WORLD_WORLD_H_
#define SWARMPROOF_WORLD_WORLD_H_

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "util/result.h"
#include "world/arena.h"
#include "world/fixed_vector.h"
#include "world/kinematics.h"
#include "world/neighbour_grid.h"
#include "util/rng.h"
#include "world/world_config.h"

namespace swarmproof::world {

// The paper's task colours (S3), in its order; an n-operation foraging
// mission uses the first n. REQUIRES: n <= 8
std::vector<std::string> PaperTaskColours(size_t n);

// A foraging task: information shown at a cell (an LED marker, a projected
// colour), not an object. Any number of robots may take its colour; the first
// delivery consumes it, after which the cell shows nothing and the colour can
// no longer be delivered by anyone.
struct Task {
  std::string colour;
  Cell cell;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  // of the cell
  std::optional<uint64_t> delivered_tick;            // set when consumed
  bool consumed() const { return delivered_tick.has_value(); }
};

// A delivery its robot has not acknowledged yet (World::unacknowledged):
// which task (index into World::tasks()) and when (World::tick() then).
struct PendingDelivery {
  size_t task = 0;
  uint64_t tick = 0;
};

// Where to put a task, for worlds built with explicit tasks (tests, replaying
// a real run whose projected cells are known).
struct TaskPlacement {
  std::string colour;
  Cell cell;
};

// A take or a delivery. `tick` is World::tick() when the call was made (the
// number of Steps done), so time_ms = tick * tick_ms.
struct TaskEvent {
  uint64_t tick = 0;
  size_t robot = 0;
  size_t task = 0;  // index into World::tasks()
  std::string colour;
};

enum class ObstacleKind : uint8_t { kWall, kRobot };

struct Obstacle {
  ObstacleKind kind = ObstacleKind::kWall;
  size_t robot = 0;          // for kRobot: which robot; 0 for walls
  double distance_m = 0;     // gap from this robot's edge to the obstacle's surface, >= 0 up to slop
  double bearing_rad = 0;    // direction of the obstacle's nearest point, relative to heading, in [-pi, pi]
};

struct VisibleTask {
  size_t task = 0;  // index into World::tasks()
  std::string colour;
  Cell cell;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double distance_m = 0;   // robot centre to cell centre, <= vision_range_m
  double bearing_rad = 0;  // to the cell centre, relative to heading, in [-pi, pi]
};

// What one robot senses (S3, Fig. S3): its own pose (the positioning sensor,
// or the real setup's tracker), its cell and whether that is the target,
// obstacles within O_range and tasks within V_range, each list nearest first
// (ties in index order: walls left, right, bottom, top, then robots).
struct Perception {
  Pose pose;
  Cell cell;
  bool in_target = false;
  FixedVector<Obstacle, kObstacleCapacity> obstacles;
  FixedVector<VisibleTask, kVisibleTaskCapacity> tasks;
};

class World {
 public:
  // A world of `robots` robots placed uniformly at random (non-overlapping,
  // inside the walls, uniform headings, outside the target cell if
  // config.place_outside_target), or on the config's start circle, and one task per colour on distinct
  // non-target cells drawn uniformly. Fails, with the reason, on an invalid
  // config, empty or repeated colours, more colours than non-target cells, or
  // when placement runs out of attempts.
  static Result<World> Create(const WorldConfig& config, size_t robots, std::vector<std::string> task_colours,
                              uint64_t seed);
  // The same with tasks at given cells (distinct, non-target); the seed then
  // only places robots. Fails as Create does, or on a bad cell.
  static Result<World> CreateWithTasks(const WorldConfig& config, size_t robots, std::vector<TaskPlacement> tasks,
                                       uint64_t seed);

  const WorldConfig& config() const { return config_; }
  const Arena& arena() const { return arena_; }
  size_t robot_count() const { return poses_.size(); }

  // Advances one tick: every robot that is not stopped executes its command,
  // clamped (kinematics.h), for tick_s; then contacts are resolved: robots are
  // pushed back inside the walls, and overlapping pairs pushed apart along the
  // line of centres, half each, or all of it by the mobile one when the other
  // is stopped or pinned against a wall, in Gauss-Seidel passes over the pairs
  // in index order. Should collision_iterations passes not suffice (a jam),
  // the robots still overlapping get their pre-Step position back (keeping
  // their new heading): they were blocked this tick. Hence no overlap ever
  // appears that was not there before. REQUIRES: commands.size() ==
  // robot_count() (checked in debug builds; otherwise missing commands count
  // as (0, 0) and extras are ignored).
  void Step(std::span<const MotionCommand> commands);

  uint64_t tick() const { return tick_; }
  uint64_t time_ms() const { return tick_ * config_.tick_ms; }
  double time_s() const { return static_cast<double>(time_ms()) * 1e-3; }
  // True once simulated time has reached the Time Cap: the caller should stop.
  bool reached_time_cap() const { return time_ms() >= config_.time_cap_ms(); }

  // What `robot` senses now. REQUIRES: robot < robot_count()
  Perception Sense(size_t robot) const;
  // The same into `out`, reusing its storage: the allocation-free form for
  // runners that sense every robot every tick. REQUIRES: out != nullptr
  void Sense(size_t robot, Perception* out) const;

  // `robot` takes the colour of the task showing `colour`. Fails, changing
  // nothing, when: the index is bad; the robot is stopped or already carries a
  // colour (drop it first); no task has that colour; the task is consumed; the
  // robot's centre is not inside the task's cell.
  Status Take(size_t robot, std::string_view colour);
  // `robot` delivers what it carries: records the delivery, consumes the task,
  // and empties the robot's hands. Fails, changing nothing, when: the index is
  // bad; the robot carries nothing; its centre is not inside the target cell;
  // the task was already delivered (by anyone). Others carrying the same
  // colour keep carrying it but can no longer deliver it. The delivery is
  // also the robot's unacknowledged one (replacing any earlier it left
  // unacknowledged) until AcknowledgeDelivery.
  Status Release(size_t robot);
  // What `robot` delivered and has not acknowledged: told to the robot in
  // every Sense until it acknowledges, so that a robot whose process died
  // between the release and the next perception still learns it delivered
  // (and records the operation). REQUIRES: robot < robot_count()
  std::optional<PendingDelivery> unacknowledged(size_t robot) const;
  // The robot has recorded its delivery: forget it. Returns whether there
  // was one. REQUIRES: robot < robot_count()
  bool AcknowledgeDelivery(size_t robot);
  // `robot` abandons what it carries, if anything (e.g. a peer proved the
  // operation already done). Not recorded. REQUIRES: robot < robot_count()
  void DropCarried(size_t robot);

  // Maze formation's Stop: `robot` stays where it is for the rest of the run,
  // ignoring its commands, and becomes an immovable obstacle. Idempotent.
  // REQUIRES: robot < robot_count()
  void Stop(size_t robot);
  // Maze formation's final positioning: a robot within tolerance_m of (x, y)
  // (a cell centre, which the robot locates with its positioning sensor) is
  // put exactly there and stopped. Exact centres make stopped robots' mutual
  // distances exact multiples of the cell side, so whether two of them are
  // within C_range does not hang on centimetres. Fails, changing nothing,
  // when farther than tolerance_m, when another robot stands at the point,
  // or on a bad index.
  Status StopAt(size_t robot, double x, double y, double tolerance_m);

  // Puts `robot` at `pose` exactly (tests; replaying tracker poses), heading
  // wrapped to [-pi, pi]. Overlaps with other robots are resolved by the next
  // Step, not here. Works on stopped robots too (the caller is the truth).
  // Fails, changing nothing, on a bad index, a non-finite pose, or a centre
  // closer than the radius to a wall.
  Status SetPose(size_t robot, Pose pose);

  // REQUIRES (all of these): robot < robot_count()
  Pose pose(size_t robot) const;
  std::span<const Pose> poses() const { return poses_; }
  std::optional<std::string> carried(size_t robot) const;
  std::optional<size_t> carried_task(size_t robot) const;
  bool stopped(size_t robot) const;
  // Centre-to-centre distance, e.g. for the caller's C_range check.
  // REQUIRES: a, b < robot_count()
  double Distance(size_t a, size_t b) const;

  // The centre of cell (cx, cy) of this world's grid. REQUIRES: inside the grid
  Eigen::Vector2d CellCentre(int cx, int cy) const { return arena_.CellCentre(Cell{cx, cy}); }

  // How many times a robot's move was undone because contact resolution ran
  // out of passes (see Step): a health counter; near 0 in sane runs.
  uint64_t blocked_moves() const { return blocked_moves_; }

  const std::vector<Task>& tasks() const { return tasks_; }
  const std::vector<TaskEvent>& takes() const { return takes_; }
  const std::vector<TaskEvent>& deliveries() const { return deliveries_; }

 private:
  // world/world_snapshot.h: restores the state Step and the actions change,
  // after checking it against this world's invariants.
  friend Status RestoreWorldSnapshot(std::span<const uint8_t> bytes, World* world);

  World(const WorldConfig& config, size_t robots);

  Status PlaceTasks(std::vector<TaskPlacement> tasks);
  Status PlaceRobots(Rng& rng);
  void ResolveContacts();
  void RevertUnresolved(double trigger2);
  void ClampInsideWalls(size_t robot);
  // The grid follows poses_: call after any change of a robot's position.
  void Reindex(size_t robot) { grid_.Move(robot, poses_[robot].x, poses_[robot].y); }
  // Calls visit(j) for every j > i that may be within `reach` of robot i on
  // each axis, ascending, as a loop over every j > i would reach them. visit
  // returns whether it moved robot i (then the grid is asked again around
  // i's new place, for the j still to come); it must Reindex what it moves.
  template <typename Visit>
  void ForEachLaterNeighbour(size_t i, double reach, Visit visit);
  std::optional<size_t> FindTask(std::string_view colour) const;
  Status CheckRobot(size_t robot) const;

  WorldConfig config_;
  Arena arena_;
  double radius_;
  double dt_;
  MotionLimits limits_;
  uint64_t tick_ = 0;
  uint64_t blocked_moves_ = 0;

  // Per robot, indexed by robot.
  std::vector<Pose> poses_;
  std::vector<Pose> previous_;     // poses_ at the start of the Step in progress
  std::vector<uint8_t> reverted_;  // scratch for RevertUnresolved
  NeighbourGrid grid_;             // robots by cell; placed robots only
  std::vector<uint32_t> near_;     // scratch for ForEachLaterNeighbour, capacity R
  std::vector<uint32_t> near_moved_;  // scratch for ResolveContacts, capacity R
  std::vector<uint8_t> visit_;        // scratch for ResolveContacts: robots this pass visits
  std::vector<uint8_t> touched_;      // scratch for ResolveContacts: moved or in contact this pass
  std::vector<uint8_t> stopped_;  // uint8_t, not the packed vector<bool>
  std::vector<int32_t> carried_;  // task index, or -1
  std::vector<std::optional<PendingDelivery>> unacknowledged_;

  std::vector<Task> tasks_;
  std::vector<TaskEvent> takes_;
  std::vector<TaskEvent> deliveries_;
};

}  // namespace swarmproof::world

#endif  // SWARMPROOF_WORLD_WORLD_H_
