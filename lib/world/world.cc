#include "world/world.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace swarmproof::world {

namespace {

constexpr std::array<std::string_view, 8> kPaperColours = {"green", "magenta", "blue", "yellow",
                                                           "red",   "cyan",    "lime", "orange"};

// Inserts a candidate at `distance` into `list`, kept sorted by distance_m
// and holding at most `limit` items, so the nearest `limit` candidates
// survive. `fill` writes every field but distance_m into the slot. Strict
// comparisons keep earlier candidates ahead on ties, so the order is fully
// determined by the order of candidates. Items move by swapping, never by
// copying, so string members keep their buffers. REQUIRES: limit <= N
template <typename T, size_t N, typename Fill>
void InsertNearest(FixedVector<T, N>& list, size_t limit, double distance, Fill&& fill) {
  if (limit == 0) return;
  if (list.size() >= limit) {
    if (!(distance < list.back().distance_m)) return;
    list.pop_back();
  }
  T& slot = list.grow_back();
  fill(slot);
  slot.distance_m = distance;
  for (size_t k = list.size() - 1; k > 0 && list[k].distance_m < list[k - 1].distance_m; --k) {
    std::swap(list[k], list[k - 1]);
  }
}

}  // namespace

std::vector<std::string> PaperTaskColours(size_t n) {
  assert(n <= kPaperColours.size());
  std::vector<std::string> out;
  for (size_t i = 0; i < n && i < kPaperColours.size(); ++i) out.emplace_back(kPaperColours[i]);
  return out;
}

World::World(const WorldConfig& config, size_t robots)
    : config_(config),
      arena_(config.arena),
      radius_(config.robot_radius_m()),
      dt_(config.tick_s()),
      limits_{config.max_speed_mps, config.max_omega_radps()},
      poses_(robots),
      previous_(robots),
      reverted_(robots, 0),
      visit_(robots, 0),
      touched_(robots, 0),
      stopped_(robots, 0),
      carried_(robots, -1),
      unacknowledged_(robots) {
  // Cells as wide as the sensing reach (surface gap <= obstacle range): a
  // Sense box then spans at most 3 x 3 cells, and a contact box (the
  // diameter) no more.
  grid_.Reset(arena_.side_m(), 2 * (2 * radius_ + config_.obstacle_range_m), robots);
  near_.reserve(robots);
  near_moved_.reserve(robots);
}

template <typename Visit>
void World::ForEachLaterNeighbour(size_t i, double reach, Visit visit) {
  size_t after = i;
  for (bool again = true; again;) {
    again = false;
    grid_.Near(poses_[i].x, poses_[i].y, reach, &near_);  // capacity R: never allocates
    for (auto it = std::upper_bound(near_.begin(), near_.end(), after); it != near_.end(); ++it) {
      after = *it;
      if (visit(static_cast<size_t>(*it))) {
        again = true;
        break;
      }
    }
  }
}

Result<World> World::Create(const WorldConfig& config, size_t robots, std::vector<std::string> task_colours,
                            uint64_t seed) {
  if (auto s = ValidateWorldConfig(config); !s.ok()) return s.failure();
  const Arena arena(config.arena);
  const size_t free_cells = static_cast<size_t>(arena.cell_count() - 1);
  if (task_colours.size() > free_cells) {
    return Error{std::to_string(task_colours.size()) + " tasks do not fit on " + std::to_string(free_cells) +
                 " non-target cells"};
  }
  Rng rng(seed);
  // Distinct cells, uniformly: a partial Fisher-Yates shuffle of the
  // non-target cells, in row-major order.
  std::vector<Cell> cells;
  for (int i = 0; i < arena.cell_count(); ++i) {
    if (!arena.IsTarget(arena.CellAt(i))) cells.push_back(arena.CellAt(i));
  }
  std::vector<TaskPlacement> placements;
  for (size_t k = 0; k < task_colours.size(); ++k) {
    const size_t pick = k + static_cast<size_t>(rng.UniformInt(cells.size() - k));
    std::swap(cells[k], cells[pick]);
    placements.push_back({std::move(task_colours[k]), cells[k]});
  }
  World w(config, robots);
  if (auto s = w.PlaceTasks(std::move(placements)); !s.ok()) return s.failure();
  if (auto s = w.PlaceRobots(rng); !s.ok()) return s.failure();
  return w;
}

