// swarmctl experiment update: missions updated mid-run, in process (lib/sim).
// For each scenario and seed it runs the swarm twice on the same world: once
// with the first version at t = 0 and the update pushed at --at-s, once with
// the updated mission pushed whole at t = 0, and reports F_t of both, the
// operations redone after the update (the goal is 0) and how far the swarm
// had got when it came. The push reaches every robot at the next tick in the
// simulator; the time from push to every robot holding the new root over DDS
// is what tests/daemon/update_test.py prints.
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "mission/mission_update.h"
#include "sim/swarm_sim.h"
#include "tools/swarmctl/commands.h"
#include "tools/swarmctl/mission_io.h"

namespace swarmproof::swarmctl {
namespace {

struct UpdateExperimentOptions {
  std::string scenario = "all";
  uint64_t seed = 1;
  uint32_t seeds = 5;
  double at_s = 60;
  bool json = false;
};

struct Scenario {
  std::string name;
  Mission before, after;
  size_t robots;
};

Result<std::vector<Scenario>> Scenarios(const std::string& which) {
  std::vector<Scenario> all;
  all.push_back({"foraging 4 -> 8 (append)", PaperForagingMission(4), PaperForagingMission(8), 4});
  auto maze_path = ShippedMission("maze.json");
  if (!maze_path.ok()) return maze_path.failure();
  auto maze = LoadMission(*maze_path);
  if (!maze.ok()) return maze.failure();
  all.push_back({"maze 10 -> 16 walls (append)", MazePrefix(*maze, 10), *maze, 16});
  Mission reordered = PaperForagingMission(8);
  std::swap(reordered.colours[6], reordered.colours[7]);
  std::swap(reordered.operations[6], reordered.operations[7]);
  all.push_back({"foraging 8, last two swapped (edit, 6 kept)", PaperForagingMission(8), reordered, 4});
  if (which == "all") return all;
  const size_t k = which == "foraging" ? 0 : which == "maze" ? 1 : 2;
  return std::vector<Scenario>{all[k]};
}

int RunUpdateExperiment(const UpdateExperimentOptions& o) {
  auto scenarios = Scenarios(o.scenario);
  if (!scenarios.ok()) {
    PrintError(scenarios.error());
    return kExitUsage;
  }
  nlohmann::json rows = nlohmann::json::array();
  if (!o.json) {
    std::cout << "scenario                                      seed  update at  held then  redone  F_t updated  F_t whole at 0\n";
  }
  for (const Scenario& sc : *scenarios) {
    const auto t0 = std::make_shared<const MissionTree>(MissionTree::Encode(sc.before));
    const auto t1 = std::make_shared<const MissionTree>(MissionTree::Encode(sc.after));
    auto u = MakeUpdate(*t0, *t1, 1);
    if (!u.ok()) {
      PrintError(sc.name + ": " + u.error());
      return kExitUsage;
    }
    for (uint64_t seed = o.seed; seed < o.seed + o.seeds; ++seed) {
      SwarmSimConfig c;
      c.robots = sc.robots;
      c.seed = seed;
      c.update = SwarmSimConfig::Update{static_cast<uint64_t>(o.at_s * 1000), sc.after, t1, u->carried};
      auto updated = RunSwarm(sc.before, t0, c);
      c.update.reset();
      auto whole = RunSwarm(sc.after, t1, c);
      if (!updated.ok() || !whole.ok()) {
        PrintError(sc.name + ": " + (updated.ok() ? whole.error() : updated.error()));
        return kExitUsage;
      }
      auto ft = [](const SwarmSimResult& r) { return r.finished ? nlohmann::json(r.finish_ms / 1000.0) : nlohmann::json(nullptr); };
      rows.push_back({{"scenario", sc.name},
                      {"kind", UpdateKindName(u->kind)},
                      {"carried", u->carried},
                      {"seed", seed},
                      {"update_at_s", o.at_s},
                      {"held_at_update", updated->held_at_update},
                      {"redone_after_update", updated->redone_after_update},
                      {"finish_s_updated", ft(*updated)},
                      {"finish_s_whole", ft(*whole)}});
      if (!o.json) {
        char line[256];
        auto fmt = [](const SwarmSimResult& r) { return r.finished ? r.finish_ms / 1000.0 : -1.0; };
        std::snprintf(line, sizeof line, "%-44s %5llu %8.0f s %10llu %7llu %10.1f s %13.1f s\n", sc.name.c_str(),
                      static_cast<unsigned long long>(seed), o.at_s,
                      static_cast<unsigned long long>(updated->held_at_update),
                      static_cast<unsigned long long>(updated->redone_after_update), fmt(*updated), fmt(*whole));
        std::cout << line;
      }
    }
  }
  if (o.json) std::cout << rows.dump(2) << "\n";
  else std::cout << "(F_t -1: not finished within the Time Cap)\n";
  return kExitOk;
}

}  // namespace

void RegisterUpdateExperiment(CLI::App& experiment) {
  auto o = std::make_shared<UpdateExperimentOptions>();
  CLI::App* cmd = experiment.add_subcommand(
      "update", "Missions updated mid-run: operations redone after the update, and F_t against the updated mission "
                "pushed whole at t = 0, on the same worlds");
  cmd->add_option("--scenario", o->scenario, "foraging (4 -> 8 colours), maze (10 -> 16 walls), reorder (an edit), or all")
      ->check(CLI::IsMember({"foraging", "maze", "reorder", "all"}))
      ->capture_default_str();
  cmd->add_option("--seed", o->seed, "First seed")->capture_default_str()->check(UnsignedRange(0, UINT64_MAX - 100000));
  cmd->add_option("--seeds", o->seeds, "How many seeds")->capture_default_str()->check(CLI::Range(1, 100000));
  cmd->add_option("--at-s", o->at_s, "When the update is pushed, in simulated seconds")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 5000.0));
  cmd->add_flag("--json", o->json, "Print the rows as JSON");
  OnRun(cmd, [o] { return RunUpdateExperiment(*o); });
}

}  // namespace swarmproof::swarmctl
