// swarmctl run: the main job. Starts a simulated swarm on this machine (one
// swarmd per robot and the sim-bridge, all over DDS on loopback), pushes the
// signed mission, shows progress, stops everything it started, and reports
// the paper's metrics, with a run record (JSON) and a picture (SVG).
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <thread>

#include <nlohmann/json.hpp>

#include "platform/file_io.h"
#include "platform/credentials.h"
#include "platform/output_file.h"
#include "platform/world_profile_file.h"
#include "platform/keys.h"
#include "platform/process.h"
#include "platform/dds/codec.h"
#include "platform/dds/contract.h"
#include "platform/dds/entities.h"
#include "metrics/accepted_by_finish.h"
#include "metrics/run_figures.h"
#include "mission/announcement.h"
#include "tools/swarmctl/tree_server.h"
#include "mission/tree_file.h"
#include "robot/controller.h"
#include "sync/cells.h"
#include "view/view_record.h"
#include "world/world.h"
#include "tools/swarmctl/commands.h"
#include "tools/swarmctl/live_view.h"
#include "tools/swarmctl/trust_io.h"
#include "tools/swarmctl/mission_io.h"
#include "tools/swarmctl/run_picture.h"

namespace swarmproof::swarmctl {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;
using nlohmann::json;

struct RunOptions {
  std::string mission_path;
  size_t robots = 4;
  uint64_t seed = 1;
  bool lockstep = false;
  bool sequential = false;  // lockstep robot by robot, as the in-process runner
  bool chunks = false;      // --chunks, the default, said explicitly
  bool whole_tree = false;  // push the tree in the announcement, not the head and chunks (as `push --whole-tree`)
  std::string protocol = "current";
  double speed = 0;  // > 0: real time x speed
  uint32_t domain = 42;
  std::string out_dir;
  double time_cap_s = 0;  // 0: the profile's (5,100 s without one)
  double arena_side_m = 0;  // 0: the profile's (2.5 m without one)
  double cell_size_m = 0;   // 0: one cell for the whole arena (SingleCellSide)
  // How peer messages travel: "bridge" (the bridge's radio: only to the
  // robots in range) or "dds" (their topics: to every robot of the cell).
  std::string radio = "bridge";
  std::string profile_path;  // empty: the built-in paper-text settings
  int wall_timeout_s = 1800;
  bool json = false;
  bool quiet = false;
  bool force = false;
  bool view = false;  // serve the live view (docs/view.md) during the run
  std::string view_listen = "127.0.0.1:0";
  double view_linger_s = 0;  // keep the view up this long after the run
  // "synced": run until every robot holds every operation (or the time cap);
  // "finished": stop at F_t, once a robot has the last operation, as the
  // paper's runs end; the robots still catching up are then not waited for.
  std::string until = "synced";
};

// A status from every robot every this much simulated time (swarmd
// --status-sim-ms), whatever the run's pace: the view's trajectories.
constexpr uint64_t kStatusSimMs = 500;

// swarmctl run starts one swarmd per robot; the arena has room for this many.
constexpr size_t kMaxRobots = 100;

// Waiting for the robots to hold the pushed mission gives up after this long
// without one more robot holding it.
constexpr int kPushStallS = 30;

// Robots started at once, before waiting until all started so far are heard.
constexpr size_t kSpawnBatch = 10;

volatile sig_atomic_t g_interrupted = 0;
void OnInterrupt(int) { g_interrupted = 1; }

// What the operator's push process served (the tree in chunks), for run.json.
json TreeServerJson(const TreeServer& server) {
  const auto& c = server.counters();
  const auto& w = server.writer_counters();
  return {{"chunks_answered", c.answered},       {"over_budget", c.over_budget},
          {"no_such_chunk", c.no_such_chunk},     {"reply_writers_made", w.writers_made},
          {"reply_writers_evicted", w.writers_evicted}, {"requests_held", w.held},
          {"requests_expired", w.expired},        {"requests_overflowed", w.overflowed}};
}

// How long the bridge waits for a robot's answer before it stops waiting
// for it: 2 s, or three heartbeats when they are slower (a command lost on
// the wire is repaired only after the writer's next heartbeat, 1 s at 100
// robots, and at the start discovery loses a few: docs/scale.md, "Session
// 12").
int AnswerTimeoutMsFor(int heartbeat_ms) { return std::max(2000, 3 * heartbeat_ms); }

// Everything the run started, stopped on every way out.
struct Children {
  std::vector<pid_t> robots;
  pid_t bridge = 0;
  ~Children() { StopAll(); }
  void StopAll() {
    if (bridge > 0) StopProcess(bridge, 5000);
    bridge = 0;
    for (pid_t p : robots) {
      if (p > 0) kill(p, SIGTERM);
    }
    for (pid_t p : robots) {
      if (p > 0) StopProcess(p, 5000);
    }
    robots.clear();
  }
};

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

// run.json is indented for people, but the view's record (view_record.h) is
// written on one line: indented, every number of every row would take a line.
constexpr const char* kViewPlaceholder = "@view-record@";
std::string RecordText(const json& record, const json& view) {
  std::string text = record.dump(2) + "\n";
  const std::string mark = json(kViewPlaceholder).dump();
  if (const size_t at = text.find(mark); at != std::string::npos) text.replace(at, mark.size(), view.dump());
  return text;
}

struct Observed {
  std::map<RobotId, dds::StatusReport> robots;
  dds::WorldStatusReport world;
  bool world_heard = false;
};

int RunSwarm(const RunOptions& given) {
  RunOptions o = given;
  // The world profile: sim-bridge and every swarmd read the same file.
  auto profile = LoadWorldProfile(o.profile_path);
  if (!profile.ok()) {
    PrintError(profile.error());
    return kExitUsage;
  }
  if (!(o.time_cap_s > 0)) o.time_cap_s = static_cast<double>(profile->world.time_cap_s);
  // One DDS partition cell for the whole arena unless asked otherwise: at
  // the swarm sizes this machine runs, every cell change (all-to-all
  // discovery) costs more than the beacons the cells keep out
  // (docs/scale.md).
  const double arena_side = o.arena_side_m > 0 ? o.arena_side_m : static_cast<double>(profile->world.arena.side_m);
  if (!(o.cell_size_m > 0)) o.cell_size_m = SingleCellSide(arena_side, profile->sync.comm_range_m);
  if (o.cell_size_m < profile->sync.comm_range_m) {
    PrintError("--cell-size " + std::to_string(o.cell_size_m) + " m is smaller than the communication range " +
               std::to_string(profile->sync.comm_range_m) + " m: a robot would not hear every robot in range");
    return kExitUsage;
  }
  if (!o.profile_path.empty()) o.profile_path = std::filesystem::absolute(o.profile_path).string();
  auto mission = LoadMission(o.mission_path);
  if (!mission.ok()) {
    PrintError(mission.error());
    return kExitUsage;
  }
  if (mission->kind != MissionKind::kForaging && mission->kind != MissionKind::kMaze) {
    PrintError(o.mission_path + ": swarmctl run simulates foraging and maze missions (the file uses \"operations\")");
    return kExitUsage;
  }
  if (auto s = CheckSwarmCanComplete(*mission, o.robots); !s.ok()) {
    PrintError(o.mission_path + ": " + s.error());
    return kExitUsage;
  }
  const std::string kind = mission->kind == MissionKind::kMaze ? "maze" : "foraging";
  const std::string dir = o.out_dir.empty() ? "runs/" + kind + "-" + std::to_string(o.robots) + "-seed" + std::to_string(o.seed)
                                            : o.out_dir;
  auto out = PrepareRunDir(dir, o.force);
  if (!out.ok()) {
    PrintError(out.error());
    return kExitUsage;
  }
  const MissionTree tree = MissionTree::Encode(*mission, 0);
  const uint64_t n = tree.size();
  const std::string tree_path = dir + "/mission.tree";
  if (auto s = WriteFileAtomic(tree_path, EncodeTreeFile(tree)); !s.ok()) {
    PrintError(s.error());
    return kExitUsage;
  }
  // The demo run is its own operator: a fresh key signs this mission.
  auto key = GenerateEd25519Key();
  if (!key.ok()) {
    PrintError(key.error());
    return kExitUsage;
  }
  auto pub = Ed25519PublicKeyOf(*key);
  if (!pub.ok() || !WritePublicKeyPem(dir + "/operator.pub", *pub).ok()) {
    PrintError("cannot write the operator key");
    return kExitUsage;
  }
  auto announcement = SignAnnouncement(1, tree, *key);
  auto head = SignHeadAnnouncement(1, tree, *key);
  if (!announcement.ok() || !head.ok()) {
    PrintError(announcement.ok() ? head.error() : announcement.error());
    return kExitUsage;
  }
  // ... and the certificate authority: it enrolls each robot and the bridge
  // (serials 1..N for the robots, N + 1 for the bridge), so that every
  // sample of the run is sealed by a participant it vouched for. The key is
  // kept (0600) for `swarmctl revoke` during the run.
  if (auto s = WritePrivateKeyPem(dir + "/operator.key", *key); !s.ok()) {
    PrintError(s.error());
    return 1;
  }
  const uint64_t enrolled_at = UnixNowMs();
  std::vector<Credential> enrolled;
  for (size_t r = 1; r <= o.robots + 1; ++r) {
    const bool is_bridge = r == o.robots + 1;
    const EnrollRequest req{is_bridge ? Role::kBridge : Role::kRobot, is_bridge ? 0 : static_cast<uint32_t>(r), r,
                            enrolled_at - 60'000, enrolled_at + 7 * 86'400'000ULL};
    const std::string where = dir + (is_bridge ? "/credentials/bridge" : "/credentials/robot-" + std::to_string(r));
    auto c = Enroll(where, req, *key);
    if (!c.ok()) {
      PrintError(c.error());
      return 1;
    }
    enrolled.push_back(std::move(c).value());
  }

  // Every participant of the run (the robots, the bridge, this process)
  // heartbeats at the swarm's interval (platform/dds/config.h).
  dds::NetworkConfig network;
  network.heartbeat_interval_ms = dds::HeartbeatMsForSwarm(o.robots + 2);
  const std::string heartbeat_ms = std::to_string(network.heartbeat_interval_ms);
  network.lease_ms = dds::LeaseMsForSwarm(o.robots + 2);
  const std::string lease_ms = std::to_string(*network.lease_ms);
  auto domain = dds::Domain::Create(o.domain, network);
  if (!domain.ok()) {
    PrintError("DDS domain " + std::to_string(o.domain) + ": " + domain.error());
    return kExitUsage;
  }
  const auto& participant = domain->participant();
  auto status_topic = dds::Topic<swarmproof_wire_RobotStatus>::Create(participant);
  auto world_topic = dds::Topic<swarmproof_wire_WorldStatus>::Create(participant);
  auto mission_topic = dds::Topic<swarmproof_wire_MissionAnnouncement>::Create(participant);
  if (!status_topic.ok() || !world_topic.ok() || !mission_topic.ok()) {
    PrintError("cannot create DDS topics");
    return kExitUsage;
  }
  auto trust = SwarmTrust::Open(participant, *pub, o.domain);
  if (!trust.ok()) {
    PrintError(trust.error());
    return 1;
  }
  // Every participant is given the roster (credentials/): with a hundred
  // starting at once, their credentials took minutes to cross DDS.
  for (const Credential& c : enrolled) (void)trust->keyring().Admit(c, UnixNowMs());
  const std::string roster = dir + "/credentials";
  auto status_reader = dds::ContractReader(*status_topic);
  auto world_reader = dds::ContractReader(*world_topic);
  auto mission_writer = dds::ContractWriter(*mission_topic);
  if (!status_reader.ok() || !world_reader.ok() || !mission_writer.ok()) {
    PrintError("cannot create DDS readers and writers");
    return kExitUsage;
  }
  // The head instead of the tree (unless --whole-tree), and the tree served
  // in chunks for as long as the run lasts (tools/swarmctl/tree_server.h).
  std::optional<dds::Topic<swarmproof_wire_MissionHead>> head_topic;
  std::optional<dds::Writer<swarmproof_wire_MissionHead>> head_writer;
  std::unique_ptr<TreeServer> tree_server;
  if (!o.whole_tree) {
    Status made = dds::Emplace(head_topic, dds::Topic<swarmproof_wire_MissionHead>::Create(participant), "head topic");
    if (made.ok()) made = dds::Emplace(head_writer, dds::ContractWriter(*head_topic), "head writer");
    auto server = TreeServer::Create(participant, *key, std::make_shared<const MissionTree>(tree),
                                     uint64_t{7} * 24 * 3600 * 1000);
    if (!made.ok() || !server.ok()) {
      PrintError("cannot serve the tree in chunks: " + (made.ok() ? server.error() : made.error()));
      return kExitUsage;
    }
    tree_server = std::move(server).value();
  }
  // What the view shows, recorded (compactly) for its replay; with --view,
  // shown live too. The run is the operator: it holds the plaintext, so its
  // live view labels; the record never keeps a label.
  view::ArenaInfo arena = view::MakeArena(&*mission, mission->kind == MissionKind::kMaze,
                                          SimulatorTasks(*mission, o.robots, o.seed));
  if (o.arena_side_m > 0) arena.side_m = o.arena_side_m;
  view::Recorder recorder(arena);
  std::unique_ptr<LiveView> live;
  if (o.view) {
    auto listen = ParseListen(o.view_listen);
    if (!listen.ok()) {
      PrintError(listen.error());
      return kExitUsage;
    }
    ViewServerOptions vo;
    vo.address = listen->first;
    vo.port = listen->second;
    auto started = LiveView::Start(arena, vo);
    if (!started.ok()) {
      PrintError(started.error());
      return kExitUsage;
    }
    live = std::move(started).value();
    // On stderr, at once (stdout is the record's, at the end): a line to read, or with --json one object.
    if (o.json) std::cerr << json{{"view_url", live->server().url()}}.dump() << std::endl;
    else std::cerr << "run: view at " << live->server().url() << std::endl;
    signal(SIGPIPE, SIG_IGN);  // a page that goes away is a failed write, not the end
  }

  signal(SIGINT, OnInterrupt);
  signal(SIGTERM, OnInterrupt);
  Children children;
  const std::string bin = ExecutableDir();
  std::string actions;
  for (const Operation& op : mission->operations) {
    if (actions.find(op.action) == std::string::npos) actions += (actions.empty() ? "" : ",") + op.action;
  }
  Observed seen;
  auto poll = [&] {
    if (tree_server) tree_server->Serve();
    // Only what enrolled robots and the enrolled bridge sealed counts: a
    // forged status cannot end the run or change its figures.
    trust->Poll();
    if (auto b = dds::TakeOpened(*status_reader, 256, trust->keyring(), trust->Me()); b.ok()) {
      trust->Count(*b);
      for (auto& r : b->messages) {
        recorder.Add(SampleOf(r.message));
        if (live) live->Add(r.message);
        seen.robots[r.message.robot] = r.message;
      }
    }
    if (auto b = dds::TakeOpened(*world_reader, 16, trust->keyring(), trust->Me()); b.ok()) {
      trust->Count(*b);
      for (auto& w : b->messages) {
        recorder.Add(SampleOf(w.message));
        if (live) live->Add(w.message);
        seen.world = w.message;
        seen.world_heard = true;
      }
    }
    if (live) live->Tick();
  };
  // Robot r walks with the in-process runner's stream for robot r
  // (lib/sim/swarm_sim.cc), so one seed means the same world and walks in both.
  if (!o.quiet) std::cerr << "run: starting " << o.robots << " swarmd processes on DDS domain " << o.domain << "\n";
  // Each swarmd starts where the bridge's world will put it (the same
  // world, made here from the same profile, arena, colours and seed). A
  // swarmd without a position is at (0, 0) until its first perception: a
  // hundred robots in one cell, each verifying every other's beacons,
  // starved the bridge's discovery, and each then moved to its place at the
  // world's first tick (docs/scale.md). Should the worlds ever differ, the
  // first perception still moves the robot where it is.
  std::vector<std::string> start_positions(o.robots);
  {
    world::WorldConfig wc = profile->world;
    if (o.arena_side_m > 0) wc.arena.side_m = o.arena_side_m;
    std::vector<std::string> colours;
    if (mission->kind == MissionKind::kForaging) colours = mission->colours;
    if (auto w = world::World::Create(wc, o.robots, colours, o.seed); w.ok()) {
      for (size_t r = 0; r < o.robots; ++r) {
        const world::Pose p = w->pose(r);
        char xy[64];
        std::snprintf(xy, sizeof xy, "%.6f,%.6f", p.x, p.y);
        start_positions[r] = xy;
      }
    }
  }
  for (size_t r = 1; r <= o.robots; ++r) {
    std::vector<std::string> args = {bin + "/swarmd", "--id", std::to_string(r), "--domain", std::to_string(o.domain),
                                     "--credential", dir + "/credentials/robot-" + std::to_string(r),
                                     "--roster", roster,
                                     "--state-dir", dir + "/robot-" + std::to_string(r),
                                     "--controller", kind, "--seed", std::to_string(o.seed * 1000003 + (r - 1)),
                                     "--actions", actions, "--protocol", o.protocol,
                                     "--status-sim-ms", std::to_string(kStatusSimMs)};
    if (!o.profile_path.empty()) args.insert(args.end(), {"--profile", o.profile_path});
    args.insert(args.end(), {"--cell-size", std::to_string(o.cell_size_m), "--radio", o.radio});
    if (!start_positions[r - 1].empty()) args.insert(args.end(), {"--position", start_positions[r - 1]});
    args.insert(args.end(), {"--heartbeat-ms", heartbeat_ms, "--lease-ms", lease_ms});
    auto pid = SpawnProcess(args, dir + "/swarmd-" + std::to_string(r) + ".log");
    if (!pid.ok()) {
      PrintError(pid.error());
      return kExitUsage;
    }
    children.robots.push_back(*pid);
    // A few at a time: a hundred participants discovering each other at
    // once lose discovery traffic and take minutes to see each other (each
    // batch waits, on progress, until swarmctl hears every robot so far).
    if (r % kSpawnBatch == 0 || r == o.robots) {
      auto last_progress = Clock::now();
      size_t heard = seen.robots.size();
      while (seen.robots.size() < r && Clock::now() - last_progress < std::chrono::seconds(kPushStallS) &&
             !g_interrupted) {
        poll();
        if (seen.robots.size() > heard) {
          heard = seen.robots.size();
          last_progress = Clock::now();
        }
        std::this_thread::sleep_for(milliseconds(50));
      }
    }
  }

  auto holding = [&] {
    size_t k = 0;
    for (const auto& [id, r] : seen.robots) k += r.root == tree.root() ? 1 : 0;
    return k;
  };
  // In chunks, the server answers only robots whose credentials it
  // holds: wait for all of them (on progress, as below) before pushing, or
  // the last to be discovered ask in vain and wait out their timeouts.
  if (tree_server) {
    auto last_progress = Clock::now();
    size_t known = tree_server->robots_known();
    while (known < o.robots && Clock::now() - last_progress < std::chrono::seconds(kPushStallS) && !g_interrupted) {
      poll();
      if (tree_server->robots_known() > known) {
        known = tree_server->robots_known();
        last_progress = Clock::now();
      }
      std::this_thread::sleep_for(milliseconds(50));
    }
  }
  // Push, and wait until every robot holds the mission before the world starts.
  if (auto s = head_writer ? dds::EncodeAndWrite(*head_writer, *head) : dds::EncodeAndWrite(*mission_writer, *announcement);
      !s.ok()) {
    PrintError("cannot push the mission: " + s.error());
    return kExitUsage;
  }
  // Discovery and the push take longer the more robots there are, so the
  // wait is on progress: it gives up only when no further robot has been
  // seen holding the mission for kPushStallS.
  const auto push_start = Clock::now();
  auto last_progress = push_start;
  size_t held = 0;
  while (held < o.robots && Clock::now() - last_progress < std::chrono::seconds(kPushStallS) && !g_interrupted) {
    poll();
    if (const size_t now_held = holding(); now_held > held) {
      held = now_held;
      last_progress = Clock::now();
    }
    std::this_thread::sleep_for(milliseconds(50));
  }
  if (held < o.robots) {
    PrintError("only " + std::to_string(held) + " of " + std::to_string(o.robots) +
               " robots were seen holding the mission, none more in the last " + std::to_string(kPushStallS) +
               " s; see " + dir + "/swarmd-*.log");
    return kExitNegative;
  }
  const double mission_held_s = std::chrono::duration<double>(Clock::now() - push_start).count();
  // Each daemon's CPU from the world's start to its end is the run's.
  auto cpu_now = [&] {
    std::vector<double> cpu;
    for (pid_t p : children.robots) {
      const auto used = ProcessCpuSeconds(p);
      cpu.push_back(used.ok() ? *used : 0.0);
    }
    return cpu;
  };
  // Taken at the first WorldStatus: the bridge's own discovery of the
  // robots, before its first tick, is not the world's.
  std::vector<double> cpu_at_start;
  uint64_t cpu_start_sim_ms = 0;
  if (!o.quiet) std::cerr << "run: every robot holds mission " << tree.root().hex().substr(0, 12) << " (" << n << " operations); starting the world\n";

  std::vector<std::string> bridge_args = {bin + "/sim-bridge", "--domain", std::to_string(o.domain), "--robots",
                                          std::to_string(o.robots), "--seed", std::to_string(o.seed), "--mission-kind",
                                          kind, "--time-cap-s", std::to_string(o.time_cap_s), "--record",
                                          dir + "/world.json", "--credential", dir + "/credentials/bridge",
                                          "--roster", roster, "--heartbeat-ms", heartbeat_ms,
                                          "--lease-ms", lease_ms, "--answer-timeout-ms",
                                          std::to_string(AnswerTimeoutMsFor(network.heartbeat_interval_ms))};
  if (mission->kind == MissionKind::kForaging) {
    std::string colours;
    for (const auto& c : mission->colours) colours += (colours.empty() ? "" : ",") + c;
    bridge_args.insert(bridge_args.end(), {"--colours", colours});
  }
  if (o.speed > 0) bridge_args.insert(bridge_args.end(), {"--speed", std::to_string(o.speed)});
  else bridge_args.push_back("--lockstep");
  if (o.sequential) bridge_args.push_back("--sequential");
  if (o.radio == "bridge") {
    char range[32];
    std::snprintf(range, sizeof range, "%.17g", profile->sync.comm_range_m);
    bridge_args.insert(bridge_args.end(), {"--radio-range", range});
  }
  if (!o.profile_path.empty()) bridge_args.insert(bridge_args.end(), {"--profile", o.profile_path});
  if (o.arena_side_m > 0) bridge_args.insert(bridge_args.end(), {"--arena-side-m", std::to_string(o.arena_side_m)});
  auto bridge = SpawnProcess(bridge_args, dir + "/sim-bridge.log");
  if (!bridge.ok()) {
    PrintError(bridge.error());
    return kExitUsage;
  }
  children.bridge = *bridge;

  const auto wall_start = Clock::now();
  const bool on_terminal = isatty(STDERR_FILENO) == 1;
  auto last_print = Clock::now();
  bool all_done = false;
  for (;;) {
    poll();
    if (cpu_at_start.empty() && seen.world_heard) {
      cpu_at_start = cpu_now();
      cpu_start_sim_ms = seen.world.time_ms;
    }
    uint64_t best = 0, synced = 0, proofs = 0;
    for (const auto& [id, r] : seen.robots) {
      best = std::max(best, r.index);
      synced += r.index == n ? 1 : 0;
      proofs += r.proofs_received;
    }
    all_done = synced == o.robots;
    const bool finished_seen = best == n && std::any_of(seen.robots.begin(), seen.robots.end(), [](const auto& kv) {
      return kv.second.finished_ms > 0;
    });
    const bool capped = seen.world_heard && seen.world.time_cap_reached;
    const bool bridge_gone = !ProcessRunning(children.bridge);
    // A line redrawn with \r only on a terminal; in a pipe, nothing.
    if (!o.quiet && on_terminal && (Clock::now() - last_print > milliseconds(1000) || all_done)) {
      std::fprintf(stderr, "\rrun: t = %7.1f s simulated | operations %3llu/%llu | robots holding all %3llu/%zu | proofs %5llu",
                   seen.world.time_ms / 1000.0, static_cast<unsigned long long>(best), static_cast<unsigned long long>(n),
                   static_cast<unsigned long long>(synced), o.robots, static_cast<unsigned long long>(proofs));
      std::fflush(stderr);
      last_print = Clock::now();
    }
    if (all_done || (o.until == "finished" && finished_seen) || capped || bridge_gone || g_interrupted ||
        Clock::now() - wall_start > std::chrono::seconds(o.wall_timeout_s)) {
      break;
    }
    std::this_thread::sleep_for(milliseconds(50));
  }
  if (!o.quiet && on_terminal) std::fprintf(stderr, "\n");
  // The world's share of each daemon's CPU, taken before the settle below
  // (in lockstep the world runs on during it) and measured against the
  // simulated time seen so far.
  const std::vector<double> cpu_at_end = cpu_now();
  const double cpu_sim_s = (seen.world.time_ms - std::min(seen.world.time_ms, cpu_start_sim_ms)) / 1000.0;
  const auto bridge_cpu = ProcessCpuSeconds(children.bridge);
  const double bridge_cpu_s = bridge_cpu.ok() ? *bridge_cpu : 0.0;
  // Last statuses, then stop everything.
  const auto settle = Clock::now() + milliseconds(800);
  while (Clock::now() < settle) {
    poll();
    std::this_thread::sleep_for(milliseconds(50));
  }
  children.StopAll();
  if (live) live->Tick(/*now=*/true);  // the final state, to every page
  // How far the world ran: the bridge's own record, written as it stopped,
  // has its last tick (WorldStatus is sampled, so the last one heard can be
  // behind a robot's last acceptance).
  uint64_t simulated_ms = seen.world.time_ms;
  // And how long it waited for the robots to match (discovery), and how
  // long the world then ran: wall time per tick is the world's alone.
  json bridge_matched_s = nullptr, world_wall_s = nullptr;
  if (auto text = ReadFileBytes(dir + "/world.json", 1ULL << 30); text.ok()) {
    const json world = json::parse(text->begin(), text->end(), nullptr, /*allow_exceptions=*/false);
    if (world.is_object() && world.contains("time_ms") && world["time_ms"].is_number_unsigned()) {
      simulated_ms = std::max(simulated_ms, world["time_ms"].get<uint64_t>());
    }
    if (world.is_object() && world.contains("robots_matched_s") && world["robots_matched_s"].is_number()) {
      bridge_matched_s = world["robots_matched_s"];
    }
    if (world.is_object() && world.contains("world_wall_s") && world["world_wall_s"].is_number()) {
      world_wall_s = world["world_wall_s"];
    }
  }

  // The report. AC at F_t is counted on the bridge's clock from the times
  // each robot reports (metrics/accepted_by_finish.h), when they are all
  // there: not when a robot accepted more proofs than the status has room
  // for, or went unheard. Otherwise over the whole run, and said so. AC_sent,
  // the proof bytes really sent, by F_t on the same terms.
  std::vector<RobotFigures> figures_of;
  std::vector<uint64_t> finished_ms;
  std::vector<AcceptedProofs> acceptances;
  std::vector<SentProofs> sends;
  json per_robot = json::array();
  bool every_robot_all = seen.robots.size() == o.robots;
  json cpu = json::array();
  double cpu_sum = 0, cpu_max = 0;
  for (size_t k = 0; k < cpu_at_end.size() && k < cpu_at_start.size(); ++k) {
    const double used = std::max(0.0, cpu_at_end[k] - cpu_at_start[k]);
    cpu.push_back(used);
    cpu_sum += used;
    cpu_max = std::max(cpu_max, used);
  }
  for (const auto& [id, r] : seen.robots) {
    RobotFigures& f = figures_of.emplace_back();
    f.operations_performed = r.operations_performed;
    f.proofs_sent = r.proofs_sent;
    f.proofs_accepted = r.proofs_received;
    f.proofs_rejected = r.proofs_rejected;
    f.paper_bytes_sent = r.paper_bytes_sent;
    f.proof_bytes_sent = r.proof_bytes_sent;
    f.wire_bytes_sent = r.bytes_sent;
    f.overheard_accepted = r.overheard_accepted;
    f.notices_sent = r.notices_sent;
    f.suspensions = r.suspensions;
    f.samples_refused = r.samples_refused;
    finished_ms.push_back(r.finished_ms);
    acceptances.push_back({r.proofs_received, r.accepted_at_ms});
    sends.push_back({r.proofs_sent, r.sent_at_ms, r.sent_bytes});
    every_robot_all = every_robot_all && r.index == n;
    per_robot.push_back({{"robot", id}, {"index", r.index}, {"operations_performed", r.operations_performed},
                         {"proofs_sent", r.proofs_sent}, {"proofs_received", r.proofs_received},
                         {"proofs_rejected", r.proofs_rejected}, {"bytes_sent", r.bytes_sent},
                         {"finished_ms", r.finished_ms}, {"samples_refused", r.samples_refused},
                         {"accepted_at_ms", r.accepted_at_ms}, {"proof_bytes_sent", r.proof_bytes_sent},
                         {"overheard_accepted", r.overheard_accepted}, {"notices_sent", r.notices_sent},
                         {"suspensions", r.suspensions}});
  }
  RunFacts facts;
  facts.n = n;
  facts.hash_bytes = DigestSize(tree.algorithm());
  facts.robots = o.robots;
  if (const auto finish = FinishFromReports(finished_ms, static_cast<uint64_t>(o.time_cap_s * 1000))) {
    facts.finish_ms = finish->ms;
    if (seen.robots.size() == o.robots) {
      facts.accepted_by_finish = ProofsAcceptedByFinish(acceptances, finish->performer, finish->ms);
      facts.proof_bytes_by_finish = ProofBytesSentByFinish(sends, finish->ms);
    }
  }
  const RunFigures figures = ComputeRunFigures(figures_of, facts);
  const RobotFigures& totals = figures.totals;
  const bool finished = figures.finished;
  const uint64_t finish_ms = figures.finish_ms;
  const uint64_t accepted = totals.proofs_accepted, sent = totals.proofs_sent, sent_paper = totals.paper_bytes_sent;
  const uint64_t wire = totals.wire_bytes_sent, rejected = totals.proofs_rejected;
  const uint64_t refused_by_robots = totals.samples_refused, proof_bytes_end = totals.proof_bytes_sent;
  const uint64_t overheard = totals.overheard_accepted, notices = totals.notices_sent;
  const uint64_t suspensions = totals.suspensions;
  const double ie = figures.equitability, ie_performers = figures.equitability_performers;
  const uint64_t ac_end = figures.ac_end_bytes, ac_ul = figures.ac_ul_bytes, ac = figures.ac_bytes;
  const bool timed_out = !all_done && Clock::now() - wall_start > std::chrono::seconds(o.wall_timeout_s);
  const bool at_finish = figures.accepted_at_finish.has_value();
  const uint64_t accepted_at_finish = figures.accepted_at_finish.value_or(0);
  const char* ac_counted_at = at_finish ? "F_t" : "end";
  const bool sent_by_finish = figures.proof_bytes_at_finish.has_value();
  const uint64_t ac_sent = figures.ac_sent_bytes;
  const char* mode = o.speed > 0 ? "realtime" : "lockstep";
  json record{{"mission", o.mission_path},
              {"kind", kind},
              {"root", tree.root().hex()},
              {"n", n},
              {"robots", o.robots},
              {"seed", o.seed},
              {"mode", mode},
              {"sequential", o.sequential},
              {"protocol", o.protocol},
              {"domain", o.domain},
              {"finished", finished},
              {"F_t_s", finished ? json(finish_ms / 1000.0) : json(nullptr)},
              {"time_cap_s", o.time_cap_s},
              {"profile", profile->name},
              {"simulated_s", simulated_ms / 1000.0},
              {"wall_s", std::chrono::duration<double>(Clock::now() - wall_start).count()},
              {"every_robot_holds_all", every_robot_all},
              {"until", o.until},
              {"arena_side_m", o.arena_side_m > 0 ? o.arena_side_m : static_cast<double>(profile->world.arena.side_m)},
              {"mission_held_s", mission_held_s},
              {"bridge_matched_s", bridge_matched_s},
              {"world_wall_s", world_wall_s},
              {"dds_heartbeat_ms", network.heartbeat_interval_ms},
              {"dds_lease_ms", *network.lease_ms},
              {"dds_cell_size_m", o.cell_size_m},
              {"radio", o.radio},
              {"tree_server", tree_server ? TreeServerJson(*tree_server) : json(nullptr)},
              {"daemon_cpu_s", cpu},
              {"bridge_cpu_s", bridge_cpu_s},
              {"daemon_cpu_per_sim_s",
               cpu_sim_s > 0 && !cpu.empty()
                   ? json{{"mean", cpu_sum / cpu.size() / cpu_sim_s}, {"max", cpu_max / cpu_sim_s}}
                   : json(nullptr)},
              {"AC_bytes", ac},
              {"AC_counted_at", ac_counted_at},
              {"AC_end_bytes", ac_end},
              {"AC_ul_bytes", ac_ul},
              {"proofs_accepted", accepted},
              {"proofs_accepted_at_F_t", at_finish ? json(accepted_at_finish) : json(nullptr)},
              {"proofs_sent", sent},
              {"proofs_sent_paper_bytes", sent_paper},
              {"bytes_sent", wire},
              {"proofs_rejected", rejected},
              {"AC_sent_bytes", ac_sent},
              {"AC_sent_counted_at", sent_by_finish ? "F_t" : "end"},
              {"proof_bytes_sent", proof_bytes_end},
              {"overheard_accepted", overheard},
              {"applied_per_reply", sent ? json(static_cast<double>(accepted) / static_cast<double>(sent)) : json(nullptr)},
              {"notices_sent", notices},
              {"suspensions", suspensions},
              {"I_e", std::isnan(ie) ? json(nullptr) : json(ie)},
              {"I_e_performers", std::isnan(ie_performers) ? json(nullptr) : json(ie_performers)},
              {"world_deliveries", seen.world.deliveries},
              {"samples_refused_by_robots", refused_by_robots},
              {"samples_refused_by_observer", trust->refused()},
              {"per_robot", per_robot},
              {"view", kViewPlaceholder}};
  const std::string record_text = RecordText(record, recorder.ToJson());
  if (auto s = WriteFileAtomic(dir + "/run.json", record_text); !s.ok()) {
    PrintError("cannot write the run record: " + s.error());
    return kExitUsage;
  }
  std::string picture_note;
  if (auto world = ReadFileText(dir + "/world.json"); world.ok()) {
    auto svg = RenderRunSvg(*mission, json::parse(*world, nullptr, false), record);
    if (svg.ok() && WriteFileAtomic(dir + "/run.svg", *svg).ok()) picture_note = dir + "/run.svg";
  }
  if (o.json) {
    std::cout << record_text;
  } else {
    std::printf("mission      %s (%s, n = %llu), %zu robots, seed %llu, %s\n", o.mission_path.c_str(), kind.c_str(),
                static_cast<unsigned long long>(n), o.robots, static_cast<unsigned long long>(o.seed),
                o.speed > 0 ? "real time" : (o.sequential ? "lockstep, robot by robot" : "lockstep"));
    if (finished) {
      std::printf("F_t          %.1f s simulated (before the time cap of %.0f s)\n", finish_ms / 1000.0, o.time_cap_s);
    } else {
      std::printf("F_t          not finished (time cap %.0f s)\n", o.time_cap_s);
    }
    std::printf("all synced   %s\n", every_robot_all ? "yes: every robot holds all n operations" : "no");
    std::printf("AC           %llu bytes %s by the paper's accounting (AC_ul = %llu); %llu at the end\n",
                static_cast<unsigned long long>(ac), at_finish ? "at F_t" : "over the whole run",
                static_cast<unsigned long long>(ac_ul), static_cast<unsigned long long>(ac_end));
    std::printf("proofs       %llu accepted%s, %llu sent\n", static_cast<unsigned long long>(accepted),
                at_finish ? (" (" + std::to_string(accepted_at_finish) + " by F_t)").c_str() : "",
                static_cast<unsigned long long>(sent));
    std::printf("AC_sent      %llu proof bytes really sent %s (evidence%s), %llu in all; %llu proofs applied from "
                "overheard replies, %.2f applied per reply sent\n",
                static_cast<unsigned long long>(ac_sent), sent_by_finish ? "by F_t" : "over the whole run",
                tree.scheme() == TreeScheme::kPaper ? " and paths" : " alone between tree-holding robots",
                static_cast<unsigned long long>(proof_bytes_end), static_cast<unsigned long long>(overheard),
                sent ? static_cast<double>(accepted) / static_cast<double>(sent) : 0.0);
    std::printf("peers        %llu suspensions (of any robot, by any robot), %llu busy/answered/nothing notices\n",
                static_cast<unsigned long long>(suspensions), static_cast<unsigned long long>(notices));
    std::printf("bytes sent   %llu on the wire (every message), %llu proofs rejected\n",
                static_cast<unsigned long long>(wire), static_cast<unsigned long long>(rejected));
    std::printf("trust        %llu sample(s) dropped at the trust boundary by the robots (from senders not enrolled, or "
                "not heard from yet; forged, replayed, garbled), %llu by this run\n",
                static_cast<unsigned long long>(refused_by_robots), static_cast<unsigned long long>(trust->refused()));
    if (std::isnan(ie)) std::printf("I_e          undefined for one robot\n");
    else std::printf("I_e          %.3f (S = R_n); %.3f over the robots that performed an operation\n", ie, ie_performers);
    std::printf("operations   ");
    for (const auto& [id, r] : seen.robots) std::printf("r%u:%llu ", id, static_cast<unsigned long long>(r.operations_performed));
    std::printf("\nrecord       %s/run.json%s%s\n", dir.c_str(), picture_note.empty() ? "" : ", picture ", picture_note.c_str());
  }
  if (live) {
    // The record is written: the page may stay on the final state a while.
    std::fflush(stdout);
    const auto linger_end = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                               std::chrono::duration<double>(o.view_linger_s));
    while (Clock::now() < linger_end && !g_interrupted) {
      std::this_thread::sleep_for(milliseconds(100));
      live->Tick(/*now=*/true);
    }
    live->server().Stop();
  }
  if (finished && (every_robot_all || o.until == "finished")) return kExitOk;
  // Say why not, in one line: the exit code alone cannot.
  if (g_interrupted) {
    PrintError("interrupted before the mission was finished; the record so far is in " + dir + "/run.json");
    return kExitInterrupted;
  }
  if (timed_out) PrintError("gave up after --timeout-s " + std::to_string(o.wall_timeout_s) + " s of wall time");
  else if (!finished) PrintError("the mission was not finished within the time cap of " + std::to_string(o.time_cap_s) + " simulated s");
  else PrintError("the mission was finished but not every robot holds all " + std::to_string(n) + " operations");
  return kExitNegative;
}

}  // namespace

