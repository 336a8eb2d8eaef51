#include "daemon/swarmd/command_line.h"

#include <signal.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <optional>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "platform/command_line.h"
#include "platform/file_io.h"
#include "platform/credentials.h"
#include "platform/keys.h"
#include "platform/world_profile_file.h"

namespace swarmproof {
namespace {

// Robot ids are 1.. (0 is no robot); sim-bridge --robots takes up to this many.
constexpr uint64_t kMaxRobotId = 100000;

Daemon* g_daemon = nullptr;

void OnSignal(int) {
  if (g_daemon != nullptr) g_daemon->Stop();
}

std::vector<std::string> SplitCommas(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

}  // namespace

std::string DaemonDescription() {
  return "swarmd: one robot of a swarmproof swarm. It holds the robot's copy of the mission tree (hashes only), announces "
      "how far it has got, and proves completed operations to peers within communication range over DDS.\n"
      "DDS stays on loopback (127.0.0.1, no multicast) unless --interface says otherwise.";
}

void AddDaemonOptions(CLI::App& app, DaemonCommandLine* cl) {
  DaemonOptions& o = cl->options;
  auto& faults = o.link_faults;
  app.add_option("--id", o.id, "This robot's id")->required()->check(UnsignedRange(1, kMaxRobotId));
  app.add_option("--domain", o.domain, "DDS domain id (all robots of a swarm use the same)")
      ->required()
      ->check(UnsignedRange(0, 232));
  app.add_option("--credential", cl->credential_dir,
                 "This robot's credential directory (from `swarmctl enroll --role robot --id N`): its keys, and the "
                 "operator's public key, the only one whose missions and credentials it believes")
      ->required();
  app.add_option("--roster", cl->roster_dir, kRosterOptionHelp)
      ->check(CLI::ExistingDirectory);
  app.add_option("--operator-key", cl->key_path,
                 "The operator's public key (PEM); if given, it must be the one in the credential directory")
      ->check(CLI::ExistingFile);
  app.add_option("--state-dir", o.state_dir, "Directory for the durable state (mission and progress); none: keep nothing");
  app.add_option("--position", cl->position, "Start position x,y in metres, until poses arrive from the bridge");
  app.add_option("--actions", cl->actions, "Comma-separated actions this robot can perform (at least one)")
      ->capture_default_str();
  auto* range_opt = app.add_option("--comm-range", o.robot.sync.comm_range_m, "C_range: peers farther than this (m) are not heard")
      ->capture_default_str()
      ->check(RealRange(0.001, 1e6));
  app.add_option("--cell-size", o.cell_size_m, "Side of a DDS partition cell (m), at least --comm-range")
      ->capture_default_str()
      ->check(RealRange(0.001, 1e6));
  app.add_option("--radio", cl->radio,
                 "How beacons, queries and proofs travel: dds, on their topics (beacons in the cell's partition: "
                 "every robot of the cell hears them); bridge, inside this robot's MotionCommand, which the bridge "
                 "(sim-bridge --radio-range) passes only to the robots in range, as a radio would; what arrives is "
                 "stepped on with the next Perception")
      ->check(CLI::IsMember({"dds", "bridge"}))
      ->capture_default_str();
  auto* beacon_opt = app.add_option("--beacon-ms", o.robot.sync.beacon_period_ms, "Beacon period")
      ->capture_default_str()
      ->check(UnsignedRange(1, 3600000));
  app.add_option("--tick-ms", o.tick_ms, "Step period when nothing arrives")
      ->capture_default_str()
      ->check(UnsignedRange(1, 60000));
  app.add_option("--status-ms", o.status_ms, "RobotStatus period (for `swarmctl status`)")
      ->capture_default_str()
      ->check(UnsignedRange(1, 3600000));
  app.add_option("--status-sim-ms", o.status_sim_ms,
                 "Also a RobotStatus every this much of the bridge's time, for the view's trajectories (0: off)")
      ->capture_default_str()
      ->check(UnsignedRange(0, 3600000));
  app.add_option("--interface", o.network.interface,
                 "Network interface for DDS (e.g. wlan0 on a real robot); default lo")->capture_default_str();
  app.add_flag("--multicast", cl->multicast, "Use multicast discovery on --interface (real LANs only)");
  app.add_option("--peer", cl->peers, "Unicast discovery address (repeat for every robot) instead of multicast");
  app.add_option("--lease-ms", cl->lease_ms, "DDS lease: how soon a crashed peer is noticed (default 10 s)")
      ->check(CLI::Range(1, 3600000));
  app.add_option("--heartbeat-ms", cl->heartbeat_ms,
                 "DDS heartbeat interval of reliable writers, ms (default Cyclone's 100): raise it for large swarms, as `swarmctl run` does (10 ms per robot, up to 1000), since each heartbeat is a datagram to every reader")
      ->check(CLI::Range(10, 10000));
  app.add_option("--log-level", cl->log_level, "trace, debug, info, warn, error")
      ->capture_default_str()
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
  app.add_option("--controller", cl->controller,
                 "foraging or maze: the robot moves by the paper's FSM on the bridge's perceptions; none: sensor "
                 "readings complete operations directly")
      ->check(CLI::IsMember({"none", "foraging", "maze"}))
      ->capture_default_str();
  app.add_option("--protocol", cl->protocol,
                 "current: evidence-only replies, applied by every robot that overhears them, busy notices; "
                 "baseline: the exchange before them (full paths, one verifier per reply), to compare")
      ->check(CLI::IsMember({"current", "baseline"}))
      ->capture_default_str();
  app.add_option("--seed", o.robot.seed, "Seed of the controller's random walk")
      ->capture_default_str()
      ->check(UnsignedRange(0, UINT64_MAX));
  app.add_option("--profile", cl->profile_path,
                 "World profile (swarmctl run --profile): C_range, beacon period, query time-out, the loss of "
                 "received messages and the controller's constants from this file")
      ->check(CLI::ExistingFile)
      ->excludes(range_opt)
      ->excludes(beacon_opt);
  // Testing: faults in the robot's own outgoing peer messages (sync/link_faults.h).
  app.add_option("--inject-delay-ms", faults.mean_delay_ms,
                 "Testing: hold each outgoing beacon, query and proof for a random delay of this mean, ms "
                 "(exponential, in order)")
      ->check(RealRange(0, 3600000));
  cl->delay_max = app.add_option("--inject-delay-max-ms", faults.max_delay_ms,
                                   "Testing: bound on that delay, ms (default 4 x --inject-delay-ms)")
                      ->check(RealRange(0, 4 * 3600000.0));
  app.add_option("--inject-drop", faults.drop_probability, "Testing: drop each outgoing peer message with this probability")
      ->check(RealRange(0, 1));
  cl->fault_seed = app.add_option("--inject-seed", faults.seed, "Testing: seed of those faults (default from --seed, --id)")
                       ->check(UnsignedRange(0, UINT64_MAX));
}

Result<DaemonOptions> FinishDaemonOptions(DaemonCommandLine& cl) {
  DaemonOptions& o = cl.options;
  auto& faults = o.link_faults;
  // NO_COLOR (no-color.org): plain log lines even on a terminal.
  auto logger = spdlog::stderr_color_mt(
      "swarmd", std::getenv("NO_COLOR") != nullptr ? spdlog::color_mode::never : spdlog::color_mode::automatic);
  spdlog::set_default_logger(logger);
  spdlog::set_pattern("%Y-%m-%d %H:%M:%S.%e [robot " + std::to_string(o.id) + "] %^%l%$ %v");
  spdlog::set_level(spdlog::level::from_str(cl.log_level));
  spdlog::flush_on(spdlog::level::trace);

  auto loaded = LoadIdentity(cl.credential_dir, UnixNowMs(), Role::kRobot, o.id);
  if (!loaded.ok()) return loaded.failure();
  o.identity = loaded->identity;
  o.operator_key = loaded->operator_key;
  if (!cl.key_path.empty()) {
    auto key = ReadPublicKeyPem(cl.key_path);
    if (!key.ok()) return key.failure();
    if (*key != o.operator_key) {
      return Error{"--operator-key " + cl.key_path + " is not the operator who enrolled " + cl.credential_dir};
    }
  }
  if (!cl.roster_dir.empty()) {
    auto roster = LoadRoster(cl.roster_dir, o.operator_key, UnixNowMs());
    if (!roster.ok()) return roster.failure();
    o.roster = std::move(roster).value();
  }
  const auto xy = SplitCommas(cl.position);
  try {
    if (xy.size() != 2) throw std::invalid_argument("");
    o.start_position = {std::stod(xy[0]), std::stod(xy[1])};
  } catch (const std::exception&) {
    return Error{"--position must be x,y in metres, got \"" + cl.position + "\""};
  }
  if (!cl.profile_path.empty()) {
    auto profile = LoadWorldProfile(cl.profile_path);
    if (!profile.ok()) return profile.failure();
    o.robot.sync.comm_range_m = profile->sync.comm_range_m;
    o.robot.sync.beacon_period_ms = profile->sync.beacon_period_ms;
    o.robot.sync.query_timeout_ms = profile->sync.query_timeout_ms;
    o.robot.control = profile->control;
    o.receive_loss = profile->loss;
    o.receive_loss_beacons_only = profile->loss_beacons_only;
    if (o.cell_size_m < o.robot.sync.comm_range_m) o.cell_size_m = o.robot.sync.comm_range_m;
  }
  o.robot.id = o.id;
  o.beacons_via_bridge = cl.radio == "bridge";
  if (cl.controller == "foraging") o.robot.controller = MissionKind::kForaging;
  if (cl.controller == "maze") o.robot.controller = MissionKind::kMaze;
  if (cl.protocol == "baseline") UseBaselineProtocol(&o.robot.sync);
  o.robot.actions = SplitCommas(cl.actions);
  if (o.robot.actions.empty()) return Error{"--actions names no action: a robot must be able to do something"};
  o.network.multicast = cl.multicast;
  if (!cl.peers.empty()) o.network.peers = cl.peers;
  else if (cl.multicast) o.network.peers.clear();
  if (cl.lease_ms > 0) o.network.lease_ms = cl.lease_ms;
  if (cl.heartbeat_ms > 0) o.network.heartbeat_interval_ms = cl.heartbeat_ms;
  if (cl.delay_max->count() == 0) faults.max_delay_ms = 4 * faults.mean_delay_ms;
  if (cl.fault_seed->count() == 0) faults.seed = (o.robot.seed * 1000003 + o.id) ^ 0x6c696e6b6661756cULL;

  return o;
}

int RunDaemon(DaemonOptions options) {
  // One daemon per state directory: a second would overwrite the first's
  // state with its own. The lock lives as long as this process.
  std::optional<FileLock> lock;
  if (!options.state_dir.empty()) {
    if (Status s = CreateDirDurably(*FileSystem::Default(), options.state_dir); !s.ok()) {
      spdlog::critical("--state-dir {}: {}", options.state_dir, s.error());
      return kExitUsage;
    }
    auto held = FileLock::Acquire(options.state_dir + "/lock");
    if (!held.ok()) {
      spdlog::critical("--state-dir {}: {}; is another swarmd using it?", options.state_dir, held.error());
      return kExitUsage;
    }
    lock.emplace(std::move(held).value());
  }
  auto daemon = Daemon::Create(std::move(options));
  if (!daemon.ok()) {
    spdlog::critical("{}", daemon.error());
    return kExitUsage;
  }
  g_daemon = daemon->get();
  struct sigaction sa {};
  sa.sa_handler = OnSignal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  const int rc = (*daemon)->Run();
  g_daemon = nullptr;
  return rc;
}

}  // namespace swarmproof
