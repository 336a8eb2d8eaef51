#include "tools/swarmctl/run_launch.h"

#include <signal.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "mission/tree_file.h"
#include "platform/command_line.h"
#include "platform/credentials.h"
#include "platform/file_io.h"
#include "platform/keys.h"
#include "platform/output_file.h"
#include "platform/process.h"
#include "platform/world_profile_file.h"
#include "robot/controller.h"
#include "sync/cells.h"
#include "tools/swarmctl/mission_io.h"
#include "world/world.h"

namespace swarmproof::swarmctl {
namespace {

// A status from every robot every this much simulated time (swarmd
// --status-sim-ms), whatever the run's pace: the view's trajectories.
constexpr uint64_t kStatusSimMs = 500;

// How long the bridge waits for a robot's answer before it stops waiting
// for it: 2 s, or three heartbeats when they are slower (a command lost on
// the wire is repaired only after the writer's next heartbeat, 1 s at 100
// robots, and at the start discovery loses a few: docs/scale.md, "relays,
// held answers, and the world's own traffic").
int AnswerTimeoutMsFor(int heartbeat_ms) { return std::max(2000, 3 * heartbeat_ms); }

// The run's directory, by platform/output_file.h's rules. A directory an
// earlier run made is refilled: its robots' state directories go, or the
// daemons would restore the earlier run's mission, and so do the
// credentials it enrolled (credentials/robot-N, credentials/bridge), which
// enrolling never overwrites: the run enrolls afresh under a new operator
// key. Nothing else is removed.
Result<OutputDir> PrepareRunDir(const std::string& dir, bool force) {
  auto out = PrepareOutputDir(dir, "swarmctl run", force);
  if (!out.ok()) return out;
  const std::filesystem::path root(dir);
  std::vector<std::filesystem::path> earlier;  // what an earlier run made here
  for (size_t r = 1; r <= kMaxRobots; ++r) {
    const std::string robot = "robot-" + std::to_string(r);
    std::error_code ec;
    if (std::filesystem::exists(std::filesystem::symlink_status(root / robot, ec))) {
      if (!out->reused) {
        return Error::InvalidArgument((root / robot).string() + ": a robot state directory this tool did not make; "
                                      "a robot would restore it. Name another --out");
      }
      earlier.push_back(root / robot);
    }
    if (out->reused) earlier.push_back(root / "credentials" / robot);
  }
  if (out->reused) earlier.push_back(root / "credentials" / "bridge");
  for (const std::filesystem::path& made : earlier) {
    std::error_code ec;
    std::filesystem::remove_all(made, ec);
    if (ec) return Error::IoError(made.string() + ": " + ec.message());
  }
  return out;
}

// Each swarmd starts where the bridge's world will put it (the same world,
// made here from the same profile, arena, colours and seed). A swarmd
// without a position is at (0, 0) until its first perception: a hundred
// robots in one cell, each verifying every other's beacons, starved the
// bridge's discovery, and each then moved to its place at the world's first
// tick (docs/scale.md). Should the worlds ever differ, the first perception
// still moves the robot where it is.
std::vector<std::string> StartPositions(const RunPlan& plan) {
  std::vector<std::string> out(plan.o.robots);
  world::WorldConfig wc = plan.profile.world;
  if (plan.o.arena_side_m > 0) wc.arena.side_m = plan.o.arena_side_m;
  std::vector<std::string> colours;
  if (plan.mission.kind == MissionKind::kForaging) colours = plan.mission.colours;
  if (auto w = world::World::Create(wc, plan.o.robots, colours, plan.o.seed); w.ok()) {
    for (size_t r = 0; r < plan.o.robots; ++r) {
      const world::Pose p = w->pose(r);
      char xy[64];
      std::snprintf(xy, sizeof xy, "%.6f,%.6f", p.x, p.y);
      out[r] = xy;
    }
  }
  return out;
}

std::string Joined(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& s : items) out += (out.empty() ? "" : ",") + s;
  return out;
}

// The mission's actions for swarmd --actions: each one not already within
// the list.
std::string ActionsOf(const Mission& mission) {
  std::string actions;
  for (const Operation& op : mission.operations) {
    if (actions.find(op.action) == std::string::npos) actions += (actions.empty() ? "" : ",") + op.action;
  }
  return actions;
}

}  // namespace

