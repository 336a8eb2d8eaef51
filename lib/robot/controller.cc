#include "robot/controller.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "robot/robot.h"

namespace swarmproof {
namespace {

double Wrap(double a) { return world::WrapAngle(a); }

}  // namespace

Controller::Controller(MissionKind kind, ControllerConfig config, uint64_t seed)
    : kind_(kind), config_(std::move(config)), rng_(seed) {}

std::string Controller::CellReading(const world::Cell& c) const {
  return FormatCellReading(config_.cell_reading, c.x, c.y);
}

bool Controller::Blocked(const world::Perception& p, double* turn_sign) {
  for (const world::Obstacle& o : p.obstacles) {
    if (std::abs(o.bearing_rad) < config_.avoid_cone_rad) {
      // Turn away from the first obstacle met, and keep turning that way
      // until the way is clear: re-deciding every tick between obstacles on
      // both sides makes a robot dither on the spot for ever.
      if (avoid_sign_ == 0) avoid_sign_ = o.bearing_rad >= 0 ? -1.0 : 1.0;
      *turn_sign = avoid_sign_;
      return true;
    }
  }
  avoid_sign_ = 0;
  return false;
}

Control Controller::RandomTwist() {
  Control c;
  const double u_forward = config_.twist_forward_uniform ? rng_.UniformDouble() : 1.0;
  const double u_turn = rng_.UniformDouble();
  c.motion = {config_.cruise_mps * u_forward, config_.twist_omega_radps * (u_turn - 0.5)};
  return c;
}

bool Controller::BackOff(uint64_t now_ms, const world::Perception& p, Control* c) {
  if (back_off_since_ms_ == UINT64_MAX) {
    if (p.obstacles.empty()) return false;
    back_off_since_ms_ = now_ms;
  } else {
    const double span = static_cast<double>(config_.back_off_max_ms - config_.back_off_min_ms);
    const double length = static_cast<double>(config_.back_off_min_ms) + rng_.UniformDouble() * span;
    if (static_cast<double>(now_ms - back_off_since_ms_) > length) {
      back_off_since_ms_ = UINT64_MAX;
      return false;
    }
  }
  if (p.obstacles.empty()) {
    c->motion = {0, config_.turn_radps};
  } else {
    const double bearing = p.obstacles[0].bearing_rad;  // the nearest
    if (std::abs(bearing) < config_.back_off_cone_rad) {
      c->motion = {-config_.cruise_mps, 0};
    } else {
      c->motion = {0, bearing < 0 ? -config_.turn_radps : config_.turn_radps};
    }
  }
  return true;
}

Control Controller::Wander(uint64_t now_ms, const world::Perception& p) {
  Control c;
  if (config_.avoid == AvoidModel::kBackOff) {
    if (BackOff(now_ms, p, &c)) return c;
  } else if (TurnAway(now_ms, p, &c)) {
    return c;
  }
  if (config_.wander == WanderModel::kRandomTwist) return RandomTwist();
  if (now_ms >= phase_end_ms_) {
    turning_ = !turning_ && phase_end_ms_ != 0;
    if (turning_) {
      const double angle = rng_.UniformReal(-std::numbers::pi, std::numbers::pi);
      turn_sign_ = angle >= 0 ? 1.0 : -1.0;
      phase_end_ms_ = now_ms + static_cast<uint64_t>(std::abs(angle) / config_.turn_radps * 1000.0);
    } else {
      const double span = static_cast<double>(config_.run_max_ms - config_.run_min_ms);
      phase_end_ms_ = now_ms + config_.run_min_ms + static_cast<uint64_t>(rng_.UniformDouble() * span);
    }
  }
  c.motion = turning_ ? world::MotionCommand{0, turn_sign_ * config_.turn_radps}
                      : world::MotionCommand{config_.cruise_mps, 0};
  return c;
}

bool Controller::TurnAway(uint64_t now_ms, const world::Perception& p, Control* c) {
  if (now_ms < escape_until_ms_) {
    // Backing out of a pocket (walls and robots all round), turning a little.
    c->motion = {-0.5 * config_.cruise_mps, escape_turn_};
    return true;
  }
  double away = 1;
  if (Blocked(p, &away)) {
    if (blocked_since_ms_ == UINT64_MAX) blocked_since_ms_ = now_ms;
    if (now_ms - blocked_since_ms_ >= config_.stuck_ms) {
      escape_until_ms_ = now_ms + config_.escape_ms;
      escape_turn_ = rng_.UniformReal(-1.0, 1.0);
      blocked_since_ms_ = UINT64_MAX;
      avoid_sign_ = 0;
    }
    c->motion = {0, away * config_.turn_radps};
    turning_ = false;  // once clear, a fresh straight run
    phase_end_ms_ = 0;
    return true;
  }
  blocked_since_ms_ = UINT64_MAX;
  return false;
}

Control Controller::SteerTo(const world::Perception& p, const Eigen::Vector2d& goal) {
  Control c;
  const Eigen::Vector2d here(p.pose.x, p.pose.y);
  const Eigen::Vector2d d = goal - here;
  const double dist = d.norm();
  if (dist <= config_.arrive_m) return c;  // arrived: stand still
  double away = 1;
  if (Blocked(p, &away)) {
    // Sidestep: turn away while creeping forward, so two robots heading for
    // each other do not deadlock.
    c.motion = {0.3 * config_.approach_mps, away * config_.turn_radps};
    return c;
  }
  const double error = Wrap(std::atan2(d.y(), d.x()) - p.pose.theta);
  const double speed = std::abs(error) > 1.0 ? 0.0 : std::min(config_.approach_mps, 2.0 * dist);
  c.motion = {speed, std::clamp(config_.heading_gain * error, -config_.turn_radps, config_.turn_radps)};
  return c;
}

void Controller::Abandon(Control* c, const Sense& s) {
  if (s.carrying) c->action = WorldAction::kDrop;
  evidence_.reset();
  state_ = State::kWander;
}

Control Controller::Step(uint64_t now_ms, const Sense& sense, const Robot& robot) {
  if (!robot.has_mission()) return Wander(now_ms, sense.perception);
  const uint64_t index = robot.state().index();
  const Digest root = robot.state().tree().root();
  if (index != checked_index_ || !(root == checked_root_)) {
    checked_index_ = index;
    checked_root_ = root;
    checked_.clear();
  }
  if (kind_ == MissionKind::kMaze) return MazeStep(now_ms, sense, robot);
  Control c = ForagingStep(now_ms, sense, robot);
  c.acknowledge = sense.delivered.has_value();
  return c;
}

std::optional<OperationHashes> Controller::Delivered(const Sense& sense, const Robot& robot) const {
  // In Releasing, ForagingStep completes it with the evidence it kept, on
  // the tick it sees empty hands, exactly as without the world's word.
  if (kind_ == MissionKind::kMaze || !sense.delivered || !robot.has_mission() || state_ == State::kReleasing) {
    return std::nullopt;
  }
  // Otherwise this controller did not see the release (a restarted
  // process). The delivered colour is evidence like any reading: if it is
  // the working operation's, the robot performed it; if not (already in the
  // state, or never this robot's to do), there is nothing to record.
  return robot.Check(*sense.delivered);
}

Control Controller::ForagingStep(uint64_t now_ms, const Sense& s, const Robot& robot) {
  const world::Perception& p = s.perception;
  const uint64_t index = robot.state().index();
  Control c;
  if (state_ != State::kWander && (robot.state().done() || index != attempt_index_)) {
    // Someone proved the operation done meanwhile.
    c = Wander(now_ms, p);
    Abandon(&c, s);
    return c;
  }
  switch (state_) {
    case State::kWander: {
      if (s.carrying) {  // left over from an abandoned attempt
        c = Wander(now_ms, p);
        c.action = WorldAction::kDrop;
        return c;
      }
      for (const world::VisibleTask& t : p.tasks) {
        if (std::find(checked_.begin(), checked_.end(), t.colour) != checked_.end()) continue;
        checked_.push_back(t.colour);
        if (auto e = robot.Check(t.colour)) {
          evidence_ = *e;
          attempt_index_ = index;
          colour_ = t.colour;
          goal_ = t.centre;
          state_ = State::kGoToTask;
          return SteerTo(p, goal_);
        }
      }
      return Wander(now_ms, p);
    }
    case State::kGoToTask: {
      const bool in_cell = p.cell.x == static_cast<int>(std::floor(goal_.x() / s.cell_size_m)) &&
                           p.cell.y == static_cast<int>(std::floor(goal_.y() / s.cell_size_m));
      if (s.carrying == colour_) {
        state_ = State::kCarry;
        goal_ = s.target_centre;
        return SteerTo(p, goal_);
      }
      c = SteerTo(p, goal_);
      if (in_cell && (Eigen::Vector2d(p.pose.x, p.pose.y) - goal_).norm() < 0.5 * s.cell_size_m - 0.05) {
        c.action = WorldAction::kTake;
        c.colour = colour_;
      }
      return c;
    }
    case State::kCarry: {
      if (!s.carrying) {  // the colour was lost (dropped elsewhere): give up
        state_ = State::kWander;
        evidence_.reset();
        return Wander(now_ms, p);
      }
      c = SteerTo(p, goal_);
      if (p.in_target) {
        c.action = WorldAction::kRelease;
        state_ = State::kReleasing;
      }
      return c;
    }
    case State::kReleasing: {
      if (!s.carrying) {
        // Delivered: the operation is done by this robot.
        const std::optional<OperationHashes> done = std::move(evidence_);
        evidence_.reset();
        state_ = State::kWander;
        c = Wander(now_ms, p);
        c.completed = done;
        return c;
      }
      // Release refused (the task was consumed by another robot): try again
      // while in the target, else carry on toward it.
      c = SteerTo(p, goal_);
      if (p.in_target) c.action = WorldAction::kRelease;
      return c;
    }
    default:
      state_ = State::kWander;
      return Wander(now_ms, p);
  }
}

Control Controller::MazeStep(uint64_t now_ms, const Sense& s, const Robot& robot) {
  const world::Perception& p = s.perception;
  Control c;
  if (state_ == State::kStopped) return c;  // for good
  const uint64_t index = robot.state().index();
  if (state_ == State::kGoToCentre) {
    if (robot.state().done() || index != attempt_index_) {
      c = Wander(now_ms, p);
      Abandon(&c, s);
      return c;
    }
    if (s.stopped) {
      c.completed = std::move(evidence_);
      evidence_.reset();
      state_ = State::kStopped;
      return c;
    }
    c = SteerTo(p, goal_);
    if ((Eigen::Vector2d(p.pose.x, p.pose.y) - goal_).norm() <= config_.arrive_m) {
      c.motion = {0, 0};
      c.action = WorldAction::kStop;
      c.point = goal_;
    }
    return c;
  }
  if (!robot.state().done()) {
    const std::string reading = CellReading(p.cell);
    if (std::find(checked_.begin(), checked_.end(), reading) == checked_.end()) {
      checked_.push_back(reading);
      if (auto e = robot.Check(reading)) {
        evidence_ = *e;
        attempt_index_ = index;
        goal_ = Eigen::Vector2d((p.cell.x + 0.5) * s.cell_size_m, (p.cell.y + 0.5) * s.cell_size_m);
        state_ = State::kGoToCentre;
        return SteerTo(p, goal_);
      }
    }
  }
  return Wander(now_ms, p);
}

Status ValidateControllerConfig(const ControllerConfig& c) {
  auto ok = [](double v) { return v >= 0 && std::isfinite(v); };
  if (!ok(c.cruise_mps) || !ok(c.approach_mps)) return Error{"speeds must be finite and >= 0"};
  if (!(c.turn_radps > 0) || !std::isfinite(c.turn_radps)) return Error{"turn rate must be positive and finite"};
  if (!ok(c.twist_omega_radps)) return Error{"random-twist turn rate must be finite and >= 0"};
  if (!ok(c.avoid_cone_rad) || !ok(c.back_off_cone_rad)) return Error{"avoidance cones must be finite and >= 0"};
  if (!ok(c.arrive_m) || !ok(c.heading_gain)) return Error{"arrive distance and heading gain must be finite and >= 0"};
  if (c.run_min_ms > c.run_max_ms) return Error{"run length: min above max"};
  if (c.back_off_min_ms > c.back_off_max_ms) return Error{"back-off length: min above max"};
  return OkStatus();
}

Status CheckSwarmCanComplete(const Mission& mission, uint64_t robots) {
  if (robots == 0) return Error{"a swarm needs at least one robot"};
  if (mission.kind == MissionKind::kMaze && robots < mission.operations.size()) {
    return Error{"a maze of " + std::to_string(mission.operations.size()) + " walls needs at least " +
                 std::to_string(mission.operations.size()) + " robots (each robot stops at the one wall it builds); " +
                 "got " + std::to_string(robots)};
  }
  return OkStatus();
}

}  // namespace swarmproof
