// LockstepTracker: the sim-bridge's bookkeeping of which robots answer and
// which of their MotionCommands count, kept out of the bridge's DDS loop so
// that every decision can be tested with made-up times. Time (ms, any epoch
// that does not go back) is an input; it holds no commands, only verdicts.
//
// Robot r (from 0) is robot id r + 1, as in the world and on the wire.
//
// Lockstep (sim-bridge/bridge.h, "Lockstep protocol"): Begin(t, group) opens
// tick t for the robots in `group` (all robots, or one in sequential mode),
// forgetting their answers; each command the bridge takes from robot r's
// partition is given to Take, which says what it is:
//   kForeign  signed with another robot's id: refused
//   kAhead    for a tick above t: ignored
//   kAnswer   for tick t, and the first such from r since r's tick opened: used
//   kStale    anything else (an earlier tick, a repeat): ignored
// Any command that is not foreign or ahead brings a robot that was not
// answering back (came_back), and it is waited for from then on. The tick is
// done when no answering robot of the group is left without an answer
// (Waiting() false) or at the deadline, answer_timeout_ms after Begin:
// Expire() then marks the answering robots of the group that did not answer
// as not answering, so that a dead robot cannot stall the swarm.
//
// Real time (--speed, --tracker): there are no rounds. TakeHeard screens a
// command like Take, against the world's tick (kForeign, kAhead, else
// kAnswer: which command's motion is used is the bridge's business), and
// counts the robot as heard; ExpireSilent() marks the answering robots not
// heard for more than answer_timeout_ms as not answering.
//
// Invariants: a robot's verdicts and its answering flag change only through
// these calls; between Begin and the next Begin at most one kAnswer per robot
// of the group; a robot stops answering only by Expire, ExpireSilent or
// MarkSilent, each time once.
//
// Thread-safety: none.
#ifndef SWARMPROOF_LOCKSTEP_LOCKSTEP_TRACKER_H_
#define SWARMPROOF_LOCKSTEP_LOCKSTEP_TRACKER_H_

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "sync/messages.h"

namespace swarmproof {

class LockstepTracker {
 public:
  enum class Verdict { kAnswer, kStale, kAhead, kForeign };
  struct Taken {
    Verdict verdict = Verdict::kStale;
    bool came_back = false;  // the robot was not answering, and is again
  };

  // Every robot starts answering, heard at time 0.
  // REQUIRES: answer_timeout_ms >= 1
  LockstepTracker(size_t robots, uint64_t answer_timeout_ms);

  size_t robots() const { return answering_.size(); }

  // Start-up: robot r is not answering (its endpoints never matched).
  // REQUIRES: r < robots()
  void MarkSilent(size_t r);

  // ---- Lockstep

  // Opens tick `tick` for `group` at time `now_ms`.
  // REQUIRES: every index in group < robots()
  void Begin(uint64_t tick, std::span<const size_t> group, uint64_t now_ms);
  // A command from robot r's partition, signed `signed_by`, for `command_tick`.
  // REQUIRES: r < robots()
  Taken Take(size_t r, RobotId signed_by, uint64_t command_tick);
  // Whether an answering robot of the group has not answered yet.
  bool Waiting() const;
  bool PastDeadline(uint64_t now_ms) const { return now_ms >= deadline_ms_; }
  uint64_t deadline_ms() const { return deadline_ms_; }
  // At the deadline: the robots of the group still waited for, now no longer
  // answering, in robot order.
  std::vector<size_t> Expire();

  // Whether robot r's answer to its current tick has come.
  bool answered(size_t r) const { return answered_[r]; }
  // Robots (of every group) with an answer to the tick being served.
  size_t answered_count() const;
  bool answering(size_t r) const { return answering_[r]; }

  // ---- Real time

  // Every robot counts as heard at `now_ms` (the clock starts).
  void HeardAll(uint64_t now_ms);
  // A command from robot r's partition while the world is at `tick`.
  Taken TakeHeard(size_t r, RobotId signed_by, uint64_t command_tick, uint64_t tick, uint64_t now_ms);
  // The answering robots not heard for more than answer_timeout_ms, now no
  // longer answering, in robot order.
  std::vector<size_t> ExpireSilent(uint64_t now_ms);

 private:
  // Foreign, ahead, or usable (kAnswer, for the caller to refine); a usable
  // command brings the robot back.
  Taken Screen(size_t r, RobotId signed_by, uint64_t command_tick, uint64_t tick);

  uint64_t timeout_ms_;
  std::vector<bool> answering_;
  std::vector<bool> answered_;      // lockstep: answered the tick its group is at
  std::vector<uint64_t> heard_ms_;  // real time: when last heard
  uint64_t tick_ = 0;
  std::vector<size_t> group_;
  uint64_t deadline_ms_ = 0;
};

}  // namespace swarmproof

#endif  // SWARMPROOF_LOCKSTEP_LOCKSTEP_TRACKER_H_