int PlanRun(const RunOptions& given, RunPlan* plan) {
  RunOptions& o = plan->o;
  o = given;
  // The world profile: sim-bridge and every swarmd read the same file.
  auto profile = LoadWorldProfile(o.profile_path);
  if (!profile.ok()) {
    PrintError(profile.error());
    return kExitUsage;
  }
  plan->profile = std::move(profile).value();
  const WorldProfile& p = plan->profile;
  if (!(o.time_cap_s > 0)) o.time_cap_s = static_cast<double>(p.world.time_cap_s);
  // One DDS partition cell for the whole arena unless asked otherwise: at
  // the swarm sizes this machine runs, every cell change (all-to-all
  // discovery) costs more than the beacons the cells keep out
  // (docs/scale.md).
  const double arena_side = o.arena_side_m > 0 ? o.arena_side_m : static_cast<double>(p.world.arena.side_m);
  if (!(o.cell_size_m > 0)) o.cell_size_m = SingleCellSide(arena_side, p.sync.comm_range_m);
  if (o.cell_size_m < p.sync.comm_range_m) {
    PrintError("--cell-size " + std::to_string(o.cell_size_m) + " m is smaller than the communication range " +
               std::to_string(p.sync.comm_range_m) + " m: a robot would not hear every robot in range");
    return kExitUsage;
  }
  if (!o.profile_path.empty()) o.profile_path = std::filesystem::absolute(o.profile_path).string();
  auto mission = LoadMission(o.mission_path);
  if (!mission.ok()) {
    PrintError(mission.error());
    return kExitUsage;
  }
  plan->mission = std::move(mission).value();
  const Mission& m = plan->mission;
  if (m.kind != MissionKind::kForaging && m.kind != MissionKind::kMaze) {
    PrintError(o.mission_path + ": swarmctl run simulates foraging and maze missions (the file uses \"operations\")");
    return kExitUsage;
  }
  if (auto s = CheckSwarmCanComplete(m, o.robots); !s.ok()) {
    PrintError(o.mission_path + ": " + s.error());
    return kExitUsage;
  }
  plan->kind = m.kind == MissionKind::kMaze ? "maze" : "foraging";
  plan->dir = o.out_dir.empty()
                  ? "runs/" + plan->kind + "-" + std::to_string(o.robots) + "-seed" + std::to_string(o.seed)
                  : o.out_dir;
  if (auto out = PrepareRunDir(plan->dir, o.force); !out.ok()) {
    PrintError(out.error());
    return kExitUsage;
  }
  plan->tree = std::make_shared<const MissionTree>(MissionTree::Encode(m, 0));
  plan->n = plan->tree->size();
  if (auto s = WriteFileAtomic(plan->dir + "/mission.tree", EncodeTreeFile(*plan->tree)); !s.ok()) {
    PrintError(s.error());
    return kExitUsage;
  }
  plan->network.heartbeat_interval_ms = dds::HeartbeatMsForSwarm(o.robots + 2);
  plan->network.lease_ms = dds::LeaseMsForSwarm(o.robots + 2);
  plan->start_positions = StartPositions(*plan);
  return kExitOk;
}

