// StatusReporter: what swarmd tells observers (`swarmctl status`, `run`, the
// view, the operator's push) in its signed RobotStatus: the mission held and
// the robot's progress, the times of the proofs it accepted and sent (for AC
// and AC_sent at F_t on the bridge's clock), its latest exchanges, and the
// last announcement it refused and why.
//
// Owns: the RobotStatus topic and writer; the history a status carries and
// when the last one went out.
// May touch: nothing else. The daemon notes each step's output and hands it
// the robot and the shell's own figures when it publishes.
#ifndef SWARMPROOF_DAEMON_SWARMD_STATUS_REPORTER_H_
#define SWARMPROOF_DAEMON_SWARMD_STATUS_REPORTER_H_

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "platform/dds/codec.h"
#include "platform/dds/entities.h"
#include "robot/robot.h"
#include "trust/seal.h"
#include "util/rate_limit.h"

namespace swarmproof {

class StatusReporter {
 public:
  // When a status is due: every `every_ms` of wall time, and also every
  // `every_sim_ms` of the bridge's time (0: never), so that a view's
  // trajectories do not depend on how fast a lockstep run goes.
  struct Config {
    uint64_t every_ms = 500;
    uint64_t every_sim_ms = 0;
  };
  // What the shell adds to the robot's own state.
  struct Shell {
    Position position;
    double theta = 0;
    uint64_t mission_version = 0;
    uint64_t seal_bytes_sent = 0;  // what the seals added to the core's wire bytes
    uint64_t samples_refused = 0;
    uint64_t sim_ms = 0;  // the bridge's time; 0 while the robot runs on its own clock
  };

  // REQUIRES: `participant` outlives the reporter.
  static Result<StatusReporter> Open(const dds::Participant& participant, Config config);

  // Notes what step `out` of `robot` did at robot time `now_ms`: operations
  // finished, proofs accepted and sent, exchanges judged, suspensions.
  // REQUIRES: robot.has_mission().
  void NoteStep(const Robot& robot, const RobotOutput& out, uint64_t now_ms);
  // Notes an announcement or head refused. True when a status should go at
  // once (the operator's push waits for it): at most one per 100 ms of wall
  // time, so that a flood of refused forgeries costs few signatures; the
  // periodic status carries the last refusal anyway.
  bool NoteRefusal(uint64_t version, const Digest& root, const std::string& why, uint64_t wall_ms);
  // A peer the shell stopped asking (a chunk forger), counted as the sync
  // engine's suspensions are.
  void NoteSuspension() { ++suspensions_; }

  // Whether the period has passed on the wall clock, or (when `sim_ms` is
  // given) on the bridge's.
  bool Due(uint64_t wall_ms, std::optional<uint64_t> sim_ms = std::nullopt) const;
  void Publish(const Robot& robot, const Shell& shell, RobotId id, Sealer& sealer, uint64_t wall_ms);

 private:
  explicit StatusReporter(Config config) : config_(config) {}
  void NoteExchange(const SyncEvent& e, uint64_t now_ms);

  Config config_;
  uint64_t last_ms_ = 0;
  uint64_t last_sim_ms_ = 0;
  uint64_t finished_ms_ = 0;
  std::vector<uint64_t> accepted_at_ms_;  // robot time of each proof accepted, the first kMaxAcceptedTimes
  std::vector<uint64_t> sent_at_ms_;      // robot time of each proof sent, the first kMaxAcceptedTimes
  std::vector<uint32_t> sent_bytes_;      // and its proof bytes
  uint64_t sent_recorded_ = 0;            // proofs sent that the two above have seen
  uint64_t suspensions_ = 0;
  uint64_t exchanges_total_ = 0;
  std::deque<dds::StatusReport::Exchange> exchanges_;  // the latest kMaxStatusExchanges
  uint64_t refused_version_ = 0;
  Digest refused_root_;
  std::string refused_reason_;
  RateLimiter refusal_now_{1, 100};
  // Declared last: the endpoints go before the state they serve.
  std::optional<dds::Topic<swarmproof_wire_RobotStatus>> topic_;
  std::optional<dds::Writer<swarmproof_wire_RobotStatus>> writer_;
};

}  // namespace swarmproof

#endif  // SWARMPROOF_DAEMON_SWARMD_STATUS_REPORTER_H_