Result<World> World::CreateWithTasks(const WorldConfig& config, size_t robots, std::vector<TaskPlacement> tasks,
                                     uint64_t seed) {
  if (auto s = ValidateWorldConfig(config); !s.ok()) return s.failure();
  World w(config, robots);
  if (auto s = w.PlaceTasks(std::move(tasks)); !s.ok()) return s.failure();
  Rng rng(seed);
  if (auto s = w.PlaceRobots(rng); !s.ok()) return s.failure();
  return w;
}

Status World::PlaceTasks(std::vector<TaskPlacement> tasks) {
  std::vector<uint8_t> used(static_cast<size_t>(arena_.cell_count()), 0);
  for (auto& t : tasks) {
    if (t.colour.empty()) return Error{"a task colour is empty"};
    if (FindTask(t.colour)) return Error{"task colour \"" + t.colour + "\" is repeated"};
    if (!arena_.Contains(t.cell)) return Error{"task cell " + ToString(t.cell) + " is outside the grid"};
    if (arena_.IsTarget(t.cell)) return Error{"task cell " + ToString(t.cell) + " is the target"};
    auto& u = used[static_cast<size_t>(arena_.IndexOf(t.cell))];
    if (u) return Error{"two tasks on cell " + ToString(t.cell)};
    u = 1;
    const Eigen::Vector2d centre = arena_.CellCentre(t.cell);
    tasks_.push_back(Task{std::move(t.colour), t.cell, centre, std::nullopt});
  }
  return OkStatus();
}

Status World::PlaceRobots(Rng& rng) {
  const double lo = radius_;
  const double hi = arena_.side_m() - radius_;
  const double min_d2 = 4 * radius_ * radius_;
  // Only robots already placed are in the grid.
  std::vector<uint32_t> near;
  auto clear_of_earlier = [&](double x, double y) {
    grid_.Near(x, y, 2 * radius_, &near);
    for (const uint32_t j : near) {
      const double dx = poses_[j].x - x;
      const double dy = poses_[j].y - y;
      if (dx * dx + dy * dy < min_d2) return false;  // touching is allowed; overlap is not
    }
    return true;
  };
  const double circle_r = config_.start_circle_radius_m;
  for (size_t i = 0; i < poses_.size(); ++i) {
    bool placed = false;
    if (circle_r > 0) {
      const double a = 2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(poses_.size());
      const double x = std::clamp(config_.start_circle_x_m + circle_r * std::cos(a), lo, hi);
      const double y = std::clamp(config_.start_circle_y_m + circle_r * std::sin(a), lo, hi);
      const double theta = rng.UniformReal(-std::numbers::pi, std::numbers::pi);
      if (clear_of_earlier(x, y)) {
        poses_[i] = Pose{x, y, WrapAngle(theta)};
        Reindex(i);
        placed = true;
      }
    }
    for (uint32_t attempt = 0; attempt < config_.placement_attempts && !placed; ++attempt) {
      // Always draw all three numbers, so the stream consumed per attempt is fixed.
      const double x = rng.UniformReal(lo, hi);
      const double y = rng.UniformReal(lo, hi);
      const double theta = rng.UniformReal(-std::numbers::pi, std::numbers::pi);
      if (config_.place_outside_target && arena_.IsTarget(arena_.CellOf(x, y))) continue;
      if (!clear_of_earlier(x, y)) continue;
      poses_[i] = Pose{x, y, WrapAngle(theta)};
      Reindex(i);
      placed = true;
    }
    if (!placed) {
      return Error{"could not place robot " + std::to_string(i) + " of " + std::to_string(poses_.size()) +
                   " without overlap in " + std::to_string(config_.placement_attempts) + " attempts"};
    }
  }
  return OkStatus();
}

void World::Step(std::span<const MotionCommand> commands) {
  assert(commands.size() == poses_.size());
  previous_ = poses_;  // same size every time: copies, never allocates
  for (size_t i = 0; i < poses_.size(); ++i) {
    if (stopped_[i]) continue;
    const MotionCommand c = i < commands.size() ? Clamp(commands[i], limits_) : MotionCommand{};
    poses_[i] = Integrate(poses_[i], c, dt_);
  }
  ResolveContacts();
  ++tick_;
}

void World::ClampInsideWalls(size_t i) {
  const double hi = arena_.side_m() - radius_;
  poses_[i].x = std::clamp(poses_[i].x, radius_, hi);
  poses_[i].y = std::clamp(poses_[i].y, radius_, hi);
}

