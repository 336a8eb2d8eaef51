#include "sync/sync_engine.h"

#include <gtest/gtest.h>

#include <functional>
#include <random>

#include "metrics/communication.h"
#include "tests/support/limit_malloc.h"

namespace swarmproof {
namespace {

std::shared_ptr<const MissionTree> MakeTree(size_t n, const std::string& salt = "") {
  Mission m;
  for (size_t i = 0; i < n; ++i) m.operations.push_back({salt + "cell " + std::to_string(i), "stop", std::nullopt});
  return std::make_shared<const MissionTree>(MissionTree::Encode(m));
}

std::vector<OperationHashes> Evidence(size_t n, const std::string& salt = "") {
  Hasher h(HashAlgorithm::kSha256);
  std::vector<OperationHashes> out;
  for (size_t i = 0; i < n; ++i) out.push_back(HashOperation(h, {salt + "cell " + std::to_string(i), "stop", std::nullopt}));
  return out;
}

// One robot's protocol side: its engine, state and position.
struct Node {
  Node(RobotId id, std::shared_ptr<const MissionTree> tree, Position at, SyncConfig config = {})
      : engine(id, config), state(tree), hasher(tree->scheme(), tree->algorithm()), position(at) {}
  void CompleteUpTo(uint64_t k, const std::vector<OperationHashes>& ev) {
    while (state.index() < k) ASSERT_TRUE(state.Complete(hasher, ev[state.index()], Origin::kPerformed, engine.self()).ok());
  }
  SyncEngine engine;
  MissionState state;
  TreeHasher hasher;
  Position position;
};

// Delivers every message sent to every other node (a broadcast medium; range
// is the engines' business), stepping time by 100 ms, until quiet or `steps`.
void RunSwarm(std::vector<Node*> nodes, uint64_t* now, int steps) {
  std::vector<PeerMessage> in_flight;
  for (int s = 0; s < steps; ++s) {
    std::vector<PeerMessage> next;
    for (Node* n : nodes) {
      SyncOutput out;
      for (const PeerMessage& m : in_flight) n->engine.Receive(m, *now, n->position, n->state, n->hasher, &out);
      n->engine.Tick(*now, n->position, n->state, &out);
      for (auto& m : out.messages) next.push_back(std::move(m));
    }
    in_flight = std::move(next);
    *now += 100;
  }
}

TEST(SyncEngineTest, HonestSyncOfKMissingOperations) {
  const size_t n = 20;
  auto tree = MakeTree(n);
  const auto ev = Evidence(n);
  for (uint64_t k : {1, 8, 13, 20}) {
    Node prover(1, tree, {0, 0}), verifier(2, tree, {0.5, 0.5});
    prover.CompleteUpTo(k, ev);
    uint64_t now = 0;
    RunSwarm({&prover, &verifier}, &now, 100);
    EXPECT_EQ(verifier.state.index(), k);
    EXPECT_EQ(verifier.engine.counters().proofs_accepted, k);
    EXPECT_EQ(prover.engine.counters().proofs_sent, k) << "no proof sent twice";
    EXPECT_EQ(prover.engine.counters().paper_bytes_sent, k * PaperProofBytes(n, 32));
    EXPECT_EQ(verifier.engine.counters().proofs_rejected, 0u);
    for (const auto& r : verifier.state.records()) {
      EXPECT_EQ(r.origin, Origin::kLearned);
      EXPECT_EQ(r.from, 1u);
    }
  }
}

TEST(SyncEngineTest, ALearnedOperationIsProvedOnward) {
  auto tree = MakeTree(9);
  Node a(1, tree, {0, 0}), b(2, tree, {0.9, 0}), c(3, tree, {1.8, 0});  // a and c are out of range
  a.CompleteUpTo(9, Evidence(9));
  uint64_t now = 0;
  RunSwarm({&a, &b, &c}, &now, 200);
  EXPECT_EQ(b.state.index(), 9u);
  EXPECT_EQ(c.state.index(), 9u);
  for (const auto& r : c.state.records()) EXPECT_EQ(r.from, 2u);
  EXPECT_GT(c.engine.counters().rejected[static_cast<size_t>(Rejection::kOutOfRange)], 0u);
}

TEST(SyncEngineTest, RobotsOutOfRangeExchangeNothing) {
  auto tree = MakeTree(5);
  Node a(1, tree, {0, 0}), b(2, tree, {1.01, 0});
  a.CompleteUpTo(5, Evidence(5));
  uint64_t now = 0;
  RunSwarm({&a, &b}, &now, 50);
  EXPECT_EQ(b.state.index(), 0u);
  EXPECT_EQ(b.engine.counters().queries_sent, 0u);
  EXPECT_EQ(a.engine.counters().proofs_sent, 0u);
}

TEST(SyncEngineTest, AnotherMissionIsIgnored) {
  auto mine = MakeTree(5), theirs = MakeTree(5, "other ");
  Node a(1, theirs, {0, 0}), b(2, mine, {0.1, 0});
  a.CompleteUpTo(5, Evidence(5, "other "));
  uint64_t now = 0;
  RunSwarm({&a, &b}, &now, 30);
  EXPECT_EQ(b.state.index(), 0u);
  EXPECT_EQ(b.engine.counters().queries_sent, 0u);
  EXPECT_GT(b.engine.counters().rejected[static_cast<size_t>(Rejection::kForeignMission)], 0u);
}

// A scripted adversary: claims an index in beacons and answers every query
// addressed to it with whatever `forge` returns.
struct Forger {
  using Forge = std::function<std::vector<ProofReply>(const ProofQuery&)>;
  RobotId id = 66;
  uint64_t claim = 0;
  Position position{0.2, 0.2};
  Forge forge;
};

struct AttackResult {
  uint64_t verifier_index;
  SyncCounters counters;
  bool suspended_event = false;
};

AttackResult Attack(std::shared_ptr<const MissionTree> tree, Forger forger, uint64_t already = 0, int steps = 20) {
  Node v(2, tree, {0, 0});
  v.CompleteUpTo(already, Evidence(tree->size()));
  uint64_t now = 0;
  AttackResult result{};
  std::vector<PeerMessage> to_verifier;
  for (int s = 0; s < steps; ++s) {
    to_verifier.push_back(Beacon{forger.id, tree->root(), forger.claim, forger.position});
    SyncOutput out;
    for (const auto& m : to_verifier) v.engine.Receive(m, now, v.position, v.state, v.hasher, &out);
    to_verifier.clear();
    v.engine.Tick(now, v.position, v.state, &out);
    for (const auto& e : out.events) result.suspended_event |= e.kind == SyncEvent::Kind::kPeerSuspended;
    for (const auto& m : out.messages) {
      if (const auto* q = std::get_if<ProofQuery>(&m); q && q->to == forger.id) {
        for (auto& r : forger.forge(*q)) to_verifier.push_back(r);
      }
    }
    now += 100;
  }
  result.verifier_index = v.state.index();
  result.counters = v.engine.counters();
  return result;
}

ProofReply Reply(const ProofQuery& q, const Forger& f, OperationProof p) {
  return ProofReply{f.id, q.from, q.root, q.query_id, std::move(p), f.position};
}

class ForgedProofTest : public ::testing::Test {
 protected:
  static constexpr size_t kN = 16;
  std::shared_ptr<const MissionTree> tree = MakeTree(kN);
  std::vector<OperationHashes> ev = Evidence(kN);
  Forger forger{66, 5, {0.2, 0.2}, nullptr};

