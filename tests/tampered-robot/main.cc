// swarmd-tampered: swarmd with a tampered robot inside, for tests only. It
// takes every swarmd option, plus --adversary: the robot claims every
// operation, never performs one, and attacks its peers in that mode
// (lib/adversary/adversary.h), or, in mode "malformed", also writes samples
// the codec must refuse (malformed_samples.h) straight to DDS. Or, with
// --crash-after-release instead, the robot is honest and the daemon kills
// itself (SIGKILL) right after it wrote its first MotionCommand carrying a
// release, before it takes the next Perception: the crash window between a
// delivery and the perception that shows it (tests/daemon/delivery_crash_test.py).
// Or, with --bad-chunks MODE, the robot is honest but every chunk of the
// tree it serves is bad: one leaf changed (wrong-leaf), one path digest
// changed (wrong-path), or a genuine chunk of another tree of the same size
// (other-tree) (tests/daemon/tree_fetch_test.py).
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
#include "mission/mission_tree.h"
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
      if (const auto* b = std::get_if<swarmproof_wire_Beacon>(&m.sample)) {
        // swarmd --radio bridge has no peer writers.
        if (w.beacon == nullptr) continue;
        s = w.beacon->Write(*b);
      }
      else if (const auto* q = std::get_if<swarmproof_wire_ProofQuery>(&m.sample)) {
        if (w.query == nullptr) continue;
        s = w.query->Write(*q);
      } else if (const auto* r = std::get_if<swarmproof_wire_ProofReply>(&m.sample)) {
        if (w.reply == nullptr) continue;
        s = w.reply->Write(*r);
      }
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

// An honest robot that serves bad chunks of its tree.
class BadChunksTampering : public Tampering {
 public:
  explicit BadChunksTampering(std::string mode) : mode_(std::move(mode)) {}

  void Step(Robot& robot, const RobotInput& in, RobotOutput* out) override { robot.Step(in, out); }

  void TamperChunk(const MerkleTree& tree, TreeChunk* chunk) override {
    ++served_;
    if (mode_ == "wrong-leaf" || (mode_ == "wrong-path" && chunk->path.empty())) {
      chunk->leaves[chunk->leaves.size() / 2] ^= 0x01;
    } else if (mode_ == "wrong-path") {
      chunk->path.back().mutable_data()[0] ^= 0x01;
    } else {
      if (!other_ || other_->size() != tree.size()) other_ = OtherTree(tree);
      *chunk = ProveChunk(other_->tree(), chunk->chunk_log2, chunk->index);
    }
  }

  std::string Describe() const override { return "bad chunks (" + mode_ + "): every chunk it serves is forged"; }
  std::string Summary() const override { return "(bad chunks, " + mode_ + "): " + std::to_string(served_) + " served"; }

 private:
  // A tree of the same size and shape whose every leaf differs.
  static std::optional<MissionTree> OtherTree(const MerkleTree& tree) {
    std::vector<uint8_t> leaves;
    for (uint64_t k = 0; k < ChunkCount(tree.size(), kMaxChunkLog2); ++k) {
      auto part = ChunkLeaves(tree, kMaxChunkLog2, k);
      leaves.insert(leaves.end(), part.begin(), part.end());
    }
    for (uint8_t& b : leaves) b ^= 0x5a;
    return MissionTree::FromLeafHashes(tree.scheme(), tree.algorithm(), leaves);
  }

  std::string mode_;
  std::optional<MissionTree> other_;
  uint64_t served_ = 0;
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
  std::string bad_chunks;
  auto* chunks = app.add_option("--bad-chunks", bad_chunks,
                                "An honest robot that serves only bad chunks of its tree: wrong-leaf, wrong-path or "
                                "other-tree (a genuine chunk of another tree)")
                     ->check(CLI::IsMember({"wrong-leaf", "wrong-path", "other-tree"}));
  chunks->excludes(adversary)->excludes(crash);
  CLI11_PARSE(app, argc, argv);
  if (mode.empty() && !crash_after_release && bad_chunks.empty()) {
    spdlog::critical("one of --adversary, --crash-after-release and --bad-chunks is required");
    return 2;
  }
  auto options = FinishDaemonOptions(cl);
  if (!options.ok()) {
    spdlog::critical("{}", options.error());
    return 2;
  }
  if (!bad_chunks.empty()) {
    options->tampering = std::make_shared<BadChunksTampering>(bad_chunks);
  } else if (crash_after_release) {
    options->tampering = std::make_shared<CrashAfterReleaseTampering>();
  } else {
    options->tampering = std::make_shared<AdversaryTampering>(mode, options->robot.seed * 1000003 + options->id);
  }
  return RunDaemon(std::move(options).value());
}
