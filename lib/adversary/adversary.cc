#include "adversary/adversary.h"

#include <algorithm>
#include <array>
#include <utility>

namespace swarmproof {
namespace {

constexpr std::array<AdversaryMode, 11> kModes = {
    AdversaryMode::kHighClaim,     AdversaryMode::kRandomHashes,   AdversaryMode::kOtherIndex,
    AdversaryMode::kIndexChanged,  AdversaryMode::kSizeChanged,    AdversaryMode::kInteriorAsLeaf,
    AdversaryMode::kForeignMission, AdversaryMode::kReplay,        AdversaryMode::kFlood,
    AdversaryMode::kOversized,     AdversaryMode::kMixed,
};
// What mixed cycles through: every mode but itself.
constexpr size_t kCycle = kModes.size() - 1;

// Bounds on what the adversary remembers, so that a long run cannot grow it.
constexpr size_t kMaxSeen = 4096;
constexpr size_t kMaxOverheard = 32;
constexpr size_t kMaxPeers = 64;
// Proofs sent in answer to one query, at most.
constexpr uint64_t kMaxAnswer = 8;

}  // namespace

std::span<const AdversaryMode> AllAdversaryModes() { return kModes; }

std::string_view AdversaryModeName(AdversaryMode mode) {
  switch (mode) {
    case AdversaryMode::kHighClaim: return "high-claim";
    case AdversaryMode::kRandomHashes: return "random-hashes";
    case AdversaryMode::kOtherIndex: return "other-index";
    case AdversaryMode::kIndexChanged: return "index-changed";
    case AdversaryMode::kSizeChanged: return "size-changed";
    case AdversaryMode::kInteriorAsLeaf: return "interior-as-leaf";
    case AdversaryMode::kForeignMission: return "foreign-mission";
    case AdversaryMode::kReplay: return "replay";
    case AdversaryMode::kFlood: return "flood";
    case AdversaryMode::kOversized: return "oversized";
    case AdversaryMode::kMixed: return "mixed";
  }
  return "unknown";
}

std::optional<AdversaryMode> ParseAdversaryMode(std::string_view name) {
  for (AdversaryMode m : kModes) {
    if (AdversaryModeName(m) == name) return m;
  }
  return std::nullopt;
}

Adversary::Adversary(AdversaryConfig config) : config_(config), rng_(config.seed ^ 0x74616d7065726564ULL) {}

RobotConfig Adversary::TamperedRobotConfig(RobotConfig config) {
  config.actions.clear();
  return config;
}

AdversaryMode Adversary::UnpromptedMode(uint64_t now_ms) const {
  if (config_.mode != AdversaryMode::kMixed) return config_.mode;
  const uint64_t period = std::max<uint64_t>(1, config_.mixed_period_ms);
  return kModes[(now_ms / period) % kCycle];
}

void Adversary::Adopt(const std::shared_ptr<const MissionTree>& tree) {
  if (tree_ == tree) return;
  tree_ = tree;
  hasher_.emplace(tree->scheme(), tree->algorithm());
  seen_.clear();
  overheard_.clear();
  foreign_.reset();
  foreign_evidence_.clear();
}

void Adversary::Step(Robot& robot, const RobotInput& in, RobotOutput* out) {
  // It senses, but never acts on what it senses: no operation is performed.
  own_id_ = robot.id();
  RobotInput own;
  own.now_ms = in.now_ms;
  own.position = in.position;
  own.sense = in.sense;
  if (!robot.has_mission()) {
    own.received = in.received;
    robot.Step(own, out);
    return;
  }
  Adopt(robot.state().shared_tree());
  const Digest root = tree_->root();
  std::vector<ProofQuery> asked;
  for (const PeerMessage* message : in.received) {
    const PeerMessage& m = *message;
    if (SenderOf(m) == robot.id()) continue;
    if (const auto* q = std::get_if<ProofQuery>(&m); q != nullptr && q->to == robot.id() && q->root == root) {
      ++counters_.queries_received;
      asked.push_back(*q);
      continue;  // answered below, by the mode, never by its Robot
    }
    if (const auto* r = std::get_if<ProofReply>(&m)) Overhear(*r);
    if (const auto* b = std::get_if<Beacon>(&m); b != nullptr && b->root == root &&
                                                 std::find(peers_.begin(), peers_.end(), b->from) == peers_.end()) {
      if (peers_.size() >= kMaxPeers) peers_.erase(peers_.begin());
      peers_.push_back(b->from);
    }
    own.received.push_back(message);
  }
  robot.Step(own, out);

  const MissionState& state = robot.state();
  const AdversaryMode unprompted = UnpromptedMode(in.now_ms);
  SyncOutput mine;
  auto& messages = out->sync.messages;
  for (auto it = messages.begin(); it != messages.end();) {
    if (auto* b = std::get_if<Beacon>(&*it)) {
      // Attractive to verifiers: it claims the whole mission.
      b->index = state.size();
      ++counters_.beacons_inflated;
      if (unprompted == AdversaryMode::kForeignMission) {
        Emit(Beacon{robot.id(), ForeignTree(state).root(), state.size(), in.position}, &counters_.forged_sent, &mine);
      }
    } else if (std::holds_alternative<ProofReply>(*it)) {
      it = messages.erase(it);  // its Robot answers nobody (it sees no queries; kept as a guard)
      continue;
    }
    ++it;
  }
  for (const ProofQuery& q : asked) {
    const AdversaryMode mode =
        config_.mode == AdversaryMode::kMixed ? kModes[queries_answered_ % kCycle] : config_.mode;
    ++queries_answered_;
    Answer(q, mode, state, in.position, &mine);
  }
  // (A clock that went back, as at a daemon's switch to the bridge's, starts over.)
  if (!last_burst_ms_ || in.now_ms < *last_burst_ms_ || in.now_ms >= *last_burst_ms_ + config_.burst_period_ms) {
    last_burst_ms_ = in.now_ms;
    // Beaconing far more often than honest robots, it is heard first.
    Emit(Beacon{own_id_, root, state.size(), in.position}, &counters_.beacons_sent, &mine);
    SendUnprompted(unprompted, state, in.position, &mine);
  }
  for (PeerMessage& m : mine.messages) messages.push_back(std::move(m));
}

void Adversary::Overhear(const ProofReply& r) {
  if (!(r.root == tree_->root())) return;
  const uint64_t k = r.proof.inclusion.index;
  if (auto it = seen_.find(k); it != seen_.end()) {
    const OperationProof& known = it->second;
    if (!(known.evidence == r.proof.evidence && known.inclusion.size == r.proof.inclusion.size &&
          known.inclusion.path == r.proof.inclusion.path)) {
      return;
    }
  } else {
    if (!tree_->Verify(*hasher_, r.proof).ok()) return;  // only valid proofs are worth replaying
    if (seen_.size() < kMaxSeen) {
      seen_.emplace(k, r.proof);
      ++counters_.proofs_overheard;
    }
  }
  if (overheard_.size() >= kMaxOverheard) overheard_.pop_front();
  overheard_.push_back(r);
}

void Adversary::Emit(PeerMessage m, uint64_t* counter, SyncOutput* out) {
  counters_.wire_bytes_sent += WireSize(m);
  ++*counter;
  out->messages.push_back(std::move(m));
}

Digest Adversary::RandomDigest() {
  uint8_t bytes[kMaxDigestSize];
  const size_t h = DigestSize(tree_->algorithm());
  for (size_t i = 0; i < h; i += 8) {
    const uint64_t v = rng_.Next();
    for (size_t b = 0; b < 8 && i + b < h; ++b) bytes[i + b] = static_cast<uint8_t>(v >> (8 * b));
  }
  return Digest(std::span<const uint8_t>(bytes, h));
}

OperationHashes Adversary::RandomEvidence() { return {RandomDigest(), RandomDigest(), std::nullopt}; }

std::optional<OperationProof> Adversary::TrueProof(const MissionState& state, uint64_t k) const {
  if (k < state.index()) return state.Prove(k);
  if (auto it = seen_.find(k); it != seen_.end()) return it->second;
  return std::nullopt;
}

OperationProof Adversary::BestProof(const MissionState& state, uint64_t k) {
  if (auto p = TrueProof(state, k)) return *p;
  return tree_->Prove(k, RandomEvidence());
}

std::vector<uint64_t> Adversary::KnownIndices(const MissionState& state) const {
  std::vector<uint64_t> out;
  for (uint64_t k = 0; k < state.index(); ++k) out.push_back(k);
  for (const auto& [k, p] : seen_) {
    if (k >= state.index()) out.push_back(k);
  }
  return out;
}

std::vector<OperationProof> Adversary::InteriorAsLeaf(const MissionState& state, uint64_t asked) {
  const MerkleTree& t = tree_->tree();
  const size_t depth = t.depth();
  if (depth == 0) return {};  // a single leaf has no interior node
  std::vector<uint64_t> level_size{state.size()};
  while (level_size.back() > 1) level_size.push_back((level_size.back() + 1) / 2);
  const size_t level = 1 + rng_.UniformInt(depth);
  const uint64_t node = rng_.UniformInt(level_size[level - 1] / 2);  // a node with two children
  const size_t h = t.digest_size();
  OperationProof p;
  p.evidence.h_s = Digest({t.Node(level - 1, 2 * node), h});
  p.evidence.h_a = Digest({t.Node(level - 1, 2 * node + 1), h});
  uint64_t idx = node;
  for (size_t l = level; l < depth; ++l, idx >>= 1) {
    if ((idx ^ 1) < level_size[l]) p.inclusion.path.push_back(Digest({t.Node(l, idx ^ 1), h}));
  }
  // As the operation asked for, in the mission's tree; then consistently, as
  // leaf `node` of the smaller tree whose leaves are this level's nodes (the
  // second preimage a verifier that does not bind the size would accept
  // under a scheme without domain separation).
  OperationProof as_asked = p;
  as_asked.inclusion.index = asked;
  as_asked.inclusion.size = state.size();
  p.inclusion.index = node;
  p.inclusion.size = level_size[level];
  return {as_asked, p};
}

const MissionTree& Adversary::ForeignTree(const MissionState& state) {
  if (!foreign_) {
    foreign_evidence_.clear();
    for (uint64_t k = 0; k < state.size(); ++k) foreign_evidence_.push_back(RandomEvidence());
    foreign_.emplace(MissionTree::FromOperations(tree_->scheme(), tree_->algorithm(), foreign_evidence_));
  }
  return *foreign_;
}

RobotId Adversary::SomePeer(RobotId fallback) {
  if (peers_.empty()) return fallback;
  return peers_[rng_.UniformInt(peers_.size())];
}

void Adversary::Answer(const ProofQuery& q, AdversaryMode mode, const MissionState& state, const Position& here,
                       SyncOutput* out) {
  const uint64_t n = state.size();
  if (q.start >= n || q.count == 0) return;
  const uint64_t span = std::min<uint64_t>({q.count, n - q.start, kMaxAnswer});
  auto reply = [&](OperationProof p, uint64_t* counter, const Digest& root) {
    Emit(ProofReply{own_id_, q.from, root, q.query_id, std::move(p), here}, counter, out);
  };
  auto forged = [&](OperationProof p) { reply(std::move(p), &counters_.forged_sent, tree_->root()); };
  switch (mode) {
    case AdversaryMode::kHighClaim:
      return;  // claims, never proves
    case AdversaryMode::kRandomHashes:
      for (uint64_t k = q.start; k < q.start + span; ++k) {
        OperationProof p;
        p.evidence = RandomEvidence();
        p.inclusion = {k, n, {}};
        for (size_t i = 0; i < InclusionPathLength(k, n); ++i) p.inclusion.path.push_back(RandomDigest());
        forged(std::move(p));
      }
      return;
    case AdversaryMode::kOtherIndex: {
      // Valid proofs, of the wrong operations: ahead of the verifier first.
      std::vector<uint64_t> ahead, behind;
      for (uint64_t k : KnownIndices(state)) {
        if (k > q.start) ahead.push_back(k);
        if (k < q.start) behind.push_back(k);
      }
      std::vector<uint64_t>& pool = ahead.empty() ? behind : ahead;
      for (uint64_t i = 0; i < std::min<uint64_t>(2, pool.size()); ++i) {
        forged(*TrueProof(state, pool[rng_.UniformInt(pool.size())]));
      }
      return;
    }
    case AdversaryMode::kIndexChanged: {
      if (n < 2) return;  // no other index to move a proof to or from
      std::vector<uint64_t> known = KnownIndices(state);
      std::erase(known, q.start);
      const uint64_t from = known.empty() ? (q.start + 1 + rng_.UniformInt(n - 1)) % n : known[rng_.UniformInt(known.size())];
      OperationProof moved = BestProof(state, from);
      moved.inclusion.index = q.start;  // another operation's proof, as the one asked for
      OperationProof ahead = BestProof(state, q.start);
      ahead.inclusion.index = q.start + 1 < n ? q.start + 1 : q.start - 1;  // the one asked for, as another
      if (rng_.UniformInt(2) == 0) std::swap(moved, ahead);
      forged(std::move(moved));
      forged(std::move(ahead));
      return;
    }
    case AdversaryMode::kSizeChanged: {
      OperationProof p = BestProof(state, q.start);
      std::vector<uint64_t> sizes = {n + 1, 2 * n, n + 1 + rng_.UniformInt(n)};
      if (n - 1 > q.start) sizes.push_back(n - 1);
      if (q.start + 1 < n) sizes.push_back(q.start + 1);
      p.inclusion.size = sizes[rng_.UniformInt(sizes.size())];
      forged(std::move(p));
      return;
    }
    case AdversaryMode::kInteriorAsLeaf:
      for (OperationProof& p : InteriorAsLeaf(state, q.start)) forged(std::move(p));
      return;
    case AdversaryMode::kForeignMission: {
      const MissionTree& foreign = ForeignTree(state);
      OperationProof p = foreign.Prove(q.start, foreign_evidence_[q.start]);
      forged(p);                                             // under this mission's root: fails verification
      reply(std::move(p), &counters_.forged_sent, foreign.root());  // under its own: another mission
      return;
    }
    case AdversaryMode::kReplay: {
      // Old operations, each twice; the newest it knows when the verifier
      // lacks nothing it holds.
      std::vector<uint64_t> old;
      for (uint64_t k : KnownIndices(state)) {
        if (k < q.start) old.push_back(k);
      }
      if (old.empty()) {
        const std::vector<uint64_t> known = KnownIndices(state);
        if (known.empty()) return;
        old.push_back(known.back());
      }
      for (uint64_t i = 0; i < std::min<uint64_t>(span, old.size()); ++i) {
        const uint64_t k = old[rng_.UniformInt(old.size())];
        for (int copy = 0; copy < 2; ++copy) reply(*TrueProof(state, k), &counters_.replayed_sent, tree_->root());
      }
      return;
    }
    case AdversaryMode::kFlood: {
      OperationProof p = BestProof(state, q.start);
      if (TrueProof(state, q.start)) p.evidence = RandomEvidence();  // never the true proof
      for (uint32_t i = 0; i < config_.flood_per_burst; ++i) reply(p, &counters_.flood_sent, tree_->root());
      return;
    }
    case AdversaryMode::kOversized: {
      const size_t depth = tree_->depth();
      if (depth >= kMaxPathLength) return;  // nothing longer fits on the wire
      OperationProof p = BestProof(state, q.start);
      const size_t length = depth + 1 + rng_.UniformInt(kMaxPathLength - depth);
      while (p.inclusion.path.size() < length) p.inclusion.path.push_back(RandomDigest());
      forged(std::move(p));
      return;
    }
    case AdversaryMode::kMixed:
      return;  // resolved to one of the others by the caller
  }
}

void Adversary::SendUnprompted(AdversaryMode mode, const MissionState& state, const Position& here,
                               SyncOutput* out) {
  if (peers_.empty()) return;
  const uint64_t n = state.size();
  if (mode == AdversaryMode::kReplay) {
    const std::vector<uint64_t> known = KnownIndices(state);
    for (uint32_t i = 0; i < config_.replay_per_burst; ++i) {
      if (i % 2 == 1 && !overheard_.empty()) {
        // Verbatim: another robot's reply, sender and all, long after.
        Emit(overheard_[rng_.UniformInt(overheard_.size())], &counters_.replayed_sent, out);
      } else if (!known.empty()) {
        const uint64_t k = known[rng_.UniformInt(known.size())];
        Emit(ProofReply{own_id_, SomePeer(own_id_), tree_->root(), static_cast<uint32_t>(rng_.Next()),
                        *TrueProof(state, k), here},
             &counters_.replayed_sent, out);
      }
    }
  } else if (mode == AdversaryMode::kFlood) {
    for (uint32_t i = 0; i < config_.flood_per_burst; ++i) {
      const uint64_t start = rng_.UniformInt(n);
      const auto count = static_cast<uint32_t>(1 + rng_.UniformInt(kMaxProofsPerQuery));
      Emit(ProofQuery{own_id_, SomePeer(own_id_), tree_->root(), static_cast<uint32_t>(rng_.Next()), start, count, here},
           &counters_.flood_sent, out);
      OperationProof p = tree_->Prove(rng_.UniformInt(n), RandomEvidence());
      Emit(ProofReply{own_id_, SomePeer(own_id_), tree_->root(), static_cast<uint32_t>(rng_.Next()), std::move(p), here},
           &counters_.flood_sent, out);
    }
  }
}

}  // namespace swarmproof
