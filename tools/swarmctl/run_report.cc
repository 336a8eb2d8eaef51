#include "tools/swarmctl/run_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <thread>

#include <nlohmann/json.hpp>

#include "metrics/accepted_by_finish.h"
#include "metrics/run_figures.h"
#include "platform/command_line.h"
#include "platform/file_io.h"
#include "tools/swarmctl/mission_io.h"
#include "tools/swarmctl/run_picture.h"

namespace swarmproof::swarmctl {
namespace {

using nlohmann::json;

// What the bridge's own record (world.json, written as it stopped) adds to
// what was heard: how far the world ran (WorldStatus is sampled, so the last
// one heard can be behind a robot's last acceptance), how long the bridge
// waited for the robots to match (discovery), and how long the world then
// ran: wall time per tick is the world's alone.
struct BridgeRecord {
  uint64_t simulated_ms = 0;
  json matched_s = nullptr;
  json world_wall_s = nullptr;
};

BridgeRecord ReadBridgeRecord(const std::string& dir, uint64_t last_heard_ms) {
  BridgeRecord b;
  b.simulated_ms = last_heard_ms;
  auto text = ReadFileBytes(dir + "/world.json", 1ULL << 30);
  if (!text.ok()) return b;
  const json world = json::parse(text->begin(), text->end(), nullptr, /*allow_exceptions=*/false);
  if (!world.is_object()) return b;
  if (world.contains("time_ms") && world["time_ms"].is_number_unsigned()) {
    b.simulated_ms = std::max(b.simulated_ms, world["time_ms"].get<uint64_t>());
  }
  if (world.contains("robots_matched_s") && world["robots_matched_s"].is_number()) {
    b.matched_s = world["robots_matched_s"];
  }
  if (world.contains("world_wall_s") && world["world_wall_s"].is_number()) b.world_wall_s = world["world_wall_s"];
  return b;
}

// The run's figures from every robot's last status. AC at F_t is counted on
// the bridge's clock from the times each robot reports
// (metrics/accepted_by_finish.h), when they are all there: not when a robot
// accepted more proofs than the status has room for, or went unheard; then
// over the whole run, and the record says so. AC_sent, the proof bytes
// really sent, by F_t on the same terms.
RunFigures FiguresOf(const RunPlan& plan, const Observed& seen) {
  std::vector<RobotFigures> robots;
  std::vector<uint64_t> finished_ms;
  std::vector<AcceptedProofs> acceptances;
  std::vector<SentProofs> sends;
  for (const auto& [id, r] : seen.robots) {
    RobotFigures& f = robots.emplace_back();
    f.operations_performed = r.operations_performed;
    f.proofs_sent = r.proofs_sent;
    f.proofs_accepted = r.proofs_received;
    f.proofs_rejected = r.proofs_rejected;
    f.paper_bytes_sent = r.paper_bytes_sent;
    f.proof_bytes_sent = r.proof_bytes_sent;
    f.wire_bytes_sent = r.bytes_sent;
    f.overheard_accepted = r.overheard_accepted;
    f.notices_sent = r.notices_sent;
    f.suspensions = r.suspensions;
    f.samples_refused = r.samples_refused;
    finished_ms.push_back(r.finished_ms);
    acceptances.push_back({r.proofs_received, r.accepted_at_ms});
    sends.push_back({r.proofs_sent, r.sent_at_ms, r.sent_bytes});
  }
  RunFacts facts;
  facts.n = plan.n;
  facts.hash_bytes = DigestSize(plan.tree->algorithm());
  facts.robots = plan.o.robots;
  if (const auto finish = FinishFromReports(finished_ms, static_cast<uint64_t>(plan.o.time_cap_s * 1000))) {
    facts.finish_ms = finish->ms;
    if (seen.robots.size() == plan.o.robots) {
      facts.accepted_by_finish = ProofsAcceptedByFinish(acceptances, finish->performer, finish->ms);
      facts.proof_bytes_by_finish = ProofBytesSentByFinish(sends, finish->ms);
    }
  }
  return ComputeRunFigures(robots, facts);
}

bool EveryRobotHoldsAll(const RunPlan& plan, const Observed& seen) {
  return seen.robots.size() == plan.o.robots &&
         std::all_of(seen.robots.begin(), seen.robots.end(), [&](const auto& kv) { return kv.second.index == plan.n; });
}

json PerRobotJson(const Observed& seen) {
  json out = json::array();
  for (const auto& [id, r] : seen.robots) {
    out.push_back({{"robot", id}, {"index", r.index}, {"operations_performed", r.operations_performed},
                   {"proofs_sent", r.proofs_sent}, {"proofs_received", r.proofs_received},
                   {"proofs_rejected", r.proofs_rejected}, {"bytes_sent", r.bytes_sent},
                   {"finished_ms", r.finished_ms}, {"samples_refused", r.samples_refused},
                   {"accepted_at_ms", r.accepted_at_ms}, {"proof_bytes_sent", r.proof_bytes_sent},
                   {"overheard_accepted", r.overheard_accepted}, {"notices_sent", r.notices_sent},
                   {"suspensions", r.suspensions}});
  }
  return out;
}

// Each daemon's CPU seconds over the world's run, and per simulated second.
struct DaemonCpu {
  json used = json::array();
  json per_sim_s = nullptr;
};

DaemonCpu DaemonCpuOf(const WorldRun& run) {
  DaemonCpu out;
  double sum = 0, max = 0;
  for (size_t k = 0; k < run.cpu_at_end.size() && k < run.cpu_at_start.size(); ++k) {
    const double used = std::max(0.0, run.cpu_at_end[k] - run.cpu_at_start[k]);
    out.used.push_back(used);
    sum += used;
    max = std::max(max, used);
  }
  if (run.cpu_sim_s > 0 && !out.used.empty()) {
    out.per_sim_s = {{"mean", sum / out.used.size() / run.cpu_sim_s}, {"max", max / run.cpu_sim_s}};
  }
  return out;
}

// What the operator's push process served (the tree in chunks), for run.json.
json TreeServerJson(const TreeServer& server) {
  const auto& c = server.counters();
  const auto& w = server.writer_counters();
  return {{"chunks_answered", c.answered},       {"over_budget", c.over_budget},
          {"no_such_chunk", c.no_such_chunk},     {"reply_writers_made", w.writers_made},
          {"reply_writers_evicted", w.writers_evicted}, {"requests_held", w.held},
          {"requests_expired", w.expired},        {"requests_overflowed", w.overflowed}};
}

json OrNull(double v) { return std::isnan(v) ? json(nullptr) : json(v); }

// run.json is indented for people, but the view's record (view_record.h) is
// written on one line: indented, every number of every row would take a line.
constexpr const char* kViewPlaceholder = "@view-record@";
std::string RecordText(const json& record, const json& view) {
  std::string text = record.dump(2) + "\n";
  const std::string mark = json(kViewPlaceholder).dump();
  if (const size_t at = text.find(mark); at != std::string::npos) text.replace(at, mark.size(), view.dump());
  return text;
}

json RunRecord(const RunPlan& plan, const RunObserver& observer, const WorldRun& run, const RunFigures& f,
               const BridgeRecord& bridge) {
  const RunOptions& o = plan.o;
  const RobotFigures& t = f.totals;
  const DaemonCpu cpu = DaemonCpuOf(run);
  const TreeServer* tree_server = observer.tree_server();
  return {{"mission", o.mission_path},
          {"kind", plan.kind},
          {"root", plan.tree->root().hex()},
          {"n", plan.n},
          {"robots", o.robots},
          {"seed", o.seed},
          {"mode", o.speed > 0 ? "realtime" : "lockstep"},
          {"sequential", o.sequential},
          {"protocol", o.protocol},
          {"domain", o.domain},
          {"finished", f.finished},
          {"F_t_s", f.finished ? json(f.finish_ms / 1000.0) : json(nullptr)},
          {"time_cap_s", o.time_cap_s},
          {"profile", plan.profile.name},
          {"simulated_s", bridge.simulated_ms / 1000.0},
          {"wall_s", std::chrono::duration<double>(RunClock::now() - run.wall_start).count()},
          {"every_robot_holds_all", EveryRobotHoldsAll(plan, observer.seen())},
          {"until", o.until},
          {"arena_side_m", o.arena_side_m > 0 ? o.arena_side_m : static_cast<double>(plan.profile.world.arena.side_m)},
          {"mission_held_s", run.mission_held_s},
          {"bridge_matched_s", bridge.matched_s},
          {"world_wall_s", bridge.world_wall_s},
          {"dds_heartbeat_ms", plan.network.heartbeat_interval_ms},
          {"dds_lease_ms", *plan.network.lease_ms},
          {"dds_cell_size_m", o.cell_size_m},
          {"radio", o.radio},
          {"tree_server", tree_server ? TreeServerJson(*tree_server) : json(nullptr)},
          {"daemon_cpu_s", cpu.used},
          {"bridge_cpu_s", run.bridge_cpu_s},
          {"daemon_cpu_per_sim_s", cpu.per_sim_s},
          {"AC_bytes", f.ac_bytes},
          {"AC_counted_at", f.accepted_at_finish ? "F_t" : "end"},
          {"AC_end_bytes", f.ac_end_bytes},
          {"AC_ul_bytes", f.ac_ul_bytes},
          {"proofs_accepted", t.proofs_accepted},
          {"proofs_accepted_at_F_t", f.accepted_at_finish ? json(*f.accepted_at_finish) : json(nullptr)},
          {"proofs_sent", t.proofs_sent},
          {"proofs_sent_paper_bytes", t.paper_bytes_sent},
          {"bytes_sent", t.wire_bytes_sent},
          {"proofs_rejected", t.proofs_rejected},
          {"AC_sent_bytes", f.ac_sent_bytes},
          {"AC_sent_counted_at", f.proof_bytes_at_finish ? "F_t" : "end"},
          {"proof_bytes_sent", t.proof_bytes_sent},
          {"overheard_accepted", t.overheard_accepted},
          {"applied_per_reply", t.proofs_sent ? json(static_cast<double>(t.proofs_accepted) /
                                                     static_cast<double>(t.proofs_sent))
                                              : json(nullptr)},
          {"notices_sent", t.notices_sent},
          {"suspensions", t.suspensions},
          {"I_e", OrNull(f.equitability)},
          {"I_e_performers", OrNull(f.equitability_performers)},
          {"world_deliveries", observer.seen().world.deliveries},
          {"samples_refused_by_robots", t.samples_refused},
          {"samples_refused_by_observer", observer.refused()},
          {"per_robot", PerRobotJson(observer.seen())},
          {"view", kViewPlaceholder}};
}

using ull = unsigned long long;

void PrintReport(const RunPlan& plan, const RunObserver& observer, const RunFigures& f, const std::string& picture) {
  const RunOptions& o = plan.o;
  const RobotFigures& t = f.totals;
  const bool at_finish = f.accepted_at_finish.has_value();
  std::printf("mission      %s (%s, n = %llu), %zu robots, seed %llu, %s\n", o.mission_path.c_str(), plan.kind.c_str(),
              static_cast<ull>(plan.n), o.robots, static_cast<ull>(o.seed),
              o.speed > 0 ? "real time" : (o.sequential ? "lockstep, robot by robot" : "lockstep"));
  if (f.finished) {
    std::printf("F_t          %.1f s simulated (before the time cap of %.0f s)\n", f.finish_ms / 1000.0, o.time_cap_s);
  } else {
    std::printf("F_t          not finished (time cap %.0f s)\n", o.time_cap_s);
  }
  std::printf("all synced   %s\n",
              EveryRobotHoldsAll(plan, observer.seen()) ? "yes: every robot holds all n operations" : "no");
  std::printf("AC           %llu bytes %s by the paper's accounting (AC_ul = %llu); %llu at the end\n",
              static_cast<ull>(f.ac_bytes), at_finish ? "at F_t" : "over the whole run",
              static_cast<ull>(f.ac_ul_bytes), static_cast<ull>(f.ac_end_bytes));
  std::printf("proofs       %llu accepted%s, %llu sent\n", static_cast<ull>(t.proofs_accepted),
              at_finish ? (" (" + std::to_string(*f.accepted_at_finish) + " by F_t)").c_str() : "",
              static_cast<ull>(t.proofs_sent));
  std::printf("AC_sent      %llu proof bytes really sent %s (evidence%s), %llu in all; %llu proofs applied from "
              "overheard replies, %.2f applied per reply sent\n",
              static_cast<ull>(f.ac_sent_bytes), f.proof_bytes_at_finish ? "by F_t" : "over the whole run",
              plan.tree->scheme() == TreeScheme::kPaper ? " and paths" : " alone between tree-holding robots",
              static_cast<ull>(t.proof_bytes_sent), static_cast<ull>(t.overheard_accepted),
              t.proofs_sent ? static_cast<double>(t.proofs_accepted) / static_cast<double>(t.proofs_sent) : 0.0);
  std::printf("peers        %llu suspensions (of any robot, by any robot), %llu busy/answered/nothing notices\n",
              static_cast<ull>(t.suspensions), static_cast<ull>(t.notices_sent));
  std::printf("bytes sent   %llu on the wire (every message), %llu proofs rejected\n",
              static_cast<ull>(t.wire_bytes_sent), static_cast<ull>(t.proofs_rejected));
  std::printf("trust        %llu sample(s) dropped at the trust boundary by the robots (from senders not enrolled, or "
              "not heard from yet; forged, replayed, garbled), %llu by this run\n",
              static_cast<ull>(t.samples_refused), static_cast<ull>(observer.refused()));
  if (std::isnan(f.equitability)) {
    std::printf("I_e          undefined for one robot\n");
  } else {
    std::printf("I_e          %.3f (S = R_n); %.3f over the robots that performed an operation\n", f.equitability,
                f.equitability_performers);
  }
  std::printf("operations   ");
  for (const auto& [id, r] : observer.seen().robots) {
    std::printf("r%u:%llu ", id, static_cast<ull>(r.operations_performed));
  }
  std::printf("\nrecord       %s/run.json%s%s\n", plan.dir.c_str(), picture.empty() ? "" : ", picture ",
              picture.c_str());
}

// With --view, the page may stay on the final state a while once the record
// is written.
void Linger(const RunOptions& o, LiveView& live) {
  std::fflush(stdout);
  const auto linger_end =
      RunClock::now() + std::chrono::duration_cast<RunClock::duration>(std::chrono::duration<double>(o.view_linger_s));
  while (RunClock::now() < linger_end && !Interrupted()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    live.Tick(/*now=*/true);
  }
  live.server().Stop();
}

// The exit code, and why not 0 in one line: the code alone cannot say.
// `timed_out`: the wall-time limit had passed when the report began.
int ExitCodeOf(const RunPlan& plan, const RunFigures& f, bool every_robot_all, bool timed_out) {
  const RunOptions& o = plan.o;
  if (f.finished && (every_robot_all || o.until == "finished")) return kExitOk;
  if (Interrupted()) {
    PrintError("interrupted before the mission was finished; the record so far is in " + plan.dir + "/run.json");
    return kExitInterrupted;
  }
  if (timed_out) {
    PrintError("gave up after --timeout-s " + std::to_string(o.wall_timeout_s) + " s of wall time");
  } else if (!f.finished) {
    PrintError("the mission was not finished within the time cap of " + std::to_string(o.time_cap_s) + " simulated s");
  } else {
    PrintError("the mission was finished but not every robot holds all " + std::to_string(plan.n) + " operations");
  }
  return kExitNegative;
}

}  // namespace

int ReportRun(const RunPlan& plan, RunObserver& observer, const WorldRun& run) {
  const Observed& seen = observer.seen();
  const BridgeRecord bridge = ReadBridgeRecord(plan.dir, seen.world.time_ms);
  const RunFigures figures = FiguresOf(plan, seen);
  const bool timed_out =
      !run.all_done && RunClock::now() - run.wall_start > std::chrono::seconds(plan.o.wall_timeout_s);
  const json record = RunRecord(plan, observer, run, figures, bridge);
  const std::string record_text = RecordText(record, observer.recorder().ToJson());
  if (auto s = WriteFileAtomic(plan.dir + "/run.json", record_text); !s.ok()) {
    PrintError("cannot write the run record: " + s.error());
    return kExitUsage;
  }
  std::string picture;
  if (auto world = ReadFileText(plan.dir + "/world.json"); world.ok()) {
    auto svg = RenderRunSvg(plan.mission, json::parse(*world, nullptr, false), record);
    if (svg.ok() && WriteFileAtomic(plan.dir + "/run.svg", *svg).ok()) picture = plan.dir + "/run.svg";
  }
  if (plan.o.json) std::cout << record_text;
  else PrintReport(plan, observer, figures, picture);
  if (observer.live()) Linger(plan.o, *observer.live());
  return ExitCodeOf(plan, figures, EveryRobotHoldsAll(plan, seen), timed_out);
}

}  // namespace swarmproof::swarmctl
