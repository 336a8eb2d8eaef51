#include "view/replay_clock.h"

#include <algorithm>
#include <cmath>

namespace swarmproof::view {

uint64_t ReplayClock::Position(uint64_t wall_ms) const {
  if (!playing_) return anchor_position_ms_;
  const double gone = static_cast<double>(wall_ms - std::min(wall_ms, anchor_wall_ms_)) * speed_;
  const double at = static_cast<double>(anchor_position_ms_) + gone;
  return at >= static_cast<double>(end_ms_) ? end_ms_ : static_cast<uint64_t>(at);
}

void ReplayClock::Anchor(uint64_t wall_ms) {
  anchor_position_ms_ = Position(wall_ms);
  anchor_wall_ms_ = wall_ms;
}

void ReplayClock::Play(uint64_t wall_ms) {
  Anchor(wall_ms);
  if (anchor_position_ms_ >= end_ms_) anchor_position_ms_ = 0;  // play at the end starts again
  playing_ = true;
}

void ReplayClock::Pause(uint64_t wall_ms) {
  Anchor(wall_ms);
  playing_ = false;
}

void ReplayClock::Seek(uint64_t position_ms, uint64_t wall_ms) {
  Anchor(wall_ms);
  anchor_position_ms_ = std::min(position_ms, end_ms_);
}

void ReplayClock::SetSpeed(double speed, uint64_t wall_ms) {
  if (std::isnan(speed)) return;
  Anchor(wall_ms);
  speed_ = std::clamp(speed, kMinReplaySpeed, kMaxReplaySpeed);
}

}  // namespace swarmproof::view
