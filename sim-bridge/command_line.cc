#include "sim-bridge/command_line.h"

#include <signal.h>
#include <unistd.h>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "platform/command_line.h"
#include "platform/credentials.h"
#include "platform/output_file.h"
#include "platform/world_profile_file.h"

namespace swarmproof::bridge {
namespace {

Bridge* g_bridge = nullptr;

void OnSignal(int) {
  if (g_bridge != nullptr) g_bridge->Stop();
}

// The DDS and world options.
void AddWorldOptions(CLI::App& app, BridgeCommandLine* cl) {
  BridgeOptions& o = cl->options;
  world::WorldConfig& wc = o.world.config;
  app.add_option("--domain", o.domain, "DDS domain id, 0..232 (the swarm's)")->required()->check(CLI::Range(0, 232));
  app.add_option("--credential", cl->credential_dir,
                 "The bridge's credential directory (from `swarmctl enroll --role bridge`): only the enrolled bridge's "
                 "perceptions are believed by the robots, and only enrolled robots' commands by the bridge")
      ->required();
  app.add_option("--roster", cl->roster_dir, kRosterOptionHelp)
      ->check(CLI::ExistingDirectory);
  app.add_option("--interface", o.network.interface, "Network interface for DDS; default lo")->capture_default_str();
  app.add_flag("--multicast", cl->multicast, "Use multicast discovery on --interface (real LANs only)");
  app.add_option("--peer", cl->peers, "Unicast discovery address (repeat for every host) instead of multicast");
  app.add_option("--lease-ms", cl->lease_ms, "DDS lease: how soon a crashed peer is noticed (default 10 s)")
      ->check(CLI::Range(1, 3600000));
  app.add_option("--heartbeat-ms", cl->heartbeat_ms,
                 "DDS heartbeat interval of reliable writers, ms (default Cyclone's 100): raise it for large swarms, as `swarmctl run` does (10 ms per robot, up to 1000), since each heartbeat is a datagram to every reader")
      ->check(CLI::Range(10, 10000));

  app.add_option("--robots", cl->robots, "Number of robots; their ids are 1..N")->required()->check(CLI::Range(1, 100000));
  app.add_option("--seed", o.world.seed, "Seed of the world: task cells and robot placement")
      ->capture_default_str()
      ->check(UnsignedRange(0, UINT64_MAX));
  app.add_option("--mission-kind", cl->mission_kind, "What the world is set up for: foraging (tasks) or maze (none)")
      ->check(CLI::IsMember({"foraging", "maze"}))
      ->capture_default_str();
  auto* colours_opt =
      app.add_option("--colours", cl->colours, "Foraging task colours, comma-separated, on cells drawn from the seed");
  app.add_option("--tasks", cl->tasks, "Foraging tasks at given cells: colour@x,y;colour@x,y;... (cells from (0,0) bottom left)")
      ->excludes(colours_opt);

  cl->world_opts.push_back(app.add_option("--tick-ms", wc.tick_ms, "Simulated time per tick, ms")->capture_default_str()->check(CLI::Range(1, 60000)));
  app.add_option("--time-cap-s", cl->time_cap_s, "Time cap TC: the run stops when simulated time reaches it, s")
      ->capture_default_str()
      ->check(RealRange(0.001, 1e9));
  cl->world_opts.push_back(app.add_option("--arena-side-m", wc.arena.side_m, "Side of the square arena, m")
      ->capture_default_str()
      ->check(RealRange(0.01, 1000)));
  cl->world_opts.push_back(app.add_option("--cells-per-side", wc.arena.cells_per_side, "Grid cells per side")->capture_default_str()->check(CLI::Range(1, 256)));
  cl->world_opts.push_back(app.add_option("--target", cl->target, "Target cell x,y (default the centre cell (2,2))"));
  cl->world_opts.push_back(app.add_option("--robot-diameter-m", wc.robot_diameter_m, "Robot diameter, m")
      ->capture_default_str()
      ->check(RealRange(0.001, 10)));
  cl->world_opts.push_back(app.add_option("--max-speed-mps", wc.max_speed_mps, "Top wheel speed, m/s")
      ->capture_default_str()
      ->check(RealRange(0.001, 100)));
  cl->world_opts.push_back(app.add_option("--obstacle-range-m", wc.obstacle_range_m, "O_range: obstacles sensed within this gap, m")
      ->capture_default_str()
      ->check(RealRange(0, 100)));
  cl->world_opts.push_back(app.add_option("--vision-range-m", wc.vision_range_m, "V_range: task cells seen within this distance, m")
      ->capture_default_str()
      ->check(RealRange(0, 100)));
  cl->world_opts.push_back(app.add_flag("--place-outside-target", wc.place_outside_target, "Place no robot in the target cell at start"));

}

// Lockstep, real time or tracker, and their timing.
void AddModeOptions(CLI::App& app, BridgeCommandLine* cl) {
  BridgeOptions& o = cl->options;
  auto* lockstep_opt = app.add_flag("--lockstep", cl->lockstep, "Advance a tick when every answering robot answered it (the default)");
  app.add_flag("--sequential", o.sequential,
               "Lockstep, robot by robot: robot N+1 senses after robot N's action, exactly as the in-process runner");
  app.add_option("--speed", cl->speed, "Real time times X: one tick every tick-ms / X wall ms")
      ->excludes(lockstep_opt)
      ->check(RealRange(0.001, 1000));
  auto* tracker_opt = app.add_flag("--tracker", cl->tracker, "Poses from a motion tracker over UDP instead of kinematics")
                          ->excludes(lockstep_opt);
  app.add_option("--answer-timeout-ms", o.answer_timeout_ms,
                 "A robot silent this long is marked not answering (and stands still)")
      ->capture_default_str()
      ->check(CLI::Range(1, 3600000));
  app.add_option("--wait-robots-ms", o.wait_robots_ms, "At start, wait for every robot to be matched, giving up after this long with no robot newly matched")
      ->capture_default_str()
      ->check(UnsignedRange(0, 3600000));
  app.add_option("--tracker-listen", cl->tracker_listen, "Tracker mode: receive pose lines on this UDP HOST:PORT only")
      ->capture_default_str()
      ->needs(tracker_opt);
  app.add_option("--command-to", cl->command_to, "Tracker mode: send command lines to this UDP HOST:PORT")
      ->capture_default_str()
      ->needs(tracker_opt);

}

// The record, checkpoints, the radio, the profile and the log.
void AddOutputOptions(CLI::App& app, BridgeCommandLine* cl) {
  BridgeOptions& o = cl->options;
  app.add_option("--record", o.record_path, "Write the run record (JSON) to this file on exit");
  app.add_option("--record-every", o.record_every, "Trajectory sample period, ticks")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--max-ticks", cl->max_ticks, "Stop after this many ticks")->check(CLI::PositiveNumber);
  auto* checkpoint_opt = app.add_option(
      "--checkpoint", o.checkpoint_path,
      "Save the world's state (tick, poses, what robots carry, tasks, stops, deliveries, the record's data) to this "
      "file, atomically, every --checkpoint-every ticks, after every tick in which an action changed the world, and "
      "on exit");
  app.add_option("--checkpoint-every", o.checkpoint_every, "Ticks between checkpoints")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  auto* resume_opt = app.add_flag("--resume", cl->resume,
                                  "Carry on from the --checkpoint file; exit with an error if it is missing or refused")
                         ->needs(checkpoint_opt);
  app.add_flag("--resume-or-fresh", cl->resume_or_fresh,
               "Carry on from the --checkpoint file if it is there and sound; otherwise start fresh (a refused file "
               "is reported and moved aside to FILE.corrupt)")
      ->needs(checkpoint_opt)
      ->excludes(resume_opt);
  app.add_option("--radio-range", o.radio_range_m,
                 "Relay the beacons robots put in their commands (swarmd --radio bridge) to the robots within this "
                 "range, m (C_range), as a radio would; 0: no relay")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e6));
  auto* profile_opt = app.add_option("--profile", cl->profile_path,
                                     "World profile (swarmctl run --profile): arena, start placement, body, sensing, "
                                     "tick and time cap from this file instead of the options above (--time-cap-s "
                                     "still overrides its cap)")
                          ->check(CLI::ExistingFile);
  for (CLI::Option* w : cl->world_opts) profile_opt->excludes(w);
  app.add_option("--log-level", cl->log_level, "trace, debug, info, warn, error")
      ->capture_default_str()
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
}