void World::ResolveContacts() {
  const size_t n = poses_.size();
  const double contact = 2 * radius_;
  // Penetration deeper than the slop: centres closer than `trigger`.
  const double trigger = contact - config_.collision_slop_m;
  const double trigger2 = trigger * trigger;
  for (size_t i = 0; i < n; ++i) {
    if (!stopped_[i]) ClampInsideWalls(i);
    Reindex(i);  // Step moved it
  }
  // The separation of i and j: unit vector from i to j and the depth of
  // overlap, or nothing when they are not deeper than the slop.
  struct Overlap {
    double nx, ny, depth;
  };
  auto overlap = [&](size_t i, size_t j) -> std::optional<Overlap> {
    const double dx = poses_[j].x - poses_[i].x;
    if (dx >= trigger || dx <= -trigger) return std::nullopt;  // cheap reject before the multiply
    const double dy = poses_[j].y - poses_[i].y;
    const double d2 = dx * dx + dy * dy;
    if (d2 >= trigger2) return std::nullopt;
    const double d = std::sqrt(d2);
    // Coincident centres have no line between them: push along +x, j ahead
    // of i, an arbitrary but fixed choice.
    if (d == 0) return Overlap{1.0, 0.0, contact};
    return Overlap{dx / d, dy / d, contact - d};
  };
  // Pushes `robot` by `depth` along (nx, ny) and back inside the walls.
  // Returns whether the walls took some of the push (the robot is pinned).
  auto push = [&](size_t robot, double depth, double nx, double ny) {
    Pose& p = poses_[robot];
    const double want_x = p.x + depth * nx;
    const double want_y = p.y + depth * ny;
    p.x = want_x;
    p.y = want_y;
    ClampInsideWalls(robot);
    return p.x != want_x || p.y != want_y;
  };
  // Pushes `robot` out of `other`, which does not give way (stopped, or
  // pinned to a wall). If a wall stops the push on one axis, the robot slides
  // along that wall to exact contact instead: between a wall and a fixed disc
  // plain projections close only part of the gap per pass (the wedge).
  auto push_off_fixed = [&](size_t robot, size_t other) {
    const size_t lo = std::min(robot, other), hi = std::max(robot, other);
    const auto o = overlap(lo, hi);
    if (!o) return;
    const double sign = robot == hi ? 1.0 : -1.0;  // the normal points from lo to hi
    Pose& p = poses_[robot];
    const double want_x = p.x + sign * o->depth * o->nx;
    const double want_y = p.y + sign * o->depth * o->ny;
    p.x = want_x;
    p.y = want_y;
    ClampInsideWalls(robot);
    const bool pinned_x = p.x != want_x, pinned_y = p.y != want_y;
    if (pinned_x == pinned_y) return;  // free (done) or in a corner (left to the next pass)
    const Pose& q = poses_[other];
    const double across = pinned_x ? p.x - q.x : p.y - q.y;  // fixed by the wall
    const double room = contact * contact - across * across;
    if (room <= 0) return;  // the wall alone separated them
    double& along = pinned_x ? p.y : p.x;
    const double centre = pinned_x ? q.y : q.x;
    along = centre + (along >= centre ? 1.0 : -1.0) * std::sqrt(room);
    ClampInsideWalls(robot);
  };
  // Which robots a pass must visit. The first pass visits every robot (Step
  // moved them all). A pair that overlaps when a later pass reaches it either
  // overlapped when the previous pass checked it, or one of the two moved
  // since: so a later pass need only visit the robots that moved or touched
  // in the previous pass, or move in this one before their turn, and the
  // robots with a lower index in range of those. Every other pair is
  // skipped where the pass over every pair would have found no overlap and
  // done nothing: the same pushes in the same order, at the cost of the
  // robots in contact rather than of the swarm.
  std::fill(visit_.begin(), visit_.end(), 1);
  for (int pass = 0; pass < config_.collision_iterations; ++pass) {
    bool any = false;
    std::fill(touched_.begin(), touched_.end(), 0);
    for (size_t i = 0; i < n; ++i) {
      if (!visit_[i]) continue;
      // A robot k moved while visiting i: pairs (m, k) and (k, m) still to
      // come this pass may overlap now.
      auto moved = [&](size_t k) {
        touched_[k] = 1;
        if (k > i) visit_[k] = 1;
        grid_.Near(poses_[k].x, poses_[k].y, trigger, &near_moved_);
        for (const uint32_t m : near_moved_) {
          if (m > i) visit_[m] = 1;
        }
      };
      // Overlap needs |dx|, |dy| < trigger: the grid finds every such j.
      ForEachLaterNeighbour(i, trigger, [&](size_t j) {
        if (stopped_[i] && stopped_[j]) return false;  // nothing can move
        const auto o = overlap(i, j);
        if (!o) return false;
        any = true;
        touched_[i] = touched_[j] = 1;
        const double ix = poses_[i].x, iy = poses_[i].y;
        const double jx = poses_[j].x, jy = poses_[j].y;
        if (stopped_[i]) {
          push_off_fixed(j, i);
        } else if (stopped_[j]) {
          push_off_fixed(i, j);
        } else {
          const bool i_pinned = push(i, 0.5 * o->depth, -o->nx, -o->ny);
          const bool j_pinned = push(j, 0.5 * o->depth, o->nx, o->ny);
          // A robot pressed against a wall cannot take its half: without
          // this, the pair would close only half the gap per pass. Give what
          // is left to the free one, as if the pinned one were stopped.
          if (i_pinned && !j_pinned) push_off_fixed(j, i);
          if (j_pinned && !i_pinned) push_off_fixed(i, j);
        }
        Reindex(i);
        Reindex(j);
        const bool i_moved = poses_[i].x != ix || poses_[i].y != iy;
        if (i_moved) moved(i);
        if (poses_[j].x != jx || poses_[j].y != jy) moved(j);
        return i_moved;
      });
    }
    if (!any) return;
    std::fill(visit_.begin(), visit_.end(), 0);
    for (size_t d = 0; d < n; ++d) {
      if (!touched_[d]) continue;
      visit_[d] = 1;
      grid_.Near(poses_[d].x, poses_[d].y, trigger, &near_moved_);
      for (const uint32_t m : near_moved_) {
        if (m < d) visit_[m] = 1;
      }
    }
  }
  RevertUnresolved(trigger2);
}

