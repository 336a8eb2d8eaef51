// swarmctl experiment foraging|maze: the paper's experiments, in process. Each
// run is the same robots, controllers and world as the DDS swarm (lib/sim),
// with an in-memory range-limited bus; runs go in parallel over the cores.
// Writes one CSV row per run, a summary per configuration (mean and standard
// deviation), and the P_s(t) curves.
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "platform/file_io.h"
#include "platform/output_file.h"
#include "platform/world_profile_file.h"
#include "metrics/communication.h"
#include "robot/controller.h"
#include "profile/world_profile.h"
#include "sim/swarm_sim.h"
#include "tools/swarmctl/commands.h"
#include "tools/swarmctl/experiment_stats.h"
#include "tools/swarmctl/parallel_runs.h"
#include "tools/swarmctl/mission_io.h"

namespace swarmproof::swarmctl {
namespace {

using Clock = std::chrono::steady_clock;

struct ExperimentOptions {
  std::string kind;
  std::string n_list = "2,4,5,6,7,8";
  std::string robots = "1-16";
  int runs = 100;
  uint64_t seed = 1;
  std::string out = "experiments";
  unsigned threads = 0;
  double drop = 0;
  double delay = 0;
  std::string maze_path;  // empty: the shipped maze.json
  std::string protocol = "current";
  std::string profile_path;  // empty: the built-in defaults (paper-text)
  double arena_side_m = 0;   // 0: the profile's
  bool quiet = false;
  bool stop_at_finish = false;
  bool force = false;
  bool json = false;
};

struct Config {
  Mission mission;
  std::shared_ptr<const MissionTree> tree;
  uint64_t n = 0;
  uint64_t robots = 0;
};

struct Row {
  size_t config = 0;
  int run = 0;
  uint64_t seed = 0;
  SwarmSimResult result;
};

// The configurations: each mission (foraging n, or the maze) with each
// number of robots.
Result<std::vector<Config>> ExperimentConfigs(const ExperimentOptions& o) {
  auto robot_counts = ParseList(o.robots, "robots", 1, kMaxSimRobots);
  if (!robot_counts.ok()) {
    return robot_counts.failure();
  }
  std::vector<Config> configs;
  if (o.kind == "foraging") {
    auto ns = ParseList(o.n_list, "n", 1, PaperColours().size());
    if (!ns.ok()) {
      return ns.failure();
    }
    for (uint64_t n : *ns) {
      const Mission m = PaperForagingMission(n);
      auto tree = std::make_shared<const MissionTree>(MissionTree::Encode(m));
      for (uint64_t r : *robot_counts) configs.push_back({m, tree, n, r});
    }
  } else {
    std::string maze_path = o.maze_path;
    if (maze_path.empty()) {
      auto shipped = ShippedMission("maze.json");
      if (!shipped.ok()) {
        return shipped.failure();
      }
      maze_path = *shipped;
    }
    auto m = LoadMission(maze_path);
    if (!m.ok()) {
      return m.failure();
    }
    if (m->kind != MissionKind::kMaze) {
      return Error::InvalidArgument(maze_path + ": is not a maze mission; `experiment maze` runs the maze formation");
    }
    auto tree = std::make_shared<const MissionTree>(MissionTree::Encode(*m));
    for (uint64_t r : *robot_counts) {
      if (auto s = CheckSwarmCanComplete(*m, r); !s.ok()) {
        return s.failure().Wrapped(maze_path + ": ");
      }
      configs.push_back({*m, tree, tree->size(), r});
    }
  }
  return configs;
}

// runs.csv, summary.csv and ps.csv into --out.
Status WriteExperimentCsvs(const ExperimentOptions& o, const WorldProfile& profile, const std::vector<Config>& configs,
                           const std::vector<Row>& rows) {
  // runs.csv: one row per run.
  std::ostringstream runs_csv;
  runs_csv << "kind,n,robots,run,seed,finished,F_t_s,synced,synced_s,AC_bytes,AC_end_bytes,AC_ul_bytes,proofs_sent,"
              "proofs_accepted,bytes_sent,I_e,ops_per_robot,AC_sent_bytes,proof_bytes_end,overheard_accepted,"
              "applied_per_reply,notices_sent,honest_suspended,I_e_performers\n";
  for (const Row& r : rows) {
    const Config& c = configs[r.config];
    const auto& x = r.result;
    std::string ops;
    for (size_t i = 0; i < x.performed.size(); ++i) ops += (i ? ";" : "") + std::to_string(x.performed[i]);
    runs_csv << o.kind << ',' << c.n << ',' << c.robots << ',' << r.run << ',' << r.seed << ',' << (x.finished ? 1 : 0)
             << ',' << (x.finished ? Num(x.finish_ms / 1000.0) : "") << ',' << (x.synced ? 1 : 0) << ','
             << (x.synced ? Num(x.synced_ms / 1000.0) : "") << ',' << x.ac_at_finish << ',' << x.paper_bytes << ','
             << PaperAcUpperLimit(c.robots, c.n, 32) << ',' << x.proofs_sent << ',' << x.proofs_accepted << ','
             << x.wire_bytes << ',' << Num(x.equitability) << ',' << ops << ',' << x.proof_bytes_at_finish << ','
             << x.proof_bytes_sent << ',' << x.overheard_accepted << ','
             << Num(x.proofs_sent ? static_cast<double>(x.proofs_accepted) / static_cast<double>(x.proofs_sent) : NAN)
             << ',' << x.notices_sent << ',' << x.honest_suspended << ',' << Num(x.equitability_performers) << '\n';
  }
  // summary.csv and ps.csv: per configuration.
  std::ostringstream summary, ps;
  summary << "kind,n,robots,runs,finished_fraction,F_t_mean_s,F_t_sd_s,AC_mean_bytes,AC_sd_bytes,AC_end_mean_bytes,"
             "AC_ul_bytes,bytes_sent_mean,I_e_mean,I_e_sd,AC_sent_mean_bytes,AC_sent_sd_bytes,applied_per_reply_mean,"
             "honest_suspended,I_e_performers_mean,I_e_performers_sd\n";
  ps << "kind,n,robots,t_s,P_s\n";
  const double cap_s = profile.world.time_cap_ms() / 1000.0;
  for (size_t ci = 0; ci < configs.size(); ++ci) {
    std::vector<double> ft, ac, ac_end, bytes, ie, finish_times, ac_sent, per_reply, ie_performers;
    uint64_t honest_suspended = 0;
    size_t finished = 0;
    for (const Row& r : rows) {
      if (r.config != ci) continue;
      const auto& x = r.result;
      if (x.finished) {
        ++finished;
        ft.push_back(x.finish_ms / 1000.0);
        finish_times.push_back(x.finish_ms / 1000.0);
      }
      ac.push_back(static_cast<double>(x.ac_at_finish));
      ac_end.push_back(static_cast<double>(x.paper_bytes));
      bytes.push_back(static_cast<double>(x.wire_bytes));
      if (!std::isnan(x.equitability)) ie.push_back(x.equitability);
      if (!std::isnan(x.equitability_performers)) ie_performers.push_back(x.equitability_performers);
      ac_sent.push_back(static_cast<double>(x.proof_bytes_at_finish));
      if (x.proofs_sent > 0) per_reply.push_back(static_cast<double>(x.proofs_accepted) / static_cast<double>(x.proofs_sent));
      honest_suspended += x.honest_suspended;
    }
    const Config& c = configs[ci];
    summary << o.kind << ',' << c.n << ',' << c.robots << ',' << o.runs << ','
            << Num(static_cast<double>(finished) / o.runs) << ',' << Num(Mean(ft)) << ',' << Num(Sd(ft)) << ','
            << Num(Mean(ac)) << ',' << Num(Sd(ac)) << ',' << Num(Mean(ac_end)) << ','
            << PaperAcUpperLimit(c.robots, c.n, 32) << ',' << Num(Mean(bytes)) << ',' << Num(Mean(ie)) << ','
            << Num(Sd(ie)) << ',' << Num(Mean(ac_sent)) << ',' << Num(Sd(ac_sent)) << ',' << Num(Mean(per_reply)) << ','
            << honest_suspended << ',' << Num(Mean(ie_performers)) << ',' << Num(Sd(ie_performers)) << '\n';
    // P_s(tau <= t) = |{j : r_j <= t}| / k, every 10 s up to TC.
    for (double t = 0; t <= cap_s + 1e-9; t += 10) {
      size_t k = 0;
      for (double f : finish_times) k += f <= t ? 1 : 0;
      ps << o.kind << ',' << c.n << ',' << c.robots << ',' << t << ',' << Num(static_cast<double>(k) / o.runs) << '\n';
    }
  }
  for (const auto& [name, text] : {std::pair<std::string, std::string>{"runs.csv", runs_csv.str()},
                                   {"summary.csv", summary.str()}, {"ps.csv", ps.str()}}) {
    if (auto s = WriteFileAtomic(o.out + "/" + name, text); !s.ok()) {
      return s;
    }
  }
  return OkStatus();
}

int RunExperiment(const ExperimentOptions& o) {
  auto profile = LoadWorldProfile(o.profile_path);
  if (!profile.ok()) {
    PrintError(profile.error());
    return kExitUsage;
  }
  if (o.drop > 0 && profile->loss > 0) {
    PrintError(o.profile_path + ": the profile sets a loss (communication.loss); give it there or with --drop, not both");
    return kExitUsage;
  }
  if (o.arena_side_m > 0) profile->world.arena.side_m = o.arena_side_m;  // same grid of cells, each bigger
  auto made = ExperimentConfigs(o);
  if (!made.ok()) {
    PrintError(made.error());
    return kExitUsage;
  }
  const std::vector<Config>& configs = *made;
  if (auto dir = PrepareOutputDir(o.out, "swarmctl experiment " + o.kind, o.force); !dir.ok()) {
    PrintError(dir.error());
    return kExitUsage;
  }

  const size_t total = configs.size() * static_cast<size_t>(o.runs);
  std::vector<Row> rows(total);
  std::atomic<uint64_t> robot_ticks{0};
  const unsigned threads = o.threads == 0 ? std::max(1u, std::thread::hardware_concurrency()) : o.threads;
  const auto start = Clock::now();
  const Status ran = RunInParallel(total, threads, o.quiet, o.kind, [&](size_t k) -> Status {
    const size_t ci = k / static_cast<size_t>(o.runs);
    const int run = static_cast<int>(k % static_cast<size_t>(o.runs));
    SwarmSimConfig sc;
    sc.robots = configs[ci].robots;
    sc.seed = o.seed + static_cast<uint64_t>(run);
    sc.world = profile->world;
    sc.sync = profile->sync;
    sc.control = profile->control;
    sc.drop_probability = o.drop > 0 ? o.drop : profile->loss;
    sc.drop_beacons_only = o.drop > 0 ? false : profile->loss_beacons_only;
    sc.delay_probability = o.delay;
    if (o.protocol == "baseline") UseBaselineProtocol(&sc.sync);
    sc.stop_at_finish = o.stop_at_finish;
    auto r = RunSwarm(configs[ci].mission, configs[ci].tree, sc);
    if (!r.ok()) return r.failure();
    robot_ticks += r->robot_ticks;
    rows[k] = Row{ci, run, sc.seed, std::move(r).value()};
    return OkStatus();
  });
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  if (!ran.ok()) {
    PrintError(ran.error());
    return kExitUsage;
  }

  if (Status s = WriteExperimentCsvs(o, *profile, configs, rows); !s.ok()) {
    PrintError(s.error());
    return kExitUsage;
  }
  const double rate = static_cast<double>(robot_ticks.load()) / seconds;
  if (o.json) {
    std::printf("%s\n", nlohmann::json{{"kind", o.kind},
                                       {"protocol", o.protocol},
                                       {"runs", total},
                                       {"configurations", configs.size()},
                                       {"seconds", seconds},
                                       {"threads", threads},
                                       {"profile", profile->name},
                                       {"robot_ticks_per_s", rate},
                                       {"outputs", {o.out + "/runs.csv", o.out + "/summary.csv", o.out + "/ps.csv"}}}
                             .dump()
                             .c_str());
    return 0;
  }
  std::printf("%zu runs of %zu configurations in %.1f s on %u threads: %.3g robot-ticks/s\n", total, configs.size(),
              seconds, threads, rate);
  std::printf("wrote %s/runs.csv, %s/summary.csv, %s/ps.csv\n", o.out.c_str(), o.out.c_str(), o.out.c_str());
  return 0;
}

}  // namespace

void RegisterExperimentCommands(CLI::App& app) {
  CLI::App* exp = app.add_subcommand("experiment", "Run the paper's experiments in process, in parallel, to CSV");
  exp->require_subcommand(1);
  for (const char* kind : {"foraging", "maze"}) {
    auto o = std::make_shared<ExperimentOptions>();
    o->kind = kind;
    if (o->kind == "maze") o->robots = "16-28";
    CLI::App* cmd = exp->add_subcommand(kind, o->kind == "maze" ? "The maze formation mission (Fig. 6)"
                                                                : "The foraging mission (Figs. 3 to 5)");
    if (o->kind == "foraging") cmd->add_option("--n", o->n_list, "Mission lengths, e.g. 2,4,5,6,7,8")->capture_default_str();
    else cmd->add_option("--mission", o->maze_path, "The maze mission file (default: the paper's, as installed)");
    cmd->add_option("--robots", o->robots, "Swarm sizes R_n, e.g. 1-16")->capture_default_str();
    cmd->add_option("--runs", o->runs, "Runs per configuration")->capture_default_str()->check(CLI::Range(1, 100000));
    cmd->add_option("--seed", o->seed, "Seed of run 0; run k uses seed + k")
        ->capture_default_str()
        ->check(UnsignedRange(0, UINT64_MAX));
    cmd->add_option("--out", o->out, "Output directory (created, or refilled if this command made it)")
        ->capture_default_str();
    cmd->add_flag("--force", o->force, "Write into a non-empty --out directory this command did not make");
    cmd->add_option("--threads", o->threads, "Worker threads (0 = one per core)")->check(UnsignedRange(0, kMaxThreads));
    cmd->add_option("--drop", o->drop, "Probability that a delivery of a message is lost")->check(CLI::Range(0.0, 1.0));
    cmd->add_option("--delay", o->delay, "Probability that a message waits another tick, repeatedly")
        ->check(CLI::Range(0.0, 0.99));
    cmd->add_option("--protocol", o->protocol,
                    "current: replies carry the evidence alone, are applied by every robot that overhears them, "
                    "and provers say when they are busy; baseline: the exchange before that (full paths, one "
                    "verifier per reply, silence over budget), for comparison with the same seeds")
        ->check(CLI::IsMember({"current", "baseline"}))
        ->capture_default_str();
    cmd->add_option("--profile", o->profile_path,
                    "World profile: every setting of the world, robots and controllers (default: the built-in "
                    "paper-text settings, missions/profiles/paper-text.json)")
        ->check(CLI::ExistingFile);
    cmd->add_option("--arena-side", o->arena_side_m,
                    "Side of the square arena in metres, its 5 x 5 cells scaled with it (default: the profile's, "
                    "2.5): e.g. 62.5 holds 10,000 robots at the density of 16 in the paper's arena")
        ->check(CLI::Range(0.1, 1000.0));
    cmd->add_flag("--stop-at-finish", o->stop_at_finish,
                  "End each run at F_t, not once every robot holds every operation (faster when syncing is slow; "
                  "synced is then empty and AC_end is AC at F_t)");
    cmd->add_flag("--quiet", o->quiet, "No progress bar");
    cmd->add_flag("--json", o->json, "Print what was run and written as JSON");
    OnRun(cmd, [o] { return RunExperiment(*o); });
  }
  RegisterAttackExperiment(*exp);
  RegisterUpdateExperiment(*exp);
}

}  // namespace swarmproof::swarmctl
