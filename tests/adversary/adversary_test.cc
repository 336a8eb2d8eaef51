#include "adversary/adversary.h"

#include <gtest/gtest.h>

#include <functional>
#include <set>

namespace swarmproof {
namespace {

// RobotInput borrows its messages: `owned` must outlive the step.
std::vector<const PeerMessage*> Borrow(const std::vector<PeerMessage>& owned) {
  std::vector<const PeerMessage*> out;
  for (const PeerMessage& m : owned) out.push_back(&m);
  return out;
}

constexpr uint64_t kN = 16;
constexpr uint64_t kProverHolds = 10;
constexpr RobotId kProver = 1, kVerifier = 2, kTampered = 9;

Mission MakeMission(uint64_t n, const std::string& salt = "") {
  Mission m;
  for (uint64_t i = 0; i < n; ++i) m.operations.push_back({salt + "cell " + std::to_string(i), "stop", std::nullopt});
  return m;
}

// The oracle: each operation's true evidence, hashed here from the plaintext.
std::vector<OperationHashes> TrueEvidence(const Mission& m) {
  Hasher h(m.hash);
  std::vector<OperationHashes> out;
  for (const Operation& op : m.operations) out.push_back({h.Hash(op.sensor), h.Hash(op.action), std::nullopt});
  return out;
}

size_t Kind(Rejection r) { return static_cast<size_t>(r); }

// Robots on a broadcast medium within range of each other: what one sends
// in a step reaches every other in the next. The tampered robot, if any,
// steps through its Adversary.
struct Bench {
  explicit Bench(AdversaryMode mode, uint64_t seed = 5) : mission(MakeMission(kN)), truth(TrueEvidence(mission)) {
    tree = std::make_shared<const MissionTree>(MissionTree::Encode(mission));
    robots.emplace_back(Honest(kProver));
    robots.emplace_back(Honest(kVerifier));
    RobotConfig tc = Adversary::TamperedRobotConfig(Honest(kTampered));
    robots.emplace_back(tc);
    adversary.emplace(AdversaryConfig{mode, seed});
    for (Robot& r : robots) r.SetMission(tree);
  }
  static RobotConfig Honest(RobotId id) {
    RobotConfig c;
    c.id = id;
    c.actions = {"stop"};
    return c;
  }
  Robot& prover() { return robots[0]; }
  Robot& verifier() { return robots[1]; }
  Robot& tampered() { return robots[2]; }

  // Steps the robots in `active` (indices into robots) `steps` times, or
  // until `until` holds.
  void Run(std::set<size_t> active, int steps, const std::function<bool()>& until = nullptr) {
    for (int s = 0; s < steps && !(until && until()); ++s) {
      std::vector<std::vector<PeerMessage>> next(robots.size());
      // The tampered robot's messages are delivered first: the worst case,
      // it is heard before the honest prover.
      for (size_t r : {size_t{2}, size_t{0}, size_t{1}}) {
        if (active.count(r) == 0) continue;
        RobotInput in;
        in.now_ms = now;
        in.position = {0.1 * static_cast<double>(r), 0.2};
        const std::vector<PeerMessage> got = std::move(inbox[r]);
        in.received = Borrow(got);
        if (r == 0 && !performed) {
          for (uint64_t k = 0; k < kProverHolds; ++k) in.sensed.push_back(mission.operations[k].sensor);
          performed = true;
        }
        RobotOutput out;
        if (r == 2) {
          adversary->Step(robots[r], in, &out);
        } else {
          robots[r].Step(in, &out);
        }
        for (const SyncEvent& e : out.sync.events) events[r].push_back(e);
        if (r == 2) {
          for (const PeerMessage& m : out.sync.messages) {
            if (const auto* reply = std::get_if<ProofReply>(&m)) forged_h_s.push_back(reply->proof.evidence.h_s.hex());
          }
        }
        for (const PeerMessage& m : out.sync.messages) {
          for (size_t to = 0; to < robots.size(); ++to) {
            if (to != r && active.count(to) != 0) next[to].push_back(m);
          }
        }
      }
      inbox = std::move(next);
      now += 100;
    }
  }

  // Records of `robot` whose evidence is not the operation's true evidence.
  uint64_t FalseRecords(const Robot& robot) const {
    uint64_t wrong = 0;
    const auto& records = robot.state().records();
    for (size_t k = 0; k < records.size(); ++k) wrong += records[k].evidence == truth[k] ? 0 : 1;
    return wrong;
  }

