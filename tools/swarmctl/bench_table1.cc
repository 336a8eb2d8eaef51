// swarmctl bench table1: the paper's Table 1 (memory, AC/R_n and the times G,
// P, V of generating a tree, a proof and a verification), measured here.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <random>
#include <vector>

#include <nlohmann/json.hpp>

#include "metrics/communication.h"
#include "mission/mission_tree.h"
#include "tools/swarmctl/commands.h"

namespace swarmproof::swarmctl {
namespace {

using Clock = std::chrono::steady_clock;

struct Table1Options {
  std::vector<uint64_t> sizes = {7541, 5923, 3599, 16384, 65536, 262144, 1048576};
  int runs = 100;
  int batch = 1000;
  unsigned threads = 0;
  std::string hash = "sha256";
  bool json = false;
};

struct Stat {
  double mean = 0, sd = 0;
};

Stat Summarize(const std::vector<double>& xs) {
  Stat s;
  for (double x : xs) s.mean += x;
  s.mean /= static_cast<double>(xs.size());
  for (double x : xs) s.sd += (x - s.mean) * (x - s.mean);
  s.sd = xs.size() > 1 ? std::sqrt(s.sd / static_cast<double>(xs.size() - 1)) : 0;
  return s;
}

double Seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

// The paper's Table 1 values, for side-by-side comparison (Gumstix Overo).
struct PaperRow {
  uint64_t n;
  const char* model;
  double memory_kb, ac_mb, g, p, v;
};
constexpr PaperRow kPaper[] = {{7541, "Millennium Falcon", 235, 3.39, 0.35, 0.0017, 0.002},
                               {5923, "Taj Mahal", 185, 2.54, 0.28, 0.0016, 0.002},
                               {3599, "Bugatti Chiron", 112, 1.46, 0.16, 0.0015, 0.0018}};

int RunTable1(const Table1Options& o) {
  auto algorithm = ParseHashAlgorithm(o.hash);
  if (!algorithm) {
    std::cerr << "swarmctl: unknown hash \"" << o.hash << "\"\n";
    return kExitUsage;
  }
  const size_t h = DigestSize(*algorithm);
  nlohmann::json rows = nlohmann::json::array();
  if (!o.json) {
    std::printf("Table 1 on this machine: %s, rfc9162, %d runs, P and V averaged over %d calls per run\n",
                std::string(HashAlgorithmName(*algorithm)).c_str(), o.runs, o.batch);
    std::printf("%9s %12s %12s %10s %22s %24s %24s\n", "n", "memory KiB", "tree KiB", "AC/Rn MB", "G s mean (sd)",
                "P s mean (sd)", "V s mean (sd)");
  }
  for (uint64_t n : o.sizes) {
    std::cerr << "table1: n = " << n << " ..." << std::flush;
    Hasher hasher(*algorithm);
    std::vector<OperationHashes> ops(n);
    for (uint64_t i = 0; i < n; ++i) {
      ops[i].h_s = hasher.Hash("piece " + std::to_string(i));
      ops[i].h_a = hasher.Hash(std::string_view("place"));
    }
    std::vector<double> g, p, v;
    std::mt19937_64 rng(n);
    std::unique_ptr<MissionTree> tree;
    for (int r = 0; r < o.runs; ++r) {
      const auto t0 = Clock::now();
      auto built = std::make_unique<MissionTree>(MissionTree::FromOperations(TreeScheme::kRfc9162, *algorithm, ops, o.threads));
      g.push_back(Seconds(t0, Clock::now()));
      tree = std::move(built);
    }
    std::vector<OperationProof> proofs(static_cast<size_t>(o.batch));
    TreeHasher th(TreeScheme::kRfc9162, *algorithm);
    const Digest root = tree->root();
    size_t failures = 0;
    for (int r = 0; r < o.runs; ++r) {
      std::vector<uint64_t> idx(proofs.size());
      for (auto& i : idx) i = rng() % n;
      const auto t0 = Clock::now();
      for (size_t k = 0; k < proofs.size(); ++k) proofs[k] = tree->Prove(idx[k], ops[idx[k]]);
      const auto t1 = Clock::now();
      for (const auto& pr : proofs) failures += VerifyOperationProof(th, pr, root).ok() ? 0 : 1;
      const auto t2 = Clock::now();
      p.push_back(Seconds(t0, t1) / static_cast<double>(proofs.size()));
      v.push_back(Seconds(t1, t2) / static_cast<double>(proofs.size()));
    }
    std::cerr << " done\n";
    if (failures != 0) {
      std::cerr << "swarmctl: " << failures << " proofs failed to verify: the tree code is broken\n";
      return kExitNegative;
    }
    const Stat G = Summarize(g), P = Summarize(p), V = Summarize(v);
    const double memory_kib = static_cast<double>(n * h) / 1024.0;
    const double tree_kib = static_cast<double>(tree->tree().memory_bytes()) / 1024.0;
    // AC/R_n: AC_ul / R_n tends to n P_l |H| as R_n grows.
    const double ac_mb = static_cast<double>(n * PaperProofBytes(n, h)) / (1024.0 * 1024.0);
    nlohmann::json row{{"n", n},          {"memory_kib", memory_kib}, {"tree_kib", tree_kib}, {"ac_per_robot_mib", ac_mb},
                       {"g_mean_s", G.mean}, {"g_sd_s", G.sd},        {"p_mean_s", P.mean},   {"p_sd_s", P.sd},
                       {"v_mean_s", V.mean}, {"v_sd_s", V.sd}};
    for (const auto& pr : kPaper) {
      if (pr.n == n) {
        row["paper"] = {{"model", pr.model}, {"memory_kb", pr.memory_kb}, {"ac_mb", pr.ac_mb},
                        {"g_s", pr.g},       {"p_s", pr.p},               {"v_s", pr.v}};
      }
    }
    rows.push_back(row);
    if (!o.json) {
      char gs[64], ps[64], vs[64];
      std::snprintf(gs, sizeof gs, "%.3e (%.1e)", G.mean, G.sd);
      std::snprintf(ps, sizeof ps, "%.3e (%.1e)", P.mean, P.sd);
      std::snprintf(vs, sizeof vs, "%.3e (%.1e)", V.mean, V.sd);
      std::printf("%9llu %12.1f %12.1f %10.2f %22s %24s %24s\n", static_cast<unsigned long long>(n), memory_kib,
                  tree_kib, ac_mb, gs, ps, vs);
    }
  }
  if (o.json) {
    std::cout << nlohmann::json{{"hash", o.hash}, {"runs", o.runs}, {"rows", rows}}.dump(2) << "\n";
  } else {
    std::printf("\nThe paper (Gumstix Overo): ");
    for (const auto& pr : kPaper) {
      std::printf("%s n=%llu: %.0f KB, %.2f MB, G %.2g s, P %.2g s, V %.2g s; ", pr.model,
                  static_cast<unsigned long long>(pr.n), pr.memory_kb, pr.ac_mb, pr.g, pr.p, pr.v);
    }
    std::printf("\nmemory = n |H| (the leaf hashes, the paper's figure); tree = all 2n-1 nodes a robot holds;\n"
                "AC/Rn = n (log2 n_hat + 2) |H|, the limit of AC_ul / R_n for large swarms.\n");
  }
  return 0;
}

}  // namespace

void RegisterBenchCommands(CLI::App& app) {
  CLI::App* bench = app.add_subcommand("bench", "Measure the costs the paper reports, on this machine");
  bench->require_subcommand(1);
  auto o = std::make_shared<Table1Options>();
  CLI::App* t1 = bench->add_subcommand(
      "table1", "Reproduce the paper's Table 1: memory, AC/R_n, and G, P, V as mean (sd) over runs");
  // 2^24 leaves: a tree of about 1 GiB of SHA-512 digests.
  t1->add_option("--sizes", o->sizes, "Mission sizes n")->delimiter(',')->check(UnsignedRange(1, uint64_t{1} << 24));
  t1->add_option("--runs", o->runs, "Runs per size")->check(CLI::Range(2, 100000));
  t1->add_option("--batch", o->batch, "Proofs generated and verified per run (P and V are per call)")
      ->check(CLI::Range(1, 1000000));
  t1->add_option("--threads", o->threads, "Threads for building trees (0 = one per core)")
      ->check(UnsignedRange(0, 256));
  t1->add_option("--hash", o->hash, "sha256, sha3-256 or sha512")->check(CLI::IsMember({"sha256", "sha3-256", "sha512"}));
  t1->add_flag("--json", o->json, "Print JSON");
  OnRun(t1, [o] { return RunTable1(*o); });
}

}  // namespace swarmproof::swarmctl
