#include "sync/tree_fetch.h"

#include <iterator>
#include <tuple>

namespace swarmproof {

TreeFetch::TreeFetch(TreeScheme scheme, HashAlgorithm algorithm, const ChunkTarget& target, TreeFetchConfig config)
    : assembler_(scheme, algorithm, target), config_(config) {}

void TreeFetch::Offer(uint64_t source) { sources_[source].claims = true; }

void TreeFetch::OfferCandidate(uint64_t source) {
  if (auto [it, added] = sources_.try_emplace(source); added) it->second.claims = false;
}

bool TreeFetch::IsForger(uint64_t source) const {
  auto it = sources_.find(source);
  return it != sources_.end() && it->second.forger;
}

std::optional<uint64_t> TreeFetch::Pick(uint64_t now_ms, std::optional<uint64_t> avoid) const {
  bool live = false;
  if (auto id = PickAmong(true, now_ms, avoid, &live); id || live) return id;
  if (!started_ms_ || now_ms - *started_ms_ < config_.candidate_after_ms) return std::nullopt;
  return PickAmong(false, now_ms, avoid, &live);
}

std::optional<uint64_t> TreeFetch::PickAmong(bool claiming, uint64_t now_ms, std::optional<uint64_t> avoid,
                                             bool* live) const {
  std::optional<uint64_t> best, fallback;
  std::tuple<size_t, bool, uint64_t> best_key{};
  for (const auto& [id, s] : sources_) {
    if (s.claims != claiming || s.forger || s.resting_until_ms > now_ms) continue;
    *live = true;
    if (s.in_flight >= config_.max_per_source) continue;
    if (avoid && id == *avoid) {
      fallback = id;
      continue;
    }
    // Fewest requests out, then never asked, then asked longest ago.
    const std::tuple<size_t, bool, uint64_t> key{s.in_flight, s.asked, s.last_asked_ms};
    if (!best || key < best_key) {
      best = id;
      best_key = key;
    }
  }
  return best ? best : fallback;
}

void TreeFetch::GiveUp(std::map<uint64_t, Outstanding>::iterator request) {
  --sources_[request->second.source].in_flight;
  outstanding_.erase(request);
}

std::vector<TreeFetch::Request> TreeFetch::Poll(uint64_t now_ms) {
  if (!started_ms_) started_ms_ = now_ms;
  for (auto it = outstanding_.begin(); it != outstanding_.end();) {
    auto next = std::next(it);
    Source& s = sources_[it->second.source];
    if (now_ms - it->second.sent_ms >= (s.answered ? config_.request_timeout_ms : config_.first_request_timeout_ms)) {
      ++counters_.timed_out;
      timed_out_from_[it->first] = it->second.source;
      timed_out_.insert({it->first, it->second.source});
      if (++s.silences >= config_.max_silences) {
        s.silences = 0;
        s.resting_until_ms = now_ms + config_.rest_ms;
      }
      GiveUp(it);
    }
    it = next;
  }
  std::vector<Request> out;
  if (complete() || outstanding_.size() >= config_.max_in_flight) return out;
  const auto in_flight = [this](uint64_t k) { return outstanding_.contains(k); };
  for (uint64_t k : assembler_.Missing(config_.max_in_flight - outstanding_.size(), in_flight)) {
    const auto avoid = timed_out_from_.find(k);
    const std::optional<uint64_t> source =
        Pick(now_ms, avoid == timed_out_from_.end() ? std::nullopt : std::optional<uint64_t>(avoid->second));
    if (!source) break;
    Source& s = sources_[*source];
    ++s.in_flight;
    s.asked = true;
    s.last_asked_ms = now_ms;
    outstanding_[k] = {*source, now_ms};
    ++counters_.requests;
    if (!s.claims) ++counters_.candidate_requests;
    out.push_back({*source, k});
  }
  return out;
}

TreeFetch::Answer TreeFetch::Take(uint64_t source, const TreeChunk& chunk) {
  auto it = outstanding_.find(chunk.index);
  bool late = false;
  if (it == outstanding_.end() || it->second.source != source) {
    // A late answer: to a request of ours that timed out, for a chunk still
    // missing (one held needs no check). Each such request is checked once.
    auto asked = timed_out_.find({chunk.index, source});
    const bool missing = chunk.index < assembler_.chunks() && !assembler_.Holds(chunk.index);
    if (asked == timed_out_.end() || !missing || IsForger(source)) {
      ++counters_.unsolicited;
      return {Answer::Kind::kUnsolicited, std::nullopt};
    }
    timed_out_.erase(asked);
    late = true;
    if (it != outstanding_.end()) GiveUp(it);  // asked of another meanwhile: this answers it
  } else {
    timed_out_.erase({chunk.index, source});
    GiveUp(it);
  }
  TreeAssembler::Verdict v = assembler_.Offer(chunk);
  Source& s = sources_[source];
  if (v.kind == TreeAssembler::Verdict::Kind::kRefused) {
    ++counters_.forged;
    ++counters_.forgers;
    s.forger = true;
    // Its other requests will not be answered honestly either.
    for (auto r = outstanding_.begin(); r != outstanding_.end();) {
      auto next = std::next(r);
      if (r->second.source == source) GiveUp(r);
      r = next;
    }
    return {Answer::Kind::kForged, std::move(v.error)};
  }
  // Only a chunk that was missing is ever asked for, so it is kept (a held
  // one would be kAlreadyHeld, which no outstanding request can meet).
  s.silences = 0;
  s.answered = true;
  s.claims = true;  // a candidate that answers holds the tree
  if (late) {
    s.resting_until_ms = 0;
    ++counters_.late;
  }
  timed_out_from_.erase(chunk.index);
  ++counters_.kept;
  return {Answer::Kind::kKept, std::nullopt};
}

}  // namespace swarmproof
