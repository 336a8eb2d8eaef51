#include "sync/sync_engine.h"

#include <gtest/gtest.h>

#include <optional>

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

// A robot still on version 1 among robots on version 2 (an append: the same
// first leaves, another root) takes nothing from them, though their evidence
// for the shared operations would match its own leaves, and suspends no one;
// once it moves to version 2, keeping what it held, it syncs from them.
TEST(SyncEngineTest, AnOlderVersionIsNotConfusedByTheNewRoot) {
  auto v1 = MakeTree(4), v2 = MakeTree(8);
  const auto ev = Evidence(8);
  Node behind(1, v1, {0, 0}), ahead(2, v2, {0.2, 0});
  behind.CompleteUpTo(2, ev);
  ahead.CompleteUpTo(6, ev);
  uint64_t now = 0;
  RunSwarm({&behind, &ahead}, &now, 40);
  EXPECT_EQ(behind.state.index(), 2u);
  EXPECT_EQ(behind.engine.counters().queries_sent, 0u);
  EXPECT_EQ(behind.engine.counters().suspensions, 0u);
  EXPECT_EQ(ahead.engine.counters().suspensions, 0u);
  EXPECT_GT(behind.engine.counters().rejected[static_cast<size_t>(Rejection::kForeignMission)], 0u);
  EXPECT_EQ(behind.engine.counters().rejected[static_cast<size_t>(Rejection::kInvalidProof)], 0u);

  auto carried = MissionState::Carry(v2, behind.state, 4);
  ASSERT_TRUE(carried.ok()) << carried.error();
  behind.state = std::move(carried).value();
  behind.engine.Reset();
  RunSwarm({&behind, &ahead}, &now, 100);
  EXPECT_EQ(behind.state.index(), 6u);
  EXPECT_EQ(behind.state.performed(), 2u) << "its own two kept, four learned";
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

// With `strip_paths`, every forged reply goes out as evidence only, as the
// tree-holding verifier's replies now do: each forgery must fail that way too.
AttackResult Attack(std::shared_ptr<const MissionTree> tree, Forger forger, uint64_t already = 0, int steps = 20,
                    bool strip_paths = false) {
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
        for (auto& r : forger.forge(*q)) {
          if (strip_paths) r.proof.inclusion.path.clear();
          to_verifier.push_back(r);
        }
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

  // Each forgery, with its path and then as evidence only.
  void ExpectRejected(Rejection why, uint64_t already = 0, bool also_stripped = true) {
    for (bool strip : {false, true}) {
      if (strip && !also_stripped) continue;
      SCOPED_TRACE(strip ? "evidence only" : "with its path");
      const AttackResult r = Attack(tree, forger, already, 20, strip);
      EXPECT_EQ(r.verifier_index, already) << "a forged proof was applied";
      EXPECT_GT(r.counters.rejected[static_cast<size_t>(why)], 0u) << RejectionName(why);
      EXPECT_EQ(r.counters.proofs_accepted, 0u);
      EXPECT_GT(r.counters.proofs_rejected, 0u);
    }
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
  ExpectRejected(Rejection::kOversized, 0, /*also_stripped=*/false);  // stripped, it is a true proof
}

// H(0x00 || h_s || h_a) alone cannot tell where h_s ends: the true bytes
// split at another place match the leaf unless digest sizes are checked.
TEST_F(ForgedProofTest, EvidenceBytesMovedAcrossTheBoundary) {
  forger.forge = [&](const ProofQuery& q) {
    std::vector<ProofReply> out;
    for (size_t cut : {31u, 33u, 0u, 64u}) {
      std::vector<uint8_t> bytes(ev[q.start].h_s.data(), ev[q.start].h_s.data() + 32);
      bytes.insert(bytes.end(), ev[q.start].h_a.data(), ev[q.start].h_a.data() + 32);
      OperationProof p = tree->Prove(q.start, ev[q.start]);
      p.evidence.h_s = Digest({bytes.data(), cut});
      p.evidence.h_a = Digest({bytes.data() + cut, 64 - cut});
      out.push_back(Reply(q, forger, p));
    }
    return out;
  };
  ExpectRejected(Rejection::kInvalidProof);
}

// A forged notice: "nothing here" from a robot that beaconed more. It is
// suspended at once, not after a query's time-out.
TEST_F(ForgedProofTest, NothingHeldFromARobotThatClaimedMore) {
  forger.forge = [&](const ProofQuery& q) {
    ProofReply r = Reply(q, forger, {});
    r.kind = ReplyKind::kNothing;
    r.proof.inclusion = {0, kN, {}};
    return std::vector<ProofReply>{r};
  };
  const AttackResult r = Attack(tree, forger, 0, 5);
  EXPECT_TRUE(r.suspended_event);
  EXPECT_EQ(r.counters.suspensions, 1u) << "one query, one suspension, well inside the 3 s time-out";
  EXPECT_EQ(r.verifier_index, 0u);
}

// "Busy" forever: the verifier waits as told, but never longer than
// max_retry_after_ms, and never suspends (so a liar gains no more than it
// does with silence); an unknown kind is ignored.
TEST_F(ForgedProofTest, BusyForeverIsHonouredWithinItsBound) {
  forger.forge = [&](const ProofQuery& q) {
    ProofReply r = Reply(q, forger, {});
    r.kind = ReplyKind::kBusy;
    r.retry_after_ms = 4000000000u;
    return std::vector<ProofReply>{r};
  };
  const AttackResult r = Attack(tree, forger, 0, 200);  // 20 s
  EXPECT_EQ(r.verifier_index, 0u);
  EXPECT_EQ(r.counters.queries_sent, 4u) << "asked at 0 s, then every 5 s (max_retry_after_ms)";
  EXPECT_EQ(r.counters.retries_honoured, 4u);
}

TEST_F(ForgedProofTest, UnsolicitedValidProofIsNotApplied) {
  Node v(2, tree, {0, 0});
  SyncOutput out;
  v.engine.Receive(ProofReply{66, 2, tree->root(), 1, tree->Prove(0, ev[0]), {0, 0}}, 0, v.position, v.state, v.hasher,
                   &out);
  EXPECT_EQ(v.state.index(), 0u);
  EXPECT_EQ(v.engine.counters().rejected[static_cast<size_t>(Rejection::kUnsolicited)], 1u);
}

// Replies addressed to another robot: applied when they are exactly our next
// operation and check against our tree; everything else is ignored without
// holding anything against the sender, whose identity nobody but the
// addressee can check over DDS.
TEST_F(ForgedProofTest, OverheardRepliesAreCheckedAndNeverJudgeTheirSender) {
  Node v(2, tree, {0, 0});
  SyncOutput out;
  auto overhear = [&](OperationProof p, uint64_t now) {
    v.engine.Receive(ProofReply{66, 9, tree->root(), 1, std::move(p), {0.1, 0}}, now, v.position, v.state, v.hasher,
                     &out);
  };
  auto evidence_only = [&](uint64_t k, OperationHashes e) {
    OperationProof p;
    p.evidence = e;
    p.inclusion = {k, kN, {}};
    return p;
  };
  overhear(evidence_only(0, ev[1]), 0);       // another operation's evidence
  overhear(evidence_only(0, {ev[0].h_a, ev[0].h_s, std::nullopt}), 0);  // h_s and h_a swapped
  overhear(evidence_only(1, ev[1]), 0);       // true, but not our next
  overhear(tree->Prove(3, ev[3]), 0);         // true, with a path, not our next
  EXPECT_EQ(v.state.index(), 0u);
  overhear(evidence_only(0, ev[0]), 0);       // true and next: applied
  overhear(tree->Prove(1, ev[1]), 0);         // with its path: applied
  EXPECT_EQ(v.state.index(), 2u);
  EXPECT_EQ(v.state.records()[1].origin, Origin::kLearned);
  EXPECT_EQ(v.engine.counters().overheard_accepted, 2u);
  EXPECT_EQ(v.engine.counters().overheard_ignored, 4u);
  EXPECT_EQ(v.engine.counters().suspensions, 0u);
  EXPECT_EQ(v.engine.counters().proofs_rejected, 0u);
  for (const auto& e : out.events) EXPECT_NE(e.kind, SyncEvent::Kind::kPeerSuspended);
}

// What unasked replies can make a robot spend: only its next operation is
// hashed, and at most overheard_per_second of those a second.
TEST_F(ForgedProofTest, OverheardChecksAreBounded) {
  SyncConfig config;
  config.overheard_per_second = 10;
  Node v(2, tree, {0, 0}, config);
  SyncOutput out;
  OperationProof forged;
  forged.evidence = ev[1];  // wrong for operation 0: each one costs a check
  forged.inclusion = {0, kN, {}};
  for (int i = 0; i < 1000; ++i) {
    v.engine.Receive(ProofReply{66, 9, tree->root(), 1, forged, {0.1, 0}}, 0, v.position, v.state, v.hasher, &out);
  }
  EXPECT_EQ(v.engine.counters().overheard_ignored, 1000u);
  // A true reply now waits for the bucket (it is empty), a second later it is checked.
  OperationProof good;
  good.evidence = ev[0];
  good.inclusion = {0, kN, {}};
  v.engine.Receive(ProofReply{66, 9, tree->root(), 1, good, {0.1, 0}}, 0, v.position, v.state, v.hasher, &out);
  EXPECT_EQ(v.state.index(), 0u) << "more than 10 checks in the first second";
  v.engine.Receive(ProofReply{66, 9, tree->root(), 1, good, {0.1, 0}}, 1000, v.position, v.state, v.hasher, &out);
  EXPECT_EQ(v.state.index(), 1u);
}

// A peer that claims operations it cannot prove is suspended, and the
// verifier then syncs from an honest peer instead.
TEST(SyncEngineTest, LiarIsSuspendedAndHonestPeerStillSyncs) {
  auto tree = MakeTree(10);
  const auto ev = Evidence(10);
  Forger liar{66, 10, {0.2, 0.2}, [](const ProofQuery&) { return std::vector<ProofReply>{}; }};
  AttackResult r = Attack(tree, liar, 0, 100);  // two silences: the first is let go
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
  config.notices = false;  // the same queries again and again would be "answered"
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

// Over budget, a prover says "busy, ask again in t" once per asker and t,
// with t the time its buckets need for one more query; the asker's queries
// before then get nothing.
TEST(SyncEngineTest, OverBudgetAProverSaysBusyOnce) {
  auto tree = MakeTree(8);
  SyncConfig config;
  config.queries_per_second_per_peer = 2;
  Node prover(1, tree, {0, 0}, config);
  prover.CompleteUpTo(8, Evidence(8));
  SyncOutput out;
  for (uint32_t i = 0; i < 10; ++i) {
    prover.engine.Receive(ProofQuery{7, 1, tree->root(), i, i % 8, 1, {0, 0}}, 0, prover.position, prover.state,
                          prover.hasher, &out);
  }
  std::vector<ProofReply> notices;
  for (const auto& m : out.messages) {
    if (const auto* r = std::get_if<ProofReply>(&m); r && r->kind != ReplyKind::kProof) notices.push_back(*r);
  }
  EXPECT_EQ(prover.engine.counters().queries_answered, 2u);
  ASSERT_EQ(notices.size(), 1u);
  EXPECT_EQ(notices[0].kind, ReplyKind::kBusy);
  EXPECT_EQ(notices[0].query_id, 2u);
  EXPECT_EQ(notices[0].retry_after_ms, 500u) << "one token at 2 a second";
  EXPECT_TRUE(notices[0].proof.evidence.h_s.empty());
  EXPECT_EQ(ProofBytes(notices[0]), 0u);
}

// Replies carry the evidence alone unless the verifier asks for paths (as
// the `paper` scheme always does); either way the verifier syncs.
TEST(SyncEngineTest, RepliesCarryEvidenceOnlyUnlessPathsAreAsked) {
  const size_t n = 16;
  for (bool want : {false, true}) {
    auto tree = MakeTree(n);
    SyncConfig config;
    config.want_paths = want;
    Node prover(1, tree, {0, 0}), verifier(2, tree, {0.5, 0}, config);
    prover.CompleteUpTo(n, Evidence(n));
    uint64_t now = 0;
    RunSwarm({&prover, &verifier}, &now, 100);
    EXPECT_EQ(verifier.state.index(), n);
    EXPECT_EQ(prover.engine.counters().proof_bytes_sent, n * (want ? 64 + 4 * 32 : 64));
    EXPECT_EQ(prover.engine.counters().paper_bytes_sent, n * PaperProofBytes(n, 32)) << "the paper's count stays";
  }
  Mission m;
  for (size_t i = 0; i < n; ++i) m.operations.push_back({"cell " + std::to_string(i), "stop", std::nullopt});
  m.scheme = TreeScheme::kPaper;
  auto paper = std::make_shared<const MissionTree>(MissionTree::Encode(m));
  Node prover(1, paper, {0, 0}), verifier(2, paper, {0.5, 0});
  for (size_t i = 0; i < n; ++i) {
    ASSERT_TRUE(prover.state.Complete(prover.hasher, HashOperation(prover.hasher.hasher(), m.operations[i]),
                                      Origin::kPerformed, 1).ok());
  }
  uint64_t now = 0;
  RunSwarm({&prover, &verifier}, &now, 100);
  EXPECT_EQ(verifier.state.index(), n);
  EXPECT_EQ(prover.engine.counters().proof_bytes_sent, n * (64 + 4 * 32)) << "the paper's scheme sends paths";
}

// Two verifiers beside one prover: the second learns from the replies to
// the first, and the prover does not prove the same operations twice.
TEST(SyncEngineTest, NeighboursLearnFromOverheardReplies) {
  const size_t n = 8;
  auto tree = MakeTree(n);
  Node prover(1, tree, {0, 0}), a(2, tree, {0.3, 0}), b(3, tree, {0, 0.3});
  prover.CompleteUpTo(n, Evidence(n));
  uint64_t now = 0;
  RunSwarm({&prover, &a, &b}, &now, 100);
  EXPECT_EQ(a.state.index(), n);
  EXPECT_EQ(b.state.index(), n);
  EXPECT_EQ(prover.engine.counters().proofs_sent, n) << "one reply per operation for both";
  EXPECT_EQ(a.engine.counters().proofs_accepted + b.engine.counters().proofs_accepted, 2 * n);
  EXPECT_EQ(a.engine.counters().overheard_accepted + b.engine.counters().overheard_accepted, n);
  EXPECT_EQ(a.engine.counters().suspensions + b.engine.counters().suspensions, 0u);
  EXPECT_EQ(a.engine.counters().proofs_rejected + b.engine.counters().proofs_rejected, 0u)
      << "an asked-for proof that an overheard one brought first is redundant, not refused";
  // The same swarm with the reply side's protocol off proves everything twice.
  SyncConfig off;
  off.apply_overheard = false;
  off.notices = false;
  Node p2(1, tree, {0, 0}, off), a2(2, tree, {0.3, 0}, off), b2(3, tree, {0, 0.3}, off);
  p2.CompleteUpTo(n, Evidence(n));
  now = 0;
  RunSwarm({&p2, &a2, &b2}, &now, 100);
  EXPECT_EQ(p2.engine.counters().proofs_sent, 2 * n);
}

// A prover with a tiny budget and many askers: everyone syncs, and nobody
// suspends the honest prover (busy notices pace the askers).
TEST(SyncEngineTest, AnHonestProverOverBudgetIsNeverSuspended) {
  const size_t n = 24;
  auto tree = MakeTree(n);
  SyncConfig tight;
  tight.queries_per_second_total = 1;
  tight.queries_per_second_per_peer = 1;
  tight.max_proofs_per_query = 2;
  Node prover(1, tree, {0, 0}, tight);
  prover.CompleteUpTo(n, Evidence(n));
  std::vector<std::unique_ptr<Node>> askers;
  std::vector<Node*> all{&prover};
  for (RobotId id = 2; id < 8; ++id) {
    // Spread on a circle 0.9 m wide around the prover: each hears the
    // prover, not all hear each other's replies... but all hear the prover's.
    const double a = static_cast<double>(id) * 1.1;
    askers.push_back(std::make_unique<Node>(id, tree, Position{0.45 * std::cos(a), 0.45 * std::sin(a)}));
    all.push_back(askers.back().get());
  }
  uint64_t now = 0;
  RunSwarm(all, &now, 1200);
  for (const auto& v : askers) {
    EXPECT_EQ(v->state.index(), n) << "robot " << v->engine.self();
    EXPECT_EQ(v->engine.counters().suspensions, 0u) << "robot " << v->engine.self();
  }
  EXPECT_GT(prover.engine.counters().notices_sent, 0u) << "the budget was reached";
}

// Silence from a prover is let go once (a verifier driving away loses the
// answer), and the prover is not asked again until heard again; a second
// silence within suspend_ms suspends it. Without notices (the baseline
// protocol) the first silence suspends, as before.
TEST(SyncEngineTest, ASilenceIsForgivenOnceThenTheProverIsSuspended) {
  auto tree = MakeTree(6);
  for (bool notices : {true, false}) {
    SyncConfig config;
    config.notices = notices;
    Node v(2, tree, {0, 0}, config);
    uint64_t now = 0;
    SyncOutput out;
    auto beacon = [&] { v.engine.Receive(Beacon{66, tree->root(), 6, {0.2, 0}}, now, v.position, v.state, v.hasher, &out); };
    beacon();
    for (; now <= 3000; now += 100) v.engine.Tick(now, v.position, v.state, &out);
    EXPECT_EQ(v.engine.counters().suspensions, notices ? 0u : 1u);
    if (!notices) continue;
    EXPECT_FALSE(v.engine.querying()) << "not asked again before it is heard again";
    EXPECT_EQ(v.engine.counters().queries_sent, 1u);
    beacon();  // heard again: asked again, and silent again
    EXPECT_TRUE(v.engine.querying());
    for (; now <= 6100; now += 100) v.engine.Tick(now, v.position, v.state, &out);
    EXPECT_EQ(v.engine.counters().suspensions, 1u);
    EXPECT_EQ(v.engine.counters().queries_sent, 2u);
  }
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

// A full table forgets the peer heard from longest ago. Robot 20 is asked
// first (and so kept); robot 10, which claims the most, is then the one
// heard from longest ago and is forgotten for 13. When the question to 20
// times out, 13 is asked: had 11 or 12 been forgotten instead, robot 10
// would be.
TEST(SyncEngineTest, AFullPeerTableForgetsThePeerHeardFromLongestAgo) {
  auto tree = MakeTree(4);
  SyncConfig config;
  config.max_peers = 4;
  Node v(2, tree, {0, 0}, config);
  SyncOutput out;
  auto hear = [&](RobotId id, uint64_t index, uint64_t at) {
    v.engine.Receive(Beacon{id, tree->root(), index, {0, 0}}, at, v.position, v.state, v.hasher, &out);
  };
  auto asked = [&]() -> std::optional<RobotId> {
    std::optional<RobotId> to;
    for (const PeerMessage& m : out.messages) {
      if (const auto* q = std::get_if<ProofQuery>(&m)) to = q->to;
    }
    out.messages.clear();
    return to;
  };
  hear(20, 1, 50);
  ASSERT_EQ(asked(), std::optional<RobotId>(20));
  hear(10, 3, 100);
  hear(11, 1, 200);
  hear(11, 1, 300);
  hear(12, 1, 400);
  hear(13, 2, 500);
  EXPECT_EQ(v.engine.peer_count(), 4u);
  EXPECT_EQ(asked(), std::nullopt) << "one question at a time";
  v.engine.Tick(50 + config.query_timeout_ms, v.position, v.state, &out);
  EXPECT_EQ(asked(), std::optional<RobotId>(13));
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
  EXPECT_EQ(test_support::CountedAllocationsOfOnePushBack(), 1u);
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
    test_support::AllocationCounter counter;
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