void RegisterRunCommand(CLI::App& app) {
  auto o = std::make_shared<RunOptions>();
  CLI::App* run = app.add_subcommand(
      "run", "Run a simulated swarm on this machine: one swarmd per robot and the sim-bridge over DDS on loopback");
  run->add_option("--mission", o->mission_path, "Mission file (foraging or maze)")->required()->check(CLI::ExistingFile);
  run->add_option("--robots", o->robots, "Number of robots")->capture_default_str()->check(UnsignedRange(1, kMaxRobots));
  run->add_option("--protocol", o->protocol,
                  "The robots' exchange: current, or baseline (before evidence-only and overheard replies), as "
                  "`swarmctl experiment --protocol`")
      ->check(CLI::IsMember({"current", "baseline"}))
      ->capture_default_str();
  run->add_option("--seed", o->seed, "Seed of the world and the robots' random walks")
      ->capture_default_str()
      ->check(UnsignedRange(0, UINT64_MAX));
  auto* lock = run->add_flag("--lockstep", o->lockstep, "Advance a tick when every robot has answered (the default)");
  auto* chunks = run->add_flag("--chunks", o->chunks,
                               "The default: push the signed head only and serve the tree in chunks while the run "
                               "lasts, as `swarmctl push` (robots fetch it from this process and from each other)");
  run->add_flag("--whole-tree", o->whole_tree,
                "Push the whole tree file in the signed announcement instead, as `swarmctl push --whole-tree`")
      ->excludes(chunks);
  auto* seq = run->add_flag("--sequential", o->sequential,
                            "Lockstep robot by robot: robot N+1 senses after robot N's action, as the in-process runner");
  run->add_option("--speed", o->speed, "Real time times this instead of lockstep")
      ->excludes(lock)
      ->excludes(seq)
      ->check(RealRange(0.001, 1000.0));
  run->add_option("--domain", o->domain, "DDS domain id for this run")->capture_default_str()->check(UnsignedRange(0, 232));
  run->add_option("--out", o->out_dir,
                  "Directory for logs, the run record and the picture (default runs/KIND-R-seedS): created, or "
                  "refilled if an earlier run made it; a non-empty directory of anything else needs --force");
  run->add_flag("--force", o->force, "Write into a non-empty --out directory that no run made (nothing is removed)");
  run->add_option("--time-cap-s", o->time_cap_s,
                  "Time cap TC, simulated seconds (default: the profile's; 5100 without --profile)")
      ->check(RealRange(0.001, 1e9));
  auto* side = run->add_option("--arena-side", o->arena_side_m,
                               "Side of the square arena, m (default the profile's, 2.5 without one): the 5 x 5 "
                               "cells grow with it, as `swarmctl experiment --arena-side`; for runs at a fixed "
                               "density, e.g. 2.5 x sqrt(R / 16) for R robots");
  side->check(RealRange(0.1, 1000.0));
  run->add_option("--cell-size", o->cell_size_m,
                  "Side of a DDS partition cell, m, for every swarmd (swarmd --cell-size): a robot hears the 3 x 3 "
                  "cells around its own, so it must be at least C_range. Default: one cell for the whole arena "
                  "(twice its side), as each cell change costs every participant of the swarm (DDS discovery is "
                  "all-to-all) more than the beacons the cells keep out, at the sizes measured in docs/scale.md")
      ->check(RealRange(0.001, 1e6));
  run->add_option("--radio", o->radio,
                  "How beacons, queries and proofs travel: bridge, by the bridge's radio: each robot's ride in its "
                  "MotionCommand and the bridge passes them, in their Perceptions, only to the robots within C_range "
                  "(swarmd --radio bridge, sim-bridge --radio-range), so a daemon's cost follows its neighbours, not "
                  "the swarm (docs/scale.md); dds, on their topics, as real robots without a bridge do (every robot "
                  "of a partition cell hears every beacon of it, every query and proof of the swarm, and drops what "
                  "comes from beyond C_range)")
      ->check(CLI::IsMember({"dds", "bridge"}))
      ->capture_default_str();
  auto* profile = run->add_option("--profile", o->profile_path,
                                  "World profile (missions/profiles/*.json): every setting of the world, the robots' "
                                  "range and loss and the controllers, given to sim-bridge and every swarmd (default: "
                                  "the built-in paper-text settings)");
  profile->check(CLI::ExistingFile);
  side->excludes(profile);  // the bridge takes the arena from the profile whole
  run->add_option("--until", o->until,
                  "synced: run until every robot holds every operation (or the time cap); finished: stop at F_t, "
                  "once the mission is finished, without waiting for the robots still catching up (the paper's runs "
                  "end at F_t; exit 0 then needs only the mission finished)")
      ->check(CLI::IsMember({"synced", "finished"}))
      ->capture_default_str();
  run->add_option("--timeout-s", o->wall_timeout_s, "Give up after this much wall time")
      ->capture_default_str()
      ->check(CLI::Range(1, 7 * 24 * 3600));
  run->add_flag("--json", o->json, "Print the run record as JSON");
  run->add_flag("--quiet", o->quiet, "No progress line");
  run->add_flag("--view", o->view, "Serve the live view during the run and print its URL (swarmctl view's page)");
  run->add_option("--view-listen", o->view_listen, "With --view: ADDR:PORT to serve on (port 0: any free one)")
      ->capture_default_str();
  run->add_option("--view-linger-s", o->view_linger_s,
                  "With --view: keep serving the final state this long after the run (Ctrl-C ends it sooner)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 86400.0));
  run->callback([o] { ExitCode() = RunSwarm(*o); });
}

}  // namespace swarmproof::swarmctl
