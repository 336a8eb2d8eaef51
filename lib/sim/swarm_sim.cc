#include "sim/swarm_sim.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <variant>

#include "metrics/run_figures.h"
#include "robot/world_actions.h"
#include "sim/message_bus.h"

namespace swarmproof {
namespace {

// Operations of `state` whose evidence is not the mission's: the evidence is
// hashed here from the plaintext, not taken from the tree or the robots.
uint64_t FalseRecords(const std::vector<OperationHashes>& truth, const MissionState& state) {
  uint64_t wrong = 0;
  const auto& records = state.records();
  for (size_t k = 0; k < records.size(); ++k) wrong += k < truth.size() && records[k].evidence == truth[k] ? 0 : 1;
  return wrong;
}

std::vector<OperationHashes> TrueEvidence(const Mission& mission) {
  Hasher h(mission.hash);
  std::vector<OperationHashes> out;
  for (const Operation& op : mission.operations) {
    OperationHashes e{h.Hash(op.sensor), h.Hash(op.action), std::nullopt};
    if (op.location) e.h_l = h.Hash(*op.location);
    out.push_back(e);
  }
  return out;
}

// Each robot's figures from its counters; tampered and idle robots are not
// counted.
std::vector<RobotFigures> FiguresOf(const std::vector<Robot>& robots, const std::vector<bool>& excluded) {
  std::vector<RobotFigures> out;
  out.reserve(robots.size());
  for (size_t r = 0; r < robots.size(); ++r) {
    const SyncCounters& c = robots[r].counters();
    RobotFigures& f = out.emplace_back();
    f.counted = !excluded[r];
    f.operations_performed = robots[r].state().performed();
    f.proofs_sent = c.proofs_sent;
    f.proofs_accepted = c.proofs_accepted;
    f.proofs_rejected = c.proofs_rejected;
    f.paper_bytes_sent = c.paper_bytes_sent;
    f.proof_bytes_sent = c.proof_bytes_sent;
    f.wire_bytes_sent = c.wire_bytes_sent;
    f.overheard_accepted = c.overheard_accepted;
    f.notices_sent = c.notices_sent;
    f.suspensions = c.suspensions;
  }
  return out;
}

}  // namespace

std::vector<SwarmSimConfig::Tampered> LastRobotsTampered(size_t robots, size_t k, AdversaryMode mode) {
  std::vector<SwarmSimConfig::Tampered> out;
  for (size_t i = 0; i < k && i < robots; ++i) out.push_back({robots - 1 - i, mode});
  return out;
}

Result<SwarmSimResult> RunSwarm(const Mission& mission, std::shared_ptr<const MissionTree> tree,
                                const SwarmSimConfig& config, const TickObserver& observer) {
  if (mission.kind != MissionKind::kForaging && mission.kind != MissionKind::kMaze) {
    return Error{"the simulator runs foraging and maze missions only"};
  }
  if (config.robots == 0) return Error{"a swarm needs at least one robot"};
  // Robots left out of the figures: tampered or idle.
  std::vector<bool> excluded(config.robots, false);
  std::vector<size_t> left_out = config.idle;
  for (const auto& t : config.tampered) left_out.push_back(t.robot);
  for (size_t r : left_out) {
    if (r >= config.robots || excluded[r]) {
      return Error{"tampered or idle robot " + std::to_string(r) + " is not a distinct robot of the " +
                   std::to_string(config.robots)};
    }
    excluded[r] = true;
  }
  if (left_out.size() >= config.robots) return Error{"at least one robot must be honest and working"};
  if (config.update && (config.update->mission.kind != mission.kind || !config.update->tree)) {
    return Error{"an update must be a mission of the same kind, with its tree"};
  }
  // What the run ends on: the updated mission, if there is one.
  const Mission& final_mission = config.update ? config.update->mission : mission;
  auto created = world::World::Create(config.world, config.robots,
                                      mission.kind == MissionKind::kForaging ? final_mission.colours : std::vector<std::string>{},
                                      config.seed);
  if (!created.ok()) return Error{"world: " + created.error()};
  world::World w = std::move(created).value();
  MessageBus bus({config.robots, config.sync.comm_range_m, config.world.arena.side_m, config.drop_probability,
                  config.drop_beacons_only, config.delay_probability, config.seed});

  std::vector<Robot> robots;
  robots.reserve(config.robots);
  for (size_t r = 0; r < config.robots; ++r) {
    RobotConfig rc;
    rc.id = static_cast<RobotId>(r + 1);
    for (const Mission* m : {&mission, &final_mission}) {
      for (const Operation& op : m->operations) {
        if (std::find(rc.actions.begin(), rc.actions.end(), op.action) == rc.actions.end()) rc.actions.push_back(op.action);
      }
    }
    rc.sync = config.sync;
    rc.controller = mission.kind;
    rc.control = config.control;
    rc.seed = config.seed * 1000003 + r;
    robots.emplace_back(excluded[r] ? Adversary::TamperedRobotConfig(rc) : rc);
    robots.back().SetMission(tree);
  }
  std::vector<std::optional<Adversary>> adversaries(config.robots);
  for (const auto& t : config.tampered) {
    AdversaryConfig ac = config.adversary;
    ac.mode = t.mode;
    ac.seed = config.seed * 7919 + t.robot;
    adversaries[t.robot].emplace(ac);
  }

  const uint64_t n = config.update ? config.update->tree->size() : tree->size();
  RunFacts facts;
  facts.n = n;
  facts.hash_bytes = DigestSize(tree->algorithm());
  facts.robots = config.robots;
  // Leaves performed before the update, to count those performed again.
  std::vector<std::string> performed_before;
  bool before_update = config.update.has_value();
  SwarmSimResult result;
  std::vector<world::MotionCommand> commands(config.robots);
  std::vector<Sense> senses(config.robots);
  while (!w.reached_time_cap()) {
    const uint64_t now = w.time_ms();
    if (before_update && now >= config.update->at_ms) {
      before_update = false;
      result.update_applied = true;
      for (Robot& robot : robots) {
        result.held_at_update = std::max(result.held_at_update, robot.state().index());
        if (auto s = robot.UpdateMission(config.update->tree, config.update->carried); !s.ok()) {
          return Error{"robot " + std::to_string(robot.id()) + " cannot take the update: " + s.error()};
        }
      }
    }
    bus.Deliver(w);
    for (size_t r = 0; r < config.robots; ++r) {
      Sense& s = senses[r];
      SenseOf(w, r, &s);
      RobotInput in;
      in.now_ms = now;
      in.position = {s.perception.pose.x, s.perception.pose.y};
      in.received = std::move(bus.inbox(r));
      in.sense = &s;
      RobotOutput out;
      if (adversaries[r]) {
        adversaries[r]->Step(robots[r], in, &out);
      } else {
        robots[r].Step(in, &out);
      }
      bus.inbox(r) = std::move(in.received);  // its buffer back: cleared, not freed, next tick
      for (uint64_t k : out.performed) {
        const std::string leaf = robots[r].state().tree().tree().leaf(k).hex();
        if (before_update) {
          performed_before.push_back(leaf);
          continue;
        }
        if (config.update && std::find(performed_before.begin(), performed_before.end(), leaf) != performed_before.end()) {
          ++result.redone_after_update;
        }
        if (k + 1 == n && !result.finished && !excluded[r]) {
          result.finished = true;
          result.finish_ms = now;
          // The counters as they stand in this step: robots stepped after
          // this one accept this tick's proofs after F_t, in the runner's
          // order (metrics/accepted_by_finish.h).
          const RobotFigures by_finish = RunTotals(FiguresOf(robots, excluded));
          facts.finish_ms = now;
          facts.accepted_by_finish = by_finish.proofs_accepted;
          facts.proof_bytes_by_finish = by_finish.proof_bytes_sent;
        }
      }
      if (!excluded[r]) {
        for (const SyncEvent& e : out.sync.events) {
          const size_t peer = static_cast<size_t>(e.peer) - 1;  // robot ids are index + 1
          if (e.kind == SyncEvent::Kind::kPeerSuspended && peer < excluded.size() && !excluded[peer]) {
            ++result.honest_suspended;
          }
        }
      }
      (void)ApplyWorldAction(w, r, out.control.acknowledge, out.control.action, out.control.colour, out.control.point.x(),
                             out.control.point.y());
      commands[r] = out.control.motion;
      for (PeerMessage& m : out.sync.messages) bus.Send(std::move(m), in.position, r, w.tick());
    }
    w.Step(commands);
    result.robot_ticks += config.robots;
    if (observer) observer(w, robots);

    bool all = !before_update;
    for (size_t h = 0; h < robots.size(); ++h) all = all && (excluded[h] || robots[h].state().done());
    if (all) {
      result.synced = true;
      result.synced_ms = w.time_ms();
      break;
    }
    if (config.stop_at_finish && result.finished) break;
  }
  result.end_ms = w.time_ms();
  result.messages_dropped = bus.counters().messages_dropped;
  result.deliveries_in_range = bus.counters().deliveries_in_range;
  result.lossy_deliveries = bus.counters().lossy_deliveries;
  const std::vector<OperationHashes> truth = TrueEvidence(final_mission);
  for (size_t r = 0; r < robots.size(); ++r) {
    const Robot& robot = robots[r];
    result.performed.push_back(robot.state().performed());
    result.final_index.push_back(robot.state().index());
    if (excluded[r]) {
      if (adversaries[r]) {
        const AdversaryCounters& a = adversaries[r]->counters();
        result.adversary_messages += a.forged_sent + a.replayed_sent + a.flood_sent + a.beacons_sent;
        result.adversary_wire_bytes += a.wire_bytes_sent;
      }
      continue;
    }
    for (size_t k = 0; k < kRejectionKinds; ++k) result.rejected[k] += robot.counters().rejected[k];
    result.false_accepted += FalseRecords(truth, robot.state());
  }
  const RunFigures figures = ComputeRunFigures(FiguresOf(robots, excluded), facts);
  result.proofs_sent = figures.totals.proofs_sent;
  result.sent_paper_bytes = figures.totals.paper_bytes_sent;
  result.proofs_accepted = figures.totals.proofs_accepted;
  result.proofs_rejected = figures.totals.proofs_rejected;
  result.proof_bytes_sent = figures.totals.proof_bytes_sent;
  result.overheard_accepted = figures.totals.overheard_accepted;
  result.notices_sent = figures.totals.notices_sent;
  result.wire_bytes = figures.totals.wire_bytes_sent + result.adversary_wire_bytes;
  result.tampered = excluded;
  result.paper_bytes = figures.ac_end_bytes;
  result.ac_at_finish = figures.accepted_at_finish ? figures.ac_bytes : 0;
  result.proof_bytes_at_finish = figures.proof_bytes_at_finish.value_or(0);
  result.equitability = figures.equitability;
  result.equitability_performers = figures.equitability_performers;
  return result;
}

}  // namespace swarmproof
