#include "sync/link_faults.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace swarmproof {
namespace {

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

Status CheckLinkFaultConfig(const LinkFaultConfig& c) {
  auto bad = [](const char* what, double v) { return !std::isfinite(v) || v < 0 ? what : nullptr; };
  for (const char* why : {bad("mean delay", c.mean_delay_ms), bad("delay bound", c.max_delay_ms),
                          bad("drop probability", c.drop_probability)}) {
    if (why != nullptr) return Error{std::string(why) + " must be a finite number, at least 0"};
  }
  if (c.drop_probability > 1) return Error{"drop probability " + Num(c.drop_probability) + " is above 1"};
  if (c.max_delay_ms < c.mean_delay_ms) {
    return Error{"delay bound " + Num(c.max_delay_ms) + " ms is below the mean delay " +
                 Num(c.mean_delay_ms) + " ms"};
  }
  // Far beyond any useful fault, and keeps every sum below 2^64.
  if (c.max_delay_ms > 3.6e6) return Error{"delay bound " + Num(c.max_delay_ms) + " ms is above one hour"};
  return OkStatus();
}

LinkFaults::LinkFaults(const LinkFaultConfig& config) : config_(config), rng_(config.seed) {}

uint64_t LinkFaults::DrawDelayMs() {
  if (config_.mean_delay_ms <= 0) return 0;
  // Inverse transform: 1 - U is in (0, 1], so the logarithm is finite.
  const double d = -config_.mean_delay_ms * std::log(1.0 - rng_.UniformDouble());
  return static_cast<uint64_t>(std::llround(std::min(d, config_.max_delay_ms)));
}

void LinkFaults::Submit(PeerMessage m, uint64_t now_ms) {
  now_ms = std::max(now_ms, last_now_ms_);
  last_now_ms_ = now_ms;
  ++counters_.submitted;
  if (config_.drop_probability > 0 && rng_.UniformDouble() < config_.drop_probability) {
    ++counters_.dropped;
    return;
  }
  // Waiting for the previous message keeps the order and stays within the
  // bound: that one is due by its own submission + max, which is no later
  // than now + max.
  const uint64_t due = std::max(now_ms + DrawDelayMs(), last_due_ms_);
  last_due_ms_ = due;
  queue_.push_back({now_ms, due, std::move(m)});
}

std::vector<PeerMessage> LinkFaults::TakeDue(uint64_t now_ms) {
  std::vector<PeerMessage> out;
  while (!queue_.empty() && queue_.front().due_ms <= now_ms) {
    Held& h = queue_.front();
    // A caller late in taking does not count against the link.
    const uint64_t waited = h.due_ms - h.submitted_ms;
    ++counters_.released;
    counters_.total_delay_ms += waited;
    counters_.max_delay_ms = std::max(counters_.max_delay_ms, waited);
    out.push_back(std::move(h.message));
    queue_.pop_front();
  }
  return out;
}

std::optional<uint64_t> LinkFaults::NextDueMs() const {
  if (queue_.empty()) return std::nullopt;
  return queue_.front().due_ms;
}

}  // namespace swarmproof
