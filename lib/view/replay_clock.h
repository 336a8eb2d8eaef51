// ReplayClock: where a replay is in its record's swarm time, given play,
// pause, speed and seek, with the wall time as an input (never read).
#ifndef SWARMPROOF_VIEW_REPLAY_CLOCK_H_
#define SWARMPROOF_VIEW_REPLAY_CLOCK_H_

#include <cstdint>

namespace swarmproof::view {

inline constexpr double kMinReplaySpeed = 0.1;
inline constexpr double kMaxReplaySpeed = 64;

class ReplayClock {
 public:
  // A replay of [0, end_ms], paused at 0.
  explicit ReplayClock(uint64_t end_ms) : end_ms_(end_ms) {}

  // The position at wall time `wall_ms` (never past the end; a replay that
  // reaches the end pauses there). REQUIRES: wall_ms not below earlier calls'.
  uint64_t Position(uint64_t wall_ms) const;
  void Play(uint64_t wall_ms);
  void Pause(uint64_t wall_ms);
  // Clamped to [0, end_ms].
  void Seek(uint64_t position_ms, uint64_t wall_ms);
  // Clamped to [kMinReplaySpeed, kMaxReplaySpeed]; NaN is refused (kept as it was).
  void SetSpeed(double speed, uint64_t wall_ms);

  bool playing(uint64_t wall_ms) const { return playing_ && Position(wall_ms) < end_ms_; }
  double speed() const { return speed_; }
  uint64_t end_ms() const { return end_ms_; }

 private:
  void Anchor(uint64_t wall_ms);

  uint64_t end_ms_;
  bool playing_ = false;
  double speed_ = 1;
  uint64_t anchor_position_ms_ = 0;
  uint64_t anchor_wall_ms_ = 0;
};

}  // namespace swarmproof::view

#endif  // SWARMPROOF_VIEW_REPLAY_CLOCK_H_
