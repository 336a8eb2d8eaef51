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
  peer_ids_.clear();
  peer_state_.clear();
  max_claimed_index_ = 0;
  outstanding_.reset();
  satisfied_.reset();
  last_beacon_ms_.reset();
  last_beacon_index_ = 0;
  last_tick_ms_.reset();
  speed_mps_ = config_.max_speed_mps;
  recent_count_ = 0;
  recent_next_ = 0;
}

void SyncEngine::FollowClock(uint64_t now_ms) {
  if (clock_ms_ && now_ms < *clock_ms_) {
    Reset();
    total_tokens_init_ = false;
    overheard_tokens_init_ = false;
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
  ++counters_.suspensions;
  if (outstanding_ && outstanding_->peer == peer) outstanding_.reset();
  out->events.push_back({SyncEvent::Kind::kPeerSuspended, peer, 0, Rejection::kInvalidProof, std::move(why)});
}

SyncEngine::Peer& SyncEngine::PeerEntry(RobotId id, uint64_t now_ms) {
  auto at = std::lower_bound(peer_ids_.begin(), peer_ids_.end(), id);
  if (at != peer_ids_.end() && *at == id) return peer_state_[static_cast<size_t>(at - peer_ids_.begin())];
  if (peer_ids_.size() >= config_.max_peers) {
    // Forget the peer heard from longest ago (the lowest id of those); never
    // the one we are querying.
    size_t oldest = peer_ids_.size();
    for (size_t k = 0; k < peer_ids_.size(); ++k) {
      if (outstanding_ && peer_ids_[k] == outstanding_->peer) continue;
      if (oldest == peer_ids_.size() || peer_state_[k].heard_ms < peer_state_[oldest].heard_ms) oldest = k;
    }
    if (oldest != peer_ids_.size()) {
      peer_ids_.erase(peer_ids_.begin() + static_cast<std::ptrdiff_t>(oldest));
      peer_state_.erase(peer_state_.begin() + static_cast<std::ptrdiff_t>(oldest));
    }
    at = std::lower_bound(peer_ids_.begin(), peer_ids_.end(), id);
  }
  const auto k = at - peer_ids_.begin();
  peer_ids_.insert(at, id);
  Peer& p = *peer_state_.insert(peer_state_.begin() + k, Peer{});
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
    if (r->to == self_) {
      if (r->kind == ReplyKind::kProof) {
        OnReply(*r, now_ms, here, state, hasher, out);
      } else {
        OnNotice(*r, now_ms, state, out);
      }
    } else if (config_.apply_overheard && r->kind == ReplyKind::kProof) {
      OnOverheard(*r, now_ms, here, state, hasher, out);
    }
  }
}

bool SyncEngine::WantPaths(const MissionState& state) const {
  return config_.want_paths || state.tree().scheme() == TreeScheme::kPaper;
}

Status SyncEngine::CheckProof(const ProofReply& r, const MissionState& state, TreeHasher& hasher) const {
  const InclusionProof& p = r.proof.inclusion;
  if (!p.path.empty() || state.tree().depth() == 0) return state.tree().Verify(hasher, r.proof);
  // Evidence only: this robot holds the tree, so leaf k itself is the check
  // (docs/security.md, "Evidence-only replies").
  if (p.size != state.size()) {
    return Error::Mismatch("proof is for a tree of " + std::to_string(p.size) + " operations, the mission has " +
                           std::to_string(state.size()));
  }
  if (p.index >= state.size()) return Error::Mismatch("operation " + std::to_string(p.index) + " does not exist");
  if (!state.tree().Matches(hasher, p.index, r.proof.evidence)) {
    return Error::Mismatch("evidence is not operation " + std::to_string(p.index));
  }
  return OkStatus();
}

void SyncEngine::OnBeacon(const Beacon& b, uint64_t now_ms, const MissionState& state) {
  Peer& p = PeerEntry(b.from, now_ms);
  p.claimed_index = std::min(b.index, state.size());  // a hint, clamped to what can exist
  max_claimed_index_ = std::max(max_claimed_index_, p.claimed_index);
  if (p.heard_ms != 0 && now_ms > p.heard_ms) {
    p.speed_mps = Distance(p.heard_at, b.position) * 1000.0 / static_cast<double>(now_ms - p.heard_ms);
  }
  p.heard_ms = now_ms;
  p.heard_at = b.position;
  p.await_beacon = false;
}

