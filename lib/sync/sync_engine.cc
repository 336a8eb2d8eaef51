#include "sync/sync_engine.h"

#include <algorithm>
#include <cmath>

#include "metrics/communication.h"

namespace swarmproof {
namespace {

double Distance(const Position& a, const Position& b) { return std::hypot(a.x - b.x, a.y - b.y); }

}  // namespace

std::string_view RejectionName(Rejection r) {
  switch (r) {
    case Rejection::kOutOfRange: return "out of range";
    case Rejection::kForeignMission: return "another mission";
    case Rejection::kInvalidProof: return "invalid proof";
    case Rejection::kDuplicate: return "duplicate";
    case Rejection::kOutOfOrder: return "out of order";
    case Rejection::kUnsolicited: return "unsolicited";
    case Rejection::kOversized: return "oversized";
    case Rejection::kRateLimited: return "rate limited";
  }
  return "unknown";
}

void SyncEngine::Reset() {
  peers_.clear();
  outstanding_.reset();
  last_beacon_ms_.reset();
  last_beacon_index_ = 0;
}

void SyncEngine::FollowClock(uint64_t now_ms) {
  if (clock_ms_ && now_ms < *clock_ms_) {
    Reset();
    total_tokens_init_ = false;
  }
  clock_ms_ = now_ms;
}

void SyncEngine::Send(PeerMessage m, SyncOutput* out) {
  counters_.wire_bytes_sent += WireSize(m);
  out->messages.push_back(std::move(m));
}

void SyncEngine::Reject(Rejection why, RobotId peer, uint64_t index, std::string detail, SyncOutput* out) {
  ++counters_.rejected[static_cast<size_t>(why)];
  out->events.push_back({SyncEvent::Kind::kRejected, peer, index, why, std::move(detail)});
}

void SyncEngine::Suspend(RobotId peer, uint64_t now_ms, std::string why, SyncOutput* out) {
  PeerEntry(peer, now_ms).suspended_until_ms = now_ms + config_.suspend_ms;
  if (outstanding_ && outstanding_->peer == peer) outstanding_.reset();
  out->events.push_back({SyncEvent::Kind::kPeerSuspended, peer, 0, Rejection::kInvalidProof, std::move(why)});
}

SyncEngine::Peer& SyncEngine::PeerEntry(RobotId id, uint64_t now_ms) {
  auto it = peers_.find(id);
  if (it != peers_.end()) return it->second;
  if (peers_.size() >= config_.max_peers) {
    // Forget the peer heard from longest ago; never the one we are querying.
    auto oldest = peers_.end();
    for (auto p = peers_.begin(); p != peers_.end(); ++p) {
      if (outstanding_ && p->first == outstanding_->peer) continue;
      if (oldest == peers_.end() || p->second.heard_ms < oldest->second.heard_ms) oldest = p;
    }
    if (oldest != peers_.end()) peers_.erase(oldest);
  }
  Peer& p = peers_[id];
  p.tokens = config_.queries_per_second_per_peer;
  p.tokens_ms = now_ms;
  return p;
}

bool SyncEngine::TakeToken(double* tokens, uint64_t* at_ms, double rate, uint64_t now_ms) {
  if (now_ms > *at_ms) {
    *tokens = std::min(rate, *tokens + rate * static_cast<double>(now_ms - *at_ms) / 1000.0);
    *at_ms = now_ms;
  }
  if (*tokens < 1.0) return false;
  *tokens -= 1.0;
  return true;
}

void SyncEngine::Receive(const PeerMessage& message, uint64_t now_ms, const Position& here, MissionState& state,
                         TreeHasher& hasher, SyncOutput* out) {
  const RobotId from = SenderOf(message);
  if (from == self_) return;  // our own sample echoed back by the transport
  FollowClock(now_ms);
  ++counters_.messages_received;
  const Position& there = PositionOf(message);
  if (!(Distance(here, there) <= config_.comm_range_m)) {
    Reject(Rejection::kOutOfRange, from, 0, "", out);
    return;
  }
  const Digest& root = std::visit([](const auto& m) -> const Digest& { return m.root; }, message);
  if (!(root == state.tree().root())) {
    Reject(Rejection::kForeignMission, from, 0, "", out);
    return;
  }
  if (const auto* b = std::get_if<Beacon>(&message)) {
    OnBeacon(*b, now_ms, state);
    MaybeQuery(now_ms, here, state, out);
  } else if (const auto* q = std::get_if<ProofQuery>(&message)) {
    if (q->to == self_) OnQuery(*q, now_ms, here, state, out);
  } else if (const auto* r = std::get_if<ProofReply>(&message)) {
    if (r->to == self_) OnReply(*r, now_ms, here, state, hasher, out);
  }
}

void SyncEngine::OnBeacon(const Beacon& b, uint64_t now_ms, const MissionState& state) {
  Peer& p = PeerEntry(b.from, now_ms);
  p.claimed_index = std::min(b.index, state.size());  // a hint, clamped to what can exist
  p.heard_ms = now_ms;
}

void SyncEngine::MaybeQuery(uint64_t now_ms, const Position& here, const MissionState& state, SyncOutput* out) {
  if (outstanding_ || state.done()) return;
  // The peer that claims most, heard recently and not suspended, is asked.
  const uint64_t fresh_ms = 2 * config_.beacon_period_ms + config_.query_timeout_ms;
  RobotId best = 0;
  uint64_t best_index = state.index();
  for (const auto& [id, p] : peers_) {
    if (p.suspended_until_ms > now_ms || now_ms - p.heard_ms > fresh_ms) continue;
    if (p.claimed_index > best_index) {
      best = id;
      best_index = p.claimed_index;
    }
  }
  if (best_index <= state.index()) return;
  const uint32_t count =
      static_cast<uint32_t>(std::min<uint64_t>(best_index - state.index(), config_.max_proofs_per_query));
  ProofQuery q{self_, best, state.tree().root(), next_query_id_++, state.index(), count, here};
  outstanding_ = Outstanding{best, q.query_id, state.index() + count, now_ms + config_.query_timeout_ms, 0};
  ++counters_.queries_sent;
  out->events.push_back({SyncEvent::Kind::kQuerySent, best, state.index(), Rejection::kInvalidProof,
                         "operations " + std::to_string(state.index()) + ".." + std::to_string(state.index() + count - 1)});
  Send(std::move(q), out);
}

void SyncEngine::OnQuery(const ProofQuery& q, uint64_t now_ms, const Position& here, const MissionState& state,
                         SyncOutput* out) {
  if (!total_tokens_init_) {
    total_tokens_ = config_.queries_per_second_total;
    total_tokens_ms_ = now_ms;
    total_tokens_init_ = true;
  }
  Peer& p = PeerEntry(q.from, now_ms);
  if (!TakeToken(&p.tokens, &p.tokens_ms, config_.queries_per_second_per_peer, now_ms) ||
      !TakeToken(&total_tokens_, &total_tokens_ms_, config_.queries_per_second_total, now_ms)) {
    Reject(Rejection::kRateLimited, q.from, q.start, "", out);
    return;
  }
  if (q.start >= state.index() || q.count == 0) return;  // nothing we can prove
  const uint64_t end = std::min<uint64_t>(
      {state.index(), q.start + std::min<uint64_t>(q.count, config_.max_proofs_per_query)});
  ++counters_.queries_answered;
  out->events.push_back({SyncEvent::Kind::kQueryAnswered, q.from, q.start, Rejection::kInvalidProof,
                         std::to_string(end - q.start) + " proofs"});
  const uint64_t paper_bytes = PaperProofBytes(state.size(), DigestSize(state.tree().algorithm()));
  for (uint64_t k = q.start; k < end; ++k) {
    ProofReply r{self_, q.from, state.tree().root(), q.query_id, state.Prove(k), here};
    ++counters_.proofs_sent;
    counters_.paper_bytes_sent += paper_bytes;
    Send(std::move(r), out);
  }
}

void SyncEngine::OnReply(const ProofReply& r, uint64_t now_ms, const Position& here, MissionState& state,
                         TreeHasher& hasher, SyncOutput* out) {
  const uint64_t k = r.proof.inclusion.index;
  auto drop = [&](Rejection why, std::string detail) {
    ++counters_.proofs_rejected;
    Reject(why, r.from, k, std::move(detail), out);
  };
  if (!outstanding_ || outstanding_->peer != r.from || outstanding_->query_id != r.query_id) {
    drop(Rejection::kUnsolicited, "no query of ours asked for it");
    return;
  }
  if (r.proof.inclusion.path.size() > state.tree().depth()) {
    drop(Rejection::kOversized, std::to_string(r.proof.inclusion.path.size()) + " hashes, the tree is " +
                                    std::to_string(state.tree().depth()) + " deep");
    Suspend(r.from, now_ms, "sent an oversized proof", out);
    return;
  }
  if (k < state.index()) {
    drop(Rejection::kDuplicate, "operation " + std::to_string(k) + " is already complete");
    return;
  }
  // Verified before the order is judged: a forged proof of any index gets its
  // sender suspended, never merely a fresh query (which a forger claiming
  // most would win again at once, forever).
  if (auto s = state.tree().Verify(hasher, r.proof); !s.ok()) {
    drop(Rejection::kInvalidProof, s.error());
    Suspend(r.from, now_ms, "sent an invalid proof", out);
    return;
  }
  if (k > state.index() || k >= outstanding_->end) {
    drop(Rejection::kOutOfOrder, "expected operation " + std::to_string(state.index()));
    outstanding_.reset();  // a reply went missing; ask again later
    // A lost reply looks the same once or twice; a peer that keeps sending
    // valid proofs of other operations is stalling us.
    uint32_t& strikes = PeerEntry(r.from, now_ms).out_of_order;
    if (++strikes >= config_.max_out_of_order) {
      strikes = 0;
      Suspend(r.from, now_ms, "keeps sending proofs of operations not asked for", out);
    }
    return;
  }
  if (auto s = state.Complete(hasher, r.proof.evidence, Origin::kLearned, r.from); !s.ok()) {
    drop(Rejection::kInvalidProof, s.error());  // unreachable after Verify, kept as a guard
    return;
  }
  ++counters_.proofs_accepted;
  ++outstanding_->delivered;
  PeerEntry(r.from, now_ms).out_of_order = 0;
  out->events.push_back({SyncEvent::Kind::kLearned, r.from, k, Rejection::kInvalidProof, ""});
  if (state.index() >= outstanding_->end) {
    outstanding_.reset();
    MaybeQuery(now_ms, here, state, out);  // continue while the prover has more
  }
}

void SyncEngine::Tick(uint64_t now_ms, const Position& here, const MissionState& state, SyncOutput* out) {
  FollowClock(now_ms);
  if (outstanding_ && now_ms >= outstanding_->deadline_ms) {
    const Outstanding o = *outstanding_;
    outstanding_.reset();
    if (o.delivered == 0) Suspend(o.peer, now_ms, "claimed operations it did not prove in time", out);
  }
  MaybeQuery(now_ms, here, state, out);
  if (!last_beacon_ms_ || now_ms - *last_beacon_ms_ >= config_.beacon_period_ms ||
      state.index() != last_beacon_index_) {
    last_beacon_ms_ = now_ms;
    last_beacon_index_ = state.index();
    ++counters_.beacons_sent;
    Send(Beacon{self_, state.tree().root(), state.index(), here}, out);
  }
}

}  // namespace swarmproof
