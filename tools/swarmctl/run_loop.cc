#include "tools/swarmctl/run_loop.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <thread>

#include <nlohmann/json.hpp>

#include "platform/command_line.h"
#include "platform/credentials.h"
#include "platform/dds/contract.h"
#include "platform/dds/sealed_codec.h"
#include "platform/process.h"
#include "tools/swarmctl/mission_io.h"
#include "view/arena.h"

namespace swarmproof::swarmctl {
namespace {

using std::chrono::milliseconds;

// Waiting for the robots (heard, known, holding the pushed mission) gives
// up after this long without one more robot.
constexpr auto kStallLimit = std::chrono::seconds(30);

// Robots started at once, before waiting until all started so far are heard.
constexpr size_t kSpawnBatch = 10;

// How long the last statuses are taken for once the world has ended.
constexpr milliseconds kSettle{800};

volatile sig_atomic_t g_interrupted = 0;
void OnInterrupt(int) { g_interrupted = 1; }

// Each robot daemon's CPU time so far (0 for one that cannot be read).
std::vector<double> DaemonCpuSeconds(const Children& children) {
  std::vector<double> cpu;
  for (pid_t p : children.robots()) {
    const auto used = ProcessCpuSeconds(p);
    cpu.push_back(used.ok() ? *used : 0.0);
  }
  return cpu;
}

// The progress line's figures, from what was heard.
struct Progress {
  uint64_t best = 0;    // operations the most advanced robot holds
  uint64_t synced = 0;  // robots holding every operation
  uint64_t proofs = 0;  // proofs accepted
  bool finished = false;  // a robot holds all n and one reports the finish
};

Progress ProgressOf(const Observed& seen, uint64_t n) {
  Progress p;
  for (const auto& [id, r] : seen.robots) {
    p.best = std::max(p.best, r.index);
    p.synced += r.index == n ? 1 : 0;
    p.proofs += r.proofs_received;
  }
  p.finished = p.best == n && std::any_of(seen.robots.begin(), seen.robots.end(),
                                          [](const auto& kv) { return kv.second.finished_ms > 0; });
  return p;
}

// Until count() reaches `target`, giving up after kStallLimit without it
// growing.
Wait UntilCount(std::function<size_t()> count, size_t target) {
  Wait w;
  w.done = [count, target] { return count() >= target; };
  w.progress = std::move(count);
  w.stall = kStallLimit;
  return w;
}

}  // namespace

void CatchInterrupts() {
  signal(SIGINT, OnInterrupt);
  signal(SIGTERM, OnInterrupt);
}

bool Interrupted() { return g_interrupted != 0; }

int RunObserver::Open(const RunPlan& plan, const Operator& op, std::unique_ptr<RunObserver>* out) {
  out->reset(new RunObserver(plan));
  return (*out)->Start(op);
}

int RunObserver::Start(const Operator& op) {
  const RunOptions& o = plan_.o;
  auto domain = dds::Domain::Create(o.domain, plan_.network);
  if (!domain.ok()) {
    PrintError("DDS domain " + std::to_string(o.domain) + ": " + domain.error());
    return kExitUsage;
  }
  domain_.emplace(std::move(domain).value());
  const dds::Participant& participant = domain_->participant();
  using dds::Topic;
  Status made = dds::Emplace(status_topic_, Topic<swarmproof_wire_RobotStatus>::Create(participant), "status");
  if (made.ok()) made = dds::Emplace(world_topic_, Topic<swarmproof_wire_WorldStatus>::Create(participant), "world");
  if (made.ok()) {
    made = dds::Emplace(mission_topic_, Topic<swarmproof_wire_MissionAnnouncement>::Create(participant), "mission");
  }
  if (!made.ok()) {
    PrintError("cannot create DDS topics");
    return kExitUsage;
  }
  auto trust = SwarmTrust::Open(participant, op.pub, o.domain);
  if (!trust.ok()) {
    PrintError(trust.error());
    return kExitNegative;
  }
  trust_.emplace(std::move(trust).value());
  // Every participant is given the roster (credentials/): with a hundred
  // starting at once, their credentials took minutes to cross DDS.
  for (const Credential& c : op.enrolled) (void)trust_->keyring().Admit(c, UnixNowMs());
  made = dds::Emplace(status_reader_, dds::ContractReader(*status_topic_), "status reader");
  if (made.ok()) made = dds::Emplace(world_reader_, dds::ContractReader(*world_topic_), "world reader");
  if (made.ok()) made = dds::Emplace(mission_writer_, dds::ContractWriter(*mission_topic_), "mission writer");
  if (!made.ok()) {
    PrintError("cannot create DDS readers and writers");
    return kExitUsage;
  }
  // The head instead of the tree (unless --whole-tree), and the tree served
  // in chunks for as long as the run lasts (tools/swarmctl/tree_server.h).
  if (!o.whole_tree) {
    made = dds::Emplace(head_topic_, dds::Topic<swarmproof_wire_MissionHead>::Create(participant), "head topic");
    if (made.ok()) made = dds::Emplace(head_writer_, dds::ContractWriter(*head_topic_), "head writer");
    auto server = TreeServer::Create(participant, op.key, plan_.tree, uint64_t{7} * 24 * 3600 * 1000);
    if (!made.ok() || !server.ok()) {
      PrintError("cannot serve the tree in chunks: " + (made.ok() ? server.error() : made.error()));
      return kExitUsage;
    }
    tree_server_ = std::move(server).value();
  }
  // What the view shows, recorded (compactly) for its replay; with --view,
  // shown live too. The run is the operator: it holds the plaintext, so its
  // live view labels; the record never keeps a label.
  const Mission& mission = plan_.mission;
  view::ArenaInfo arena =
      view::MakeArena(&mission, mission.kind == MissionKind::kMaze, SimulatorTasks(mission, o.robots, o.seed));
  if (o.arena_side_m > 0) arena.side_m = o.arena_side_m;
  recorder_.emplace(arena);
  if (!o.view) return kExitOk;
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
  live_ = std::move(started).value();
  // On stderr, at once (stdout is the record's, at the end): a line to read, or with --json one object.
  if (o.json) std::cerr << nlohmann::json{{"view_url", live_->server().url()}}.dump() << std::endl;
  else std::cerr << "run: view at " << live_->server().url() << std::endl;
  signal(SIGPIPE, SIG_IGN);  // a page that goes away is a failed write, not the end
  return kExitOk;
}

void RunObserver::Poll() {
  if (tree_server_) tree_server_->Serve();
  trust_->Poll();
  if (auto b = dds::TakeOpened(*status_reader_, 256, trust_->keyring(), trust_->Me()); b.ok()) {
    trust_->Count(*b);
    for (auto& r : b->messages) {
      recorder_->Add(SampleOf(r.message));
      if (live_) live_->Add(r.message);
      seen_.robots[r.message.robot] = r.message;
    }
  }
  if (auto b = dds::TakeOpened(*world_reader_, 16, trust_->keyring(), trust_->Me()); b.ok()) {
    trust_->Count(*b);
    for (auto& w : b->messages) {
      recorder_->Add(SampleOf(w.message));
      if (live_) live_->Add(w.message);
      seen_.world = w.message;
      seen_.world_heard = true;
    }
  }
  if (live_) live_->Tick();
}

Status RunObserver::Push(const Operator& op) {
  if (head_writer_) return dds::EncodeAndWrite(*head_writer_, op.head);
  return dds::EncodeAndWrite(*mission_writer_, op.announcement);
}

size_t RunObserver::robots_holding_mission() const {
  size_t k = 0;
  for (const auto& [id, r] : seen_.robots) k += r.root == plan_.tree->root() ? 1 : 0;
  return k;
}

size_t RunObserver::robots_known_to_tree_server() const {
  return tree_server_ ? tree_server_->robots_known() : plan_.o.robots;
}

WaitEnd WaitOnProgress(RunObserver& observer, const Wait& wait) {
  size_t reached = wait.progress ? wait.progress() : 0;
  auto last_progress = RunClock::now();
  for (;;) {
    observer.Poll();
    if (wait.after_poll) wait.after_poll();
    if (const size_t now_reached = wait.progress ? wait.progress() : 0; now_reached > reached) {
      reached = now_reached;
      last_progress = RunClock::now();
    }
    if (wait.done && wait.done()) return WaitEnd::kDone;
    if (wait.interruptible && Interrupted()) return WaitEnd::kInterrupted;
    const auto now = RunClock::now();
    if (now - last_progress >= wait.stall) return WaitEnd::kStalled;
    if (now > wait.deadline) return WaitEnd::kDeadline;
    std::this_thread::sleep_for(milliseconds(50));
  }
}

int StartRobots(const RunPlan& plan, RunObserver& observer, Children& children) {
  const RunOptions& o = plan.o;
  if (!o.quiet) std::cerr << "run: starting " << o.robots << " swarmd processes on DDS domain " << o.domain << "\n";
  for (size_t r = 1; r <= o.robots; ++r) {
    if (Status s = children.Start(plan, r); !s.ok()) {
      PrintError(s.error());
      return kExitUsage;
    }
    if (r % kSpawnBatch != 0 && r != o.robots) continue;
    (void)WaitOnProgress(observer, UntilCount([&] { return observer.seen().robots.size(); }, r));
  }
  return kExitOk;
}

int PushMission(const RunPlan& plan, const Operator& op, RunObserver& observer, double* held_s) {
  const size_t robots = plan.o.robots;
  // In chunks, the server answers only robots whose credentials it holds:
  // wait for all of them (on progress, as below) before pushing, or the last
  // to be discovered ask in vain and wait out their timeouts.
  if (observer.tree_server()) {
    (void)WaitOnProgress(observer, UntilCount([&] { return observer.robots_known_to_tree_server(); }, robots));
  }
  // Push, and wait until every robot holds the mission before the world starts.
  if (Status s = observer.Push(op); !s.ok()) {
    PrintError("cannot push the mission: " + s.error());
    return kExitUsage;
  }
  // Discovery and the push take longer the more robots there are, so the
  // wait is on progress: it gives up only when no further robot has been
  // seen holding the mission for the stall limit.
  const auto push_start = RunClock::now();
  const auto holding = [&] { return observer.robots_holding_mission(); };
  if (WaitOnProgress(observer, UntilCount(holding, robots)) != WaitEnd::kDone) {
    PrintError("only " + std::to_string(holding()) + " of " + std::to_string(robots) +
               " robots were seen holding the mission, none more in the last " +
               std::to_string(std::chrono::seconds(kStallLimit).count()) + " s; see " + plan.dir + "/swarmd-*.log");
    return kExitNegative;
  }
  *held_s = std::chrono::duration<double>(RunClock::now() - push_start).count();
  return kExitOk;
}

int RunWorld(const RunPlan& plan, RunObserver& observer, Children& children, WorldRun* run) {
  const RunOptions& o = plan.o;
  const uint64_t n = plan.n;
  if (!o.quiet) {
    std::cerr << "run: every robot holds mission " << plan.tree->root().hex().substr(0, 12) << " (" << n
              << " operations); starting the world\n";
  }
  if (Status s = children.Start(plan, kBridge); !s.ok()) {
    PrintError(s.error());
    return kExitUsage;
  }
  run->wall_start = RunClock::now();
  const bool on_terminal = isatty(STDERR_FILENO) == 1;
  auto last_print = RunClock::now();
  uint64_t cpu_start_sim_ms = 0;
  const Observed& seen = observer.seen();
  bool ended = false;
  const auto follow = [&] {
    if (run->cpu_at_start.empty() && seen.world_heard) {
      run->cpu_at_start = DaemonCpuSeconds(children);
      cpu_start_sim_ms = seen.world.time_ms;
    }
    const Progress p = ProgressOf(seen, n);
    run->all_done = p.synced == o.robots;
    const bool capped = seen.world_heard && seen.world.time_cap_reached;
    const bool bridge_gone = !ProcessRunning(children.bridge());
    // A line redrawn with \r only on a terminal; in a pipe, nothing.
    if (!o.quiet && on_terminal && (RunClock::now() - last_print > milliseconds(1000) || run->all_done)) {
      std::fprintf(stderr,
                   "\rrun: t = %7.1f s simulated | operations %3llu/%llu | robots holding all %3llu/%zu | proofs %5llu",
                   seen.world.time_ms / 1000.0, static_cast<unsigned long long>(p.best),
                   static_cast<unsigned long long>(n), static_cast<unsigned long long>(p.synced), o.robots,
                   static_cast<unsigned long long>(p.proofs));
      std::fflush(stderr);
      last_print = RunClock::now();
    }
    ended = run->all_done || (o.until == "finished" && p.finished) || capped || bridge_gone;
  };
  Wait world;
  world.done = [&] { return ended; };
  world.deadline = run->wall_start + std::chrono::seconds(o.wall_timeout_s);
  world.after_poll = follow;
  (void)WaitOnProgress(observer, world);
  if (!o.quiet && on_terminal) std::fprintf(stderr, "\n");
  // The world's share of each daemon's CPU, taken before the settle below
  // (in lockstep the world runs on during it) and measured against the
  // simulated time seen so far.
  run->cpu_at_end = DaemonCpuSeconds(children);
  run->cpu_sim_s = (seen.world.time_ms - std::min(seen.world.time_ms, cpu_start_sim_ms)) / 1000.0;
  const auto bridge_cpu = ProcessCpuSeconds(children.bridge());
  run->bridge_cpu_s = bridge_cpu.ok() ? *bridge_cpu : 0.0;
  // Last statuses, even after an interruption, then stop everything.
  Wait settle;
  settle.deadline = RunClock::now() + kSettle;
  settle.interruptible = false;
  (void)WaitOnProgress(observer, settle);
  children.StopAll();
  if (observer.live()) observer.live()->Tick(/*now=*/true);  // the final state, to every page
  return kExitOk;
}

}  // namespace swarmproof::swarmctl
