// swarmctl run, the main job. Starts a simulated swarm on this machine (one
// swarmd per robot and the sim-bridge, all over DDS on loopback), pushes the
// signed mission, shows progress, stops everything it started, and reports
// the paper's metrics, with a run record (JSON) and a picture (SVG).
//
// In phases, each its own part: the launch (run_launch.h: the plan, the
// operator and its enrolment, the children's command lines), the run loop
// (run_loop.h: this process on DDS, and every wait), the report
// (run_report.h: the figures, the record, the exit code). This file holds
// the command line and the order of the phases.
#include <memory>

#include "platform/command_line.h"
#include "tools/swarmctl/commands.h"
#include "tools/swarmctl/run_launch.h"
#include "tools/swarmctl/run_loop.h"
#include "tools/swarmctl/run_report.h"

namespace swarmproof::swarmctl {
namespace {

int RunSwarm(const RunOptions& given) {
  RunPlan plan;
  if (const int rc = PlanRun(given, &plan); rc != kExitOk) return rc;
  Operator op;
  if (const int rc = MakeOperator(plan, &op); rc != kExitOk) return rc;
  std::unique_ptr<RunObserver> observer;
  if (const int rc = RunObserver::Open(plan, op, &observer); rc != kExitOk) return rc;
  CatchInterrupts();
  // Declared after the observer, so stopped before it leaves the domain.
  Children children;
  if (const int rc = StartRobots(plan, *observer, children); rc != kExitOk) return rc;
  WorldRun run;
  if (const int rc = PushMission(plan, op, *observer, &run.mission_held_s); rc != kExitOk) return rc;
  if (const int rc = RunWorld(plan, *observer, children, &run); rc != kExitOk) return rc;
  return ReportRun(plan, *observer, run);
}

}  // namespace

void RegisterRunCommand(CLI::App& app) {
  auto o = std::make_shared<RunOptions>();
  CLI::App* run = app.add_subcommand(
      "run", "Run a simulated swarm on this machine: one swarmd per robot and the sim-bridge over DDS on loopback");
  run->add_option("--mission", o->mission_path, "Mission file (foraging or maze)")->required()->check(CLI::ExistingFile);
  run->add_option("--robots", o->robots, "Number of robots")->capture_default_str()->check(UnsignedRange(1, kMaxRobots));
  run->add_option("--protocol", o->protocol,
                  "The robots' exchange: current, or baseline (before evidence-only and overheard replies), as "
                  "`swarmctl experiment --protocol`")
      ->check(CLI::IsMember({"current", "baseline"}))
      ->capture_default_str();
  run->add_option("--seed", o->seed, "Seed of the world and the robots' random walks")
      ->capture_default_str()
      ->check(UnsignedRange(0, UINT64_MAX));
  auto* lock = run->add_flag("--lockstep", o->lockstep, "Advance a tick when every robot has answered (the default)");
  auto* chunks = run->add_flag("--chunks", o->chunks,
                               "The default: push the signed head only and serve the tree in chunks while the run "
                               "lasts, as `swarmctl push` (robots fetch it from this process and from each other)");
  run->add_flag("--whole-tree", o->whole_tree,
                "Push the whole tree file in the signed announcement instead, as `swarmctl push --whole-tree`")
      ->excludes(chunks);
  auto* seq = run->add_flag("--sequential", o->sequential,
                            "Lockstep robot by robot: robot N+1 senses after robot N's action, as the in-process runner");
  run->add_option("--speed", o->speed, "Real time times this instead of lockstep")
      ->excludes(lock)
      ->excludes(seq)
      ->check(RealRange(0.001, 1000.0));
  run->add_option("--domain", o->domain, "DDS domain id for this run")->capture_default_str()->check(UnsignedRange(0, 232));
  run->add_option("--out", o->out_dir,
                  "Directory for logs, the run record and the picture (default runs/KIND-R-seedS): created, or "
                  "refilled if an earlier run made it; a non-empty directory of anything else needs --force");
  run->add_flag("--force", o->force, "Write into a non-empty --out directory that no run made (nothing is removed)");
  run->add_option("--time-cap-s", o->time_cap_s,
                  "Time cap TC, simulated seconds (default: the profile's; 5100 without --profile)")
      ->check(RealRange(0.001, 1e9));
  auto* side = run->add_option("--arena-side", o->arena_side_m,
                               "Side of the square arena, m (default the profile's, 2.5 without one): the 5 x 5 "
                               "cells grow with it, as `swarmctl experiment --arena-side`; for runs at a fixed "
                               "density, e.g. 2.5 x sqrt(R / 16) for R robots");
  side->check(RealRange(0.1, 1000.0));
  run->add_option("--cell-size", o->cell_size_m,
                  "Side of a DDS partition cell, m, for every swarmd (swarmd --cell-size): a robot hears the 3 x 3 "
                  "cells around its own, so it must be at least C_range. Default: one cell for the whole arena "
                  "(twice its side), as each cell change costs every participant of the swarm (DDS discovery is "
                  "all-to-all) more than the beacons the cells keep out, at the sizes measured in docs/scale.md")
      ->check(RealRange(0.001, 1e6));
  run->add_option("--radio", o->radio,
                  "How beacons, queries and proofs travel: bridge, by the bridge's radio: each robot's ride in its "
                  "MotionCommand and the bridge passes them, in their Perceptions, only to the robots within C_range "
                  "(swarmd --radio bridge, sim-bridge --radio-range), so a daemon's cost follows its neighbours, not "
                  "the swarm (docs/scale.md); dds, on their topics, as real robots without a bridge do (every robot "
                  "of a partition cell hears every beacon of it, every query and proof of the swarm, and drops what "
                  "comes from beyond C_range)")
      ->check(CLI::IsMember({"dds", "bridge"}))
      ->capture_default_str();
  auto* profile = run->add_option("--profile", o->profile_path,
                                  "World profile (missions/profiles/*.json): every setting of the world, the robots' "
                                  "range and loss and the controllers, given to sim-bridge and every swarmd (default: "
                                  "the built-in paper-text settings)");
  profile->check(CLI::ExistingFile);
  side->excludes(profile);  // the bridge takes the arena from the profile whole
  run->add_option("--until", o->until,
                  "synced: run until every robot holds every operation (or the time cap); finished: stop at F_t, "
                  "once the mission is finished, without waiting for the robots still catching up (the paper's runs "
                  "end at F_t; exit 0 then needs only the mission finished)")
      ->check(CLI::IsMember({"synced", "finished"}))
      ->capture_default_str();
  run->add_option("--timeout-s", o->wall_timeout_s, "Give up after this much wall time")
      ->capture_default_str()
      ->check(CLI::Range(1, 7 * 24 * 3600));
  run->add_flag("--json", o->json, "Print the run record as JSON");
  run->add_flag("--quiet", o->quiet, "No progress line");
  run->add_flag("--view", o->view, "Serve the live view during the run and print its URL (swarmctl view's page)");
  run->add_option("--view-listen", o->view_listen, "With --view: ADDR:PORT to serve on (port 0: any free one)")
      ->capture_default_str();
  run->add_option("--view-linger-s", o->view_linger_s,
                  "With --view: keep serving the final state this long after the run (Ctrl-C ends it sooner)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 86400.0));
  OnRun(run, [o] { return RunSwarm(*o); });
}

}  // namespace swarmproof::swarmctl
