// Controllers: the robot's brain for the paper's two missions (S4, Fig. S2),
// as finite state machines stepped once per tick. A controller reads what the
// robot senses, asks the Robot's Check whether a reading is its working
// operation, and answers with a wheel command and at most one action on the
// world (take a colour, release it, drop it, stop for good). It names an
// operation completed (Control::completed, which Robot::Step performs) only
// once the world has shown the action done: the colour left the robot's
// hands at the target, or the robot stands stopped at the cell centre. It
// reads the robot, never changes it.
//
//   foraging  Wander -> (a visible task passes Check) -> GoToTask -> Take ->
//             Carry to the target cell -> Release -> completed, i + 1 -> Wander
//   maze      Wander -> (the current cell passes Check) -> GoToCentre -> Stop
//             -> completed -> Stopped, for good
// A foraging robot acknowledges every delivery the world tells it of
// (Sense::delivered) once the operation is in its state: in Releasing it
// completes it with the evidence it kept, as above; a controller that never
// saw the release (its process died after sending it and came back with a
// fresh controller) checks the delivered colour (Delivered) and the robot
// performs it, before the step, if it is the working operation; if the
// state already holds it, the controller only acknowledges.
// In any state but Stopped, a proof received meanwhile that the working
// operation is done (Robot's index moves on) abandons the attempt (the
// paper's Handle and Stop rules): the robot drops what it carries and wanders.
//
// Wander is a random walk with obstacle avoidance, parameters in
// ControllerConfig: straight runs at cruise speed of uniformly random
// length, each followed by a turn on the spot by a uniformly random angle;
// an obstacle within O_range ahead (|bearing| < avoid_cone) makes the robot
// turn away from it on the spot until the way ahead is clear; a robot blocked
// for stuck_ms (a pocket between walls and stopped robots, where every heading
// is blocked) backs out for escape_ms. This is the
// behaviour ARGoS's foot-bot/e-puck diffusion examples use, kept simple so
// that coverage of the 2.5 m arena, not cleverness, sets finishing times.
//
// Deterministic: all randomness comes from the controller's own seeded Rng.
#ifndef SWARMPROOF_ROBOT_CONTROLLER_H_
#define SWARMPROOF_ROBOT_CONTROLLER_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "crypto/digest.h"
#include "mission/mission.h"
#include "world/kinematics.h"
#include "util/rng.h"
#include "util/result.h"
#include "world/world.h"

namespace swarmproof {

class Robot;

// What the robot senses in one tick: the world's Perception plus the state of
// its own hands, which the world (or the bridge) reports back.
struct Sense {
  world::Perception perception;
  std::optional<std::string> carrying;  // the colour held, if any
  // A colour this robot delivered that it has not acknowledged yet
  // (world::World::unacknowledged): the world repeats it in every Sense
  // until a Control acknowledges it.
  std::optional<std::string> delivered;
  bool stopped = false;
  Eigen::Vector2d target_centre{1.25, 1.25};  // centre of the target cell
  double cell_size_m = 0.5;
};

enum class WorldAction : uint8_t { kNone = 0, kTake = 1, kRelease = 2, kDrop = 3, kStop = 4 };

struct Control {
  world::MotionCommand motion;
  WorldAction action = WorldAction::kNone;
  std::string colour;  // for kTake
  Eigen::Vector2d point = Eigen::Vector2d::Zero();  // for kStop: where (a cell centre)
  // The Sense's delivery is recorded in the robot's state: the world may
  // forget it. The host must persist the state before this leaves the robot.
  bool acknowledge = false;
  // The working operation the world showed done this step, with its
  // evidence: Robot::Step performs it.
  std::optional<OperationHashes> completed;
};

// How Wander moves. kRunAndTurn: ours, straight runs and turns on the spot
// (above). kRandomTwist: the authors' published code's random walk, a fresh
// command every step: forward cruise_mps x U (or cruise_mps, when
// twist_forward_uniform is off), turning twist_omega_radps x (U - 0.5), U
// uniform in [0, 1) drawn each time.
enum class WanderModel : uint8_t { kRunAndTurn, kRandomTwist };
// How Wander avoids obstacles. kTurnAway: ours (above). kBackOff: the
// authors' published code's AVOID state: any obstacle sensed, at any bearing,
// starts a back-off that ends at the first step at which the time spent in it
// exceeds a duration drawn afresh, uniformly in [back_off_min_ms,
// back_off_max_ms], at every step; meanwhile, with an obstacle sensed, the
// robot reverses at cruise_mps when the nearest is within back_off_cone_rad
// of its heading and otherwise turns towards it at turn_radps; with none
// sensed it turns on the spot at turn_radps.
enum class AvoidModel : uint8_t { kTurnAway, kBackOff };

struct ControllerConfig {
  double cruise_mps = 0.15;         // the e-puck's top speed
  double approach_mps = 0.10;       // when steering to a point
  double turn_radps = 3.0;          // turning on the spot
  uint64_t run_min_ms = 2000;       // straight runs last U[min, max]
  uint64_t run_max_ms = 8000;
  double avoid_cone_rad = 0.9;      // obstacles within this of the heading (about 50 degrees) block the way
  uint64_t stuck_ms = 3000;         // blocked this long (a pocket of walls and robots): back out
  uint64_t escape_ms = 1500;        // for this long, in reverse with a slight random turn
  double arrive_m = 0.04;           // a point counts as reached within this
  double heading_gain = 3.0;        // omega = gain * heading error, when steering
  std::string cell_reading = "({x},{y})";  // maze: how a cell is read, as the mission encodes it
  WanderModel wander = WanderModel::kRunAndTurn;
  bool twist_forward_uniform = true;    // kRandomTwist: forward speed cruise_mps x U
  double twist_omega_radps = 0.30;      // kRandomTwist: turning this x (U - 0.5)
  AvoidModel avoid = AvoidModel::kTurnAway;
  uint64_t back_off_min_ms = 1000;      // kBackOff: its length, drawn at every step
  uint64_t back_off_max_ms = 2500;
  double back_off_cone_rad = 0.5;       // kBackOff: reverse when the obstacle is this close to ahead
};

// Checks the bounds the controller relies on (finite, non-negative speeds
// and rates, min <= max durations), with a one-line reason.
Status ValidateControllerConfig(const ControllerConfig& config);

class Controller {
 public:
  enum class State { kWander, kGoToTask, kCarry, kReleasing, kGoToCentre, kStopped };

