// The interface between a robot's controller and the world, in one place for
// both shells that host a world: the in-process runner (sim/swarm_sim.cc) and
// the sim-bridge. What a robot senses (its Perception plus its own hands), and
// how its Control's action is carried out. Both hosts call exactly these, so
// a DDS run and an in-process run apply the same rules.
#ifndef SWARMPROOF_ROBOT_WORLD_ACTIONS_H_
#define SWARMPROOF_ROBOT_WORLD_ACTIONS_H_

#include <optional>
#include <string>
#include <string_view>

#include "robot/controller.h"
#include "util/result.h"
#include "world/world.h"

namespace swarmproof {

// How far from the cell centre a maze robot may be when it stops there
// (World::StopAt then puts it exactly at the centre).
inline constexpr double kStopToleranceM = 0.05;

// Fills `out` with what `robot` senses now, reusing its storage: with `out`
// kept per robot, allocation-free in steady state (World::Sense's claim, and
// the colour held reuses its buffer while the robot keeps carrying).
// REQUIRES: robot < w.robot_count()
inline void SenseOf(const world::World& w, size_t robot, Sense* out) {
  w.Sense(robot, &out->perception);
  // The colour held is assigned in place: a robot that keeps carrying keeps
  // its string's buffer, so a colour beyond the small-string buffer (a token
  // mission's COLOUR#TOKEN) costs no allocation per tick.
  if (const std::optional<size_t> task = w.carried_task(robot)) {
    const std::string& colour = w.tasks()[*task].colour;
    if (out->carrying) {
      out->carrying->assign(colour);
    } else {
      out->carrying.emplace(colour);
    }
  } else {
    out->carrying.reset();
  }
  out->stopped = w.stopped(robot);
  out->target_centre = w.arena().CellCentre(w.arena().target());
  out->cell_size_m = w.arena().cell_side_m();
}

// Carries out a controller's action for `robot`. Fails, changing nothing,
// when the world refuses it (e.g. a take outside the task's cell).
// REQUIRES: robot < w.robot_count()
inline Status ApplyWorldAction(world::World& w, size_t robot, WorldAction action, std::string_view colour, double x,
                               double y) {
  switch (action) {
    case WorldAction::kTake: return w.Take(robot, colour);
    case WorldAction::kRelease: return w.Release(robot);
    case WorldAction::kDrop: w.DropCarried(robot); return OkStatus();
    case WorldAction::kStop: return w.StopAt(robot, x, y, kStopToleranceM);
    case WorldAction::kNone: return OkStatus();
  }
  return OkStatus();
}

}  // namespace swarmproof

#endif  // SWARMPROOF_ROBOT_WORLD_ACTIONS_H_
