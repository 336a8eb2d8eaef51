// swarmctl experiment attack: the foraging mission in process with k of the
// R_n robots tampered (lib/adversary), for each attack mode and k, and with k
// idle robots (honest but never working) as the control. Runs go in
// parallel over the cores like the other experiments. Writes one CSV row per
// run and one per (mode, k), prints the table (or --json), and fails if any
// honest robot ever accepted an operation whose evidence is not the
// mission's: that number must be 0.
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "platform/file_io.h"
#include "platform/output_file.h"
#include "sim/swarm_sim.h"
#include "tools/swarmctl/commands.h"
#include "tools/swarmctl/experiment_stats.h"
#include "tools/swarmctl/parallel_runs.h"
#include "tools/swarmctl/mission_io.h"

namespace swarmproof::swarmctl {
namespace {

using Clock = std::chrono::steady_clock;

struct AttackOptions {
  std::string protocol = "current";
  uint64_t n = 4;
  uint64_t robots = 8;
  std::string tampered = "0-4";
  std::string modes = "all";
  int runs = 100;
  uint64_t seed = 1;
  std::string out = "experiments/attack";
  unsigned threads = 0;
  bool quiet = false;
  bool json = false;
  bool force = false;
};

// One (mode, k); k = 0 is the honest baseline, run once for all modes, and
// "idle" with k > 0 the control: the same k robots not working, not attacking.
struct AttackConfig {
  std::optional<AdversaryMode> mode;
  uint64_t k = 0;
  bool idle = false;
  std::string name() const {
    if (idle) return "idle";
    return mode ? std::string(AdversaryModeName(*mode)) : "none";
  }
};

struct Summary {
  size_t runs = 0;
  double finished = 0, synced = 0;  // fractions
  double ft_mean = NAN, ft_sd = NAN, ac_mean = NAN, ac_sd = NAN;
  uint64_t false_accepted = 0;      // over all runs
  double rejected_mean = NAN;       // proof replies honest robots dropped, per run
  std::array<double, kRejectionKinds> by_kind{};  // messages rejected per run, by reason
  double adversary_messages = NAN;
};

Result<std::vector<AdversaryMode>> ParseModes(const std::string& text) {
  if (text == "all") return std::vector<AdversaryMode>(AllAdversaryModes().begin(), AllAdversaryModes().end());
  std::vector<AdversaryMode> out;
  std::stringstream in(text);
  std::string part;
  while (std::getline(in, part, ',')) {
    auto m = ParseAdversaryMode(part);
    if (!m) {
      std::string names;
      for (AdversaryMode x : AllAdversaryModes()) names += (names.empty() ? "" : ", ") + std::string(AdversaryModeName(x));
      return Error{"--modes: unknown mode \"" + part + "\" (all, or some of: " + names + ")"};
    }
    out.push_back(*m);
  }
  if (out.empty()) return Error{"--modes is empty"};
  return out;
}

// Rejection names as CSV column suffixes: "invalid_proof", ...
std::string Column(Rejection r) {
  std::string s(RejectionName(r));
  for (char& c : s) c = c == ' ' ? '_' : c;
  return s;
}

Summary Summarise(const std::vector<const SwarmSimResult*>& runs) {
  Summary s;
  s.runs = runs.size();
  std::vector<double> ft, ac, rejected, adv;
  std::array<std::vector<double>, kRejectionKinds> kinds;
  size_t finished = 0, synced = 0;
  for (const SwarmSimResult* r : runs) {
    if (r->finished) {
      ++finished;
      ft.push_back(r->finish_ms / 1000.0);
    }
    synced += r->synced ? 1 : 0;
    ac.push_back(static_cast<double>(r->ac_at_finish));
    rejected.push_back(static_cast<double>(r->proofs_rejected));
    adv.push_back(static_cast<double>(r->adversary_messages));
    s.false_accepted += r->false_accepted;
    for (size_t k = 0; k < kRejectionKinds; ++k) kinds[k].push_back(static_cast<double>(r->rejected[k]));
  }
  s.finished = runs.empty() ? NAN : static_cast<double>(finished) / static_cast<double>(runs.size());
  s.synced = runs.empty() ? NAN : static_cast<double>(synced) / static_cast<double>(runs.size());
  s.ft_mean = Mean(ft);
  s.ft_sd = Sd(ft);
  s.ac_mean = Mean(ac);
  s.ac_sd = Sd(ac);
  s.rejected_mean = Mean(rejected);
  s.adversary_messages = Mean(adv);
  for (size_t k = 0; k < kRejectionKinds; ++k) s.by_kind[k] = Mean(kinds[k]);
  return s;
}

// The rejection reasons, in the table's order: proofs first, then queries
// and other messages.
constexpr std::array<Rejection, 8> kAttackKinds = {Rejection::kInvalidProof,   Rejection::kOutOfOrder,
                                                   Rejection::kDuplicate,      Rejection::kUnsolicited,
                                                   Rejection::kOversized,      Rejection::kRateLimited,
                                                   Rejection::kForeignMission, Rejection::kOutOfRange};

// The rows of the experiment: for each k, the control (k idle robots) and
// each mode of tampering.
Result<std::vector<AttackConfig>> AttackConfigs(const AttackOptions& o) {
  auto ks = ParseList(o.tampered, "tampered", 0, kMaxSimRobots);
  if (!ks.ok()) {
    return ks.failure();
  }
  auto modes = ParseModes(o.modes);
  if (!modes.ok()) {
    return modes.failure();
  }
  if (o.n < 1 || o.n > PaperColours().size()) {
    return Error::InvalidArgument("--n must be 1..8 (the paper's colours)");
  }
  std::vector<AttackConfig> configs;
  for (uint64_t k : *ks) {
    if (k >= o.robots) {
      return Error::InvalidArgument("--tampered " + std::to_string(k) + " leaves no honest robot among --robots " +
                                    std::to_string(o.robots));
    }
    if (k == 0) {
      configs.push_back({std::nullopt, 0});
      continue;
    }
    configs.push_back({std::nullopt, k, true});
    for (AdversaryMode m : *modes) configs.push_back({m, k});
  }
  return configs;
}

// runs.csv (a row per run) and summary.csv (a row per configuration) into
// --out; the summaries.
Result<std::vector<Summary>> WriteAttackCsvs(const AttackOptions& o, const std::vector<AttackConfig>& configs,
                                             const std::vector<SwarmSimResult>& results) {
  std::ostringstream runs_csv, summary_csv;
  runs_csv << "mode,k,robots,n,run,seed,finished,F_t_s,synced,synced_s,AC_bytes,AC_end_bytes,false_accepted,"
              "proofs_rejected,adversary_messages,bytes_sent";
  summary_csv << "mode,k,robots,n,runs,finished_fraction,synced_fraction,F_t_mean_s,F_t_sd_s,AC_mean_bytes,AC_sd_bytes,"
                 "false_accepted,proofs_rejected_mean,adversary_messages_mean";
  for (size_t k = 0; k < kRejectionKinds; ++k) {
    runs_csv << ",rejected_" << Column(static_cast<Rejection>(k));
    summary_csv << ",rejected_" << Column(static_cast<Rejection>(k)) << "_mean";
  }
  runs_csv << '\n';
  summary_csv << '\n';
  std::vector<Summary> summaries;
  for (size_t ci = 0; ci < configs.size(); ++ci) {
    const AttackConfig& c = configs[ci];
    std::vector<const SwarmSimResult*> runs;
    for (int run = 0; run < o.runs; ++run) {
      const SwarmSimResult& x = results[ci * static_cast<size_t>(o.runs) + static_cast<size_t>(run)];
      runs.push_back(&x);
      runs_csv << c.name() << ',' << c.k << ',' << o.robots << ',' << o.n << ',' << run << ',' << o.seed + run << ','
               << (x.finished ? 1 : 0) << ',' << (x.finished ? Num(x.finish_ms / 1000.0) : "") << ','
               << (x.synced ? 1 : 0) << ',' << (x.synced ? Num(x.synced_ms / 1000.0) : "") << ',' << x.ac_at_finish
               << ',' << x.paper_bytes << ',' << x.false_accepted << ',' << x.proofs_rejected << ','
               << x.adversary_messages << ',' << x.wire_bytes;
      for (uint64_t v : x.rejected) runs_csv << ',' << v;
      runs_csv << '\n';
    }
    const Summary s = Summarise(runs);
    summaries.push_back(s);
    summary_csv << c.name() << ',' << c.k << ',' << o.robots << ',' << o.n << ',' << s.runs << ',' << Num(s.finished)
                << ',' << Num(s.synced) << ',' << Num(s.ft_mean) << ',' << Num(s.ft_sd) << ',' << Num(s.ac_mean) << ','
                << Num(s.ac_sd) << ',' << s.false_accepted << ',' << Num(s.rejected_mean) << ','
                << Num(s.adversary_messages);
    for (double v : s.by_kind) summary_csv << ',' << Num(v);
    summary_csv << '\n';
  }
  for (const auto& [name, text] :
       {std::pair<std::string, std::string>{"runs.csv", runs_csv.str()}, {"summary.csv", summary_csv.str()}}) {
    if (auto st = WriteFileAtomic(o.out + "/" + name, text); !st.ok()) {
      return st.failure();
    }
  }

  return summaries;
}

// The report (--json or a table).
void PrintAttackReport(const AttackOptions& o, const Mission& mission, const std::vector<AttackConfig>& configs,
                       const std::vector<Summary>& summaries, uint64_t false_total, size_t total, double seconds,
                       unsigned threads) {
  if (o.json) {
    nlohmann::json rows = nlohmann::json::array();
    for (size_t ci = 0; ci < configs.size(); ++ci) {
      const Summary& s = summaries[ci];
      auto num = [](double x) { return std::isnan(x) ? nlohmann::json(nullptr) : nlohmann::json(x); };
      nlohmann::json kinds = nlohmann::json::object();
      for (size_t k = 0; k < kRejectionKinds; ++k) kinds[Column(static_cast<Rejection>(k))] = num(s.by_kind[k]);
      rows.push_back({{"mode", configs[ci].name()}, {"k", configs[ci].k}, {"runs", s.runs},
                      {"finished_fraction", num(s.finished)}, {"synced_fraction", num(s.synced)},
                      {"F_t_mean_s", num(s.ft_mean)}, {"F_t_sd_s", num(s.ft_sd)}, {"AC_mean_bytes", num(s.ac_mean)},
                      {"false_accepted", s.false_accepted}, {"proofs_rejected_mean", num(s.rejected_mean)},
                      {"rejected_mean", kinds}, {"adversary_messages_mean", num(s.adversary_messages)}});
    }
    std::cout << nlohmann::json{{"mission", mission.name}, {"robots", o.robots}, {"runs", o.runs}, {"seed", o.seed},
                                {"seconds", seconds}, {"false_accepted", false_total}, {"rows", rows}}
                     .dump(2)
              << "\n";
  } else {
    std::printf("foraging n = %llu, R_n = %llu, %d runs per row (seeds %llu..%llu), tampered robots: the last k\n",
                static_cast<unsigned long long>(o.n), static_cast<unsigned long long>(o.robots), o.runs,
                static_cast<unsigned long long>(o.seed), static_cast<unsigned long long>(o.seed + o.runs - 1));
    std::printf("%-16s %2s %8s %7s %17s %9s %6s %9s  %s\n", "mode", "k", "finished", "synced", "F_t mean (sd) s",
                "AC mean B", "false", "rejected", "rejected per run, by reason");
    for (size_t ci = 0; ci < configs.size(); ++ci) {
      const Summary& s = summaries[ci];
      std::string kinds;
      for (Rejection r : kAttackKinds) {
        const double v = s.by_kind[static_cast<size_t>(r)];
        if (v > 0) kinds += (kinds.empty() ? "" : ", ") + std::string(RejectionName(r)) + " " + Num(v);
      }
      char ft[40];
      std::snprintf(ft, sizeof ft, "%.0f (%.0f)", s.ft_mean, s.ft_sd);
      std::printf("%-16s %2llu %7.0f%% %6.0f%% %17s %9.0f %6llu %9.1f  %s\n", configs[ci].name().c_str(),
                  static_cast<unsigned long long>(configs[ci].k), 100 * s.finished, 100 * s.synced, ft, s.ac_mean,
                  static_cast<unsigned long long>(s.false_accepted), s.rejected_mean, kinds.empty() ? "-" : kinds.c_str());
    }
    std::printf("%zu runs in %.1f s on %u threads; wrote %s/runs.csv, %s/summary.csv\n", total, seconds, threads,
                o.out.c_str(), o.out.c_str());
  }
}

int RunAttack(const AttackOptions& o) {
  auto made = AttackConfigs(o);
  if (!made.ok()) {
    PrintError(made.error());
    return kExitUsage;
  }
  const std::vector<AttackConfig>& configs = *made;
  const Mission mission = PaperForagingMission(o.n);
  auto tree = std::make_shared<const MissionTree>(MissionTree::Encode(mission));
  if (auto dir = PrepareOutputDir(o.out, "swarmctl experiment attack", o.force); !dir.ok()) {
    PrintError(dir.error());
    return kExitUsage;
  }

  const size_t total = configs.size() * static_cast<size_t>(o.runs);
  std::vector<SwarmSimResult> results(total);
  const unsigned threads = o.threads == 0 ? std::max(1u, std::thread::hardware_concurrency()) : o.threads;
  const auto start = Clock::now();
  const Status ran = RunInParallel(total, threads, o.quiet, "attack", [&](size_t i) -> Status {
    const AttackConfig& c = configs[i / static_cast<size_t>(o.runs)];
    SwarmSimConfig sc;
    sc.robots = o.robots;
    // Run r of every configuration uses the same seed: the same world and
    // walks, with and without tampered robots.
    sc.seed = o.seed + i % static_cast<size_t>(o.runs);
    if (o.protocol == "baseline") UseBaselineProtocol(&sc.sync);
    if (c.mode) sc.tampered = LastRobotsTampered(o.robots, c.k, *c.mode);
    for (uint64_t j = 0; c.idle && j < c.k; ++j) sc.idle.push_back(o.robots - 1 - j);
    auto r = RunSwarm(mission, tree, sc);
    if (!r.ok()) return r.failure();
    results[i] = std::move(r).value();
    return OkStatus();
  });
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  if (!ran.ok()) {
    PrintError(ran.error());
    return kExitUsage;
  }

  auto summaries = WriteAttackCsvs(o, configs, results);
  if (!summaries.ok()) {
    PrintError(summaries.error());
    return kExitUsage;
  }
  uint64_t false_total = 0;
  for (const Summary& s : *summaries) false_total += s.false_accepted;
  PrintAttackReport(o, mission, configs, *summaries, false_total, total, seconds, threads);
  if (false_total > 0) {
    PrintError("honest robots accepted " + std::to_string(false_total) + " false operation(s)");
    return kExitNegative;
  }
  return 0;
}

}  // namespace

void RegisterAttackExperiment(CLI::App& experiment) {
  auto o = std::make_shared<AttackOptions>();
  CLI::App* cmd = experiment.add_subcommand(
      "attack", "Foraging with k tampered robots per attack mode: completion, F_t, AC, rejections, false accepts");
  cmd->add_option("--n", o->n, "Mission length (foraging colours)")
      ->capture_default_str()
      ->check(UnsignedRange(1, PaperColours().size()));
  cmd->add_option("--robots", o->robots, "Swarm size R_n, tampered robots included")
      ->capture_default_str()
      ->check(UnsignedRange(1, kMaxSimRobots));
  cmd->add_option("--tampered", o->tampered, "Numbers k of tampered robots, e.g. 0-4")->capture_default_str();
  cmd->add_option("--modes", o->modes, "Attack modes, comma-separated, or all")->capture_default_str();
  cmd->add_option("--runs", o->runs, "Runs per (mode, k)")->capture_default_str()->check(CLI::Range(1, 100000));
  cmd->add_option("--seed", o->seed, "Seed of run 0; run r uses seed + r in every row")
      ->capture_default_str()
      ->check(UnsignedRange(0, UINT64_MAX));
  cmd->add_option("--out", o->out, "Output directory (created, or refilled if this command made it)")->capture_default_str();
  cmd->add_flag("--force", o->force, "Write into a non-empty --out directory this command did not make");
  cmd->add_option("--threads", o->threads, "Worker threads (0 = one per core)")->check(UnsignedRange(0, kMaxThreads));
  cmd->add_option("--protocol", o->protocol,
                  "The honest robots' exchange: current, or baseline (before evidence-only and overheard replies), "
                  "as `swarmctl experiment --protocol`")
      ->check(CLI::IsMember({"current", "baseline"}))
      ->capture_default_str();
  cmd->add_flag("--quiet", o->quiet, "No progress bar");
  cmd->add_flag("--json", o->json, "Print the summary as JSON instead of the table");
  OnRun(cmd, [o] { return RunAttack(*o); });
}

}  // namespace swarmproof::swarmctl
