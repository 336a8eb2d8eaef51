#include "sim-bridge/radio_relay.h"

#include <spdlog/spdlog.h>

#include <string>

#include "world/radio.h"

namespace swarmproof::bridge {

void RadioRelay::Take(const swarmproof_wire_MotionCommand& sample, RobotId id, size_t index, uint64_t serial,
                      double x, double y, const dds::Receiver& me, uint64_t now_ms) {
  if (sample.beacon._length + sample.queries._length + sample.replies._length == 0) return;
  dds::RadioBatch r = dds::RadioOf(sample);
  counters_.refused += r.garbled;
  std::string why = r.last_garbled;
  for (dds::SealedBeacon& b : r.beacons) {
    auto o = dds::Open(b, *keyring_, me);
    if (!o.ok() || o->sender.id != id || o->sender.role != Role::kRobot) {
      ++counters_.refused;
      why = o.ok() ? "a beacon signed by robot " + std::to_string(o->sender.id) : o.error();
      continue;
    }
    ++counters_.taken;
    next_.beacons.push_back({index, x, y, std::move(b)});
  }
  auto keep = [&](auto& list, auto& out, const char* what) {
    for (auto& m : list) {
      if (m.message.from != id || m.seal.signer != serial) {
        ++counters_.refused;
        why = std::string(what) + " from robot " + std::to_string(m.message.from) + ", sealed by serial " +
              std::to_string(m.seal.signer);
        continue;
      }
      ++counters_.taken;
      out.push_back({index, x, y, std::move(m)});
    }
  };
  keep(r.queries, next_.queries, "a query");
  keep(r.replies, next_.replies, "a reply");
  if (!why.empty() && log_.Allow(now_ms)) spdlog::warn("robot {}'s command carried a message not relayed: {}", id, why);
}

void RadioRelay::NextRound() {
  std::swap(now_, next_);
  next_.beacons.clear();
  next_.queries.clear();
  next_.replies.clear();
}

void RadioRelay::Gather(size_t index, RobotId id, double x, double y, dds::Radio* heard) {
  heard->clear();
  if (!on()) return;
  auto gather = [&](const auto& round, auto& out, size_t bound, auto addressed) {
    for (const auto& m : round) {
      if (m.sender == index || !addressed(m.message.message) || world::OutOfRange(m.x - x, m.y - y, range_m_)) {
        continue;
      }
      if (out.size() == bound) {
        ++counters_.overflowed;
        continue;
      }
      out.push_back(m.message);
    }
  };
  auto anyone = [](const auto&) { return true; };
  gather(now_.beacons, heard->beacons, dds::kMaxHeardBeacons, anyone);
  gather(now_.queries, heard->queries, dds::kMaxHeardQueries, [&](const ProofQuery& q) { return q.to == id; });
  gather(now_.replies, heard->replies, dds::kMaxHeardReplies, anyone);
  counters_.delivered += heard->size();
}

}  // namespace swarmproof::bridge
