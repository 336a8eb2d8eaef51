// Robot: one robot's mind as a step function. Each step takes what happened
// since the last (the time, the robot's pose, what its sensors reported, the
// messages peers sent) and returns what to do (messages to send, events to
// log, whether the mission state changed and must be persisted).
//
// The same Robot drives a swarmd process over DDS and a robot of the
// in-process experiment runner, so results from one hold for the other.
//
// Sensing follows the paper's Check: for a sensor reading s, the robot hashes
// h_s = H(s) and, for every action a it can perform, h_a = H(a), and tests
// whether (h_s, h_a) is its working operation i. It never learns anything else
// about the mission: the tree holds hashes only.
//
// Thread-safety: none.
#ifndef SWARMPROOF_ROBOT_ROBOT_H_
#define SWARMPROOF_ROBOT_ROBOT_H_

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "robot/controller.h"
#include "sync/mission_state.h"
#include "sync/sync_engine.h"

namespace swarmproof {

struct RobotConfig {
  RobotId id = 0;
  std::vector<std::string> actions;  // what this robot can do
  SyncConfig sync;
  // With a controller, the robot moves and acts in a world (Sense in,
  // Control out); without, sensor readings complete operations directly.
  std::optional<MissionKind> controller;
  ControllerConfig control;
  uint64_t seed = 0;  // the controller's random walk
};

struct RobotInput {
  uint64_t now_ms = 0;
  Position position;
  std::vector<std::string> sensed;  // sensor readings since the last step
  // Peer messages since the last step, in the order they arrived. Borrowed,
  // not owned: each must outlive the Step that reads it. The in-process bus
  // hands every receiver in range a pointer to one copy (copying a 352-byte
  // variant into 10,000 inboxes was a twentieth of a tick), and swarmd points
  // into the samples it took.
  std::vector<const PeerMessage*> received;
  const Sense* sense = nullptr;  // this tick's senses, for the controller
};

struct RobotOutput {
  SyncOutput sync;                // messages to send, protocol events
  std::vector<uint64_t> performed;  // operations this robot completed itself
  bool state_changed = false;     // persist before sending
  Control control;                // the controller's command (zero without one)
};

class Robot {
 public:
  explicit Robot(RobotConfig config);

  RobotId id() const { return config_.id; }
  const RobotConfig& config() const { return config_; }

  // Starts (or replaces) the mission. With `restored`, resumes from a state
  // loaded from disk. REQUIRES: tree != nullptr; restored, if given, is of tree.
  void SetMission(std::shared_ptr<const MissionTree> tree, std::optional<MissionState> restored = std::nullopt);
  // Moves to the next version of the mission, keeping the first `carried`
  // operations held (an accepted update, mission/announcement.h). Without a
  // mission held, or carrying nothing, it is SetMission(tree). Fails, and
  // keeps the mission it has, if a kept operation is not in the new tree.
  // REQUIRES: tree != nullptr
  Status UpdateMission(std::shared_ptr<const MissionTree> tree, uint64_t carried);
  bool has_mission() const { return state_.has_value(); }
  // REQUIRES: has_mission()
  const MissionState& state() const { return *state_; }
  const SyncCounters& counters() const { return sync_.counters(); }
  // The controller's state; none without a controller.
  std::optional<Controller::State> controller_state() const {
    if (!controller_) return std::nullopt;
    return controller_->state();
  }

  // The paper's Check: does sensing `reading` let this robot perform its
  // working operation, and with which evidence? Does not change the state.
  std::optional<OperationHashes> Check(const std::string& reading) const;

  // Completes the working operation with evidence from Check.
  Status Perform(const OperationHashes& evidence);

  // One step. Without a mission, only drops the received messages.
  void Step(const RobotInput& in, RobotOutput* out);

 private:
  RobotConfig config_;
  SyncEngine sync_;
  std::optional<MissionState> state_;
  // Scratch, not state: a reusable digest context, which Check (const) uses.
  mutable std::optional<TreeHasher> hasher_;
  std::vector<Digest> action_hashes_;  // H(a) for each action, for the mission's hash
  std::optional<Controller> controller_;
};

}  // namespace swarmproof

#endif  // SWARMPROOF_ROBOT_ROBOT_H_
