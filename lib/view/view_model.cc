#include "view/view_model.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <utility>

#include "metrics/communication.h"
#include "metrics/equitability.h"

namespace swarmproof::view {

using nlohmann::json;

std::vector<Exchange> NewExchanges(const RobotSample& s, uint64_t* seen_total) {
  if (s.exchanges_total < *seen_total) *seen_total = 0;  // a restarted robot counts again
  std::vector<Exchange> out;
  const uint64_t listed = s.exchanges.size();
  if (listed > s.exchanges_total) return out;  // the codec refuses this; never trusted here either
  const uint64_t first_number = s.exchanges_total - listed + 1;
  for (uint64_t k = 0; k < listed; ++k) {
    if (first_number + k <= *seen_total) continue;
    const StatusExchange& e = s.exchanges[k];
    out.push_back({e.prover, s.robot, e.index, e.at_ms, e.accepted});
  }
  *seen_total = s.exchanges_total;
  return out;
}

json ToJson(const ArenaInfo& a) {
  json tasks = json::array();
  for (const auto& t : a.tasks) tasks.push_back({{"x", t.x}, {"y", t.y}, {"label", t.label}});
  json walls = json::array();
  for (const auto& w : a.walls) walls.push_back({{"x", w.x}, {"y", w.y}, {"operation", w.operation}});
  return {{"side_m", a.side_m}, {"cells", a.cells},  {"target", {a.target_x, a.target_y}},
          {"maze", a.maze},     {"tasks", tasks},     {"walls", walls},
          {"labels", a.labels}};
}

std::string_view StateName(uint32_t state) {
  switch (state) {
    case 1: return "wander";
    case 2: return "go to task";
    case 3: return "carry";
    case 4: return "releasing";
    case 5: return "go to centre";
    case 6: return "stopped";
    default: return "none";
  }
}

ViewModel::ViewModel(ArenaInfo arena, ViewConfig config) : arena_(std::move(arena)), config_(config) {}

void ViewModel::Advance(uint64_t t_ms) {
  now_ms_ = std::max(now_ms_, t_ms);
  while (!exchanges_.empty() && exchanges_.front().at_ms + config_.exchange_lifetime_ms < now_ms_) {
    exchanges_.pop_front();
  }
}

void ViewModel::Apply(const RobotSample& s, bool take_exchanges) {
  Robot& r = robots_[s.robot];
  if (take_exchanges) {
    for (const Exchange& e : NewExchanges(s, &r.exchanges_seen)) AddExchange(e);
  }
  r.last = s;
  r.last.exchanges.clear();  // kept as lines, not per robot
  // Before its first Perception a robot has no time and no place of its own
  // (it reports where it was started, 0 before the bridge says): no trail.
  const bool placed = s.time_ms > 0;
  const bool moved =
      placed && (r.trail.empty() || std::hypot(s.x - r.trail.back().x, s.y - r.trail.back().y) >= config_.trail_step_m);
  if (moved) {
    r.trail.push_back({next_seq_++, s.time_ms, s.x, s.y});
    while (r.trail.size() > config_.trail_points) r.trail.pop_front();
  }
  Advance(s.time_ms);
  uint64_t total = 0;
  for (const auto& [id, robot] : robots_) total += robot.last.messages_received;
  message_totals_.emplace_back(now_ms_, total);
  while (message_totals_.size() > 2 && message_totals_.front().first + config_.rate_window_ms < now_ms_) {
    message_totals_.pop_front();
  }
}

void ViewModel::Apply(const WorldSample& w) {
  if (w.time_ms >= world_.time_ms) world_ = w;
  Advance(w.time_ms);
}

void ViewModel::AddExchange(const Exchange& e) {
  // Kept in time order: a robot's status may arrive after a later one's.
  auto at = std::upper_bound(exchanges_.begin(), exchanges_.end(), e.at_ms,
                             [](uint64_t t, const Exchange& x) { return t < x.at_ms; });
  exchanges_.insert(at, e);
  Advance(e.at_ms);
}

ViewModel::Counters ViewModel::counters() const {
  Counters c;
  c.time_ms = now_ms_;
  c.tick = world_.tick;
  c.time_cap_reached = world_.time_cap_reached;
  std::vector<uint64_t> performed;
  uint64_t n = 0, hash_bytes = 0;
  for (const auto& [id, r] : robots_) {
    const RobotSample& s = r.last;
    if (s.finished_ms > 0 && (!c.finished_ms || s.finished_ms < *c.finished_ms)) c.finished_ms = s.finished_ms;
    c.proofs_accepted += s.accepted;
    c.proofs_rejected += s.rejected;
    c.robots_complete += s.size > 0 && s.index == s.size ? 1 : 0;
    performed.push_back(s.performed);
    n = std::max(n, s.size);
    hash_bytes = std::max<uint64_t>(hash_bytes, s.hash_bytes);
  }
  if (n > 0) c.ac_bytes = c.proofs_accepted * PaperProofBytes(n, hash_bytes);
  const double ie = ShannonEquitability(performed);
  if (!std::isnan(ie)) c.ie = ie;
  if (message_totals_.size() >= 2) {
    const auto& [t0, m0] = message_totals_.front();
    const auto& [t1, m1] = message_totals_.back();
    if (t1 > t0 && m1 >= m0) c.messages_per_s = static_cast<double>(m1 - m0) * 1000.0 / static_cast<double>(t1 - t0);
  }
  return c;
}

namespace {

double Rounded(double v, double unit) { return std::round(v / unit) * unit; }
// Positions go out in millimetres and headings in milliradians, as integers:
// shorter than decimals, and what a page draws needs no more.
int64_t Milli(double v) { return static_cast<int64_t>(std::llround(v * 1000.0)); }

json RobotJson(const RobotSample& s) {
  return {{"id", s.robot},
          {"x_mm", Milli(s.x)},
          {"y_mm", Milli(s.y)},
          {"theta_mrad", Milli(s.theta)},
          {"i", s.index},
          {"n", s.size},
          {"state", StateName(s.state)},
          {"performed", s.performed},
          {"learned", s.accepted},
          {"sent", s.proofs_sent},
          {"accepted", s.accepted},
          {"rejected", s.rejected},
          {"suspensions", s.suspensions},
          {"t", s.time_ms}};
}

json CountersJson(const ViewModel::Counters& c) {
  return {{"t", c.time_ms},
          {"tick", c.tick},
          {"F_t_ms", c.finished_ms ? json(*c.finished_ms) : json(nullptr)},
          {"AC_bytes", c.ac_bytes},
          {"I_e", c.ie ? json(Rounded(*c.ie, 1e-4)) : json(nullptr)},
          {"messages_per_s", std::llround(c.messages_per_s)},
          {"proofs_accepted", c.proofs_accepted},
          {"proofs_rejected", c.proofs_rejected},
          {"robots_complete", c.robots_complete},
          {"time_cap_reached", c.time_cap_reached}};
}

}  // namespace

json ViewModel::State() const {
  json robots = json::array();
  json walls = json::array();
  for (const auto& [id, r] : robots_) {
    robots.push_back(RobotJson(r.last));
    // A maze robot stops for good at the wall it builds: the wall is where it stands.
    if (arena_.maze && r.last.state == kStoppedState) {
      const double cell = arena_.side_m / arena_.cells;
      const int cx = std::clamp(static_cast<int>(std::floor(r.last.x / cell)), 0, arena_.cells - 1);
      const int cy = std::clamp(static_cast<int>(std::floor(r.last.y / cell)), 0, arena_.cells - 1);
      walls.push_back({cx, cy, id});
    }
  }
  json lines = json::array();
  for (const Exchange& e : exchanges_) {
    lines.push_back({{"from", e.prover}, {"to", e.verifier}, {"index", e.index}, {"at", e.at_ms}, {"accepted", e.accepted}});
  }
  return {{"t", now_ms_}, {"robots", robots}, {"built", walls}, {"exchanges", lines}, {"counters", CountersJson(counters())}};
}

json ViewModel::Snapshot() const {
  json s = State();
  s["kind"] = "snapshot";
  s["arena"] = ToJson(arena_);
  s["lifetime_ms"] = config_.exchange_lifetime_ms;
  json trails = json::array();
  for (const auto& [id, r] : robots_) {
    for (const auto& p : r.trail) trails.push_back({id, p.t_ms, Milli(p.x), Milli(p.y)});
  }
  s["trail"] = trails;
  return s;
}

json ViewModel::Frame(uint64_t* cursor) const {
  json s = State();
  s["kind"] = "frame";
  json trails = json::array();
  uint64_t last = *cursor;
  for (const auto& [id, r] : robots_) {
    auto first = r.trail.end();
    while (first != r.trail.begin() && std::prev(first)->seq > *cursor) --first;
    for (auto it = first; it != r.trail.end(); ++it) {
      trails.push_back({id, it->t_ms, Milli(it->x), Milli(it->y)});
      last = std::max(last, it->seq);
    }
  }
  *cursor = last;
  s["trail"] = trails;
  return s;
}

json ViewModel::Summary() const {
  json robots = json::array();
  for (const auto& [id, r] : robots_) {
    const RobotSample& s = r.last;
    robots.push_back({{"id", id}, {"i", s.index}, {"n", s.size}, {"state", StateName(s.state)},
                      {"performed", s.performed}, {"accepted", s.accepted}, {"rejected", s.rejected},
                      {"sent", s.proofs_sent}, {"suspensions", s.suspensions}});
  }
  const Counters c = counters();
  return {{"robots", robots},
          {"F_t_ms", c.finished_ms ? json(*c.finished_ms) : json(nullptr)},
          {"AC_bytes", c.ac_bytes},
          {"proofs_accepted", c.proofs_accepted},
          {"robots_complete", c.robots_complete}};
}

}  // namespace swarmproof::view
