// swarmctl run, the report: what the run found, once its children are
// stopped.
//
// It owns the run's figures (lib/metrics/run_figures.h, from every robot's
// last RobotStatus and the bridge's record: the same computation as the
// in-process runner's), the run record (run.json, with the view's record
// inside), the picture (run.svg), the report on stdout (with --json, the
// record itself) and the exit code, with its one-line reason on stderr.
//
// It may read world.json and write run.json and run.svg in the run's
// directory, write stdout and stderr and, with --view, keep the live view
// up for --view-linger-s; it starts and stops no process and sends nothing.
#ifndef SWARMPROOF_TOOLS_SWARMCTL_RUN_REPORT_H_
#define SWARMPROOF_TOOLS_SWARMCTL_RUN_REPORT_H_

#include "tools/swarmctl/run_launch.h"
#include "tools/swarmctl/run_loop.h"

namespace swarmproof::swarmctl {

// Writes the record and the picture, reports, and returns the run's exit
// code: kExitOk when the mission was finished and every robot holds it
// (with --until finished, finished is enough), else the reason is printed.
// REQUIRES: RunWorld(plan, observer, ..., &run) returned kExitOk
int ReportRun(const RunPlan& plan, RunObserver& observer, const WorldRun& run);

}  // namespace swarmproof::swarmctl

#endif  // SWARMPROOF_TOOLS_SWARMCTL_RUN_REPORT_H_