// The mode, the world and the tracker's addresses, from the options as parsed.
Status ApplyWorld(BridgeCommandLine& cl, const CLI::App& app) {
  BridgeOptions& o = cl.options;
  world::WorldConfig& wc = o.world.config;
  o.world.robots = cl.robots;
  o.mission_kind = cl.mission_kind;
  o.network.multicast = cl.multicast;
  if (!cl.peers.empty()) {
    o.network.peers = cl.peers;
  } else if (cl.multicast) {
    o.network.peers.clear();
  }
  if (cl.lease_ms > 0) o.network.lease_ms = cl.lease_ms;
  if (cl.heartbeat_ms > 0) o.network.heartbeat_interval_ms = cl.heartbeat_ms;
  if (cl.tracker) {
    o.mode = Mode::kTracker;
    if (cl.speed < 0 || (app.count("--speed") > 0 && !(cl.speed > 0))) return Error::InvalidArgument("--speed must be positive");
    o.speed = cl.speed > 0 ? cl.speed : 1.0;
  } else if (app.count("--speed") > 0) {
    if (!(cl.speed > 0) || !std::isfinite(cl.speed)) return Error::InvalidArgument("--speed must be positive");
    o.mode = Mode::kRealtime;
    o.speed = cl.speed;
  }
  if (o.sequential && o.mode != Mode::kLockstep) return Error::InvalidArgument("--sequential is a lockstep option");
  if (!cl.profile_path.empty()) {
    auto profile = LoadWorldProfile(cl.profile_path);
    if (!profile.ok()) return Error::InvalidArgument(profile.error());
    wc = profile->world;
    if (app.count("--time-cap-s") == 0) cl.time_cap_s = static_cast<double>(wc.time_cap_s);
  }
  // The world keeps whole seconds; the bridge stops at the exact cap.
  if (!(cl.time_cap_s > 0) || !std::isfinite(cl.time_cap_s) || cl.time_cap_s > 1e9) {
    return Error::InvalidArgument("--time-cap-s must be positive");
  }
  o.time_cap_ms = static_cast<uint64_t>(std::llround(cl.time_cap_s * 1000));
  if (o.time_cap_ms == 0) return Error::InvalidArgument("--time-cap-s must be at least 1 ms");
  wc.time_cap_s = static_cast<uint64_t>(std::ceil(cl.time_cap_s));
  if (cl.max_ticks > 0) o.max_ticks = cl.max_ticks;
  if (!cl.target.empty()) {
    std::istringstream in(cl.target);
    char comma = 0;
    int x = 0, y = 0;
    if (!(in >> x >> comma >> y) || comma != ',' || !in.eof()) return Error::InvalidArgument("--target must be x,y, got \"" + cl.target + "\"");
    wc.arena.target = {x, y};
  }
  if (cl.mission_kind == "maze" && (!cl.colours.empty() || !cl.tasks.empty())) {
    return Error::InvalidArgument("a maze world has no tasks: drop --colours / --tasks");
  }
  if (!cl.colours.empty()) {
    auto c = ParseColours(cl.colours);
    if (!c.ok()) return Error::InvalidArgument("--colours: " + c.error());
    o.world.colours = *c;
  }
  if (!cl.tasks.empty()) {
    auto t = ParseTasks(cl.tasks);
    if (!t.ok()) return Error::InvalidArgument("--tasks: " + t.error());
    o.world.tasks = *t;
  }
  if (cl.mission_kind == "foraging" && o.world.colours.empty() && o.world.tasks.empty()) {
    spdlog::warn("foraging world without tasks (no --colours or --tasks): robots will find nothing to carry");
  }
  if (o.mode == Mode::kTracker) {
    auto listen = ParseHostPort(cl.tracker_listen);
    if (!listen.ok()) return Error::InvalidArgument("--tracker-listen: " + listen.error());
    o.tracker_listen = *listen;
    auto to = ParseHostPort(cl.command_to);
    if (!to.ok()) return Error::InvalidArgument("--command-to: " + to.error());
    o.command_to = *to;
  }

  return OkStatus();
}

