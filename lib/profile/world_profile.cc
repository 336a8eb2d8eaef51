#include "profile/world_profile.h"

#include <array>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "mission/strict_json.h"

namespace swarmproof {
namespace {

using nlohmann::json;

// Reads the fields of one object. The first problem sticks, later reads
// return a harmless 0, and the caller checks error() once at the end; every
// read records its key, so that unknown fields can be named.
class Section {
 public:
  Section(const json* obj, std::string path, std::string* error) : obj_(obj), path_(std::move(path)), error_(error) {}

  // A nested object, required.
  Section Child(const std::string& key) {
    const json* v = Find(key);
    if (v != nullptr && !v->is_object()) Fail(key, "must be an object");
    return Section(v != nullptr && v->is_object() ? v : nullptr, Path(key), error_);
  }

  // A number in [lo, hi]; positive when `positive`.
  double Number(const std::string& key, double lo, double hi, bool positive = false) {
    const json* v = Find(key);
    if (v == nullptr) return 0;
    const double x = v->is_number() ? v->get<double>() : std::numeric_limits<double>::quiet_NaN();
    const bool ok = std::isfinite(x) && x >= lo && x <= hi && (!positive || x > 0);
    if (!ok) {
      Fail(key, std::string("must be a ") + (positive ? "positive " : "") + "number" + Bounds(lo, hi));
      return 0;
    }
    return x;
  }

