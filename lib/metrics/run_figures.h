// The figures of one run, by the paper's accounting: F_t, AC (at F_t and at
// the end), AC_ul, AC_sent, I_e and the robots' totals. Both runners report
// them from here, so that a figure of the DDS swarm (`swarmctl run`) and the
// same figure of the in-process runner (lib/sim) are one computation:
//
// - `swarmctl run` takes each robot's figures from its last RobotStatus,
//   F_t from the finishing times the robots report (FinishFromReports), and
//   what was accepted and sent by F_t from the times each robot reports
//   (accepted_by_finish.h): the bridge's clock, exact.
// - the in-process runner takes each robot's figures from its counters, F_t
//   from the step in which an honest robot performed the last operation,
//   and what was accepted and sent by F_t from the counters summed in that
//   step (RunTotals of the robots' figures then).
//
// Robots not counted (the in-process runner's tampered and idle robots) add
// their bytes on the wire to the run's, and nothing else: every other figure
// is the counted robots'.
#ifndef SWARMPROOF_METRICS_RUN_FIGURES_H_
#define SWARMPROOF_METRICS_RUN_FIGURES_H_

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "metrics/communication.h"
#include "metrics/equitability.h"

namespace swarmproof {

// One robot's part in a run, as it counts it; also the sum over a run's
// robots (RunTotals).
struct RobotFigures {
  bool counted = true;  // false: left out of every figure but the bytes on the wire
  uint64_t operations_performed = 0;
  uint64_t proofs_sent = 0;
  uint64_t proofs_accepted = 0;
  uint64_t proofs_rejected = 0;
  uint64_t paper_bytes_sent = 0;    // proofs sent x P_l |H|
  uint64_t proof_bytes_sent = 0;    // evidence and paths really sent
  uint64_t wire_bytes_sent = 0;     // every message, as encoded on the wire
  uint64_t overheard_accepted = 0;  // proofs accepted from replies addressed to another robot
  uint64_t notices_sent = 0;        // busy / answered / nothing notices
  uint64_t suspensions = 0;         // peers it suspended
  uint64_t samples_refused = 0;     // samples dropped at its trust boundary
};

// The counted robots' figures summed, with the wire bytes of every robot.
inline RobotFigures RunTotals(std::span<const RobotFigures> robots) {
  RobotFigures t;
  for (const RobotFigures& r : robots) {
    t.wire_bytes_sent += r.wire_bytes_sent;
    if (!r.counted) continue;
    t.operations_performed += r.operations_performed;
    t.proofs_sent += r.proofs_sent;
    t.proofs_accepted += r.proofs_accepted;
    t.proofs_rejected += r.proofs_rejected;
    t.paper_bytes_sent += r.paper_bytes_sent;
    t.proof_bytes_sent += r.proof_bytes_sent;
    t.overheard_accepted += r.overheard_accepted;
    t.notices_sent += r.notices_sent;
    t.suspensions += r.suspensions;
    t.samples_refused += r.samples_refused;
  }
  return t;
}

// F_t and the robot that performed the last operation, by its index in the
// reports.
struct Finish {
  uint64_t ms = 0;
  size_t performer = 0;
};

// F_t from what each robot reports of when it performed the last operation
// (0: it did not): the earliest report, the first robot of it on a tie;
// nullopt when none is before the time cap.
inline std::optional<Finish> FinishFromReports(std::span<const uint64_t> finished_ms, uint64_t time_cap_ms) {
  std::optional<Finish> first;
  for (size_t r = 0; r < finished_ms.size(); ++r) {
    if (finished_ms[r] > 0 && (!first || finished_ms[r] < first->ms)) first = Finish{finished_ms[r], r};
  }
  if (first && first->ms >= time_cap_ms) return std::nullopt;
  return first;
}

// What a run knows beside its robots' figures.
struct RunFacts {
  uint64_t n = 0;           // operations of the mission the run ends on
  uint64_t hash_bytes = 0;  // |H|
  uint64_t robots = 0;      // R_n, for AC_ul
  std::optional<uint64_t> finish_ms;  // F_t, when the mission was finished before the time cap
  // By F_t, when the runner knows it exactly: proofs accepted, and proof
  // bytes sent, by the counted robots. Without F_t neither is read.
  std::optional<uint64_t> accepted_by_finish;
  std::optional<uint64_t> proof_bytes_by_finish;
};

struct RunFigures {
  RobotFigures totals;  // RunTotals
  bool finished = false;
  uint64_t finish_ms = 0;    // F_t (0 when not finished)
  uint64_t proof_bytes = 0;  // P_l |H|
  uint64_t ac_end_bytes = 0;  // every proof accepted in the run x P_l |H|
  std::optional<uint64_t> accepted_at_finish;  // proofs accepted by F_t, when known
  uint64_t ac_bytes = 0;  // AC: at F_t when accepted_at_finish is known, else ac_end_bytes
  uint64_t ac_ul_bytes = 0;
  std::optional<uint64_t> proof_bytes_at_finish;  // AC_sent at F_t, when known
  uint64_t ac_sent_bytes = 0;  // AC_sent: at F_t when known, else over the whole run
  double equitability = 0;            // I_e with S = the counted robots (NaN for one)
  double equitability_performers = 0;  // I_e with S = those that performed an operation
};

// REQUIRES: facts.n >= 1, facts.robots >= 1
inline RunFigures ComputeRunFigures(std::span<const RobotFigures> robots, const RunFacts& facts) {
  RunFigures f;
  f.totals = RunTotals(robots);
  f.finished = facts.finish_ms.has_value();
  f.finish_ms = facts.finish_ms.value_or(0);
  f.proof_bytes = PaperProofBytes(facts.n, facts.hash_bytes);
  f.ac_end_bytes = f.totals.proofs_accepted * f.proof_bytes;
  if (f.finished) {
    f.accepted_at_finish = facts.accepted_by_finish;
    f.proof_bytes_at_finish = facts.proof_bytes_by_finish;
  }
  f.ac_bytes = f.accepted_at_finish ? *f.accepted_at_finish * f.proof_bytes : f.ac_end_bytes;
  f.ac_ul_bytes = PaperAcUpperLimit(facts.robots, facts.n, facts.hash_bytes);
  f.ac_sent_bytes = f.proof_bytes_at_finish.value_or(f.totals.proof_bytes_sent);
  std::vector<uint64_t> performed, performers;
  for (const RobotFigures& r : robots) {
    if (!r.counted) continue;
    performed.push_back(r.operations_performed);
    if (r.operations_performed > 0) performers.push_back(r.operations_performed);
  }
  f.equitability = ShannonEquitability(performed);
  f.equitability_performers = ShannonEquitability(performers);
  return f;
}

}  // namespace swarmproof

#endif  // SWARMPROOF_METRICS_RUN_FIGURES_H_