// The outputs checked now rather than after a long run (the record is
// written at exit), the credential and the roster.
Status CheckOutputsAndLoadIdentity(BridgeCommandLine& cl) {
  BridgeOptions& o = cl.options;
  // Fail now rather than after a long run: the record is written at exit.
  for (const auto& [flag, path] : {std::pair<const char*, const std::string&>{"--record", o.record_path},
                                   std::pair<const char*, const std::string&>{"--checkpoint", o.checkpoint_path}}) {
    if (path.empty()) continue;
    const std::filesystem::path parent = std::filesystem::path(path).parent_path();
    const std::string dir = parent.empty() ? "." : parent.string();
    if (!std::filesystem::is_directory(dir) || access(dir.c_str(), W_OK) != 0) {
      return Error::InvalidArgument(std::string(flag) + ": cannot write into directory " + dir);
    }
    // The bridge replaces its own record and checkpoint on every run, but
    // never a FIFO, a device or a symlink's target (platform/output_file.h).
    if (auto out = CheckOutputFile(path, /*force=*/true); !out.ok() || out->to_stdout()) {
      return Error::InvalidArgument(std::string(flag) + ": " + (out.ok() ? "standard output cannot be replaced atomically" : out.error()));
    }
  }
  auto loaded = LoadIdentity(cl.credential_dir, UnixNowMs(), Role::kBridge);
  if (!loaded.ok()) return Error::InvalidArgument(loaded.error());
  o.identity = loaded->identity;
  o.operator_key = loaded->operator_key;
  if (!cl.roster_dir.empty()) {
    auto roster = LoadRoster(cl.roster_dir, o.operator_key, UnixNowMs());
    if (!roster.ok()) return Error::InvalidArgument(roster.error());
    o.roster = std::move(roster).value();
  }
  if (cl.resume) o.resume = Resume::kRequired;
  if (cl.resume_or_fresh) o.resume = Resume::kOrFresh;

  return OkStatus();
}

}  // namespace

