// swarmctl audit: what a captured robot leaks. The robot's tree holds only
// hashes, but a hash hides its input only if the input cannot be guessed.
// The audit sizes each operation's input space over an attacker's alphabet,
// then runs the attack for real (audit/exhaustive_search.h) against the tree
// built from the mission, handing the attacker the tree and nothing else,
// and times it on this machine. The plaintext is read only to size the
// spaces and to check what the attack recovered.
//
// A search that does not finish within --max-seconds (a token mission's, by
// design) is stopped; its measured rate gives the expected time for the rest,
// which the output marks as extrapolated.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "audit/alphabet.h"
#include "audit/exhaustive_search.h"
#include "audit/input_space.h"
#include "platform/file_io.h"
#include "tools/swarmctl/commands.h"
#include "tools/swarmctl/mission_io.h"
#include "world/world_config.h"

namespace swarmproof::swarmctl {
namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

struct AuditOptions {
  std::string mission_path;
  std::string alphabet_path;
  double max_seconds = 3;
  bool json = false;
};

double SecondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// "85 us", "3.2 s", "4.1 days", "10^27 years".
std::string Duration(double s) {
  char buf[64];
  constexpr double kYear = 365.25 * 86400;
  if (!std::isfinite(s)) return "forever";
  if (s < 1e-3) std::snprintf(buf, sizeof buf, "%.0f us", s * 1e6);
  else if (s < 1) std::snprintf(buf, sizeof buf, "%.2f ms", s * 1e3);
  else if (s < 120) std::snprintf(buf, sizeof buf, "%.1f s", s);
  else if (s < 7200) std::snprintf(buf, sizeof buf, "%.0f min", s / 60);
  else if (s < 2 * 86400) std::snprintf(buf, sizeof buf, "%.0f h", s / 3600);
  else if (s < kYear) std::snprintf(buf, sizeof buf, "%.0f days", s / 86400);
  else if (s < 1e4 * kYear) std::snprintf(buf, sizeof buf, "%.0f years", s / kYear);
  else std::snprintf(buf, sizeof buf, "10^%.0f years", std::floor(std::log10(s / kYear)));
  return buf;
}

// A count given as log2: exact below 2^53, else "2^136.0".
std::string Count(double log2) {
  char buf[64];
  if (log2 < 40) std::snprintf(buf, sizeof buf, "%.0f", std::round(std::exp2(log2)));
  else std::snprintf(buf, sizeof buf, "2^%.1f", log2);
  return buf;
}

std::string Rate(double per_second) {
  char buf[64];
  if (per_second >= 1e6) std::snprintf(buf, sizeof buf, "%.2f M hashes/s", per_second / 1e6);
  else std::snprintf(buf, sizeof buf, "%.0f k hashes/s", per_second / 1e3);
  return buf;
}

// Prints "audit: what: N hashes, T of MAX s" to stderr once a second after
// the first, so a slow search shows it is alive; on one line on a terminal.
class Progress {
 public:
  Progress(std::string what, double max_seconds)
      : what_(std::move(what)), max_(max_seconds), tty_(isatty(STDERR_FILENO) == 1) {}
  void Update(double elapsed, uint64_t hashes) {
    if (elapsed < next_) return;
    next_ = std::floor(elapsed) + 1;
    std::fprintf(stderr, "%saudit: %s: %.3g M hashes, %.0f of %.0f s%s", tty_ ? "\r" : "", what_.c_str(),
                 static_cast<double>(hashes) / 1e6, elapsed, max_, tty_ ? "" : "\n");
    shown_ = true;
  }
  ~Progress() {
    if (shown_ && tty_) std::fprintf(stderr, "\n");
  }

