// swarmctl run, the launch: what the run is and what it starts.
//
// It owns the run's plan (the command line resolved against the world
// profile, the mission and its tree, the DDS timings), the run's directory
// as the robots and the bridge read it (mission.tree, operator.pub and
// operator.key, credentials/: the run is its own operator and certificate
// authority), and the processes the run starts: every child's command line
// is built by ChildArgv alone, so swarmd and sim-bridge are always given the
// same world, seed, timings and roster.
//
// It may touch the filesystem under the run's directory and start and stop
// processes; it holds no DDS entity (run_loop.h does) and prints nothing but
// the errors that stop the run.
#ifndef SWARMPROOF_TOOLS_SWARMCTL_RUN_LAUNCH_H_
#define SWARMPROOF_TOOLS_SWARMCTL_RUN_LAUNCH_H_

#include <sys/types.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "crypto/ed25519.h"
#include "mission/announcement.h"
#include "mission/mission.h"
#include "mission/mission_tree.h"
#include "platform/dds/config.h"
#include "profile/world_profile.h"
#include "trust/credential.h"
#include "util/result.h"

namespace swarmproof::swarmctl {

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

// swarmctl run starts one swarmd per robot; the arena has room for this many.
inline constexpr size_t kMaxRobots = 100;

// The run, decided before anything starts.
// Invariants: o.time_cap_s > 0; o.cell_size_m >= profile.sync.comm_range_m;
// o.profile_path is empty or absolute; the mission is foraging or maze and
// o.robots can complete it; dir exists and holds mission.tree.
struct RunPlan {
  RunOptions o;
  WorldProfile profile;
  Mission mission;
  std::string kind;  // "foraging" or "maze"
  std::string dir;   // the run's directory
  std::shared_ptr<const MissionTree> tree;
  uint64_t n = 0;  // operations
  // Every participant of the run (the robots, the bridge, swarmctl)
  // heartbeats and leases at the swarm's timings (platform/dds/config.h).
  dds::NetworkConfig network;
  // Where the bridge's world puts each robot at its start, "x,y" (empty
  // when that world cannot be made).
  std::vector<std::string> start_positions;
};

// Resolves `given`, loads the profile and the mission, prepares the run's
// directory (platform/output_file.h's rules) and writes the tree file.
// Returns kExitOk, or the exit code after printing why the run cannot start.
int PlanRun(const RunOptions& given, RunPlan* plan);

// The run's operator: a fresh key that signs the mission and enrolls every
// participant.
struct Operator {
  Ed25519PrivateKey key{};
  Ed25519PublicKey pub{};
  MissionAnnouncement announcement;  // the whole tree (--whole-tree)
  HeadAnnouncement head;             // the head, the tree then served in chunks
  std::vector<Credential> enrolled;  // robots 1..R (serials 1..R), then the bridge (serial R + 1)
};

// Makes the operator key, writes operator.pub and operator.key (0600, for
// `swarmctl revoke` during the run), signs both announcements and enrolls
// every participant under credentials/. Returns kExitOk, or the exit code
// after printing why not.
int MakeOperator(const RunPlan& plan, Operator* op);

// The bridge, where ChildArgv and Children::Start take a robot's number.
inline constexpr size_t kBridge = 0;

// The command line of robot `child` (1..R: swarmd) or of kBridge
// (sim-bridge). REQUIRES: child <= plan.o.robots
std::vector<std::string> ChildArgv(const RunPlan& plan, size_t child);

// Everything the run started, stopped on every way out.
class Children {
 public:
  Children() = default;
  Children(const Children&) = delete;
  Children& operator=(const Children&) = delete;
  ~Children() { StopAll(); }

  // Starts `child` (as ChildArgv), its output in the run's directory
  // (swarmd-N.log, sim-bridge.log). REQUIRES: robots start in order, 1 first
  Status Start(const RunPlan& plan, size_t child);
  // The bridge, then every robot (each told at once, then each waited for).
  void StopAll();

  const std::vector<pid_t>& robots() const { return robots_; }
  pid_t bridge() const { return bridge_; }

 private:
  std::vector<pid_t> robots_;
  pid_t bridge_ = 0;
};

}  // namespace swarmproof::swarmctl

#endif  // SWARMPROOF_TOOLS_SWARMCTL_RUN_LAUNCH_H_