int MakeOperator(const RunPlan& plan, Operator* op) {
  const std::string& dir = plan.dir;
  // The demo run is its own operator: a fresh key signs this mission.
  auto key = GenerateEd25519Key();
  if (!key.ok()) {
    PrintError(key.error());
    return kExitUsage;
  }
  op->key = *key;
  auto pub = Ed25519PublicKeyOf(op->key);
  if (!pub.ok() || !WritePublicKeyPem(dir + "/operator.pub", *pub).ok()) {
    PrintError("cannot write the operator key");
    return kExitUsage;
  }
  op->pub = *pub;
  auto announcement = SignAnnouncement(1, *plan.tree, op->key);
  auto head = SignHeadAnnouncement(1, *plan.tree, op->key);
  if (!announcement.ok() || !head.ok()) {
    PrintError(announcement.ok() ? head.error() : announcement.error());
    return kExitUsage;
  }
  op->announcement = std::move(announcement).value();
  op->head = std::move(head).value();
  // ... and the certificate authority: it enrolls each robot and the bridge
  // (serials 1..N for the robots, N + 1 for the bridge), so that every
  // sample of the run is sealed by a participant it vouched for. The key is
  // kept (0600) for `swarmctl revoke` during the run.
  if (auto s = WritePrivateKeyPem(dir + "/operator.key", op->key); !s.ok()) {
    PrintError(s.error());
    return kExitNegative;
  }
  const uint64_t enrolled_at = UnixNowMs();
  const size_t robots = plan.o.robots;
  for (size_t r = 1; r <= robots + 1; ++r) {
    const bool is_bridge = r == robots + 1;
    const EnrollRequest req{is_bridge ? Role::kBridge : Role::kRobot, is_bridge ? 0 : static_cast<uint32_t>(r), r,
                            enrolled_at - 60'000, enrolled_at + 7 * 86'400'000ULL};
    const std::string where = dir + (is_bridge ? "/credentials/bridge" : "/credentials/robot-" + std::to_string(r));
    auto c = Enroll(where, req, op->key);
    if (!c.ok()) {
      PrintError(c.error());
      return kExitNegative;
    }
    op->enrolled.push_back(std::move(c).value());
  }
  return kExitOk;
}

std::vector<std::string> ChildArgv(const RunPlan& plan, size_t child) {
  const RunOptions& o = plan.o;
  const std::string& dir = plan.dir;
  const std::string bin = ExecutableDir();
  const std::string heartbeat_ms = std::to_string(plan.network.heartbeat_interval_ms);
  std::vector<std::string> args;
  if (child == kBridge) {
    args = {bin + "/sim-bridge", "--domain", std::to_string(o.domain), "--robots", std::to_string(o.robots),
            "--seed", std::to_string(o.seed), "--mission-kind", plan.kind, "--time-cap-s",
            std::to_string(o.time_cap_s), "--record", dir + "/world.json", "--credential", dir + "/credentials/bridge"};
  } else {
    // Robot r walks with the in-process runner's stream for robot r
    // (lib/sim/swarm_sim.cc), so one seed means the same world and walks in both.
    args = {bin + "/swarmd", "--id", std::to_string(child), "--domain", std::to_string(o.domain),
            "--credential", dir + "/credentials/robot-" + std::to_string(child)};
  }
  // What every participant shares: the roster (with a hundred starting at
  // once, their credentials took minutes to cross DDS) and the timings.
  args.insert(args.end(), {"--roster", dir + "/credentials", "--heartbeat-ms", heartbeat_ms, "--lease-ms",
                           std::to_string(*plan.network.lease_ms)});
  if (!o.profile_path.empty()) args.insert(args.end(), {"--profile", o.profile_path});
  if (child == kBridge) {
    args.insert(args.end(),
                {"--answer-timeout-ms", std::to_string(AnswerTimeoutMsFor(plan.network.heartbeat_interval_ms))});
    if (plan.mission.kind == MissionKind::kForaging) {
      args.insert(args.end(), {"--colours", Joined(plan.mission.colours)});
    }
    if (o.speed > 0) args.insert(args.end(), {"--speed", std::to_string(o.speed)});
    else args.push_back("--lockstep");
    if (o.sequential) args.push_back("--sequential");
    if (o.radio == "bridge") {
      char range[32];
      std::snprintf(range, sizeof range, "%.17g", plan.profile.sync.comm_range_m);
      args.insert(args.end(), {"--radio-range", range});
    }
    if (o.arena_side_m > 0) args.insert(args.end(), {"--arena-side-m", std::to_string(o.arena_side_m)});
    return args;
  }
  args.insert(args.end(), {"--state-dir", dir + "/robot-" + std::to_string(child), "--controller", plan.kind, "--seed",
                           std::to_string(o.seed * 1000003 + (child - 1)), "--actions", ActionsOf(plan.mission),
                           "--protocol", o.protocol, "--status-sim-ms", std::to_string(kStatusSimMs), "--cell-size",
                           std::to_string(o.cell_size_m), "--radio", o.radio});
  if (const std::string& at = plan.start_positions[child - 1]; !at.empty()) args.insert(args.end(), {"--position", at});
  return args;
}

Status Children::Start(const RunPlan& plan, size_t child) {
  const std::string log =
      plan.dir + (child == kBridge ? "/sim-bridge.log" : "/swarmd-" + std::to_string(child) + ".log");
  auto pid = SpawnProcess(ChildArgv(plan, child), log);
  if (!pid.ok()) return pid.failure();
  if (child == kBridge) bridge_ = *pid;
  else robots_.push_back(*pid);
  return OkStatus();
}

void Children::StopAll() {
  if (bridge_ > 0) StopProcess(bridge_, 5000);
  bridge_ = 0;
  for (pid_t p : robots_) {
    if (p > 0) kill(p, SIGTERM);
  }
  for (pid_t p : robots_) {
    if (p > 0) StopProcess(p, 5000);
  }
  robots_.clear();
}

}  // namespace swarmproof::swarmctl