 private:
  std::string what_;
  double max_;
  bool tty_;
  double next_ = 1;
  bool shown_ = false;
};

struct Timed {
  uint64_t hashes = 0;
  double seconds = 0;
  uint64_t runs = 1;
  bool stopped = false;  // the time ran out before the search was done
  double rate() const { return seconds > 0 ? static_cast<double>(hashes) / seconds : 0; }
};

// Runs `search` until done or max_seconds pass, in slices small enough to
// check the clock often.
Timed RunTimed(ExhaustiveSearch& search, double max_seconds, Progress& progress) {
  constexpr uint64_t kSlice = 1 << 15;
  const auto t0 = Clock::now();
  Timed t;
  const uint64_t start = search.hashes();
  while (!search.Run(kSlice)) {
    t.seconds = SecondsSince(t0);
    progress.Update(t.seconds, search.hashes() - start);
    if (t.seconds >= max_seconds) {
      t.stopped = true;
      break;
    }
  }
  t.seconds = SecondsSince(t0);
  t.hashes = search.hashes() - start;
  return t;
}

CandidateAlphabet DefaultAlphabetFor(const Mission& m, std::string* description) {
  // What the robots are configured with, not the mission: the actions swarmd
  // is started with (swarmctl run passes every action of the mission), the
  // cell format its controller reads, the arena's grid.
  std::vector<std::string> robot_actions;
  for (const Operation& op : m.operations) robot_actions.push_back(op.action);
  const std::string format = m.kind == MissionKind::kMaze ? m.cell_reading : "({x},{y})";
  const int side = world::WorldConfig{}.arena.cells_per_side;
  CandidateAlphabet a = DefaultAlphabet(robot_actions, format, side, side);
  std::ostringstream d;
  d << a.sensors.size() << " readings (" << PaperColours().size() << " colours, " << side * side << " cells \""
    << format << "\" of " << side << " x " << side << ") x " << a.actions.size()
    << " actions (common names and the robots' configured actions)";
  *description = d.str();
  return a;
}

// What the audit works on: the mission (plaintext, to judge against) and
// the attacker's candidate inputs.
struct AuditInputs {
  Mission mission;
  CandidateAlphabet alphabet;
  std::string alphabet_description;
};

Result<AuditInputs> LoadAuditInputs(const AuditOptions& o) {
  if (!(o.max_seconds > 0) || !std::isfinite(o.max_seconds)) {
    return Error::InvalidArgument("--max-seconds must be a positive number of seconds");
  }
  auto bytes = ReadFileBytes(o.mission_path, size_t{256} << 20);
  if (!bytes.ok()) return Error::InvalidArgument(o.mission_path + ": " + bytes.error());
  if (bytes->size() >= 8 && std::memcmp(bytes->data(), "SWPTREE\n", 8) == 0) {
    return Error::InvalidArgument(o.mission_path + ": this is a tree file; the audit needs the mission file, to check "
                                  "what the attack recovers against it");
  }
  auto parsed = ParseMission(std::string(bytes->begin(), bytes->end()));
  if (!parsed.ok()) return Error::InvalidArgument(o.mission_path + ": " + parsed.error());
  AuditInputs in{std::move(parsed).value(), {}, {}};
  WarnIfPaperScheme(in.mission.scheme);
  if (o.alphabet_path.empty()) {
    in.alphabet = DefaultAlphabetFor(in.mission, &in.alphabet_description);
    return in;
  }
  auto text = ReadFileText(o.alphabet_path, size_t{64} << 20);
  if (!text.ok()) return Error::InvalidArgument(o.alphabet_path + ": " + text.error());
  auto a = ParseAlphabet(*text);
  if (!a.ok()) return Error::InvalidArgument(o.alphabet_path + ": " + a.error());
  in.alphabet = std::move(a).value();
  in.alphabet_description = std::to_string(in.alphabet.sensors.size()) + " readings x " +
                            std::to_string(in.alphabet.actions.size()) + " actions from " + o.alphabet_path;
  return in;
}

// The attack, run: over the alphabet, and with tokens over every token for
// the time allowed; which leaves it got right, judged against the plaintext.
struct AuditRun {
  std::optional<ExhaustiveSearch> plain;
  Timed plain_time;
  std::optional<ExhaustiveSearch> token_search;
  Timed token_time;
  std::vector<bool> recovered;
  uint64_t recovered_count = 0;
};

void RunAttacks(const AuditOptions& o, const AuditInputs& in, const MissionTree& tree, bool tokens, AuditRun* run) {
  const Mission& mission = in.mission;
  const CandidateAlphabet& alphabet = in.alphabet;
  const uint64_t n = mission.operations.size();
  // A fast search is repeated for a steadier figure (mean of the runs).
  Progress plain_progress("search over the alphabet", o.max_seconds);
  run->plain.emplace(tree, SearchSpace{alphabet, false});
  ExhaustiveSearch& plain = *run->plain;
  run->plain_time = RunTimed(plain, o.max_seconds, plain_progress);
  Timed& plain_time = run->plain_time;
  if (!plain_time.stopped && plain_time.seconds < 0.05) {
    const auto t0 = Clock::now();
    uint64_t runs = 0;
    while (runs < 100000 && SecondsSince(t0) < 0.25) {
      ExhaustiveSearch again(tree, SearchSpace{alphabet, false});
      again.Run(UINT64_MAX);
      ++runs;
    }
    plain_time.seconds = SecondsSince(t0) / static_cast<double>(runs);
    plain_time.runs = runs;
  }
  run->recovered.assign(n, false);
  auto judge = [&](const ExhaustiveSearch& s) {
    for (uint64_t i = 0; i < n; ++i) {
      const auto& r = s.recovered()[i];
      const Operation& op = mission.operations[i];
      if (r && !op.location && r->sensor == op.sensor && r->action == op.action) run->recovered[i] = true;
    }
  };
  judge(plain);
  // With tokens, the attacker who knows the format tries every token: run
  // that for the time allowed, to measure its rate.
  if (tokens && !plain.complete()) {
    Progress token_progress("token search", o.max_seconds);
    run->token_search.emplace(tree, SearchSpace{alphabet, true});
    run->token_time = RunTimed(*run->token_search, o.max_seconds, token_progress);
    judge(*run->token_search);
  }
  for (bool r : run->recovered) run->recovered_count += r;
}

// The report, as --json prints it (the text report is drawn from it).
json AuditReport(const AuditOptions& o, const AuditInputs& in, bool tokens, const AuditRun& run) {
  const Mission& mission = in.mission;
  const CandidateAlphabet& alphabet = in.alphabet;
  const uint64_t n = mission.operations.size();
  const ExhaustiveSearch& plain = *run.plain;
  const Timed& plain_time = run.plain_time;
  const std::optional<ExhaustiveSearch>& token_search = run.token_search;
  const Timed& token_time = run.token_time;
  const std::vector<bool>& recovered = run.recovered;
  const uint64_t recovered_count = run.recovered_count;
  // The whole mission: measured when the search finished, else the rest of
  // the space at the measured rate.
  const ExhaustiveSearch& whole = token_search ? *token_search : plain;
  const Timed& whole_time = token_search ? token_time : plain_time;
  const bool extrapolated = whole_time.stopped;
  const double rate = whole_time.rate() > 0 ? whole_time.rate() : plain_time.rate();
  double whole_seconds = whole_time.seconds;
  if (extrapolated) whole_seconds = std::exp2(whole.log2_space_hashes()) / rate;
  const double hashes_per_candidate = 1.0 + 1.0 / static_cast<double>(alphabet.actions.size());

  // Per operation: when the attack found it (measured, from the hashes it
  // had spent by then), or, if it did not, half its space at the rate.
  json ops = json::array();
  for (uint64_t i = 0; i < n; ++i) {
    const OperationInputSpace s = InputSpaceOf(mission, i, alphabet);
    const double log2_expected = s.log2_candidates - 1;
    json op{{"index", i},
            {"token", s.token},
            {"in_alphabet", s.in_alphabet},
            {"log2_input_space", s.log2_candidates},
            {"input_space", std::exp2(s.log2_candidates)},
            {"log2_expected_tries", log2_expected},
            {"recovered", static_cast<bool>(recovered[i])}};
    if (recovered[i]) {
      const bool by_plain = plain.recovered()[i].has_value();
      const ExhaustiveSearch& by = by_plain ? plain : *token_search;
      const Timed& t = by_plain ? plain_time : token_time;
      op["seconds_to_find"] = t.seconds * static_cast<double>(by.found_at()[i]) / static_cast<double>(t.hashes);
      op["extrapolated"] = false;
    } else if (s.in_alphabet) {
      op["seconds_to_find"] = std::exp2(log2_expected) * hashes_per_candidate / rate;
      op["extrapolated"] = true;
    } else {
      op["seconds_to_find"] = nullptr;  // the search over this alphabet cannot find it
      op["extrapolated"] = false;
    }
    ops.push_back(op);
  }
  json search{{"hashes", plain_time.hashes},
              {"seconds", plain_time.seconds},
              {"runs", plain_time.runs},
              {"hashes_per_second", plain_time.rate()},
              {"recovered", plain.recovered_count()},
              {"complete", plain.complete()},
              {"exhausted", plain.exhausted()},
              {"stopped_at_max_seconds", plain_time.stopped}};
  json report{{"mission", o.mission_path},
              {"name", mission.name},
              {"n", n},
              {"scheme", TreeSchemeName(mission.scheme)},
              {"hash", HashAlgorithmName(mission.hash)},
              {"tokens", tokens},
              {"alphabet",
               {{"source", o.alphabet_path.empty() ? "default" : o.alphabet_path},
                {"sensors", alphabet.sensors.size()},
                {"actions", alphabet.actions.size()}}},
              {"operations", ops},
              {"search", search},
              {"whole_mission",
               {{"recovered", recovered_count},
                {"log2_hashes", whole.log2_space_hashes()},
                {"seconds", whole_seconds},
                {"hashes_per_second", rate},
                {"extrapolated", extrapolated}}}};
  if (token_search) {
    report["token_search"] = {{"hashes", token_time.hashes},
                              {"seconds", token_time.seconds},
                              {"hashes_per_second", token_time.rate()},
                              {"recovered", token_search->recovered_count()},
                              {"log2_space_hashes", token_search->log2_space_hashes()}};
  }
  return report;
}

// The text report.
void PrintAuditReport(const AuditOptions& o, const AuditInputs& in, bool tokens, const AuditRun& run,
                      const json& report) {
  const Mission& mission = in.mission;
  const uint64_t n = mission.operations.size();
  const json& ops = report["operations"];
  const ExhaustiveSearch& plain = *run.plain;
  const Timed& plain_time = run.plain_time;
  const std::optional<ExhaustiveSearch>& token_search = run.token_search;
  const Timed& token_time = run.token_time;
  const std::vector<bool>& recovered = run.recovered;
  const uint64_t recovered_count = run.recovered_count;
  const std::string& alphabet_description = in.alphabet_description;
  const json& w = report["whole_mission"];
  const bool extrapolated = w["extrapolated"].get<bool>();
  const double whole_seconds = w["seconds"].get<double>();
  const double rate = w["hashes_per_second"].get<double>();
  const double whole_log2 = w["log2_hashes"].get<double>();
  std::cout << "audit of " << o.mission_path << ": " << n << " operations, " << TreeSchemeName(mission.scheme) << ", "
            << HashAlgorithmName(mission.hash) << (tokens ? ", readings carry 128-bit tokens" : "") << "\n"
            << "attacker: holds a captured robot's tree and nothing else; tries " << alphabet_description << "\n\n";
  std::printf("%4s  %-6s  %-14s  %6s  %-36s  %s\n", "op", "input", "input space", "log2", "time to find it",
              "recovered");
  const uint64_t shown = n <= 64 ? n : 32;
  for (uint64_t i = 0; i < shown; ++i) {
    const json& op = ops[i];
    const double log2 = op["log2_input_space"].get<double>();
    std::string space = tokens ? "2^128 x " + Count(log2 - 128) : Count(log2);
    std::string when = op["seconds_to_find"].is_null()
                           ? "never: not in the alphabet"
                           : Duration(op["seconds_to_find"].get<double>()) +
                                 (op["extrapolated"].get<bool>() ? " expected (extrapolated)" : " (measured)");
    std::printf("%4llu  %-6s  %-14s  %6.1f  %-36s  %s\n", static_cast<unsigned long long>(i),
                tokens ? "token" : "plain", space.c_str(), log2, when.c_str(), recovered[i] ? "yes" : "no");
  }
  if (shown < n) std::printf("  ... %llu more operations\n", static_cast<unsigned long long>(n - shown));
  std::cout << "\n";

  std::ostringstream out;
  out << "search over the alphabet, measured: " << plain.recovered_count() << " of " << n << " leaves recovered, "
      << plain_time.hashes << " hashes in " << Duration(plain_time.seconds) << " (" << Rate(plain_time.rate());
  if (plain_time.runs > 1) out << ", mean of " << plain_time.runs << " runs";
  out << ")" << (plain_time.stopped ? ", stopped at --max-seconds" : "") << "\n";
  if (token_search) {
    out << "token search, measured: " << token_time.hashes << " hashes in " << Duration(token_time.seconds) << " ("
        << Rate(token_time.rate()) << "), " << token_search->recovered_count() << " of " << n << " leaves recovered\n";
  }
  out << "whole mission, " << (extrapolated ? "extrapolated" : "measured") << ": ";
  if (extrapolated) {
    out << "2^" << std::lround(whole_log2 * 10) / 10.0 << " hashes, " << Duration(whole_seconds) << " at "
        << Rate(rate) << " on one core\n";
  } else {
    out << recovered_count << " of " << n << " operations recovered in " << Duration(whole_seconds) << "\n";
  }
  if (recovered_count == n) {
    out << "verdict: no secrecy: the tree gives away the whole mission, every operation as the mission file has it\n";
  } else if (recovered_count > 0) {
    out << "verdict: partly secret: " << recovered_count << " of " << n << " operations recovered\n";
  } else if (extrapolated) {
    out << "verdict: secret against exhaustive search: nothing recovered, and the search would take "
        << Duration(whole_seconds) << "\n";
  } else {
    out << "verdict: nothing recovered with this alphabet; the audit cannot tell how large the real input space is\n";
  }
  std::cout << out.str();
}

int RunAudit(const AuditOptions& o) {
  auto in = LoadAuditInputs(o);
  if (!in.ok()) {
    PrintError(in.error());
    return kExitUsage;
  }
  const bool tokens = HasTokens(in->mission);
  // What a captured robot holds: the tree. The attacker gets that alone.
  const MissionTree tree = MissionTree::Encode(in->mission, 0);
  AuditRun run;
  RunAttacks(o, *in, tree, tokens, &run);
  const json report = AuditReport(o, *in, tokens, run);
  if (o.json) {
    std::cout << report.dump(2) << "\n";
    return 0;
  }
  PrintAuditReport(o, *in, tokens, run, report);
  return 0;
}

}  // namespace

void RegisterAuditCommand(CLI::App& app) {
  auto o = std::make_shared<AuditOptions>();
  CLI::App* audit = app.add_subcommand(
      "audit", "What a captured robot leaks: each operation's input space, and this machine's time to recover the "
               "mission from the tree by exhaustive search");
  audit->add_option("MISSION", o->mission_path, "Mission file (JSON)")->required();
  audit->add_option("--alphabet", o->alphabet_path,
                    "JSON {\"sensors\": [...], \"grid\": {\"width\", \"height\", \"format\"}, \"actions\": [...]} "
                    "(default: the paper's colours, the 5 x 5 cells, common actions)");
  audit->add_option("--max-seconds", o->max_seconds, "Stop a search after this long and extrapolate")
      ->capture_default_str();
  audit->add_flag("--json", o->json, "Print JSON");
  OnRun(audit, [o] { return RunAudit(*o); });
}

}  // namespace swarmproof::swarmctl