  void ExpectRejected(Rejection why, uint64_t already = 0) {
    const AttackResult r = Attack(tree, forger, already);
    EXPECT_EQ(r.verifier_index, already) << "a forged proof was applied";
    EXPECT_GT(r.counters.rejected[static_cast<size_t>(why)], 0u) << RejectionName(why);
    EXPECT_EQ(r.counters.proofs_accepted, 0u);
    EXPECT_GT(r.counters.proofs_rejected, 0u);
  }
};

TEST_F(ForgedProofTest, RandomHashes) {
  std::mt19937_64 rng(7);
  forger.forge = [&](const ProofQuery& q) {
    auto random_digest = [&] {
      uint8_t b[32];
      for (auto& x : b) x = static_cast<uint8_t>(rng());
      return Digest({b, 32});
    };
    OperationProof p;
    p.evidence = {random_digest(), random_digest(), std::nullopt};
    p.inclusion = {q.start, kN, {}};
    for (int i = 0; i < 4; ++i) p.inclusion.path.push_back(random_digest());
    return std::vector<ProofReply>{Reply(q, forger, p)};
  };
  ExpectRejected(Rejection::kInvalidProof);
}

TEST_F(ForgedProofTest, ValidProofOfAnotherIndex) {
  forger.forge = [&](const ProofQuery& q) { return std::vector<ProofReply>{Reply(q, forger, tree->Prove(3, ev[3]))}; };
  ExpectRejected(Rejection::kOutOfOrder);
}

TEST_F(ForgedProofTest, ValidProofWithIndexChanged) {
  forger.forge = [&](const ProofQuery& q) {
    OperationProof p = tree->Prove(3, ev[3]);
    p.inclusion.index = q.start;
    return std::vector<ProofReply>{Reply(q, forger, p)};
  };
  ExpectRejected(Rejection::kInvalidProof);
}

TEST_F(ForgedProofTest, ValidProofWithSizeChanged) {
  forger.forge = [&](const ProofQuery& q) {
    OperationProof p = tree->Prove(q.start, ev[q.start]);
    p.inclusion.size = kN + 1;
    return std::vector<ProofReply>{Reply(q, forger, p)};
  };
  ExpectRejected(Rejection::kInvalidProof);
}

// The second-preimage attempt: the children of an interior node presented as
// (h_s, h_a) of a leaf, with the upper path, in a tree half the size.
TEST_F(ForgedProofTest, InteriorNodePassedOffAsLeaf) {
  forger.forge = [&](const ProofQuery& q) {
    const MerkleTree& t = tree->tree();
    OperationProof p;
    p.evidence = {Digest({t.Node(0, 0), 32}), Digest({t.Node(0, 1), 32}), std::nullopt};
    p.inclusion = {0, kN / 2, {}};
    for (size_t level = 1; level < t.depth(); ++level) p.inclusion.path.push_back(Digest({t.Node(level, 1), 32}));
    std::vector<ProofReply> out{Reply(q, forger, p)};
    p.inclusion.size = kN;  // and with the true size
    out.push_back(Reply(q, forger, p));
    return out;
  };
  ExpectRejected(Rejection::kInvalidProof);
}

TEST_F(ForgedProofTest, ProofFromAnotherMission) {
  auto other = MakeTree(kN, "other ");
  const auto other_ev = Evidence(kN, "other ");
  forger.forge = [&](const ProofQuery& q) {
    ProofReply r = Reply(q, forger, other->Prove(q.start, other_ev[q.start]));
    std::vector<ProofReply> out{r};
    r.root = other->root();  // honest about its root: dropped as foreign
    out.push_back(r);
    return out;
  };
  ExpectRejected(Rejection::kInvalidProof);
}

TEST_F(ForgedProofTest, ReplayedOldProof) {
  forger.forge = [&](const ProofQuery& q) {
    return std::vector<ProofReply>{Reply(q, forger, tree->Prove(q.start - 1, ev[q.start - 1]))};
  };
  ExpectRejected(Rejection::kDuplicate, /*already=*/2);
}

TEST_F(ForgedProofTest, OversizedPath) {
  forger.forge = [&](const ProofQuery& q) {
    OperationProof p = tree->Prove(q.start, ev[q.start]);
    while (p.inclusion.path.size() <= kMaxPathLength) p.inclusion.path.push_back(p.inclusion.path[0]);
    return std::vector<ProofReply>{Reply(q, forger, p)};
  };
  ExpectRejected(Rejection::kOversized);
}

TEST_F(ForgedProofTest, UnsolicitedValidProofIsNotApplied) {
  Node v(2, tree, {0, 0});
  SyncOutput out;
  v.engine.Receive(ProofReply{66, 2, tree->root(), 1, tree->Prove(0, ev[0]), {0, 0}}, 0, v.position, v.state, v.hasher,
                   &out);
  EXPECT_EQ(v.state.index(), 0u);
  EXPECT_EQ(v.engine.counters().rejected[static_cast<size_t>(Rejection::kUnsolicited)], 1u);
}

// A peer that claims operations it cannot prove is suspended, and the
// verifier then syncs from an honest peer instead.
TEST(SyncEngineTest, LiarIsSuspendedAndHonestPeerStillSyncs) {
  auto tree = MakeTree(10);
  const auto ev = Evidence(10);
  Forger liar{66, 10, {0.2, 0.2}, [](const ProofQuery&) { return std::vector<ProofReply>{}; }};
  AttackResult r = Attack(tree, liar, 0, 60);
  EXPECT_EQ(r.verifier_index, 0u);
  EXPECT_TRUE(r.suspended_event);

  Node v(2, tree, {0, 0}), honest(3, tree, {0.3, 0});
  honest.CompleteUpTo(4, ev);
  uint64_t now = 0;
  for (int s = 0; s < 200 && v.state.index() < 4; ++s) {
    SyncOutput out;
    v.engine.Receive(Beacon{66, tree->root(), 10, {0.2, 0.2}}, now, v.position, v.state, v.hasher, &out);
    SyncOutput hout;
    honest.engine.Tick(now, honest.position, honest.state, &hout);
    for (const auto& m : hout.messages) v.engine.Receive(m, now, v.position, v.state, v.hasher, &out);
    v.engine.Tick(now, v.position, v.state, &out);
    SyncOutput hout2;
    for (const auto& m : out.messages) honest.engine.Receive(m, now, honest.position, honest.state, honest.hasher, &hout2);
    for (const auto& m : hout2.messages) v.engine.Receive(m, now, v.position, v.state, v.hasher, &out);
    now += 100;
  }
  EXPECT_EQ(v.state.index(), 4u);
}

TEST(SyncEngineTest, AClockThatGoesBackStartsTheTimersOver) {
  auto tree = MakeTree(6);
  Node prover(1, tree, {0, 0}), verifier(2, tree, {0.4, 0});
  prover.CompleteUpTo(6, Evidence(6));
  // At 300 s the verifier hears the prover and queries it; the query is lost
  // with the simulator that dies at that moment.
  const uint64_t before = 300000;
  SyncOutput pout, vout;
  prover.engine.Tick(before, prover.position, prover.state, &pout);
  for (const auto& m : pout.messages) verifier.engine.Receive(m, before, verifier.position, verifier.state, verifier.hasher, &vout);
  verifier.engine.Tick(before, verifier.position, verifier.state, &vout);
  ASSERT_TRUE(verifier.engine.querying());
  // A fresh simulator's clock starts at 0: the lost query's deadline (303 s on
  // the old clock) must not hold the verifier up for 303 s of the new one.
  uint64_t now = 0;
  RunSwarm({&prover, &verifier}, &now, 20);
  EXPECT_EQ(verifier.state.index(), 6u);
}

TEST(SyncEngineTest, QueriesAreAnsweredWithinRateLimits) {
  auto tree = MakeTree(8);
  SyncConfig config;
  config.queries_per_second_per_peer = 5;
  config.queries_per_second_total = 8;
  Node prover(1, tree, {0, 0}, config);
  prover.CompleteUpTo(8, Evidence(8));
  auto flood = [&](RobotId from, int count, uint64_t now) {
    SyncOutput out;
    for (int i = 0; i < count; ++i) {
      prover.engine.Receive(ProofQuery{from, 1, tree->root(), static_cast<uint32_t>(i), 0, 8, {0, 0}}, now,
                            prover.position, prover.state, prover.hasher, &out);
    }
    return out;
  };
  SyncOutput burst = flood(7, 100, 0);
  EXPECT_EQ(prover.engine.counters().queries_answered, 5u);  // the per-peer burst
  EXPECT_EQ(burst.messages.size(), 5u * config.max_proofs_per_query);
  flood(8, 100, 0);
  EXPECT_EQ(prover.engine.counters().queries_answered, 8u);  // the total budget
  flood(9, 100, 1000);  // a second later the buckets have refilled
  EXPECT_EQ(prover.engine.counters().queries_answered, 13u);
  EXPECT_EQ(prover.engine.counters().rejected[static_cast<size_t>(Rejection::kRateLimited)], 300u - 13u);
}

TEST(SyncEngineTest, QueryCountIsClampedToTheLimit) {
  auto tree = MakeTree(40);
  Node prover(1, tree, {0, 0});
  prover.CompleteUpTo(40, Evidence(40));
  SyncOutput out;
  prover.engine.Receive(ProofQuery{7, 1, tree->root(), 1, 0, 1000000, {0, 0}}, 0, prover.position, prover.state,
                        prover.hasher, &out);
  EXPECT_EQ(out.messages.size(), SyncConfig{}.max_proofs_per_query);
}

TEST(SyncEngineTest, PeerTableIsBounded) {
  auto tree = MakeTree(4);
  SyncConfig config;
  config.max_peers = 32;
  Node v(2, tree, {0, 0}, config);
  SyncOutput out;
  for (RobotId id = 100; id < 1100; ++id) {
    v.engine.Receive(Beacon{id, tree->root(), 0, {0, 0}}, id, v.position, v.state, v.hasher, &out);
  }
  EXPECT_LE(v.engine.peer_count(), 32u);
}

TEST(SyncEngineTest, BeaconsArePeriodicAndOnChange) {
  auto tree = MakeTree(4);
  Node a(1, tree, {0, 0});
  SyncOutput out;
  for (uint64_t now = 0; now < 5000; now += 100) a.engine.Tick(now, a.position, a.state, &out);
  EXPECT_EQ(a.engine.counters().beacons_sent, 5u);  // every 1000 ms
  a.CompleteUpTo(1, Evidence(4));
  a.engine.Tick(5050, a.position, a.state, &out);
  EXPECT_EQ(a.engine.counters().beacons_sent, 6u);  // at once on change
  const auto& last = std::get<Beacon>(out.messages.back());
  EXPECT_EQ(last.index, 1u);
}

// ---- Allocation in steady state (sync_engine.h): a robot with nothing to
// ask for, beaconing and hearing peers at its own index, ticked with a
// reused SyncOutput (cleared, capacity kept), allocates nothing.

TEST(SyncEngineAllocationTest, TheCounterCountsInThisBinary) {
  EXPECT_EQ(testing::CountedAllocationsOfOnePushBack(), 1u);
}

TEST(SyncEngineAllocationTest, TickInSteadyStateAllocatesNothing) {
  const size_t n = 20;
  auto tree = MakeTree(n);
  const auto ev = Evidence(n);
  Node robot(1, tree, {0.5, 0.5});
  robot.CompleteUpTo(7, ev);
  SyncOutput out;
  uint64_t now = 0;
  // Peers in range on the same mission, at our index and below: heard, with
  // nothing to ask them for.
  auto hear_peers = [&] {
    robot.engine.Receive(Beacon{2, tree->root(), 7, {0.6, 0.5}}, now, robot.position, robot.state, robot.hasher, &out);
    robot.engine.Receive(Beacon{3, tree->root(), 4, {0.5, 0.7}}, now, robot.position, robot.state, robot.hasher, &out);
  };
  auto tick = [&] {
    out.messages.clear();
    out.events.clear();
    robot.engine.Tick(now, robot.position, robot.state, &out);
    now += 100;
  };
  for (int t = 0; t < 50; ++t) {
    if (t % 10 == 0) hear_peers();
    tick();
  }
  ASSERT_EQ(robot.engine.peer_count(), 2u);
  const uint64_t beacons_before = robot.engine.counters().beacons_sent;
  size_t allocations = 0;
  {
    testing::AllocationCounter counter;
    for (int t = 0; t < 2000; ++t) tick();
    allocations = counter.allocations();
  }
  EXPECT_EQ(allocations, 0u);
  // It did work: one beacon a second, and no query.
  EXPECT_EQ(robot.engine.counters().beacons_sent - beacons_before, 200u);
  EXPECT_FALSE(robot.engine.querying());
}

}  // namespace
}  // namespace swarmproof