void World::RevertUnresolved(double trigger2) {
  // The passes ran out with overlaps left (a jam: a chain of robots pressed
  // against a wall or a stopped robot closes only part of its gap per pass).
  // Put the mobile robots of each still-overlapping pair back where they
  // were before this Step, keeping their new heading, as if blocked; repeat,
  // since a robot put back may now overlap one that moved into its old place.
  // Each round puts back at least one more robot, so this ends within R
  // rounds, and when the previous state had no overlap neither has this one:
  // positions from before the Step never overlap each other, and a stopped
  // robot's position is always from before.
  const size_t n = poses_.size();
  std::fill(reverted_.begin(), reverted_.end(), 0);
  const double trigger = std::sqrt(trigger2);
  for (bool again = true; again;) {
    again = false;
    for (size_t i = 0; i < n; ++i) {
      ForEachLaterNeighbour(i, trigger, [&](size_t j) {
        const bool i_can = !stopped_[i] && !reverted_[i];
        const bool j_can = !stopped_[j] && !reverted_[j];
        if (!i_can && !j_can) return false;
        const double dx = poses_[j].x - poses_[i].x;
        const double dy = poses_[j].y - poses_[i].y;
        if (dx * dx + dy * dy >= trigger2) return false;
        const double ix = poses_[i].x, iy = poses_[i].y;
        for (const size_t k : {i, j}) {
          if (stopped_[k] || reverted_[k]) continue;
          poses_[k].x = previous_[k].x;
          poses_[k].y = previous_[k].y;
          reverted_[k] = 1;
          ++blocked_moves_;
          Reindex(k);
        }
        again = true;
        return poses_[i].x != ix || poses_[i].y != iy;
      });
    }
  }
}

Perception World::Sense(size_t robot) const {
  Perception p;
  Sense(robot, &p);
  return p;
}