std::string BridgeDescription() {
  return
      "sim-bridge: the world of a swarmproof swarm. Each tick it publishes to every robot's swarmd what the robot "
      "senses (DDS topic Perception, partition robot.N), takes back what the robot does (MotionCommand: wheels plus "
      "take / release / drop / stop), applies the actions and advances the world. It never sees the mission.\n"
      "Modes: --lockstep (default; a tick advances when every answering robot has answered it, so runs go as fast "
      "as the robots think; a robot silent for --answer-timeout-ms is not waited for until it answers again), "
      "--speed X (real time times X, with each robot's latest command), or --tracker (real robots: poses arrive as "
      "JSON lines over UDP and commands leave as JSON lines over UDP).\n"
      "DDS stays on loopback (127.0.0.1, no multicast) unless --interface says otherwise. --record writes a JSON "
      "record (tasks, deliveries, stops, trajectories) on exit, including on SIGINT/SIGTERM. --checkpoint and "
      "--resume let a bridge that died carry on where it was.";
}

void AddBridgeOptions(CLI::App& app, BridgeCommandLine* cl) {
  AddWorldOptions(app, cl);
  AddModeOptions(app, cl);
  AddOutputOptions(app, cl);
}

Result<BridgeOptions> FinishBridgeOptions(BridgeCommandLine& cl, const CLI::App& app) {
  // NO_COLOR (no-color.org): plain log lines even on a terminal.
  auto logger = spdlog::stderr_color_mt(
      "sim-bridge", std::getenv("NO_COLOR") != nullptr ? spdlog::color_mode::never : spdlog::color_mode::automatic);
  spdlog::set_default_logger(logger);
  spdlog::set_pattern("%Y-%m-%d %H:%M:%S.%e [sim-bridge] %^%l%$ %v");
  spdlog::set_level(spdlog::level::from_str(cl.log_level));
  spdlog::flush_on(spdlog::level::info);

  if (Status s = ApplyWorld(cl, app); !s.ok()) return s.failure();
  if (Status s = CheckOutputsAndLoadIdentity(cl); !s.ok()) return s.failure();
  return cl.options;
}

int RunBridge(const BridgeOptions& options) {
  auto bridge = Bridge::Create(options);
  if (!bridge.ok()) {
    spdlog::critical("{}", bridge.error());
    return kExitUsage;
  }
  g_bridge = bridge->get();
  struct sigaction sa {};
  sa.sa_handler = OnSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  const int rc = (*bridge)->Run();
  g_bridge = nullptr;
  return rc;
}

}  // namespace swarmproof::bridge
