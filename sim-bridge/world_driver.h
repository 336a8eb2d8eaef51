// WorldDriver: everything the sim-bridge does to the world, with no DDS, no
// clock and no I/O, so that it can be tested against the in-process runner.
// It owns one world::World and, per robot, the motion the next Step uses; it
// turns the world's state into a robot's Perception (dds::PerceptionReport)
// and applies a robot's action exactly as lib/sim/swarm_sim.cc does:
//   take -> World::Take(colour), release -> World::Release,
//   drop -> World::DropCarried, stop -> World::StopAt(x, y, kStopToleranceM)
// and it keeps the world facts the record needs that the World does not keep
// itself (stops, sampled trajectories).
//
// Robot ids are 1..N; robot id k is world index k - 1 everywhere.
//
// Invariants: the World only changes through this class; a stop is recorded
// once, when a robot that was not stopped becomes stopped; Perceive never
// reports a hidden robot (SetVisible(i, false)) as an obstacle, so in tracker
// mode a robot the tracker has not reported yet, still at its random
// placement, is no phantom to the others.
//
// Thread-safety: none.
#ifndef SWARMPROOF_SIM_BRIDGE_WORLD_DRIVER_H_
#define SWARMPROOF_SIM_BRIDGE_WORLD_DRIVER_H_

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "platform/dds/codec.h"
#include "util/result.h"
#include "robot/world_actions.h"
#include "world/world.h"

namespace swarmproof::bridge {

// World::StopAt's tolerance, the in-process runner's (lib/sim/swarm_sim.cc):
// the two must agree or DDS runs and in-process runs diverge.

// What the world is made of.
struct WorldSetup {
  world::WorldConfig config;
  size_t robots = 1;
  uint64_t seed = 1;
  // Foraging tasks: either colours on cells drawn from the seed, or explicit
  // cells (used when non-empty; then `colours` must be empty).
  std::vector<std::string> colours;
  std::vector<world::TaskPlacement> tasks;
};

// "red,green" -> {"red", "green"}; blanks around names are trimmed. Refuses
// empty names, names longer than the wire's colour bound, names with ',' ';'
// '@' or control characters, invalid UTF-8 and repeats.
Result<std::vector<std::string>> ParseColours(std::string_view text);
// "red@1,3;green@4,0" -> {{"red", (1,3)}, {"green", (4,0)}}. Cell
// coordinates are integers; whether the cell is in the grid and not the
// target is World's check. Colours as ParseColours.
Result<std::vector<world::TaskPlacement>> ParseTasks(std::string_view text);

struct StopEvent {
  uint64_t tick = 0;
  RobotId robot = 0;
  double x = 0;
  double y = 0;
};

struct TrajectoryPoint {
  uint64_t t_ms = 0;
  double x = 0;
  double y = 0;
};

// What the driver keeps besides the world, for checkpoints
// (sim-bridge/checkpoint.h): the record's stops and trajectories, and which
// robots are shown to the others.
struct DriverMemory {
  std::vector<StopEvent> stops;
  std::vector<std::vector<TrajectoryPoint>> trajectories;  // by index
  std::vector<uint8_t> visible;                            // by index, 0 or 1
  std::optional<uint64_t> sampled_at_ms;
};

class WorldDriver {
 public:
  static Result<WorldDriver> Create(const WorldSetup& setup);

  const world::World& world() const { return world_; }
  size_t robots() const { return world_.robot_count(); }

  // Robot `index`'s Perception now: the world's Sense, what it carries,
  // whether it is stopped, the target cell's centre and the cell size, at
  // tick world().tick(), time_ms = tick * tick_ms. With colour names that
  // fit the small-string buffer (the paper's), it allocates nothing into a
  // reused report, whether kept per robot or shared. Longer names (a token
  // mission's COLOUR#TOKEN): into a report kept per robot, as the bridge
  // does, only the first time each of its slots holds one; into a shared
  // report, whenever it passes from a robot carrying nothing to a carrier.
  // REQUIRES: index < robots()
  void Perceive(size_t index, dds::PerceptionReport* out) const;
  dds::PerceptionReport Perceive(size_t index) const;

  // Applies the acknowledgement and then the action of `command` for robot
  // `index` (as swarm_sim.cc); the world's refusal of the action, if any, is
  // returned for logs and changes nothing else. kNone without an
  // acknowledgement does nothing. REQUIRES: index < robots()
  Status ApplyAction(size_t index, const dds::MotionCommand& command);
  // The wheel command robot `index` executes in the next Step (and after,
  // until set again). REQUIRES: index < robots()
  void SetMotion(size_t index, double v, double omega);
  void SetAllMotionsToZero();
  // World::Step with the motions set.
  void Step();

  // Tracker mode: puts robot `index` where the tracker saw it.
  Status SetPose(size_t index, const world::Pose& pose);
  // Whether robot `index` is reported to the others as an obstacle.
  void SetVisible(size_t index, bool visible);

  // Appends every visible robot's current position, at time_ms(), to its
  // trajectory (a hidden robot's world pose is no one's). Sampling twice at
  // the same time adds nothing.
  void SampleTrajectories();
  const std::vector<std::vector<TrajectoryPoint>>& trajectories() const { return trajectories_; }
  const std::vector<StopEvent>& stops() const { return stops_; }
  size_t stopped_count() const;

  DriverMemory memory() const;
  // Puts the world in the state `world_snapshot` describes
  // (world::RestoreWorldSnapshot) and the driver's memory to `memory`, after
  // checking that it fits the restored world: one trajectory and visibility
  // per robot; trajectory samples in time order, none after the world's
  // time; stops in tick order, none after the world's tick, at most one per
  // robot and only of robots the world has stopped. Motions are zero
  // afterwards. Fails, changing nothing, with the reason.
  Status Restore(std::span<const uint8_t> world_snapshot, DriverMemory memory);

 private:
  explicit WorldDriver(world::World w);

  world::World world_;
  std::vector<world::MotionCommand> motions_;
  std::vector<uint8_t> visible_;
  std::vector<StopEvent> stops_;
  std::vector<std::vector<TrajectoryPoint>> trajectories_;
  std::optional<uint64_t> sampled_at_ms_;
};

}  // namespace swarmproof::bridge

#endif  // SWARMPROOF_SIM_BRIDGE_WORLD_DRIVER_H_
