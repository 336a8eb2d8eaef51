// swarmd: one robot's daemon. It holds the robot's copy of the mission tree,
// beacons how far the robot has got, proves completed operations to peers in
// range and checks theirs, over Cyclone DDS, pinned to loopback by default.
#include <signal.h>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <sstream>

#include "common/keys.h"
#include "swarmd/daemon.h"

namespace {

swarmproof::Daemon* g_daemon = nullptr;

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

int main(int argc, char** argv) {
  using swarmproof::DaemonOptions;
  DaemonOptions o;
  std::string key_path, position = "0,0", actions = "stop,carry to target", log_level = "info";
  std::vector<std::string> peers;
  bool multicast = false;
  int lease_ms = 0;

  CLI::App app{
      "swarmd: one robot of a swarmproof swarm. It holds the robot's copy of the mission tree (hashes only), announces "
      "how far it has got, and proves completed operations to peers within communication range over DDS.\n"
      "DDS stays on loopback (127.0.0.1, no multicast) unless --interface says otherwise."};
  app.add_option("--id", o.id, "This robot's id")->required();
  app.add_option("--domain", o.domain, "DDS domain id, 0..232 (all robots of a swarm use the same)")->required();
  app.add_option("--operator-key", key_path, "The operator's public key (PEM, from `swarmctl keygen`)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--state-dir", o.state_dir, "Directory for the durable state (mission and progress); none: keep nothing");
  app.add_option("--position", position, "Start position x,y in metres, until poses arrive from the bridge");
  app.add_option("--actions", actions, "Comma-separated actions this robot can perform")->capture_default_str();
  app.add_option("--comm-range", o.robot.sync.comm_range_m, "C_range: peers farther than this (m) are not heard")
      ->capture_default_str();
  app.add_option("--cell-size", o.cell_size_m, "Side of a DDS partition cell (m), at least --comm-range")
      ->capture_default_str();
  app.add_option("--beacon-ms", o.robot.sync.beacon_period_ms, "Beacon period")->capture_default_str();
  app.add_option("--tick-ms", o.tick_ms, "Step period when nothing arrives")->capture_default_str();
  app.add_option("--status-ms", o.status_ms, "RobotStatus period (for `swarmctl status`)")->capture_default_str();
  app.add_option("--interface", o.network.interface,
                 "Network interface for DDS (e.g. wlan0 on a real robot); default lo")->capture_default_str();
  app.add_flag("--multicast", multicast, "Use multicast discovery on --interface (real LANs only)");
  app.add_option("--peer", peers, "Unicast discovery address (repeat for every robot) instead of multicast");
  app.add_option("--lease-ms", lease_ms, "DDS lease: how soon a crashed peer is noticed (default 10 s)");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error")->capture_default_str();
  std::string controller = "none";
  app.add_option("--controller", controller,
                 "foraging or maze: the robot moves by the paper's FSM on the bridge's perceptions; none: sensor "
                 "readings complete operations directly")
      ->check(CLI::IsMember({"none", "foraging", "maze"}))
      ->capture_default_str();
  app.add_option("--seed", o.robot.seed, "Seed of the controller's random walk")->capture_default_str();
  // Testing: faults in the robot's own outgoing peer messages (sync/link_faults.h).
  auto& faults = o.link_faults;
  app.add_option("--inject-delay-ms", faults.mean_delay_ms,
                 "Testing: hold each outgoing beacon, query and proof for a random delay of this mean, ms "
                 "(exponential, in order)");
  auto* delay_max = app.add_option("--inject-delay-max-ms", faults.max_delay_ms,
                                   "Testing: bound on that delay, ms (default 4 x --inject-delay-ms)");
  app.add_option("--inject-drop", faults.drop_probability, "Testing: drop each outgoing peer message with this probability");
  auto* fault_seed = app.add_option("--inject-seed", faults.seed, "Testing: seed of those faults (default from --seed, --id)");
  std::vector<std::string> adversary_modes;
  for (auto m : swarmproof::AllAdversaryModes()) adversary_modes.emplace_back(swarmproof::AdversaryModeName(m));
  adversary_modes.emplace_back("malformed");
  app.add_option("--adversary", o.adversary,
                 "Testing: run as a tampered robot that claims every operation, never performs one and attacks its "
                 "peers in this mode (lib/adversary/adversary.h; malformed: samples the codec must refuse)")
      ->check(CLI::IsMember(adversary_modes));
  CLI11_PARSE(app, argc, argv);

  auto logger = spdlog::stderr_color_mt("swarmd");
  spdlog::set_default_logger(logger);
  spdlog::set_pattern("%Y-%m-%d %H:%M:%S.%e [robot " + std::to_string(o.id) + "] %^%l%$ %v");
  spdlog::set_level(spdlog::level::from_str(log_level));
  spdlog::flush_on(spdlog::level::trace);

  auto key = swarmproof::ReadPublicKeyPem(key_path);
  if (!key.ok()) {
    spdlog::critical("{}", key.error());
    return 2;
  }
  o.operator_key = *key;
  const auto xy = SplitCommas(position);
  try {
    if (xy.size() != 2) throw std::invalid_argument("");
    o.start_position = {std::stod(xy[0]), std::stod(xy[1])};
  } catch (const std::exception&) {
    spdlog::critical("--position must be x,y in metres, got \"{}\"", position);
    return 2;
  }
  o.robot.id = o.id;
  if (controller == "foraging") o.robot.controller = swarmproof::MissionKind::kForaging;
  if (controller == "maze") o.robot.controller = swarmproof::MissionKind::kMaze;
  o.robot.actions = SplitCommas(actions);
  o.network.multicast = multicast;
  if (!peers.empty()) o.network.peers = peers;
  else if (multicast) o.network.peers.clear();
  if (lease_ms > 0) o.network.lease_ms = lease_ms;
  if (delay_max->count() == 0) faults.max_delay_ms = 4 * faults.mean_delay_ms;
  if (fault_seed->count() == 0) faults.seed = (o.robot.seed * 1000003 + o.id) ^ 0x6c696e6b6661756cULL;

  auto daemon = swarmproof::Daemon::Create(o);
  if (!daemon.ok()) {
    spdlog::critical("{}", daemon.error());
    return 2;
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
