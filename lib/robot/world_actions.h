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

// `task`'s colour into `out` (reusing its buffer), or none.
inline void AssignColour(const world::World& w, std::optional<size_t> task, std::optional<std::string>* out) {
  if (!task) {
    out->reset();
  } else if (*out) {
    (*out)->assign(w.tasks()[*task].colour);
  } else {
    out->emplace(w.tasks()[*task].colour);
  }
}

// Fills `out` with what `robot` senses now, reusing its storage: with `out`
// kept per robot, allocation-free in steady state (World::Sense's claim, and
// the colour held reuses its buffer while the robot keeps carrying).
// REQUIRES: robot < w.robot_count()
inline void SenseOf(const world::World& w, size_t robot, Sense* out) {
  w.Sense(robot, &out->perception);
  // The colours held and delivered are assigned in place: a robot that keeps
  // carrying keeps its string's buffer, so a colour beyond the small-string
  // buffer (a token mission's COLOUR#TOKEN) costs no allocation per tick.
  const std::optional<size_t> carried = w.carried_task(robot);
  AssignColour(w, carried, &out->carrying);
  const std::optional<world::PendingDelivery> delivered = w.unacknowledged(robot);
  AssignColour(w, delivered ? std::optional<size_t>(delivered->task) : std::nullopt, &out->delivered);
  out->stopped = w.stopped(robot);
  out->target_centre = w.arena().CellCentre(w.arena().target());
  out->cell_size_m = w.arena().cell_side_m();
}

// Carries out a controller's action for `robot`, after its acknowledgement
// of a delivery, if it sends one (so that an acknowledgement never clears a
// delivery made by the same command's release). Fails, changing nothing but
// the acknowledgement, when the world refuses the action (e.g. a take
// outside the task's cell). REQUIRES: robot < w.robot_count()
inline Status ApplyWorldAction(world::World& w, size_t robot, bool acknowledge, WorldAction action,
                               std::string_view colour, double x, double y) {
  if (acknowledge) (void)w.AcknowledgeDelivery(robot);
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