  // A whole number in [lo, hi].
  uint64_t Whole(const std::string& key, uint64_t lo, uint64_t hi) {
    const json* v = Find(key);
    if (v == nullptr) return 0;
    if (!v->is_number_unsigned() || v->get<uint64_t>() < lo || v->get<uint64_t>() > hi) {
      Fail(key, "must be a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
      return 0;
    }
    return v->get<uint64_t>();
  }

  bool Bool(const std::string& key) {
    const json* v = Find(key);
    if (v == nullptr) return false;
    if (!v->is_boolean()) Fail(key, "must be true or false");
    return v->is_boolean() && v->get<bool>();
  }

  // One of `choices`; returns its index.
  size_t Choice(const std::string& key, std::initializer_list<const char*> choices) {
    const json* v = Find(key);
    if (v == nullptr) return 0;
    std::string list;
    size_t i = 0;
    for (const char* c : choices) {
      if (v->is_string() && v->get<std::string>() == c) return i;
      list += (i++ ? ", " : "") + std::string("\"") + c + "\"";
    }
    Fail(key, "must be one of " + list);
    return 0;
  }

  // [x, y], two numbers in [lo, hi].
  std::array<double, 2> Pair(const std::string& key, double lo, double hi) {
    const json* v = Find(key);
    if (v == nullptr) return {0, 0};
    if (!v->is_array() || v->size() != 2 || !(*v)[0].is_number() || !(*v)[1].is_number()) {
      Fail(key, "must be a pair of numbers [x, y]");
      return {0, 0};
    }
    const std::array<double, 2> p{(*v)[0].get<double>(), (*v)[1].get<double>()};
    for (double x : p) {
      if (!std::isfinite(x) || x < lo || x > hi) {
        Fail(key, "must be a pair of numbers" + Bounds(lo, hi));
        return {0, 0};
      }
    }
    return p;
  }

  // After every read: refuses the fields not read (a "comment" string is
  // always allowed).
  void NoOthers() {
    if (obj_ == nullptr || !error_->empty()) return;
    for (const auto& [key, value] : obj_->items()) {
      if (key == "comment") {
        if (!value.is_string()) Fail(key, "must be a string");
        continue;
      }
      bool known = false;
      for (const std::string& k : read_) known = known || k == key;
      if (!known) {
        *error_ = "unknown field \"" + Path(key) + "\"";
        return;
      }
    }
  }

 private:
  std::string Path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  void Fail(const std::string& key, const std::string& what) {
    if (error_->empty()) *error_ = "field \"" + Path(key) + "\": " + what;
  }
  static std::string Bounds(double lo, double hi) {
    if (hi == std::numeric_limits<double>::max()) return lo == 0 ? " (>= 0)" : "";
    return " in [" + Num(lo) + ", " + Num(hi) + "]";
  }
  static std::string Num(double x) {
    std::string s = std::to_string(x);
    while (s.size() > 1 && s.back() == '0') s.pop_back();
    if (!s.empty() && s.back() == '.') s.pop_back();
    return s;
  }
  const json* Find(const std::string& key) {
    read_.push_back(key);
    if (obj_ == nullptr || !error_->empty()) return nullptr;
    const auto it = obj_->find(key);
    if (it == obj_->end()) {
      *error_ = "field \"" + Path(key) + "\" is missing (a profile gives every setting)";
      return nullptr;
    }
    return &*it;
  }

  const json* obj_;
  std::string path_;
  std::string* error_;
  std::vector<std::string> read_;
};

constexpr double kBig = std::numeric_limits<double>::max();
constexpr uint64_t kHourMs = 3'600'000;

void ReadArena(Section s, world::WorldConfig* w) {
  w->arena.side_m = s.Number("side_m", 0, 1000, true);
  w->arena.cells_per_side = static_cast<int>(s.Whole("cells_per_side", 1, 256));
  const auto target = s.Pair("target_cell", 0, 255);
  w->arena.target = {static_cast<int>(target[0]), static_cast<int>(target[1])};
  s.NoOthers();
}

void ReadStart(Section s, world::WorldConfig* w) {
  const bool circle = s.Choice("placement", {"uniform", "circle"}) == 1;
  if (circle) {
    w->start_circle_radius_m = s.Number("circle_radius_m", 0, 1000, true);
    const auto c = s.Pair("circle_centre_m", 0, 1000);
    w->start_circle_x_m = c[0];
    w->start_circle_y_m = c[1];
  }
  w->place_outside_target = s.Bool("outside_target");
  s.NoOthers();
}

void ReadRobot(Section s, world::WorldConfig* w) {
  w->robot_diameter_m = s.Number("diameter_m", 0, 10, true);
  w->max_speed_mps = s.Number("max_speed_mps", 0, 100, true);
  w->wheel_base_m = s.Number("wheel_base_m", 0, 10, true);
  s.NoOthers();
}

void ReadSensing(Section s, world::WorldConfig* w) {
  w->obstacle_range_m = s.Number("obstacle_range_m", 0, kBig);
  w->vision_range_m = s.Number("vision_range_m", 0, kBig);
  s.NoOthers();
}

void ReadCommunication(Section s, WorldProfile* p) {
  p->sync.comm_range_m = s.Number("range_m", 0, kBig);
  p->loss = s.Number("loss", 0, 1);
  p->loss_beacons_only = s.Choice("loss_applies_to", {"every message", "beacons"}) == 1;
  p->sync.beacon_period_ms = s.Whole("beacon_period_ms", 1, kHourMs);
  p->sync.query_timeout_ms = s.Whole("query_timeout_ms", 1, kHourMs);
  s.NoOthers();
}

void ReadWander(Section s, ControllerConfig* c) {
  const bool twist = s.Choice("model", {"run-and-turn", "random-twist"}) == 1;
  c->wander = twist ? WanderModel::kRandomTwist : WanderModel::kRunAndTurn;
  if (twist) {
    c->twist_forward_uniform = s.Bool("forward_uniform");
    c->twist_omega_radps = s.Number("omega_radps", 0, 1000);
  } else {
    c->run_min_ms = s.Whole("run_min_ms", 0, kHourMs);
    c->run_max_ms = s.Whole("run_max_ms", 0, kHourMs);
  }
  s.NoOthers();
}

void ReadAvoid(Section s, ControllerConfig* c) {
  c->avoid = s.Choice("model", {"turn-away", "back-off"}) == 1 ? AvoidModel::kBackOff : AvoidModel::kTurnAway;
  if (c->avoid == AvoidModel::kTurnAway) {
    c->stuck_ms = s.Whole("stuck_ms", 0, kHourMs);
    c->escape_ms = s.Whole("escape_ms", 0, kHourMs);
    s.NoOthers();
    return;
  }
  c->back_off_min_ms = s.Whole("min_ms", 0, kHourMs);
  c->back_off_max_ms = s.Whole("max_ms", 0, kHourMs);
  c->back_off_cone_rad = s.Number("cone_rad", 0, 3.2);
  s.NoOthers();
}

void ReadController(Section s, ControllerConfig* c) {
  c->cruise_mps = s.Number("cruise_mps", 0, 100, true);
  c->approach_mps = s.Number("approach_mps", 0, 100, true);
  c->turn_radps = s.Number("turn_radps", 0, 1000, true);
  c->heading_gain = s.Number("heading_gain", 0, 1000, true);
  c->arrive_m = s.Number("arrive_m", 0, 10, true);
  c->avoid_cone_rad = s.Number("avoid_cone_rad", 0, 3.2);
  ReadWander(s.Child("wander"), c);
  ReadAvoid(s.Child("avoid"), c);
  s.NoOthers();
}

void ReadTime(Section s, world::WorldConfig* w) {
  w->tick_ms = static_cast<uint32_t>(s.Whole("tick_ms", 1, 60'000));
  w->time_cap_s = s.Whole("time_cap_s", 1, 10'000'000);
  s.NoOthers();
}

}  // namespace

WorldProfile DefaultWorldProfile() {
  WorldProfile p;
  p.name = "paper-text";
  return p;
}

Result<WorldProfile> ParseWorldProfile(std::string_view json_text) {
  auto doc = ParseStrictJson(json_text);
  if (!doc.ok()) return Error::InvalidArgument(doc.error());
  if (!doc->is_object()) return Error::InvalidArgument("a profile must be a JSON object");
  WorldProfile p;
  std::string error;
  Section top(&*doc, "", &error);
  {
    const auto it = doc->find("profile");
    if (it == doc->end() || !it->is_string() || it->get<std::string>().empty()) {
      return Error::InvalidArgument("field \"profile\": must be the profile's name, a non-empty string");
    }
    p.name = it->get<std::string>();
    (void)top.Choice("profile", {p.name.c_str()});  // marks it read
  }
  ReadArena(top.Child("arena"), &p.world);
  ReadStart(top.Child("start"), &p.world);
  ReadRobot(top.Child("robot"), &p.world);
  ReadSensing(top.Child("sensing"), &p.world);
  ReadCommunication(top.Child("communication"), &p);
  ReadController(top.Child("controller"), &p.control);
  ReadTime(top.Child("time"), &p.world);
  top.NoOthers();
  if (!error.empty()) return Error::InvalidArgument(error);
  if (auto s = world::ValidateWorldConfig(p.world); !s.ok()) return Error::InvalidArgument("world: " + s.error());
  if (auto s = ValidateControllerConfig(p.control); !s.ok()) return Error::InvalidArgument("controller: " + s.error());
  return p;
}

bool SameSettings(const WorldProfile& a, const WorldProfile& b) {
  const world::WorldConfig& x = a.world;
  const world::WorldConfig& y = b.world;
  const bool world_same =
      x.arena.side_m == y.arena.side_m && x.arena.cells_per_side == y.arena.cells_per_side &&
      x.arena.target == y.arena.target && x.robot_diameter_m == y.robot_diameter_m &&
      x.max_speed_mps == y.max_speed_mps && x.wheel_base_m == y.wheel_base_m && x.tick_ms == y.tick_ms &&
      x.time_cap_s == y.time_cap_s && x.obstacle_range_m == y.obstacle_range_m &&
      x.max_sensed_obstacles == y.max_sensed_obstacles && x.vision_range_m == y.vision_range_m &&
      x.max_visible_tasks == y.max_visible_tasks && x.collision_iterations == y.collision_iterations &&
      x.collision_slop_m == y.collision_slop_m && x.place_outside_target == y.place_outside_target &&
      x.placement_attempts == y.placement_attempts && x.start_circle_radius_m == y.start_circle_radius_m &&
      (x.start_circle_radius_m == 0 ||
       (x.start_circle_x_m == y.start_circle_x_m && x.start_circle_y_m == y.start_circle_y_m));
  const SyncConfig& s = a.sync;
  const SyncConfig& t = b.sync;
  const bool sync_same = s.comm_range_m == t.comm_range_m && s.beacon_period_ms == t.beacon_period_ms &&
                         s.query_timeout_ms == t.query_timeout_ms && s.max_proofs_per_query == t.max_proofs_per_query &&
                         s.queries_per_second_per_peer == t.queries_per_second_per_peer &&
                         s.queries_per_second_total == t.queries_per_second_total && s.suspend_ms == t.suspend_ms &&
                         s.max_out_of_order == t.max_out_of_order && s.max_peers == t.max_peers;
  const ControllerConfig& c = a.control;
  const ControllerConfig& d = b.control;
  const bool control_same =
      c.cruise_mps == d.cruise_mps && c.approach_mps == d.approach_mps && c.turn_radps == d.turn_radps &&
      c.run_min_ms == d.run_min_ms && c.run_max_ms == d.run_max_ms && c.avoid_cone_rad == d.avoid_cone_rad &&
      c.stuck_ms == d.stuck_ms && c.escape_ms == d.escape_ms && c.arrive_m == d.arrive_m &&
      c.heading_gain == d.heading_gain && c.cell_reading == d.cell_reading && c.wander == d.wander &&
      c.twist_forward_uniform == d.twist_forward_uniform && c.twist_omega_radps == d.twist_omega_radps &&
      c.avoid == d.avoid && c.back_off_min_ms == d.back_off_min_ms && c.back_off_max_ms == d.back_off_max_ms &&
      c.back_off_cone_rad == d.back_off_cone_rad;
  return world_same && sync_same && control_same && a.loss == b.loss && a.loss_beacons_only == b.loss_beacons_only;
}

}  // namespace swarmproof
