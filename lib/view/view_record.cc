#include "view/view_record.h"

#include "view/arena.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

namespace swarmproof::view {

using nlohmann::json;

namespace {

int64_t Milli(double v) { return static_cast<int64_t>(std::llround(v * 1000.0)); }

// Anything a page shows, apart from the pose.
json Row(const RobotSample& s) {
  return {s.time_ms,      s.robot,       Milli(s.x),      Milli(s.y),        Milli(s.theta),
          s.index,        s.size,        s.state,         s.performed,       s.proofs_sent,
          s.accepted,     s.rejected,    s.suspensions,   s.messages_received, s.finished_ms,
          s.hash_bytes};
}

bool SameFacts(const RobotSample& a, const RobotSample& b) {
  return a.index == b.index && a.size == b.size && a.state == b.state && a.performed == b.performed &&
         a.proofs_sent == b.proofs_sent && a.accepted == b.accepted && a.rejected == b.rejected &&
         a.suspensions == b.suspensions && a.finished_ms == b.finished_ms && a.hash_bytes == b.hash_bytes;
}

double AngleBetween(double a, double b) {
  const double d = std::remainder(a - b, 2 * M_PI);
  return std::abs(d);
}

}  // namespace

// A record never carries the plaintext: no label, no planned wall.
Recorder::Recorder(ArenaInfo arena, RecordPolicy policy) : arena_(WithoutSecrets(std::move(arena))), policy_(policy) {}

void Recorder::Add(const RobotSample& s) {
  auto [it, fresh] = last_.try_emplace(s.robot);
  Last& l = it->second;
  for (const Exchange& e : NewExchanges(s, &l.exchanges_seen)) {
    exchanges_.push_back({e.at_ms, e.prover, e.verifier, e.index, e.accepted ? 1 : 0});
  }
  const RobotSample& k = l.kept;
  const bool keep = fresh || !SameFacts(s, k) || std::hypot(s.x - k.x, s.y - k.y) >= policy_.move_m ||
                    AngleBetween(s.theta, k.theta) >= policy_.turn_rad || s.time_ms >= k.time_ms + policy_.keep_every_ms ||
                    s.time_ms < k.time_ms;
  if (!keep) {
    l.pending = s;
    return;
  }
  l.kept = s;
  l.kept.exchanges.clear();
  l.pending.reset();
  robots_.push_back(Row(s));
}

void Recorder::Add(const WorldSample& w) {
  const bool keep = !last_world_ || w.stopped != last_world_->stopped ||
                    w.time_cap_reached != last_world_->time_cap_reached ||
                    w.time_ms >= last_world_->time_ms + policy_.world_every_ms || w.time_ms < last_world_->time_ms;
  if (!keep) return;
  last_world_ = w;
  world_.push_back({w.time_ms, w.tick, w.robots, w.stopped, w.time_cap_reached ? 1 : 0});
}

json Recorder::ToJson() const {
  // Each robot's latest status ends its rows, so a replay ends where the run did.
  json robots = robots_;
  for (const auto& [id, l] : last_) {
    if (l.pending) robots.push_back(Row(*l.pending));
  }
  return {{"format", kViewRecordFormat}, {"arena", view::ToJson(arena_)}, {"robots", robots},
          {"exchanges", exchanges_},     {"world", world_}};
}

namespace {

Result<uint64_t> Unsigned(const json& row, size_t k, const char* what) {
  if (k >= row.size() || !row[k].is_number_unsigned()) {
    return Error::Corruption(std::string("view record: ") + what + ": field " + std::to_string(k) +
                             " is not a non-negative integer");
  }
  return row[k].get<uint64_t>();
}

Result<int64_t> Signed(const json& row, size_t k, const char* what) {
  if (k >= row.size() || !row[k].is_number_integer()) {
    return Error::Corruption(std::string("view record: ") + what + ": field " + std::to_string(k) + " is not an integer");
  }
  return row[k].get<int64_t>();
}

// Reads a row of `width` fields, each checked by `read`.
template <typename Read>
Status Rows(const json& view, const char* key, size_t width, Read read) {
  if (!view.contains(key) || !view[key].is_array()) {
    return Error::Corruption(std::string("view record: \"") + key + "\" is missing or not a list");
  }
  for (const json& row : view[key]) {
    if (!row.is_array() || row.size() != width) {
      return Error::Corruption(std::string("view record: a row of \"") + key + "\" is not a list of " +
                               std::to_string(width));
    }
    if (Status s = read(row); !s.ok()) return s;
  }
  return OkStatus();
}

#define VIEW_TRY_ASSIGN(var, expr)      \
  auto var##_r = (expr);                \
  if (!var##_r.ok()) return var##_r.failure(); \
  const auto var = *var##_r

Result<ArenaInfo> ReadArena(const json& a) {
  if (!a.is_object()) return Error::Corruption("view record: \"arena\" is missing");
  ArenaInfo out;
  try {
    out.side_m = a.at("side_m").get<double>();
    out.cells = a.at("cells").get<int>();
    out.target_x = a.at("target").at(0).get<int>();
    out.target_y = a.at("target").at(1).get<int>();
    out.maze = a.at("maze").get<bool>();
    for (const json& t : a.at("tasks")) out.tasks.push_back({t.at("x").get<int>(), t.at("y").get<int>(), ""});
    for (const json& w : a.at("walls")) {
      out.walls.push_back({w.at("x").get<int>(), w.at("y").get<int>(), w.at("operation").get<uint64_t>()});
    }
  } catch (const json::exception& e) {
    return Error::Corruption(std::string("view record: arena: ") + e.what());
  }
  if (!(out.side_m > 0) || !std::isfinite(out.side_m) || out.cells < 1 || out.cells > 1000) {
    return Error::Corruption("view record: arena: side_m or cells out of range");
  }
  return out;
}

}  // namespace

Result<Timeline> ReadTimeline(const json& view) {
  if (!view.is_object()) return Error::Corruption("view record: \"view\" is missing: a run recorded before the view");
  if (!view.contains("format") || view["format"] != kViewRecordFormat) {
    return Error::Corruption(std::string("view record: format is not ") + kViewRecordFormat);
  }
  Timeline t;
  auto arena = ReadArena(view.contains("arena") ? view["arena"] : json());
  if (!arena.ok()) return arena.failure();
  t.arena = std::move(arena).value();
  Status s = Rows(view, "robots", 16, [&](const json& row) -> Status {
    RobotSample r;
    VIEW_TRY_ASSIGN(time, Unsigned(row, 0, "robots"));
    VIEW_TRY_ASSIGN(id, Unsigned(row, 1, "robots"));
    VIEW_TRY_ASSIGN(x, Signed(row, 2, "robots"));
    VIEW_TRY_ASSIGN(y, Signed(row, 3, "robots"));
    VIEW_TRY_ASSIGN(theta, Signed(row, 4, "robots"));
    r.time_ms = time;
    r.robot = static_cast<RobotNumber>(id);
    r.x = static_cast<double>(x) / 1000.0;
    r.y = static_cast<double>(y) / 1000.0;
    r.theta = static_cast<double>(theta) / 1000.0;
    uint64_t* fields[] = {&r.index,    &r.size,        &r.performed,         &r.proofs_sent, &r.accepted,
                          &r.rejected, &r.suspensions, &r.messages_received, &r.finished_ms};
    const size_t at[] = {5, 6, 8, 9, 10, 11, 12, 13, 14};
    for (size_t k = 0; k < 9; ++k) {
      VIEW_TRY_ASSIGN(v, Unsigned(row, at[k], "robots"));
      *fields[k] = v;
    }
    VIEW_TRY_ASSIGN(state, Unsigned(row, 7, "robots"));
    VIEW_TRY_ASSIGN(hash, Unsigned(row, 15, "robots"));
    if (id > UINT32_MAX || state > kStoppedState || hash > 64 || r.index > r.size) {
      return Error::Corruption("view record: a robot row is out of range");
    }
    r.state = static_cast<uint32_t>(state);
    r.hash_bytes = static_cast<uint32_t>(hash);
    t.events.push_back({r.time_ms, r});
    return OkStatus();
  });
  if (!s.ok()) return s.failure();
  s = Rows(view, "exchanges", 5, [&](const json& row) -> Status {
    VIEW_TRY_ASSIGN(at, Unsigned(row, 0, "exchanges"));
    VIEW_TRY_ASSIGN(prover, Unsigned(row, 1, "exchanges"));
    VIEW_TRY_ASSIGN(verifier, Unsigned(row, 2, "exchanges"));
    VIEW_TRY_ASSIGN(index, Unsigned(row, 3, "exchanges"));
    VIEW_TRY_ASSIGN(accepted, Unsigned(row, 4, "exchanges"));
    if (prover > UINT32_MAX || verifier > UINT32_MAX || accepted > 1) {
      return Error::Corruption("view record: an exchange row is out of range");
    }
    t.events.push_back({at, Exchange{static_cast<RobotNumber>(prover), static_cast<RobotNumber>(verifier), index, at,
                                     accepted == 1}});
    return OkStatus();
  });
  if (!s.ok()) return s.failure();
  s = Rows(view, "world", 5, [&](const json& row) -> Status {
    WorldSample w;
    VIEW_TRY_ASSIGN(time, Unsigned(row, 0, "world"));
    VIEW_TRY_ASSIGN(tick, Unsigned(row, 1, "world"));
    VIEW_TRY_ASSIGN(robots, Unsigned(row, 2, "world"));
    VIEW_TRY_ASSIGN(stopped, Unsigned(row, 3, "world"));
    VIEW_TRY_ASSIGN(cap, Unsigned(row, 4, "world"));
    if (robots > UINT32_MAX || stopped > UINT32_MAX || cap > 1) {
      return Error::Corruption("view record: a world row is out of range");
    }
    w = {tick, time, static_cast<uint32_t>(robots), static_cast<uint32_t>(stopped), cap == 1};
    t.events.push_back({time, w});
    return OkStatus();
  });
  if (!s.ok()) return s.failure();
  std::stable_sort(t.events.begin(), t.events.end(),
                   [](const TimelineEvent& a, const TimelineEvent& b) { return a.t_ms < b.t_ms; });
  return t;
}

size_t FoldTimeline(const Timeline& t, uint64_t until_ms, ViewModel* model, size_t from) {
  size_t next = from;
  for (; next < t.events.size(); ++next) {
    const TimelineEvent& e = t.events[next];
    if (e.t_ms > until_ms) break;
    if (const auto* r = std::get_if<RobotSample>(&e.what)) model->Apply(*r, /*take_exchanges=*/false);
    else if (const auto* x = std::get_if<Exchange>(&e.what)) model->AddExchange(*x);
    else model->Apply(std::get<WorldSample>(e.what));
  }
  return next;
}

}  // namespace swarmproof::view
