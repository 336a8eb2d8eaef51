// Child processes for the shells that orchestrate others (`swarmctl run`):
// start one with its output in a log file, and stop it, politely first.
#ifndef SWARMPROOF_PLATFORM_PROCESS_H_
#define SWARMPROOF_PLATFORM_PROCESS_H_

#include <sys/types.h>

#include <string>
#include <vector>

#include "util/result.h"

namespace swarmproof {

// Starts argv[0] (a path) with stdout and stderr appended to log_path.
Result<pid_t> SpawnProcess(const std::vector<std::string>& argv, const std::string& log_path);

// SIGTERM, then SIGKILL after grace_ms; reaps the child. Returns its exit
// status as waitpid reports it (-1 if it was already gone).
int StopProcess(pid_t pid, int grace_ms);

// True while the child runs (reaps it, and stores its status, once it ends).
bool ProcessRunning(pid_t pid, int* status = nullptr);

// CPU time (user + system, s) a running process has used so far, from
// /proc/PID/stat; an error when it is gone or /proc is unreadable.
Result<double> ProcessCpuSeconds(pid_t pid);

// The directory of the running executable, to find its sibling programs.
std::string ExecutableDir();

}  // namespace swarmproof

#endif  // SWARMPROOF_PLATFORM_PROCESS_H_