  Controller(MissionKind kind, ControllerConfig config, uint64_t seed);

  // A delivery the world tells of (Sense::delivered) that this controller
  // did not see released: the working operation's evidence when it is the
  // one delivered, for the robot to perform before the step. None in the
  // maze, while releasing (the step completes it), and otherwise.
  std::optional<OperationHashes> Delivered(const Sense& sense, const Robot& robot) const;
  Control Step(uint64_t now_ms, const Sense& sense, const Robot& robot);
  State state() const { return state_; }

 private:
  Control Wander(uint64_t now_ms, const world::Perception& p);
  Control RandomTwist();
  // kBackOff: true, with the command in *c, while backing off.
  bool BackOff(uint64_t now_ms, const world::Perception& p, Control* c);
  // kTurnAway: true, with the command in *c, while escaping or turning away.
  bool TurnAway(uint64_t now_ms, const world::Perception& p, Control* c);
  Control SteerTo(const world::Perception& p, const Eigen::Vector2d& goal);
  bool Blocked(const world::Perception& p, double* turn_sign);
  void Abandon(Control* c, const Sense& s);
  std::string CellReading(const world::Cell& c) const;
  Control ForagingStep(uint64_t now_ms, const Sense& s, const Robot& robot);
  Control MazeStep(uint64_t now_ms, const Sense& s, const Robot& robot);

  MissionKind kind_;
  ControllerConfig config_;
  world::Rng rng_;
  State state_ = State::kWander;
  // Wander's plan: a straight run or a turn on the spot, until phase_end_ms_
  // (0: no plan yet).
  bool turning_ = false;
  uint64_t phase_end_ms_ = 0;
  double turn_sign_ = 1;
  double avoid_sign_ = 0;  // the way an avoidance turn goes, 0 when not avoiding
  uint64_t blocked_since_ms_ = UINT64_MAX;
  uint64_t escape_until_ms_ = 0;
  double escape_turn_ = 0;
  uint64_t back_off_since_ms_ = UINT64_MAX;  // kBackOff: when the back-off began (none: UINT64_MAX)
  // The attempt in progress.
  std::optional<OperationHashes> evidence_;
  uint64_t attempt_index_ = 0;
  std::string colour_;
  Eigen::Vector2d goal_ = Eigen::Vector2d::Zero();
  // Readings already checked against the current working index, so Check
  // (two hashes per action) runs once per reading and operation.
  uint64_t checked_index_ = UINT64_MAX;
  // The mission the readings were checked against: a mission update may
  // leave the index where it was and change what operation it is.
  Digest checked_root_;
  std::vector<std::string> checked_;
};

// Whether a swarm of `robots` running these controllers can complete
// `mission` at all. A maze robot stops for good at the one wall it builds
// (the paper's FSM), so a maze of w walls needs at least w robots: with fewer
// it can never finish, and the commands that run swarms refuse it up front
// with this reason rather than run to their time cap.
Status CheckSwarmCanComplete(const Mission& mission, uint64_t robots);

}  // namespace swarmproof

#endif  // SWARMPROOF_ROBOT_CONTROLLER_H_
