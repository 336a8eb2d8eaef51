// swarmctl run, the run loop: this process's side of the swarm while it
// runs, and every wait of the run.
//
// It owns the DDS domain swarmctl takes part in (its topics, the trust
// boundary, the mission's push and, unless --whole-tree, the tree served in
// chunks), what it has heard of the robots and the world (Observed), the
// view's record and, with --view, the live view. Every wait (the robots
// heard as they start, the tree server knowing them, the mission held, the
// world running, the last statuses) is one WaitOnProgress: a predicate,
// progress, a time-out and the operator's interruption.
//
// It may touch DDS, the view's server, stderr (the progress lines and the
// errors that stop the run) and the children (starting them through
// Children, their liveness and CPU time); it writes no file (run_report.h
// writes the record).
#ifndef SWARMPROOF_TOOLS_SWARMCTL_RUN_LOOP_H_
#define SWARMPROOF_TOOLS_SWARMCTL_RUN_LOOP_H_

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "platform/dds/codec.h"
#include "platform/dds/entities.h"
#include "tools/swarmctl/live_view.h"
#include "tools/swarmctl/run_launch.h"
#include "tools/swarmctl/tree_server.h"
#include "tools/swarmctl/trust_io.h"
#include "view/view_record.h"

namespace swarmproof::swarmctl {

using RunClock = std::chrono::steady_clock;

// From now on SIGINT and SIGTERM end the waits (Interrupted()) instead of
// the process, so that the run stops its children and writes its record.
void CatchInterrupts();
bool Interrupted();

// The last of what every robot and the bridge sent, as opened at the trust
// boundary.
struct Observed {
  std::map<RobotId, dds::StatusReport> robots;
  dds::WorldStatusReport world;
  bool world_heard = false;
};

// swarmctl's participant in the run's domain. Not movable: its readers and
// writers hold its domain's participant.
class RunObserver {
 public:
  // Joins the domain, opens the trust boundary (the operator's key, every
  // enrolled credential admitted), and starts the tree server and, with
  // --view, the live view. Returns kExitOk, or the exit code after printing
  // why not. REQUIRES: plan and op outlive the observer
  static int Open(const RunPlan& plan, const Operator& op, std::unique_ptr<RunObserver>* out);
  RunObserver(const RunObserver&) = delete;
  RunObserver& operator=(const RunObserver&) = delete;

  // Serves the tree's chunks asked for and takes what arrived: only what
  // enrolled robots and the enrolled bridge sealed counts, so a forged
  // status cannot end the run or change its figures.
  void Poll();
  // The signed head, or with --whole-tree the whole announcement.
  Status Push(const Operator& op);

  const Observed& seen() const { return seen_; }
  size_t robots_holding_mission() const;
  // Robots whose credentials the tree server holds (all of them without one).
  size_t robots_known_to_tree_server() const;
  const TreeServer* tree_server() const { return tree_server_.get(); }
  uint64_t refused() const { return trust_->refused(); }
  const view::Recorder& recorder() const { return *recorder_; }
  LiveView* live() { return live_.get(); }

 private:
  explicit RunObserver(const RunPlan& plan) : plan_(plan) {}
  int Start(const Operator& op);

  const RunPlan& plan_;
  // In the order made, so that each is destroyed before what it was made from.
  std::optional<dds::Domain> domain_;
  std::optional<dds::Topic<swarmproof_wire_RobotStatus>> status_topic_;
  std::optional<dds::Topic<swarmproof_wire_WorldStatus>> world_topic_;
  std::optional<dds::Topic<swarmproof_wire_MissionAnnouncement>> mission_topic_;
  std::optional<SwarmTrust> trust_;
  std::optional<dds::Reader<swarmproof_wire_RobotStatus>> status_reader_;
  std::optional<dds::Reader<swarmproof_wire_WorldStatus>> world_reader_;
  std::optional<dds::Writer<swarmproof_wire_MissionAnnouncement>> mission_writer_;
  std::optional<dds::Topic<swarmproof_wire_MissionHead>> head_topic_;
  std::optional<dds::Writer<swarmproof_wire_MissionHead>> head_writer_;
  std::unique_ptr<TreeServer> tree_server_;
  std::optional<view::Recorder> recorder_;
  std::unique_ptr<LiveView> live_;
  Observed seen_;
};

// What a wait waits for. Every 50 ms it polls the observer, then calls
// after_poll, then ends as soon as one of its ends is reached.
struct Wait {
  std::function<bool()> done;        // what is waited for; none: only a time-out ends the wait
  std::function<size_t()> progress;  // grows as the wait nears its end; none: no stall
  RunClock::duration stall = RunClock::duration::max();  // give up after this long without progress
  RunClock::time_point deadline = RunClock::time_point::max();
  bool interruptible = true;  // false: it runs on after an interruption
  std::function<void()> after_poll;
};
enum class WaitEnd { kDone, kInterrupted, kStalled, kDeadline };
WaitEnd WaitOnProgress(RunObserver& observer, const Wait& wait);

// Starts the robots, a few at a time: a hundred participants discovering
// each other at once lose discovery traffic and take minutes to see each
// other, so each batch waits (on progress) until every robot so far is
// heard. Returns kExitOk, or the exit code after printing why not.
int StartRobots(const RunPlan& plan, RunObserver& observer, Children& children);

// Pushes the mission and waits until every robot holds it, on progress;
// `held_s` is how long that took. Returns kExitOk, or the exit code after
// printing why not.
int PushMission(const RunPlan& plan, const Operator& op, RunObserver& observer, double* held_s);

// What the world's run measured, for the report.
struct WorldRun {
  double mission_held_s = 0;
  RunClock::time_point wall_start;  // the bridge started
  bool all_done = false;            // every robot was seen holding every operation
  // Each daemon's CPU time at the first WorldStatus (the bridge's own
  // discovery of the robots, before its first tick, is not the world's) and
  // when the loop ended, and the simulated time between.
  std::vector<double> cpu_at_start, cpu_at_end;
  double cpu_sim_s = 0;
  double bridge_cpu_s = 0;
};

// Starts the bridge and follows the world (a progress line on a terminal)
// until every robot holds every operation, the mission is finished (--until
// finished), the time cap, the bridge's end, the wall-time limit or an
// interruption; then takes the last statuses and stops every child.
// Returns kExitOk, or the exit code after printing why not.
int RunWorld(const RunPlan& plan, RunObserver& observer, Children& children, WorldRun* run);

}  // namespace swarmproof::swarmctl

#endif  // SWARMPROOF_TOOLS_SWARMCTL_RUN_LOOP_H_