bool SyncEngine::StillInRangeForAnAnswer(const Peer& p, uint64_t now_ms, const Position& here) const {
  // Where the peer may be by the time its answer comes back: its beacon's
  // place, moved apart from us at both our speeds (as last seen; the top
  // speed until seen) for the beacon's age and a round trip.
  const double seconds = static_cast<double>(now_ms - p.heard_ms + config_.answer_round_trip_ms) / 1000.0;
  const double closing = std::min(p.speed_mps, config_.max_speed_mps) + std::min(speed_mps_, config_.max_speed_mps);
  return Distance(here, p.heard_at) + closing * seconds <= config_.comm_range_m;
}

void SyncEngine::MaybeQuery(uint64_t now_ms, const Position& here, const MissionState& state, SyncOutput* out) {
  if (outstanding_ || state.done()) return;
  // Nobody ever claimed more than this robot holds: the loop below would pick
  // no one. Checked first because it is the common case, and the loop is
  // over every peer this robot has heard (profiled: a third of the
  // in-process runner's time at 10,000 robots).
  if (max_claimed_index_ <= state.index()) return;
  // The peer that claims most, heard recently and not suspended, is asked.
  const uint64_t fresh_ms = 2 * config_.beacon_period_ms + config_.query_timeout_ms;
  RobotId best = 0;
  uint64_t best_index = state.index();
  for (size_t k = 0; k < peer_ids_.size(); ++k) {
    const RobotId id = peer_ids_[k];
    const Peer& p = peer_state_[k];
    if (p.suspended_until_ms > now_ms || p.retry_at_ms > now_ms || p.await_beacon || now_ms - p.heard_ms > fresh_ms) {
      continue;
    }
    if (config_.notices && !StillInRangeForAnAnswer(p, now_ms, here)) continue;
    if (p.claimed_index > best_index) {
      best = id;
      best_index = p.claimed_index;
    }
  }
  if (best_index <= state.index()) return;
  const uint32_t count =
      static_cast<uint32_t>(std::min<uint64_t>(best_index - state.index(), config_.max_proofs_per_query));
  ProofQuery q{self_, best, state.tree().root(), next_query_id_++, state.index(), count, here, WantPaths(state)};
  outstanding_ = Outstanding{best, q.query_id, state.index() + count, now_ms + config_.query_timeout_ms, 0, state.index()};
  ++counters_.queries_sent;
  out->events.push_back({SyncEvent::Kind::kQuerySent, best, state.index(), Rejection::kInvalidProof,
                         "operations " + std::to_string(state.index()) + ".." + std::to_string(state.index() + count - 1)});
  Send(std::move(q), out);
}

void SyncEngine::SendNotice(const ProofQuery& q, ReplyKind kind, uint64_t retry_after_ms, const Position& here,
                            const MissionState& state, SyncOutput* out) {
  ProofReply r{self_, q.from, state.tree().root(), q.query_id, {}, here, kind, 0};
  r.proof.inclusion.index = state.index();
  r.proof.inclusion.size = state.size();
  r.retry_after_ms = static_cast<uint32_t>(std::min<uint64_t>(retry_after_ms, UINT32_MAX));
  ++counters_.notices_sent;
  Send(std::move(r), out);
}