void World::Sense(size_t robot, Perception* out) const {
  assert(robot < poses_.size() && out != nullptr);
  const Pose& me = poses_[robot];
  out->pose = me;
  out->cell = arena_.CellOf(me.x, me.y);
  out->in_target = arena_.IsTarget(out->cell);
  out->obstacles.clear();
  out->tasks.clear();

  // Walls: the gap from the edge is the centre's distance to the wall minus
  // the radius; the nearest point is straight across, at a fixed world angle.
  const double range = config_.obstacle_range_m;
  const size_t max_obstacles = config_.max_sensed_obstacles;
  // hi - x rather than side - x - r: exactly 0 for a robot the walls stopped.
  const double hi = arena_.side_m() - radius_;
  const std::array<std::pair<double, double>, 4> walls = {{
      {me.x - radius_, std::numbers::pi},             // left
      {hi - me.x, 0.0},                               // right
      {me.y - radius_, -0.5 * std::numbers::pi},      // bottom
      {hi - me.y, 0.5 * std::numbers::pi}             // top
  }};
  for (const auto& [gap, angle] : walls) {
    if (gap > range) continue;
    InsertNearest(out->obstacles, max_obstacles, std::max(gap, 0.0), [&, a = angle](Obstacle& o) {
      o.kind = ObstacleKind::kWall;
      o.robot = 0;
      o.bearing_rad = WrapAngle(a - me.theta);
    });
  }

  // Robots: the gap between the two surfaces is centre distance minus a
  // diameter; squared-distance rejection keeps the sqrt and atan2 for the few
  // robots in range.
  const double reach = 2 * radius_ + range;
  const double reach2 = reach * reach;
  auto sense_robot = [&](size_t j) {
    if (j == robot) return;
    const double dx = poses_[j].x - me.x;
    const double dy = poses_[j].y - me.y;
    const double d2 = dx * dx + dy * dy;
    if (d2 > reach2) return;
    const double gap = std::sqrt(d2) - 2 * radius_;
    if (gap > range) return;
    InsertNearest(out->obstacles, max_obstacles, std::max(gap, 0.0), [&](Obstacle& o) {
      o.kind = ObstacleKind::kRobot;
      o.robot = j;
      o.bearing_rad = WrapAngle(std::atan2(dy, dx) - me.theta);
    });
  };
  // Candidates on the stack (Sense is const and may run concurrently); a
  // crowd too big for it (only SetPose can pile robots up) scans them all.
  std::array<uint32_t, 128> near;
  const size_t count = grid_.Near(me.x, me.y, reach, near);
  if (count <= near.size()) {
    for (size_t k = 0; k < count; ++k) sense_robot(near[k]);
  } else {
    for (size_t j = 0; j < poses_.size(); ++j) sense_robot(j);
  }

  // Tasks: a consumed task shows nothing.
  const double vision2 = config_.vision_range_m * config_.vision_range_m;
  for (size_t t = 0; t < tasks_.size(); ++t) {
    const Task& task = tasks_[t];
    if (task.consumed()) continue;
    const double dx = task.centre.x() - me.x;
    const double dy = task.centre.y() - me.y;
    const double d2 = dx * dx + dy * dy;
    if (d2 > vision2) continue;
    InsertNearest(out->tasks, config_.max_visible_tasks, std::sqrt(d2), [&](VisibleTask& v) {
      v.task = t;
      v.colour.assign(task.colour);  // reuses the slot's buffer
      v.cell = task.cell;
      v.centre = task.centre;
      v.bearing_rad = WrapAngle(std::atan2(dy, dx) - me.theta);
    });
  }
}

Status World::CheckRobot(size_t robot) const {
  if (robot >= poses_.size()) {
    return Error{"no robot " + std::to_string(robot) + " (the world has " + std::to_string(poses_.size()) + ")"};
  }
  return OkStatus();
}

std::optional<size_t> World::FindTask(std::string_view colour) const {
  for (size_t t = 0; t < tasks_.size(); ++t) {
    if (tasks_[t].colour == colour) return t;
  }
  return std::nullopt;
}

Status World::Take(size_t robot, std::string_view colour) {
  if (auto s = CheckRobot(robot); !s.ok()) return s;
  if (stopped_[robot]) return Error{"robot " + std::to_string(robot) + " is stopped"};
  if (carried_[robot] >= 0) {
    return Error{"robot " + std::to_string(robot) + " already carries " +
                 tasks_[static_cast<size_t>(carried_[robot])].colour};
  }
  const auto t = FindTask(colour);
  if (!t) return Error{"no task of colour " + std::string(colour)};
  const Task& task = tasks_[*t];
  if (task.consumed()) return Error{"task " + task.colour + " was already delivered"};
  const Cell here = arena_.CellOf(poses_[robot].x, poses_[robot].y);
  if (!(here == task.cell)) {
    return Error{"robot " + std::to_string(robot) + " is in cell " + ToString(here) + ", not in task " + task.colour +
                 "'s cell " + ToString(task.cell)};
  }
  carried_[robot] = static_cast<int32_t>(*t);
  takes_.push_back(TaskEvent{tick_, robot, *t, task.colour});
  return OkStatus();
}

