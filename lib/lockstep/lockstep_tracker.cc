#include "lockstep/lockstep_tracker.h"

namespace swarmproof {

LockstepTracker::LockstepTracker(size_t robots, uint64_t answer_timeout_ms)
    : timeout_ms_(answer_timeout_ms), answering_(robots, true), answered_(robots, false), heard_ms_(robots, 0) {}

void LockstepTracker::MarkSilent(size_t r) { answering_[r] = false; }

void LockstepTracker::Begin(uint64_t tick, std::span<const size_t> group, uint64_t now_ms) {
  tick_ = tick;
  group_.assign(group.begin(), group.end());
  // Only the group's answers are forgotten: in sequential mode a robot
  // served earlier in the tick keeps its answer, so a repeat of it is stale.
  for (size_t r : group_) answered_[r] = false;
  deadline_ms_ = now_ms + timeout_ms_;
}

LockstepTracker::Taken LockstepTracker::Screen(size_t r, RobotId signed_by, uint64_t command_tick, uint64_t tick) {
  if (signed_by != r + 1) return {Verdict::kForeign, false};
  if (command_tick > tick) return {Verdict::kAhead, false};
  // Even a stale command shows the robot is alive: it answers again, and is
  // waited for from the next tick it is sent.
  const bool came_back = !answering_[r];
  answering_[r] = true;
  return {Verdict::kAnswer, came_back};
}

LockstepTracker::Taken LockstepTracker::Take(size_t r, RobotId signed_by, uint64_t command_tick) {
  Taken t = Screen(r, signed_by, command_tick, tick_);
  if (t.verdict != Verdict::kAnswer) return t;
  // The first answer to the tick counts; whether r is in the group being
  // served does not matter, as the bridge has always done.
  if (command_tick == tick_ && !answered_[r]) {
    answered_[r] = true;
  } else {
    t.verdict = Verdict::kStale;
  }
  return t;
}

bool LockstepTracker::Waiting() const {
  for (size_t r : group_) {
    if (answering_[r] && !answered_[r]) return true;
  }
  return false;
}

std::vector<size_t> LockstepTracker::Expire() {
  std::vector<size_t> missed;
  for (size_t r : group_) {
    if (answering_[r] && !answered_[r]) {
      answering_[r] = false;
      missed.push_back(r);
    }
  }
  return missed;
}

size_t LockstepTracker::answered_count() const {
  size_t n = 0;
  for (bool a : answered_) n += a ? 1 : 0;
  return n;
}

void LockstepTracker::HeardAll(uint64_t now_ms) {
  for (uint64_t& h : heard_ms_) h = now_ms;
}

LockstepTracker::Taken LockstepTracker::TakeHeard(size_t r, RobotId signed_by, uint64_t command_tick, uint64_t tick,
                                                  uint64_t now_ms) {
  const Taken t = Screen(r, signed_by, command_tick, tick);
  if (t.verdict == Verdict::kAnswer) heard_ms_[r] = now_ms;
  return t;
}

std::vector<size_t> LockstepTracker::ExpireSilent(uint64_t now_ms) {
  std::vector<size_t> silent;
  for (size_t r = 0; r < answering_.size(); ++r) {
    // Heard at a later time than now_ms (a caller's clocks disagreeing) is
    // not silence.
    if (answering_[r] && now_ms > heard_ms_[r] && now_ms - heard_ms_[r] > timeout_ms_) {
      answering_[r] = false;
      silent.push_back(r);
    }
  }
  return silent;
}

}  // namespace swarmproof