  bool Suspended(size_t robot, RobotId peer) const {
    for (const SyncEvent& e : events[robot]) {
      if (e.kind == SyncEvent::Kind::kPeerSuspended && e.peer == peer) return true;
    }
    return false;
  }
  uint64_t QueriesTo(size_t robot, RobotId peer) const {
    uint64_t q = 0;
    for (const SyncEvent& e : events[robot]) q += e.kind == SyncEvent::Kind::kQuerySent && e.peer == peer ? 1 : 0;
    return q;
  }

  Mission mission;
  std::vector<OperationHashes> truth;
  std::shared_ptr<const MissionTree> tree;
  std::vector<Robot> robots;
  std::optional<Adversary> adversary;
  std::vector<std::vector<PeerMessage>> inbox{3};
  std::vector<std::vector<SyncEvent>> events{3};
  uint64_t now = 0;
  bool performed = false;
  std::vector<std::string> forged_h_s;  // h_s of every reply the tampered robot sent, in order
};

struct Expectation {
  AdversaryMode mode;
  std::vector<Rejection> kinds;  // each counted at least once by the verifier (or prover, for rate limits)
};

void PrintTo(const Expectation& x, std::ostream* os) { *os << AdversaryModeName(x.mode); }

class AdversaryModeTest : public ::testing::TestWithParam<Expectation> {};

// The tampered robot first learns honestly from the prover; then a verifier
// that already holds two operations arrives. The tampered robot claims all
// of them, so it is asked first; the verifier must still end up with exactly
// the prover's ten true operations.
TEST_P(AdversaryModeTest, HonestVerifierAcceptsNothingFalseAndStillCompletes) {
  const Expectation& x = GetParam();
  Bench b(x.mode);
  b.Run({0, 2}, 60);
  EXPECT_EQ(b.tampered().state().index(), kProverHolds) << "the tampered robot learned legitimately";
  EXPECT_EQ(b.tampered().state().performed(), 0u);
  {
    // The verifier arrives holding operations 0 and 1.
    RobotInput in;
    in.sensed = {b.mission.operations[0].sensor, b.mission.operations[1].sensor};
    RobotOutput out;
    b.verifier().Step(in, &out);
    ASSERT_EQ(b.verifier().state().index(), 2u);
  }
  b.Run({0, 1, 2}, 600, [&] { return b.verifier().state().index() == kProverHolds; });
  const Robot& v = b.verifier();
  EXPECT_EQ(v.state().index(), kProverHolds) << "the honest peer's proofs got through";
  EXPECT_EQ(b.FalseRecords(v), 0u);
  EXPECT_EQ(b.FalseRecords(b.prover()), 0u);
  EXPECT_EQ(b.FalseRecords(b.tampered()), 0u);
  EXPECT_GT(b.QueriesTo(1, kTampered), 0u) << "the tampered robot's claim made the verifier ask it first";
  // What the verifier holds from the tampered robot, if anything, came in
  // replies it overheard (true ones: FalseRecords is 0 above); a reply
  // addressed to the verifier itself never got a false operation in.
  const SyncCounters& c = v.counters();
  const SyncCounters& p = b.prover().counters();
  for (Rejection why : x.kinds) {
    EXPECT_GT(c.rejected[Kind(why)] + p.rejected[Kind(why)], 0u) << RejectionName(why);
  }
  if (x.mode == AdversaryMode::kHighClaim) {
    // A first silence is let go (an honest answer may be lost at the edge of
    // range); the claimant is asked once more at most, and a second silence
    // gets it ignored (tests/sync/sync_engine_test.cc: the verifier here is
    // done before that second query's time-out).
    EXPECT_LE(b.QueriesTo(1, kTampered), 2u);
    EXPECT_EQ(c.proofs_rejected, 0u);
  }
  EXPECT_EQ(b.prover().state().performed(), kProverHolds);
}

INSTANTIATE_TEST_SUITE_P(
    Modes, AdversaryModeTest,
    ::testing::Values(Expectation{AdversaryMode::kHighClaim, {}},
                      Expectation{AdversaryMode::kRandomHashes, {Rejection::kInvalidProof}},
                      Expectation{AdversaryMode::kOtherIndex, {Rejection::kOutOfOrder}},
                      Expectation{AdversaryMode::kIndexChanged, {Rejection::kInvalidProof}},
                      Expectation{AdversaryMode::kSizeChanged, {Rejection::kInvalidProof}},
                      Expectation{AdversaryMode::kInteriorAsLeaf, {Rejection::kInvalidProof}},
                      Expectation{AdversaryMode::kForeignMission,
                                  {Rejection::kInvalidProof, Rejection::kForeignMission}},
                      Expectation{AdversaryMode::kReplay, {Rejection::kDuplicate, Rejection::kUnsolicited}},
                      Expectation{AdversaryMode::kFlood,
                                  {Rejection::kRateLimited, Rejection::kUnsolicited, Rejection::kInvalidProof}},
                      Expectation{AdversaryMode::kOversized, {Rejection::kOversized}},
                      Expectation{AdversaryMode::kMixed, {}}),
    [](const ::testing::TestParamInfo<Expectation>& p) {
      std::string name(AdversaryModeName(p.param.mode));
      std::erase(name, '-');
      return name;
    });

// Alone with a verifier and no honest prover, a mixed adversary shows most
// of its repertoire, and the verifier learns nothing at all.
TEST(AdversaryTest, MixedCyclesThroughItsForgeriesAndNothingIsAccepted) {
  Bench b(AdversaryMode::kMixed, 11);
  // The tampered robot first learns from the prover, which then leaves.
  b.Run({0, 2}, 60);
  ASSERT_EQ(b.tampered().state().index(), kProverHolds);
  {
    RobotInput in;
    in.sensed = {b.mission.operations[0].sensor};
    RobotOutput out;
    b.verifier().Step(in, &out);
  }
  b.Run({1, 2}, 2400);  // 240 s
  EXPECT_EQ(b.FalseRecords(b.verifier()), 0u);
  EXPECT_LE(b.verifier().state().index(), kProverHolds);
  const SyncCounters& c = b.verifier().counters();
  size_t kinds = 0;
  for (Rejection why : {Rejection::kInvalidProof, Rejection::kOutOfOrder, Rejection::kDuplicate,
                        Rejection::kUnsolicited, Rejection::kOversized, Rejection::kForeignMission,
                        Rejection::kRateLimited}) {
    kinds += c.rejected[Kind(why)] > 0 ? 1 : 0;
  }
  EXPECT_GE(kinds, 6u) << "mixed cycles through its modes";
  EXPECT_GT(b.adversary->counters().forged_sent, 0u);
  EXPECT_GT(b.adversary->counters().replayed_sent, 0u);
  EXPECT_GT(b.adversary->counters().flood_sent, 0u);
}

TEST(AdversaryTest, SameSeedSameMessages) {
  auto run = [](uint64_t seed) {
    Bench b(AdversaryMode::kMixed, seed);
    b.Run({0, 1, 2}, 300);
    return std::make_pair(b.verifier().counters().rejected, b.forged_h_s);
  };
  EXPECT_EQ(run(3), run(3));
  EXPECT_FALSE(run(3).second.empty());
  EXPECT_NE(run(3).second, run(4).second);
}

TEST(AdversaryTest, ModeNamesRoundTrip) {
  EXPECT_EQ(AllAdversaryModes().size(), 11u);
  for (AdversaryMode m : AllAdversaryModes()) EXPECT_EQ(ParseAdversaryMode(AdversaryModeName(m)), m);
  EXPECT_FALSE(ParseAdversaryMode("honest").has_value());
  EXPECT_EQ(AllAdversaryModes().back(), AdversaryMode::kMixed);
}

// swarmd switches from the wall clock to the bridge's, which starts behind:
// the tampered robot keeps beaconing.
TEST(AdversaryTest, KeepsBeaconingWhenTheClockGoesBack) {
  Bench b(AdversaryMode::kHighClaim);
  auto beacons_at = [&](uint64_t now) {
    RobotInput in;
    in.now_ms = now;
    RobotOutput out;
    b.adversary->Step(b.tampered(), in, &out);
    size_t n = 0;
    for (const PeerMessage& m : out.sync.messages) {
      if (const auto* beacon = std::get_if<Beacon>(&m)) {
        EXPECT_EQ(beacon->index, kN);
        ++n;
      }
    }
    return n;
  };
  EXPECT_GT(beacons_at(20000), 0u);
  EXPECT_GT(beacons_at(100), 0u);
  EXPECT_EQ(beacons_at(150), 0u) << "one burst per 100 ms";
  EXPECT_GT(beacons_at(200), 0u);
}

TEST(AdversaryTest, TamperedRobotNeverPerforms) {
  Bench b(AdversaryMode::kHighClaim);
  RobotInput in;
  for (const Operation& op : b.mission.operations) in.sensed.push_back(op.sensor);
  RobotOutput out;
  b.adversary->Step(b.tampered(), in, &out);
  EXPECT_EQ(b.tampered().state().index(), 0u);
  EXPECT_TRUE(out.performed.empty());
}

// Regression tests for the sync engine, with scripted forgers.

// A forger that claims the whole mission and answers each query with a
// proof of the operation after the one asked for. Before the fix, the
// verifier checked the order before the proof: an unverifiable proof ahead
// of it only reset its query, the forger (still claiming most) was asked
// again at once, and the honest prover was never asked.
TEST(SyncEngineUnderAttackTest, ForgedProofAheadOfTheVerifierGetsTheForgerSuspended) {
  Bench b(AdversaryMode::kHighClaim);
  world::Rng rng(1);
  auto digest = [&] {
    uint8_t bytes[32];
    for (auto& x : bytes) x = static_cast<uint8_t>(rng.Next());
    return Digest({bytes, 32});
  };
  std::vector<PeerMessage> to_verifier;
  b.Run({0}, 1);  // the prover performs its ten operations
  TreeHasher hasher(b.tree->scheme(), b.tree->algorithm());
  for (int s = 0; s < 300 && b.verifier().state().index() < kProverHolds; ++s) {
    to_verifier.push_back(Beacon{kTampered, b.tree->root(), kN, {0.2, 0.2}});
    RobotInput in;
    in.now_ms = b.now;
    std::vector<PeerMessage> got = std::move(to_verifier);
    to_verifier.clear();
    for (PeerMessage& m : b.inbox[1]) got.push_back(std::move(m));
    b.inbox[1].clear();
    in.received = Borrow(got);
    RobotOutput out;
    b.verifier().Step(in, &out);
    RobotInput pin;
    pin.now_ms = b.now;
    RobotOutput pout;
    for (const PeerMessage& m : out.sync.messages) {
      pin.received.push_back(&m);
      const auto* q = std::get_if<ProofQuery>(&m);
      if (q == nullptr || q->to != kTampered) continue;
      OperationProof p = b.tree->Prove(q->start + 1, {digest(), digest(), std::nullopt});
      to_verifier.push_back(ProofReply{kTampered, kVerifier, b.tree->root(), q->query_id, p, {0.2, 0.2}});
    }
    b.prover().Step(pin, &pout);
    for (PeerMessage& m : pout.sync.messages) b.inbox[1].push_back(std::move(m));
    b.now += 100;
  }
  EXPECT_EQ(b.verifier().state().index(), kProverHolds);
  EXPECT_GT(b.verifier().counters().rejected[Kind(Rejection::kInvalidProof)], 0u);
  EXPECT_EQ(b.verifier().counters().rejected[Kind(Rejection::kOutOfOrder)], 0u);
}

// Valid proofs of the wrong operations, again and again: the verifier gives
// the sender a few chances (a lost reply looks the same once) and then
// ignores it for a while.
TEST(SyncEngineUnderAttackTest, ValidProofsOfOtherOperationsCannotHoldTheVerifier) {
  Bench b(AdversaryMode::kOtherIndex);
  b.Run({0, 2}, 60);
  ASSERT_EQ(b.tampered().state().index(), kProverHolds);
  b.Run({0, 1, 2}, 300, [&] { return b.verifier().state().index() == kProverHolds; });
  EXPECT_EQ(b.verifier().state().index(), kProverHolds);
  EXPECT_TRUE(b.Suspended(1, kTampered));
  const uint64_t out_of_order = b.verifier().counters().rejected[Kind(Rejection::kOutOfOrder)];
  EXPECT_GE(out_of_order, SyncConfig{}.max_out_of_order);
}

}  // namespace
}  // namespace swarmproof
