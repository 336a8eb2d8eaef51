#include "sim/message_bus.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <variant>

#include "world/radio.h"

namespace swarmproof {

MessageBus::MessageBus(const Config& config)
    : config_(config),
      range_is_finite_(config.range_m >= 0 && std::isfinite(config.range_m)),
      rng_(config.seed ^ 0x6275735f726e67ULL),
      inbox_(config.robots) {
  if (range_is_finite_) grid_.Reset(config.arena_side_m, std::max(config.range_m, 0.05), config.robots);
}

void MessageBus::Deliver(const world::World& w) {
  for (auto& box : inbox_) box.clear();
  if (range_is_finite_ && !in_flight_.empty()) {
    for (size_t r = 0; r < config_.robots; ++r) grid_.Move(r, w.pose(r).x, w.pose(r).y);
  }
  // What is due, in the order it was sent; the rest stays in flight.
  delivering_.clear();
  if (std::all_of(in_flight_.begin(), in_flight_.end(),
                  [&](const InFlight& f) { return f.deliver_tick <= w.tick(); })) {
    delivering_.swap(in_flight_);
  } else {
    size_t keep = 0;
    for (InFlight& f : in_flight_) {
      if (f.deliver_tick > w.tick()) {
        // Never onto itself: a moved-onto-itself std::vector comes out
        // empty, and a reply would lose its path.
        if (&in_flight_[keep] != &f) in_flight_[keep] = std::move(f);
        ++keep;
      } else {
        delivering_.push_back(std::move(f));
      }
    }
    in_flight_.resize(keep);
  }
  for (const InFlight& f : delivering_) {
    // Only robots the grid puts near the sender's position, in index order:
    // the same robots, and the same draws of the bus's stream, as a loop
    // over every robot.
    if (range_is_finite_) {
      grid_.Near(f.from.x, f.from.y, config_.range_m, &near_);
    } else {
      near_.resize(config_.robots);
      std::iota(near_.begin(), near_.end(), 0u);
    }
    for (const uint32_t r : near_) {
      if (r == f.sender) continue;
      const world::Pose p = w.pose(r);
      if (world::OutOfRange(p.x - f.from.x, p.y - f.from.y, config_.range_m)) continue;
      const bool lossy = world::Lossy(std::holds_alternative<Beacon>(f.message), config_.drop_beacons_only);
      ++counters_.deliveries_in_range;
      counters_.lossy_deliveries += lossy ? 1 : 0;
      if (lossy && config_.drop_probability > 0 && rng_.UniformDouble() < config_.drop_probability) {
        ++counters_.messages_dropped;
        continue;
      }
      inbox_[r].push_back(&f.message);
    }
  }
}

void MessageBus::Send(PeerMessage m, const Position& from, size_t sender, uint64_t tick) {
  uint64_t due = tick + 1;
  while (config_.delay_probability > 0 && rng_.UniformDouble() < config_.delay_probability) ++due;
  in_flight_.push_back({std::move(m), from, sender, due});
}

}  // namespace swarmproof