Status World::Release(size_t robot) {
  if (auto s = CheckRobot(robot); !s.ok()) return s;
  if (carried_[robot] < 0) return Error{"robot " + std::to_string(robot) + " carries nothing"};
  const size_t t = static_cast<size_t>(carried_[robot]);
  Task& task = tasks_[t];
  const Cell here = arena_.CellOf(poses_[robot].x, poses_[robot].y);
  if (!arena_.IsTarget(here)) {
    return Error{"robot " + std::to_string(robot) + " is in cell " + ToString(here) + ", not in the target " +
                 ToString(arena_.target())};
  }
  if (task.consumed()) return Error{"task " + task.colour + " was already delivered"};
  task.delivered_tick = tick_;
  carried_[robot] = -1;
  deliveries_.push_back(TaskEvent{tick_, robot, t, task.colour});
  unacknowledged_[robot] = PendingDelivery{t, tick_};
  return OkStatus();
}

std::optional<PendingDelivery> World::unacknowledged(size_t robot) const {
  assert(robot < poses_.size());
  return unacknowledged_[robot];
}

bool World::AcknowledgeDelivery(size_t robot) {
  assert(robot < poses_.size());
  const bool had = unacknowledged_[robot].has_value();
  unacknowledged_[robot].reset();
  return had;
}

void World::DropCarried(size_t robot) {
  assert(robot < poses_.size());
  carried_[robot] = -1;
}

void World::Stop(size_t robot) {
  assert(robot < poses_.size());
  stopped_[robot] = 1;
}

Status World::StopAt(size_t robot, double x, double y, double tolerance_m) {
  if (auto s = CheckRobot(robot); !s.ok()) return s;
  const Pose p = poses_[robot];
  const double d = std::hypot(p.x - x, p.y - y);
  if (!(d <= tolerance_m)) {
    return Error{"robot is " + std::to_string(d) + " m from the stopping point, more than " + std::to_string(tolerance_m)};
  }
  // Two robots can be within tolerance of one point at once (on either side
  // of it); only one can stand there.
  for (size_t other = 0; other < poses_.size(); ++other) {
    if (other != robot && std::hypot(poses_[other].x - x, poses_[other].y - y) < 2 * radius_) {
      return Error{"robot " + std::to_string(other) + " stands at the stopping point"};
    }
  }
  if (auto s = SetPose(robot, Pose{x, y, p.theta}); !s.ok()) return s;
  Stop(robot);
  return OkStatus();
}

Status World::SetPose(size_t robot, Pose pose) {
  if (auto s = CheckRobot(robot); !s.ok()) return s;
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.theta)) {
    return Error{"pose is not finite"};
  }
  const double hi = arena_.side_m() - radius_;
  if (pose.x < radius_ || pose.x > hi || pose.y < radius_ || pose.y > hi) {
    return Error{"pose (" + std::to_string(pose.x) + ", " + std::to_string(pose.y) +
                 ") puts the robot into a wall"};
  }
  poses_[robot] = Pose{pose.x, pose.y, WrapAngle(pose.theta)};
  Reindex(robot);
  return OkStatus();
}

Pose World::pose(size_t robot) const {
  assert(robot < poses_.size());
  return poses_[robot];
}

std::optional<size_t> World::carried_task(size_t robot) const {
  assert(robot < poses_.size());
  if (carried_[robot] < 0) return std::nullopt;
  return static_cast<size_t>(carried_[robot]);
}

std::optional<std::string> World::carried(size_t robot) const {
  const auto t = carried_task(robot);
  if (!t) return std::nullopt;
  return tasks_[*t].colour;
}

bool World::stopped(size_t robot) const {
  assert(robot < poses_.size());
  return stopped_[robot] != 0;
}

double World::Distance(size_t a, size_t b) const {
  assert(a < poses_.size() && b < poses_.size());
  return std::hypot(poses_[b].x - poses_[a].x, poses_[b].y - poses_[a].y);
}

}  // namespace swarmproof::world
