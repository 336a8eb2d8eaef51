// RunInParallel: how the in-process experiment commands (experiment_command.cc,
// attack_command.cc) spread independent runs over the machine's cores, with a
// progress bar on stderr. Each run is a pure function of its index (its seed
// and configuration come from it), so the results do not depend on the
// number of threads or on which thread ran what.
#ifndef SWARMPROOF_TOOLS_SWARMCTL_PARALLEL_RUNS_H_
#define SWARMPROOF_TOOLS_SWARMCTL_PARALLEL_RUNS_H_

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include "util/result.h"

namespace swarmproof::swarmctl {

// The most worker threads an experiment takes: more than any machine here
// has cores, and far from what the process's stack space allows.
inline constexpr uint64_t kMaxThreads = 256;
// The largest swarm the in-process experiments simulate (10,000 fits, at the
// paper's density, in an arena of --arena-side 62.5).
inline constexpr uint64_t kMaxSimRobots = 10000;

// Calls job(i) once for every i in [0, total), on `threads` threads (0: one
// per core). The progress bar is drawn only on a terminal. REQUIRES: job(i) touches only what belongs to run i. Returns
// the error of a failed job, if any (every job still runs).
inline Status RunInParallel(size_t total, unsigned threads, bool quiet, const std::string& label,
                            const std::function<Status(size_t)>& job) {
  using Clock = std::chrono::steady_clock;
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  std::atomic<size_t> next{0}, done{0};
  std::mutex error_mu;
  std::string error;
  // The caller's clock stops when the last job does, not at the next redraw
  // of the bar (a 200 ms sleep used to round every run's time up to it).
  std::mutex done_mu;
  std::condition_variable all_done;
  const auto start = Clock::now();
  quiet = quiet || isatty(STDERR_FILENO) != 1;
  auto worker = [&] {
    for (size_t i = next++; i < total; i = next++) {
      Status s = job(i);
      if (!s.ok()) {
        std::lock_guard<std::mutex> l(error_mu);
        error = s.error();
      }
      if (++done == total) {
        std::lock_guard<std::mutex> l(done_mu);
        all_done.notify_one();
      }
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t) pool.emplace_back(worker);
  while (done < total) {
    if (!quiet) {
      const double f = static_cast<double>(done) / static_cast<double>(total);
      const int bar = static_cast<int>(f * 40);
      std::fprintf(stderr, "\r%s [%.*s%*s] %zu/%zu runs, %.0f s", label.c_str(), bar,
                   "########################################", 40 - bar, "", done.load(), total,
                   std::chrono::duration<double>(Clock::now() - start).count());
      std::fflush(stderr);
    }
    std::unique_lock<std::mutex> l(done_mu);
    all_done.wait_for(l, std::chrono::milliseconds(200), [&] { return done >= total; });
  }
  for (auto& t : pool) t.join();
  if (!quiet) std::fprintf(stderr, "\n");
  if (!error.empty()) return Error{error};
  return OkStatus();
}

}  // namespace swarmproof::swarmctl

#endif  // SWARMPROOF_TOOLS_SWARMCTL_PARALLEL_RUNS_H_
