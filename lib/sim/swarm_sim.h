// SwarmSim: the in-process experiment runner's inner loop. It runs one
// mission with R robots, each the same Robot and Controller a swarmd process
// runs, in one World, with an in-memory bus in place of DDS: what a robot
// sends at tick t reaches, at tick t + 1 (plus any injected delay), every
// robot within C_range of where the sender was, unless dropped.
//
// One seed fixes the world (task and robot placement), every robot's random
// walk and the bus's losses: the same seed gives the same run, bit for bit.
//
// A run ends when every robot holds all n operations, or at the Time Cap.
// F_t is when the last operation was performed (the paper's finishing time).
// AC counts, by the paper's accounting, the prover-verifier exchanges that
// took place: proofs a verifier received and accepted. At F_t that is the
// paper's AC; once every robot holds every operation it is exactly AC_ul,
// since each robot accepts each operation it did not perform once. Proofs
// sent but lost on the way (the verifier moved out of range) are counted
// apart, with every byte of every message.
//
// Some robots may be tampered with (lib/adversary): each runs the same Robot
// through an Adversary in a given mode, never performs an operation and
// attacks its peers. Then every figure above is about the honest robots
// only: the mission is finished when honest robots have performed all n
// operations (tampered ones cannot), synced when every honest robot holds
// all n, and proofs, AC and I_e count honest robots' exchanges. An oracle
// outside the robots checks each operation honest robots hold against the
// plaintext mission: `false_accepted` counts those whose evidence is not the
// operation's, which the protocol must keep at 0. With no tampered robot a
// run is exactly what it was without this option.
#ifndef SWARMPROOF_SIM_SWARM_SIM_H_
#define SWARMPROOF_SIM_SWARM_SIM_H_

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "adversary/adversary.h"
#include "mission/mission.h"
#include "mission/mission_tree.h"
#include "robot/robot.h"
#include "world/world.h"

namespace swarmproof {

struct SwarmSimConfig {
  size_t robots = 4;
  uint64_t seed = 1;
  world::WorldConfig world;
  SyncConfig sync;
  ControllerConfig control;
  double drop_probability = 0;   // each delivery of each message (of drop_beacons_only: each beacon)
  // Loss only on beacons, the robots' presence announcements: queries and
  // proofs in range always arrive. The authors' published code loses its
  // range-and-bearing messages, which carry only the sender's id, and moves
  // the tree's data over another, lossless channel.
  bool drop_beacons_only = false;
  double delay_probability = 0;  // a delivered message waits one more tick, repeatedly
  bool stop_at_finish = false;   // end at F_t instead of when all robots are synced
  // Tampered robots: which (0-based, distinct, fewer than `robots`) and how.
  struct Tampered {
    size_t robot = 0;
    AdversaryMode mode = AdversaryMode::kMixed;
  };
  std::vector<Tampered> tampered;
  AdversaryConfig adversary;  // rates of the tampered robots; mode and seed are set per robot
  // Idle robots: honest, but without actions, so they never perform; left
  // out of the figures like tampered ones. The control for a tampered run:
  // the same swarm with the same robots not working, but not attacking.
  std::vector<size_t> idle;
  // A mission update pushed mid-run (mission/mission_update.h): at at_ms,
  // every robot moves to `tree`, keeping its first `carried` operations, as
  // swarmd does when it accepts the announcement (the push reaches every
  // robot at once: the simulator has no operator link). The world shows the
  // tasks of the updated mission from the start, so a run with an update and
  // one of the updated mission pushed whole at t = 0 share their world.
  struct Update {
    uint64_t at_ms = 0;
    Mission mission;
    std::shared_ptr<const MissionTree> tree;
    uint64_t carried = 0;
  };
  std::optional<Update> update;
};

// The last k of `robots` robots, tampered in `mode`: robots are placed at
// random, so which ones does not matter, only that the choice is fixed.
std::vector<SwarmSimConfig::Tampered> LastRobotsTampered(size_t robots, size_t k, AdversaryMode mode);

struct SwarmSimResult {
  bool finished = false;           // every operation performed before TC
  uint64_t finish_ms = 0;          // F_t (valid when finished)
  bool synced = false;             // every robot holds every operation
  uint64_t synced_ms = 0;
  uint64_t end_ms = 0;
  uint64_t proofs_sent = 0;        // by provers, including those lost on the way
  uint64_t proofs_accepted = 0;    // by verifiers
  uint64_t ac_at_finish = 0;       // AC at F_t, bytes (paper accounting)
  uint64_t paper_bytes = 0;        // AC at the end of the run, bytes (paper accounting)
  uint64_t sent_paper_bytes = 0;   // proofs sent x P_l |H|
  uint64_t wire_bytes = 0;         // every message as encoded on the wire
  uint64_t proof_bytes_at_finish = 0;  // AC_sent: evidence and path bytes sent by F_t (ProofBytes)
  uint64_t proof_bytes_sent = 0;   // the same over the whole run
  uint64_t overheard_accepted = 0; // proofs accepted from replies addressed to another robot
  uint64_t notices_sent = 0;       // busy / answered / nothing notices
  uint64_t honest_suspended = 0;   // times an honest robot suspended an honest peer
  uint64_t messages_dropped = 0;
  uint64_t deliveries_in_range = 0;  // (message, receiver in range) pairs the bus tried
  uint64_t lossy_deliveries = 0;     // of those, the ones the loss applied to (all, or beacons only)
  uint64_t proofs_rejected = 0;
  std::vector<uint64_t> performed;  // operations each robot performed itself
  std::vector<uint64_t> final_index;
  double equitability = 0;          // I_e with S = R_n, the paper's definition (NaN for one robot)
  double equitability_performers = 0;  // I_e with S = the robots that performed at least one operation
  uint64_t robot_ticks = 0;
  std::vector<bool> tampered;        // per robot: tampered or idle, left out of the figures
  uint64_t false_accepted = 0;       // operations honest robots hold with evidence not the mission's
  std::array<uint64_t, kRejectionKinds> rejected{};  // messages honest robots rejected, by reason
  // With an update: whether it was applied, operations (by leaf) performed
  // before it that some robot performed again after it (the goal is 0),
  // and the most operations any robot held when it came.
  bool update_applied = false;
  uint64_t redone_after_update = 0;
  uint64_t held_at_update = 0;
  uint64_t adversary_messages = 0;   // sent by tampered robots on top of their Robot's own
  uint64_t adversary_wire_bytes = 0;
};

// Called after every tick with the world, for traces and pictures.
using TickObserver = std::function<void(const world::World&, const std::vector<Robot>&)>;

// REQUIRES: mission.kind is kForaging or kMaze; tree encodes mission; an
// update's mission is of the same kind and its tree encodes it. With an
// update, F_t, n and the oracle are the updated mission's.
Result<SwarmSimResult> RunSwarm(const Mission& mission, std::shared_ptr<const MissionTree> tree,
                                const SwarmSimConfig& config, const TickObserver& observer = nullptr);

}  // namespace swarmproof

#endif  // SWARMPROOF_SIM_SWARM_SIM_H_