bool SyncEngine::RecentlyProvedTo(uint64_t start, uint64_t end, bool with_path, const Position& asker,
                                  uint64_t now_ms, uint64_t* window_left_ms) const {
  // Every operation asked for must have gone out within the window from a
  // place the asker was in range of; the answer waits out the oldest one.
  uint64_t left = config_.answered_window_ms;
  for (uint64_t k = start; k < end; ++k) {
    bool found = false;
    for (size_t j = 0; j < recent_count_ && !found; ++j) {
      const RecentProof& p = recent_[j];
      if (p.index != k || now_ms - p.at_ms > config_.answered_window_ms || (with_path && !p.with_path)) continue;
      if (!(Distance(p.where, asker) <= config_.comm_range_m)) continue;
      found = true;
      left = std::min(left, config_.answered_window_ms - (now_ms - p.at_ms));
    }
    if (!found) return false;
  }
  *window_left_ms = left;
  return true;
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
    // "Busy" once per peer and wait: a verifier that honours it never hears
    // silence; one that does not gets nothing more until the wait is over.
    if (config_.notices && now_ms >= p.busy_told_until_ms) {
      auto wait_ms = [](double tokens, double rate) -> uint64_t {
        if (tokens >= 1.0 || rate <= 0) return 0;
        return static_cast<uint64_t>(std::ceil((1.0 - tokens) / rate * 1000.0));
      };
      const uint64_t wait = std::max<uint64_t>(
          {wait_ms(p.tokens, config_.queries_per_second_per_peer),
           wait_ms(total_tokens_, config_.queries_per_second_total), 1});
      p.busy_told_until_ms = now_ms + wait;
      SendNotice(q, ReplyKind::kBusy, wait, here, state, out);
    }
    return;
  }
  if (q.count == 0) return;
  if (q.start >= state.index()) {
    if (config_.notices) SendNotice(q, ReplyKind::kNothing, 0, here, state, out);
    return;
  }
  const uint64_t end = std::min<uint64_t>(
      {state.index(), q.start + std::min<uint64_t>(q.count, config_.max_proofs_per_query)});
  uint64_t window_left_ms = 0;
  if (config_.notices && RecentlyProvedTo(q.start, end, q.want_paths, q.position, now_ms, &window_left_ms)) {
    ++counters_.queries_deduplicated;
    SendNotice(q, ReplyKind::kAnswered, window_left_ms + 1, here, state, out);
    return;
  }
  ++counters_.queries_answered;
  out->events.push_back({SyncEvent::Kind::kQueryAnswered, q.from, q.start, Rejection::kInvalidProof,
                         std::to_string(end - q.start) + " proofs"});
  const uint64_t paper_bytes = PaperProofBytes(state.size(), DigestSize(state.tree().algorithm()));
  for (uint64_t k = q.start; k < end; ++k) {
    ProofReply r{self_, q.from, state.tree().root(), q.query_id, {}, here};
    if (q.want_paths) {
      r.proof = state.Prove(k);
    } else {
      r.proof.evidence = state.records()[k].evidence;
      r.proof.inclusion.index = k;
      r.proof.inclusion.size = state.size();
    }
    ++counters_.proofs_sent;
    counters_.paper_bytes_sent += paper_bytes;
    counters_.proof_bytes_sent += ProofBytes(r);
    recent_[recent_next_] = RecentProof{k, now_ms, here, q.want_paths};
    recent_next_ = (recent_next_ + 1) % kRecentProofs;
    recent_count_ = std::min(recent_count_ + 1, kRecentProofs);
    Send(std::move(r), out);
  }
}

void SyncEngine::OnNotice(const ProofReply& r, uint64_t now_ms, const MissionState& state, SyncOutput* out) {
  // Only a notice for our outstanding query from the prover we asked means
  // anything; others are dropped without a word (they cost a comparison).
  if (!outstanding_ || outstanding_->peer != r.from || outstanding_->query_id != r.query_id) return;
  if (static_cast<uint8_t>(r.kind) > kMaxReplyKind) return;
  Peer& p = PeerEntry(r.from, now_ms);
  outstanding_.reset();
  if (r.kind == ReplyKind::kNothing) {
    // We asked because it beaconed more than we hold; an honest robot's
    // index never goes back within a mission, so that claim was a lie.
    const bool contradicted = p.claimed_index > r.proof.inclusion.index;
    p.claimed_index = std::min(p.claimed_index, r.proof.inclusion.index);
    if (contradicted) Suspend(r.from, now_ms, "claimed operations it then said it did not hold", out);
    return;
  }
  ++counters_.retries_honoured;
  p.retry_at_ms = now_ms + std::min<uint64_t>(r.retry_after_ms, config_.max_retry_after_ms);
  out->events.push_back({SyncEvent::Kind::kNotice, r.from, state.index(), Rejection::kRateLimited,
                         std::string(r.kind == ReplyKind::kBusy ? "busy" : "answered") + ", asking again in " +
                             std::to_string(p.retry_at_ms - now_ms) + " ms"});
}

