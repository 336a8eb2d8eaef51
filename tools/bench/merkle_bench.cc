// swarmproof_bench: how close the mission tree comes to the cost of the
// SHA-256 it cannot avoid.
//
// Before any benchmark runs, the binary measures what one SHA-256 compression
// block costs on this machine when hashing in bulk (no per-call overhead).
// Every Merkle node and RFC 9162 leaf is a 65-byte message, two blocks, so
// that figure gives the limit for one thread hashing one message at a time:
//   G  build a tree of n operations: (2n - 1) nodes x 2 blocks
//   V  verify one proof:             (path length + 1 leaf) x 2 blocks
// and the benchmarks report their time as a ratio to that bound. P (produce a
// proof) hashes nothing; it is judged in absolute time. After the run, a
// summary compares the figures with the project's performance goals. The
// summary is informational: the exit status does not depend on it. Last,
// the large-mission figure (mission_encode_figure.h).
//
// Usage: swarmproof_bench [--benchmark_filter=REGEX] [other Google Benchmark flags]
// The machine is shared and noisy: --benchmark_repetitions=3 makes the
// summary use each benchmark's fastest repetition.
#include <benchmark/benchmark.h>
#include <openssl/evp.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "crypto/hasher.h"
#include "merkle/chunk_proof.h"
#include "merkle/inclusion_proof.h"
#include "merkle/merkle_tree.h"
#include "merkle/tree_assembler.h"
#include "merkle/tree_hasher.h"
#include "mission/mission_tree.h"
#include "mission/operation.h"
#include "tools/bench/mission_encode_figure.h"

