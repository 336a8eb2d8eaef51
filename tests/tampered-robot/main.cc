// swarmd-tampered: swarmd with a tampered robot inside, for tests only. It
// takes every swarmd option, plus --adversary: the robot claims every
// operation, never performs one, and attacks its peers in that mode
// (lib/adversary/adversary.h), or, in mode "malformed", also writes samples
// the codec must refuse (malformed_samples.h) straight to DDS. Or, with
// --crash-after-release instead, the robot is honest and the daemon kills
// itself (SIGKILL) right after it wrote its first MotionCommand carrying a
// release, before it takes the next Perception: the crash window between a
// delivery and the perception that shows it (tests/daemon/delivery_crash_test.py).
//
// Built from tests/ and marked TESTONLY: no production program can link it.
#include <spdlog/spdlog.h>

#include <csignal>
#include <memory>
#include <optional>
#include <string>

#include "adversary/adversary.h"
#include "daemon/swarmd/command_line.h"
#include "daemon/swarmd/tampering.h"
#include "tests/tampered-robot/malformed_samples.h"

namespace swarmproof {
namespace {

class AdversaryTampering : public Tampering {
 public:
  // `mode` is an AdversaryModeName or "malformed".
  AdversaryTampering(std::string mode, uint64_t seed) : mode_(std::move(mode)) {
    AdversaryConfig ac;
    // malformed: valid high claims, so that peers listen, beside its samples.
    ac.mode = ParseAdversaryMode(mode_).value_or(AdversaryMode::kHighClaim);
    ac.seed = seed;
    adversary_.emplace(ac);
  }

  RobotConfig Configure(RobotConfig config) const override {
    return Adversary::TamperedRobotConfig(std::move(config));  // it never performs
  }

  void Step(Robot& robot, const RobotInput& in, RobotOutput* out) override { adversary_->Step(robot, in, out); }

  void AfterPublish(const PeerWriters& w, const Robot& robot, const Position& at, uint64_t wall_ms) override {
    if (mode_ != "malformed") return;
    if (last_malformed_ms_ != 0 && wall_ms - last_malformed_ms_ < 500) return;
    last_malformed_ms_ = wall_ms;
    malformed_.emplace(robot.config().id, robot.state().tree().root(), robot.state().size(), at);
    size_t written = 0;
    for (const MalformedSample& m : malformed_->samples()) {
      Status s = OkStatus();
      if (const auto* b = std::get_if<swarmproof_wire_Beacon>(&m.sample)) s = w.beacon->Write(*b);
      else if (const auto* q = std::get_if<swarmproof_wire_ProofQuery>(&m.sample)) s = w.query->Write(*q);
      else if (const auto* r = std::get_if<swarmproof_wire_ProofReply>(&m.sample)) s = w.reply->Write(*r);
      if (s.ok()) ++written;
      else spdlog::debug("malformed sample not written ({}): {}", m.what, s.error());
    }
    spdlog::debug("wrote {} of {} malformed samples", written, malformed_->samples().size());
  }

  std::string Describe() const override {
    return "adversary mode " + mode_ + ": it claims every operation, attacks its peers and never performs an operation";
  }

  std::string Summary() const override {
    const AdversaryCounters& c = adversary_->counters();
    return "(" + mode_ + "): " + std::to_string(c.queries_received) + " queries received, " +
           std::to_string(c.forged_sent) + " forged, " + std::to_string(c.replayed_sent) + " replayed, " +
           std::to_string(c.flood_sent) + " flood messages sent";
  }

 private:
  std::string mode_;
  std::optional<Adversary> adversary_;
  std::optional<MalformedSamples> malformed_;
  uint64_t last_malformed_ms_ = 0;
};

// An honest robot whose daemon dies at the release.
class CrashAfterReleaseTampering : public Tampering {
 public:
  void Step(Robot& robot, const RobotInput& in, RobotOutput* out) override { robot.Step(in, out); }

  void AfterCommand(WorldAction action) override {
    if (action != WorldAction::kRelease) return;
    spdlog::warn("crash-after-release: the release is written; killing this process before the next perception");
    spdlog::default_logger()->flush();
    std::raise(SIGKILL);
  }

  std::string Describe() const override {
    return "crash after release: an honest robot whose daemon kills itself right after its first release command";
  }
  std::string Summary() const override { return "(crash after release): no release was sent"; }
};

}  // namespace
}  // namespace swarmproof

int main(int argc, char** argv) {
  using namespace swarmproof;
  CLI::App app{"swarmd-tampered (testing only): " + DaemonDescription() +
               "\nThe robot inside is tampered with: see --adversary."};
  DaemonCommandLine cl;
  AddDaemonOptions(app, &cl);
  std::vector<std::string> modes;
  for (auto m : AllAdversaryModes()) modes.emplace_back(AdversaryModeName(m));
  modes.emplace_back("malformed");
  std::string mode;
  auto* adversary = app.add_option("--adversary", mode,
                                   "The tampered robot's mode (lib/adversary/adversary.h; malformed: high claims, plus "
                                   "samples the codec must refuse)")
                        ->check(CLI::IsMember(modes));
  bool crash_after_release = false;
  auto* crash = app.add_flag("--crash-after-release", crash_after_release,
                             "An honest robot; the daemon kills itself (SIGKILL) right after it sends its first "
                             "release, before it takes the next Perception");
  adversary->excludes(crash);
  CLI11_PARSE(app, argc, argv);
  if (mode.empty() && !crash_after_release) {
    spdlog::critical("one of --adversary and --crash-after-release is required");
    return 2;
  }
  auto options = FinishDaemonOptions(cl);
  if (!options.ok()) {
    spdlog::critical("{}", options.error());
    return 2;
  }
  if (crash_after_release) {
    options->tampering = std::make_shared<CrashAfterReleaseTampering>();
  } else {
    options->tampering = std::make_shared<AdversaryTampering>(mode, options->robot.seed * 1000003 + options->id);
  }
  return RunDaemon(std::move(options).value());
}