void SyncEngine::OnOverheard(const ProofReply& r, uint64_t now_ms, const Position& here, MissionState& state,
                             TreeHasher& hasher, SyncOutput* out) {
  // Cheap tests first: only our very next operation is worth a hash.
  const uint64_t k = r.proof.inclusion.index;
  if (state.done() || k != state.index() || r.proof.inclusion.path.size() > state.tree().depth()) {
    ++counters_.overheard_ignored;
    return;
  }
  if (!overheard_tokens_init_) {
    overheard_tokens_ = config_.overheard_per_second;
    overheard_tokens_ms_ = now_ms;
    overheard_tokens_init_ = true;
  }
  if (!TakeToken(&overheard_tokens_, &overheard_tokens_ms_, config_.overheard_per_second, now_ms)) {
    ++counters_.overheard_ignored;
    return;
  }
  // Checked against our own tree exactly as an asked-for proof is. A reply
  // that fails is ignored, never held against its sender: over DDS nobody
  // but the robot it is addressed to can authenticate it.
  if (!CheckProof(r, state, hasher).ok() || !state.Complete(hasher, r.proof.evidence, Origin::kLearned, r.from).ok()) {
    ++counters_.overheard_ignored;
    return;
  }
  ++counters_.proofs_accepted;
  ++counters_.overheard_accepted;
  out->events.push_back({SyncEvent::Kind::kLearned, r.from, k, Rejection::kInvalidProof, "overheard"});
  if (outstanding_ && state.index() >= outstanding_->end) {
    satisfied_ = Satisfied{outstanding_->peer, outstanding_->query_id};
    outstanding_.reset();  // what we asked for came by another way
    MaybeQuery(now_ms, here, state, out);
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
    // The answer to a query that overheard replies completed first is late,
    // not unsolicited.
    if (satisfied_ && satisfied_->peer == r.from && satisfied_->query_id == r.query_id && k < state.index() &&
        state.records()[k].evidence == r.proof.evidence) {
      ++counters_.proofs_redundant;
      return;
    }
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
    // Overheard replies may have brought it first: a true proof of an
    // operation we asked for is redundant, not refused, and shows that the
    // prover answered. One we did not ask for (a replay) is a duplicate.
    if (k >= outstanding_->start && state.records()[k].evidence == r.proof.evidence) {
      ++outstanding_->delivered;
      ++counters_.proofs_redundant;
      return;
    }
    drop(Rejection::kDuplicate, "operation " + std::to_string(k) + " is already complete");
    return;
  }
  // Verified before the order is judged: a forged proof of any index gets its
  // sender suspended, never merely a fresh query (which a forger claiming
  // most would win again at once, forever).
  if (auto s = CheckProof(r, state, hasher); !s.ok()) {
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
  if (last_tick_ms_ && now_ms > *last_tick_ms_) {
    speed_mps_ = Distance(last_here_, here) * 1000.0 / static_cast<double>(now_ms - *last_tick_ms_);
  }
  last_tick_ms_ = now_ms;
  last_here_ = here;
  if (outstanding_ && now_ms >= outstanding_->deadline_ms) {
    const Outstanding o = *outstanding_;
    outstanding_.reset();
    if (o.delivered == 0) {
      // An honest prover always answers (a proof or a notice), so silence
      // is a lie or a lost message: a verifier driving out of range loses
      // the answer, and it may have chosen a prover it last heard seconds
      // ago. The first silence from a peer is let go (the peer is not asked
      // again until heard again); a second within suspend_ms suspends it,
      // so a liar gains one time-out more than it did before notices.
      Peer& p = PeerEntry(o.peer, now_ms);
      const bool forgiven_lately = p.forgiven_ms != 0 && now_ms - p.forgiven_ms < config_.suspend_ms;
      if (!config_.notices || forgiven_lately) {
        p.forgiven_ms = 0;
        Suspend(o.peer, now_ms, "claimed operations it did not prove in time", out);
      } else {
        p.forgiven_ms = std::max<uint64_t>(now_ms, 1);
        p.await_beacon = true;
      }
    }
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