namespace {

using swarmproof::ChunkCount;
using swarmproof::ChunkTarget;
using swarmproof::Digest;
using swarmproof::HashAlgorithm;
using swarmproof::Hasher;
using swarmproof::MerkleTree;
using swarmproof::MissionTree;
using swarmproof::OperationHashes;
using swarmproof::OperationProof;
using swarmproof::ProveChunk;
using swarmproof::TreeAssembler;
using swarmproof::TreeChunk;
using swarmproof::TreeHasher;
using swarmproof::TreeScheme;

constexpr TreeScheme kScheme = TreeScheme::kRfc9162;
constexpr HashAlgorithm kAlgorithm = HashAlgorithm::kSha256;

// Three irregular sizes, whose odd level counts exercise promoted nodes, then
// two powers of two where threading and memory effects show.
constexpr uint64_t kMissionSizes[] = {3599, 5923, 7541, 65536, 1048576};
// The size from which G(2 threads) is expected to beat one thread's limit;
// below 8192 the library hashes on one thread whatever it is asked.
constexpr uint64_t kLargeMission = 65536;

// Both node and leaf inputs are 65 bytes: with SHA-256 padding, two blocks.
constexpr double kBlocksPerHash = 2.0;

// Goals the summary judges against.
constexpr double kGoalBuildRatio1Thread = 1.3;
constexpr double kGoalBuildRatio2Threads = 1.0;
constexpr double kGoalPathNs = 200.0;
constexpr double kGoalVerifyRatio = 1.5;
constexpr double kGoalBytesPerLeaf = 2 * 32.0;

// Power-of-two counts so the benchmark loops cycle with a mask. P draws from
// many indices so that, on the large trees, the paths are not all cache-hot;
// V holds fewer because each proof is a ~1.5 KB object.
constexpr size_t kProveIndices = size_t{1} << 16;
constexpr size_t kVerifyProofs = size_t{1} << 10;

// Measured in main before any benchmark runs; the benchmarks' own
// ratio_to_limit counters use it. The summary measures it again after them
// and judges against the lower of the two: a limit measured while the machine
// was busy is too high and flatters every ratio (a one-thread build "below
// its limit" is the symptom).
double g_block_ns = 0.0;

// Best time per 64-byte block of bulk SHA-256 through EVP with the digest
// fetched once: the compression cost with no per-call overhead to amortise.
double MeasureBlockNs() {
  constexpr size_t kBufferBytes = size_t{64} << 20;
  constexpr int kPasses = 5;
  // Filled (so every page is touched) before timing: a first touch costs
  // about 11 us per page here, more than hashing the page.
  std::vector<uint8_t> buffer(kBufferBytes, 0xa5);
  EVP_MD* md = EVP_MD_fetch(nullptr, "SHA2-256", nullptr);
  EVP_MD_CTX* ctx = EVP_MD_CTX_new();
  if (md == nullptr || ctx == nullptr) {
    std::fprintf(stderr, "OpenSSL cannot provide SHA2-256\n");
    std::exit(1);
  }
  double best_ns = std::numeric_limits<double>::infinity();
  unsigned char out[EVP_MAX_MD_SIZE];
  unsigned int out_len = 0;
  for (int pass = 0; pass < kPasses; ++pass) {
    const auto start = std::chrono::steady_clock::now();
    const bool ok = EVP_DigestInit_ex2(ctx, md, nullptr) == 1 &&
                    EVP_DigestUpdate(ctx, buffer.data(), buffer.size()) == 1 &&
                    EVP_DigestFinal_ex(ctx, out, &out_len) == 1;
    const auto stop = std::chrono::steady_clock::now();
    if (!ok) {
      std::fprintf(stderr, "SHA2-256 of the calibration buffer failed\n");
      std::exit(1);
    }
    benchmark::DoNotOptimize(out);
    best_ns = std::min(best_ns, std::chrono::duration<double, std::nano>(stop - start).count());
  }
  EVP_MD_CTX_free(ctx);
  EVP_MD_free(md);
  return best_ns / static_cast<double>(kBufferBytes / 64);
}

// SplitMix64: a fixed, portable sequence, so every run proves and verifies
// the same indices.
uint64_t NextRandom(uint64_t* state) {
  uint64_t z = (*state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// One mission of n operations with what P and V need precomputed.
struct MissionFixture {
  uint64_t n = 0;
  std::vector<OperationHashes> ops;
  std::optional<MissionTree> tree;  // optional: MissionTree has no empty state
  std::vector<uint64_t> prove_indices;
  std::vector<OperationProof> proofs;
  double mean_path_length = 0.0;  // over `proofs`
};

std::unique_ptr<MissionFixture> MakeFixture(uint64_t n) {
  auto f = std::make_unique<MissionFixture>();
  f->n = n;
  Hasher hasher(kAlgorithm);
  const Digest h_a = hasher.Hash(std::string_view("place"));
  f->ops.resize(n);
  for (uint64_t i = 0; i < n; ++i) {
    f->ops[i].h_s = hasher.Hash("piece " + std::to_string(i));
    f->ops[i].h_a = h_a;
  }
  f->tree = MissionTree::FromOperations(kScheme, kAlgorithm, f->ops, 1);

  uint64_t rng = 0x5eed0000 + n;
  f->prove_indices.resize(kProveIndices);
  for (uint64_t& index : f->prove_indices) index = NextRandom(&rng) % n;

  TreeHasher th(kScheme, kAlgorithm);
  uint64_t total_path = 0;
  f->proofs.reserve(kVerifyProofs);
  for (size_t k = 0; k < kVerifyProofs; ++k) {
    const uint64_t index = NextRandom(&rng) % n;
    f->proofs.push_back(f->tree->Prove(index, f->ops[index]));
    total_path += swarmproof::InclusionPathLength(index, n);
    // A benchmark of a failing verification would measure the error path.
    if (!swarmproof::VerifyOperationProof(th, f->proofs.back(), f->tree->root()).ok()) {
      std::fprintf(stderr, "proof of operation %llu of %llu does not verify\n",
                   static_cast<unsigned long long>(index), static_cast<unsigned long long>(n));
      std::exit(1);
    }
  }
  f->mean_path_length = static_cast<double>(total_path) / kVerifyProofs;
  return f;
}

// The benchmarks are registered size by size, so only one fixture is alive at
// a time: the 2^20 one alone holds about 260 MB.
MissionFixture& FixtureOfSize(uint64_t n) {
  static std::unique_ptr<MissionFixture> current;
  if (!current || current->n != n) {
    current.reset();  // free the old one before building the new one
    current = MakeFixture(n);
  }
  return *current;
}

long MinorPageFaults() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);  // all threads, including finished helpers
  return usage.ru_minflt;
}

// A counter showing seconds-per-iteration divided by `seconds`: Google
// Benchmark divides a rate counter by the measured time, and kInvert flips it.
benchmark::Counter TimeRatioTo(double seconds) {
  return benchmark::Counter(seconds, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// One interior node through the library's hash path. Not a goal: it shows
// how much of the G and V ratios is per-hash overhead rather than tree code.
void BM_NodeHash(benchmark::State& state) {
  TreeHasher th(kScheme, kAlgorithm);
  uint8_t nodes[64][32];
  for (size_t i = 0; i < 64; ++i) std::memset(nodes[i], static_cast<int>(i), sizeof nodes[i]);
  uint8_t out[32];
  size_t k = 0;
  for (auto _ : state) {
    th.NodeHash(nodes[k & 63], nodes[(k + 1) & 63], out);
    benchmark::DoNotOptimize(out);
    ++k;
  }
  state.counters["ratio_to_limit"] = TimeRatioTo(kBlocksPerHash * g_block_ns * 1e-9);
  state.counters["ns_per_call"] = TimeRatioTo(1e-9);
}

void BM_Build(benchmark::State& state, uint64_t n, unsigned threads) {
  const MissionFixture& f = FixtureOfSize(n);
  const double limit_ns = (2.0 * static_cast<double>(n) - 1.0) * kBlocksPerHash * g_block_ns;
  size_t memory_bytes = 0;
  const long faults_before = MinorPageFaults();
  for (auto _ : state) {
    MissionTree tree = MissionTree::FromOperations(kScheme, kAlgorithm, f.ops, threads);
    Digest root = tree.root();
    benchmark::DoNotOptimize(root);
    memory_bytes = tree.tree().memory_bytes();
  }
  const long faults = MinorPageFaults() - faults_before;
  state.counters["ratio_to_limit"] = TimeRatioTo(limit_ns * 1e-9);
  state.counters["bytes_per_leaf"] = static_cast<double>(memory_bytes) / static_cast<double>(n);
  // On the largest tree, first touches of fresh pages cost more than hashing.
  state.counters["faults_per_iter"] = benchmark::Counter(static_cast<double>(faults), benchmark::Counter::kAvgIterations);
}

void BM_Prove(benchmark::State& state, uint64_t n) {
  const MissionFixture& f = FixtureOfSize(n);
  // Assigning into one proof keeps the evidence storage; Prove still builds a
  // new path vector each call, which is part of what this measures.
  OperationProof proof;
  size_t k = 0;
  for (auto _ : state) {
    const uint64_t index = f.prove_indices[k++ & (kProveIndices - 1)];
    proof = f.tree->Prove(index, f.ops[index]);
    benchmark::DoNotOptimize(proof.inclusion.path.data());
    benchmark::ClobberMemory();
  }
  state.counters["ns_per_call"] = TimeRatioTo(1e-9);
}

void BM_InclusionPath(benchmark::State& state, uint64_t n) {
  const MissionFixture& f = FixtureOfSize(n);
  std::vector<Digest> path;
  path.reserve(64);  // deeper than any tree: the loop never allocates
  size_t k = 0;
  for (auto _ : state) {
    const uint64_t index = f.prove_indices[k++ & (kProveIndices - 1)];
    f.tree->tree().InclusionPath(index, &path);
    benchmark::DoNotOptimize(path.data());
    benchmark::ClobberMemory();
  }
  state.counters["ns_per_call"] = TimeRatioTo(1e-9);
}

// A tree fetched in checked chunks (merkle/tree_assembler.h): every chunk of
// 2^10 leaves verified against the root and kept, then the levels above
// hashed. Informational: beside G, it shows what a robot that fetches its
// tree spends hashing it and holds. The leaves come hashed, so its limit is
// the n - 1 interior nodes (a chunk's path costs a dozen hashes more).
constexpr unsigned kAssembleChunkLog2 = 10;

void BM_Assemble(benchmark::State& state, uint64_t n) {
  const MissionFixture& f = FixtureOfSize(n);
  const MerkleTree& tree = f.tree->tree();
  std::vector<TreeChunk> chunks;
  for (uint64_t k = 0; k < ChunkCount(n, kAssembleChunkLog2); ++k) chunks.push_back(ProveChunk(tree, kAssembleChunkLog2, k));
  const ChunkTarget target{tree.root(), n, kAssembleChunkLog2};
  size_t memory_bytes = 0;
  for (auto _ : state) {
    TreeAssembler a(kScheme, kAlgorithm, target);
    for (const TreeChunk& c : chunks) {
      if (a.Offer(c).kind != TreeAssembler::Verdict::Kind::kKept) {
        state.SkipWithError("an honest chunk was refused");
        return;
      }
    }
    memory_bytes = a.memory_bytes();
    auto assembled = a.Finish();
    if (!assembled.ok()) {
      state.SkipWithError("the assembled tree has another root");
      return;
    }
    Digest root = assembled->root();
    benchmark::DoNotOptimize(root);
  }
  state.counters["bytes_per_leaf"] = static_cast<double>(memory_bytes) / static_cast<double>(n);
}

void BM_Verify(benchmark::State& state, uint64_t n) {
  const MissionFixture& f = FixtureOfSize(n);
  TreeHasher th(kScheme, kAlgorithm);
  const Digest root = f.tree->root();
  const double limit_ns = (f.mean_path_length + 1.0) * kBlocksPerHash * g_block_ns;
  size_t k = 0;
  for (auto _ : state) {
    const OperationProof& proof = f.proofs[k++ & (kVerifyProofs - 1)];
    bool ok = swarmproof::VerifyOperationProof(th, proof, root).ok();
    benchmark::DoNotOptimize(ok);
  }
  state.counters["ratio_to_limit"] = TimeRatioTo(limit_ns * 1e-9);
  state.counters["ns_per_call"] = TimeRatioTo(1e-9);
  state.counters["path_length"] = f.mean_path_length;
}

constexpr char kNodeHashName[] = "H_node_hash";
std::string BuildName(uint64_t n, unsigned threads) {
  return "G_build/n:" + std::to_string(n) + "/threads:" + std::to_string(threads);
}
std::string ProveName(uint64_t n) { return "P_prove/n:" + std::to_string(n); }
std::string PathName(uint64_t n) { return "P_inclusion_path/n:" + std::to_string(n); }
std::string VerifyName(uint64_t n) { return "V_verify/n:" + std::to_string(n); }
std::string AssembleName(uint64_t n) {
  return "A_assemble/n:" + std::to_string(n) + "/chunk:" + std::to_string(1u << kAssembleChunkLog2);
}

void RegisterBenchmarks() {
  benchmark::RegisterBenchmark(kNodeHashName, BM_NodeHash)->UseRealTime()->MinTime(0.2);
  for (const uint64_t n : kMissionSizes) {
    for (const unsigned threads : {1u, 2u}) {
      auto* b = benchmark::RegisterBenchmark(BuildName(n, threads).c_str(), BM_Build, n, threads);
      // Real time: with two threads the helper's CPU time is not the caller's.
      b->UseRealTime()->Unit(benchmark::kMillisecond);
      // A 2^20 build takes a few hundred ms; a fixed count keeps the run short.
      if (n >= 1048576) {
        b->Iterations(4);
      } else {
        b->MinTime(0.3);
      }
    }
    benchmark::RegisterBenchmark(ProveName(n).c_str(), BM_Prove, n)->UseRealTime()->MinTime(0.2);
    benchmark::RegisterBenchmark(PathName(n).c_str(), BM_InclusionPath, n)->UseRealTime()->MinTime(0.2);
    benchmark::RegisterBenchmark(VerifyName(n).c_str(), BM_Verify, n)->UseRealTime()->MinTime(0.2);
    if (n >= kLargeMission) {
      auto* a = benchmark::RegisterBenchmark(AssembleName(n).c_str(), BM_Assemble, n);
      a->UseRealTime()->Unit(benchmark::kMillisecond);
      if (n >= 1048576) a->Iterations(4);
      else a->MinTime(0.3);
    }
  }
}

// What the summary needs of one benchmark's result.
struct Measured {
  double real_ns_per_iter = 0.0;
  std::map<std::string, double> counters;
};

// Prints as the console reporter does and keeps each benchmark's fastest
// repetition for the summary.
class CollectingReporter : public benchmark::ConsoleReporter {
 public:
  using benchmark::ConsoleReporter::ConsoleReporter;

  void ReportRuns(const std::vector<Run>& runs) override {
    // The counters are final by now; without their rate and invert flags the
    // console prints a ratio as "1.23" rather than as a time ("1.23s").
    std::vector<Run> shown = runs;
    for (Run& run : shown) {
      for (auto& named : run.counters) named.second.flags = benchmark::Counter::kDefaults;
    }
    benchmark::ConsoleReporter::ReportRuns(shown);
    for (const Run& run : runs) {
      if (run.error_occurred || run.run_type != Run::RT_Iteration || run.iterations == 0) continue;
      Measured m;
      m.real_ns_per_iter = run.real_accumulated_time * 1e9 / static_cast<double>(run.iterations);
      for (const auto& [name, counter] : run.counters) m.counters[name] = counter.value;
      // The registered name, without the "/min_time:..." decorations.
      auto [it, inserted] = results_.try_emplace(run.run_name.function_name, m);
      if (!inserted && m.real_ns_per_iter < it->second.real_ns_per_iter) it->second = m;
    }
  }

  const Measured* Find(const std::string& name) const {
    auto it = results_.find(name);
    return it == results_.end() ? nullptr : &it->second;
  }

 private:
  std::map<std::string, Measured> results_;
};

const char* Verdict(bool pass) { return pass ? "PASS" : "MISS"; }

double CounterOf(const Measured& m, const std::string& name) {
  auto it = m.counters.find(name);
  return it == m.counters.end() ? std::nan("") : it->second;
}

// The load averages (1, 5, 15 minutes) as text, or "unknown".
std::string LoadAverage() {
  double load[3];
  if (getloadavg(load, 3) != 3) return "unknown";
  char text[64];
  std::snprintf(text, sizeof text, "%.2f %.2f %.2f", load[0], load[1], load[2]);
  return text;
}

// A ratio to the limit, marked where it is below `floor`: one thread cannot
// hash a tree faster per node than it hashes a single node (the node-hash
// ratio, below 1 because its two-block fast path beats bulk EVP), so a lower
// figure means the limit was measured while the machine was busy.
std::string Ratio(double ratio, double floor) {
  char text[96];
  std::snprintf(text, sizeof text, "%5.2fx%s", ratio,
                ratio < 0.95 * floor ? " (below one node hash's ratio: limit measured under load?)" : "");
  return text;
}

void PrintSummary(const CollectingReporter& reporter) {
  std::printf("\nGoals (block_ns = %.2f; informational)\n", g_block_ns);
  double floor = 0.0;  // one node hash's ratio: no one-thread figure can be lower
  if (const Measured* h = reporter.Find(kNodeHashName)) {
    const double ns = CounterOf(*h, "ns_per_call");
    floor = ns / (kBlocksPerHash * g_block_ns);
    std::printf("one node hash  %8.1f ns  limit %8.1f ns  ratio %s  (no goal: the floor under G and V)\n", ns,
                kBlocksPerHash * g_block_ns, Ratio(floor, 0.0).c_str());
  }
  for (const uint64_t n : kMissionSizes) {
    std::printf("n = %llu\n", static_cast<unsigned long long>(n));
    const double limit_ms = (2.0 * static_cast<double>(n) - 1.0) * kBlocksPerHash * g_block_ns * 1e-6;
    if (const Measured* g1 = reporter.Find(BuildName(n, 1))) {
      const double ratio = g1->real_ns_per_iter * 1e-6 / limit_ms;
      std::printf("  G 1 thread   %10.3f ms  limit %8.3f ms  ratio %s  goal <= %.1fx  %s  (%.0f page faults)\n",
                  g1->real_ns_per_iter * 1e-6, limit_ms, Ratio(ratio, floor).c_str(), kGoalBuildRatio1Thread,
                  Verdict(ratio <= kGoalBuildRatio1Thread), CounterOf(*g1, "faults_per_iter"));
    }
    if (const Measured* g2 = reporter.Find(BuildName(n, 2))) {
      const double ratio = g2->real_ns_per_iter * 1e-6 / limit_ms;
      std::printf("  G 2 threads  %10.3f ms  limit %8.3f ms  ratio %s  goal <  %.1fx  %s  (%.0f page faults)\n",
                  g2->real_ns_per_iter * 1e-6, limit_ms, Ratio(ratio, 0.0).c_str(), kGoalBuildRatio2Threads,
                  n >= kLargeMission ? Verdict(ratio < kGoalBuildRatio2Threads) : "(not judged below 65536)",
                  CounterOf(*g2, "faults_per_iter"));
    }
    if (const Measured* p = reporter.Find(PathName(n))) {
      const double ns = CounterOf(*p, "ns_per_call");
      std::printf("  P path       %10.1f ns                              goal <  %.0f ns  %s\n", ns, kGoalPathNs,
                  Verdict(ns < kGoalPathNs));
    }
    if (const Measured* p = reporter.Find(ProveName(n))) {
      std::printf("  P Prove()    %10.1f ns                              (by value, informational)\n",
                  CounterOf(*p, "ns_per_call"));
    }
    if (const Measured* a = reporter.Find(AssembleName(n))) {
      const double nodes_limit_ms = (static_cast<double>(n) - 1.0) * kBlocksPerHash * g_block_ns * 1e-6;
      std::printf("  A chunks     %10.3f ms  limit %8.3f ms  ratio %s  (fetched in checked chunks of %u, the n - 1 "
                  "interior nodes hashed; %.2f bytes/leaf; informational)\n",
                  a->real_ns_per_iter * 1e-6, nodes_limit_ms,
                  Ratio(a->real_ns_per_iter * 1e-6 / nodes_limit_ms, 0.0).c_str(), 1u << kAssembleChunkLog2,
                  CounterOf(*a, "bytes_per_leaf"));
    }
    if (const Measured* v = reporter.Find(VerifyName(n))) {
      const double path_length = CounterOf(*v, "path_length");
      const double limit_ns = (path_length + 1.0) * kBlocksPerHash * g_block_ns;
      const double ratio = CounterOf(*v, "ns_per_call") / limit_ns;
      std::printf("  V            %10.1f ns  limit %8.1f ns  ratio %s  goal <  %.1fx  %s\n",
                  CounterOf(*v, "ns_per_call"), limit_ns, Ratio(ratio, floor).c_str(), kGoalVerifyRatio,
                  Verdict(ratio < kGoalVerifyRatio));
    }
    if (const Measured* g1 = reporter.Find(BuildName(n, 1))) {
      const double bytes = CounterOf(*g1, "bytes_per_leaf");
      std::printf("  memory       %10.2f bytes/leaf                      goal <= %.0f    %s\n", bytes,
                  kGoalBytesPerLeaf, Verdict(bytes <= kGoalBytesPerLeaf));
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;

  const std::string load_before = LoadAverage();
  g_block_ns = MeasureBlockNs();
  std::printf("SHA-256 bulk: block_ns = %.2f ns per 64-byte block (best of 5 passes over 64 MiB); load average %s\n",
              g_block_ns, load_before.c_str());
  std::fflush(stdout);

  RegisterBenchmarks();
  // Colour only on a terminal, so that redirected output stays plain text.
  const int options = benchmark::ConsoleReporter::OO_Tabular | (isatty(STDOUT_FILENO) ? benchmark::ConsoleReporter::OO_Color : 0);
  CollectingReporter reporter(static_cast<benchmark::ConsoleReporter::OutputOptions>(options));
  benchmark::RunSpecifiedBenchmarks(&reporter);
  std::fflush(stdout);
  const std::string load_after = LoadAverage();
  const double block_ns_before = g_block_ns;
  const double block_ns_after = MeasureBlockNs();
  g_block_ns = std::min(block_ns_before, block_ns_after);
  std::printf("\nSHA-256 limit: block_ns %.2f before the benchmarks, %.2f after; the summary judges against the lower "
              "(the table's ratio_to_limit used the first)\nload average (1, 5, 15 min): %s before, %s after\n",
              block_ns_before, block_ns_after, load_before.c_str(), load_after.c_str());
  PrintSummary(reporter);
  swarmproof::bench::PrintMissionEncodeFigure();
  benchmark::Shutdown();
  return 0;
}
