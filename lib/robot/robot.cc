#include "robot/robot.h"

namespace swarmproof {

Robot::Robot(RobotConfig config) : config_(std::move(config)), sync_(config_.id, config_.sync) {
  if (config_.controller) controller_.emplace(*config_.controller, config_.control, config_.seed);
}

void Robot::SetMission(std::shared_ptr<const MissionTree> tree, std::optional<MissionState> restored) {
  state_.reset();
  state_.emplace(restored ? std::move(*restored) : MissionState(tree));
  hasher_.emplace(tree->scheme(), tree->algorithm());
  action_hashes_.clear();
  for (const std::string& a : config_.actions) action_hashes_.push_back(hasher_->hasher().Hash(a));
  sync_.Reset();
}

Status Robot::UpdateMission(std::shared_ptr<const MissionTree> tree, uint64_t carried) {
  if (!state_ || carried == 0) {
    SetMission(std::move(tree));
    return OkStatus();
  }
  auto next = MissionState::Carry(tree, *state_, carried);
  if (!next.ok()) return next.failure();
  SetMission(std::move(tree), std::move(next).value());
  return OkStatus();
}

std::optional<OperationHashes> Robot::Check(const std::string& reading) const {
  if (!state_ || state_->done()) return std::nullopt;
  OperationHashes e;
  e.h_s = hasher_->hasher().Hash(reading);
  for (const Digest& h_a : action_hashes_) {
    e.h_a = h_a;
    if (state_->tree().Matches(*hasher_, state_->index(), e)) return e;
  }
  return std::nullopt;
}

Status Robot::Perform(const OperationHashes& evidence) {
  if (!state_) return Error{"no mission"};
  return state_->Complete(*hasher_, evidence, Origin::kPerformed, config_.id);
}

void Robot::Step(const RobotInput& in, RobotOutput* out) {
  if (!state_) {
    // Without a mission a robot still moves (and wanders), but proves nothing.
    if (controller_ && in.sense != nullptr) out->control = controller_->Step(in.now_ms, *in.sense, *this);
    return;
  }
  const uint64_t before = state_->index();
  for (const PeerMessage* m : in.received) sync_.Receive(*m, in.now_ms, in.position, *state_, *hasher_, &out->sync);
  for (const std::string& reading : in.sensed) {
    if (auto evidence = Check(reading)) {
      const uint64_t k = state_->index();
      if (Perform(*evidence).ok()) out->performed.push_back(k);
    }
  }
  if (controller_ && in.sense != nullptr) {
    const uint64_t k = state_->index();
    const uint64_t performed = state_->performed();
    // A delivery the controller did not see released is recorded first: the
    // step then sees the operation done.
    if (auto delivered = controller_->Delivered(*in.sense, *this)) (void)Perform(*delivered);
    out->control = controller_->Step(in.now_ms, *in.sense, *this);
    if (out->control.completed) (void)Perform(*out->control.completed);
    if (state_->performed() != performed) out->performed.push_back(k);
  }
  sync_.Tick(in.now_ms, in.position, *state_, &out->sync);
  out->state_changed = out->state_changed || state_->index() != before;
}

}  // namespace swarmproof
