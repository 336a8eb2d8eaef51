#include "sim-bridge/record.h"

namespace swarmproof::bridge {

using nlohmann::ordered_json;

ordered_json BuildRecord(const RecordFacts& f) {
  const BridgeOptions& o = *f.options;
  const world::World& w = f.driver->world();
  const world::WorldConfig& c = w.config();

  ordered_json r;
  r["format"] = kRecordFormat;
  r["mode"] = ModeName(o.mode);
  r["sequential"] = o.mode == Mode::kLockstep && o.sequential;
  r["speed"] = o.mode == Mode::kLockstep ? ordered_json(nullptr) : ordered_json(o.speed);
  ordered_json config;
  config["robots"] = w.robot_count();
  config["mission_kind"] = o.mission_kind;
  config["domain"] = o.domain;
  config["tick_ms"] = c.tick_ms;
  config["time_cap_ms"] = o.time_cap_ms;
  config["arena_side_m"] = c.arena.side_m;
  config["cells_per_side"] = c.arena.cells_per_side;
  config["target"] = {c.arena.target.x, c.arena.target.y};
  config["robot_diameter_m"] = c.robot_diameter_m;
  config["max_speed_mps"] = c.max_speed_mps;
  config["wheel_base_m"] = c.wheel_base_m;
  config["obstacle_range_m"] = c.obstacle_range_m;
  config["vision_range_m"] = c.vision_range_m;
  config["place_outside_target"] = c.place_outside_target;
  config["stop_tolerance_m"] = kStopToleranceM;
  config["answer_timeout_ms"] = o.answer_timeout_ms;
  config["wait_robots_ms"] = o.wait_robots_ms;
  config["record_every"] = o.record_every;
  config["max_ticks"] = o.max_ticks ? ordered_json(*o.max_ticks) : ordered_json(nullptr);
  if (o.mode == Mode::kTracker) {
    config["tracker_listen"] = o.tracker_listen.ToString();
    config["command_to"] = o.command_to.ToString();
  }
  r["config"] = std::move(config);
  r["seed"] = o.world.seed;
  r["ticks"] = w.tick();
  r["time_ms"] = w.time_ms();
  r["time_cap_reached"] = w.time_ms() >= o.time_cap_ms;
  r["stopped_by"] = f.stopped_by;
  r["wall_s"] = f.wall_s;
  r["robots_matched_s"] = f.robots_matched_s;
  r["world_wall_s"] = f.world_wall_s;
  r["resumed_at_ticks"] = f.resumed_at_ticks;

  ordered_json tasks = ordered_json::array();
  for (const world::Task& t : w.tasks()) {
    tasks.push_back({{"colour", t.colour},
                     {"cell", {t.cell.x, t.cell.y}},
                     {"delivered_tick", t.delivered_tick ? ordered_json(*t.delivered_tick) : ordered_json(nullptr)}});
  }
  r["tasks"] = std::move(tasks);
  auto events = [&](const std::vector<world::TaskEvent>& list) {
    ordered_json out = ordered_json::array();
    for (const world::TaskEvent& e : list) {
      out.push_back(
          {{"tick", e.tick}, {"time_ms", e.tick * c.tick_ms}, {"robot", e.robot + 1}, {"colour", e.colour}});
    }
    return out;
  };
  r["takes"] = events(w.takes());
  r["deliveries"] = events(w.deliveries());
  ordered_json stops = ordered_json::array();
  for (const StopEvent& s : f.driver->stops()) {
    stops.push_back({{"tick", s.tick}, {"robot", s.robot}, {"x", s.x}, {"y", s.y}});
  }
  r["stops"] = std::move(stops);

  ordered_json robots = ordered_json::array();
  for (size_t i = 0; i < f.robots.size(); ++i) {
    const RobotCounters& k = f.robots[i];
    const auto carrying = w.carried(i);
    robots.push_back({{"robot", i + 1},
                      {"answers", k.answers},
                      {"stale", k.stale},
                      {"ahead", k.ahead},
                      {"refused", k.refused},
                      {"timeouts", k.timeouts},
                      {"comebacks", k.comebacks},
                      {"action_failures", k.action_failures},
                      {"carrying", carrying ? ordered_json(*carrying) : ordered_json(nullptr)},
                      {"stopped", w.stopped(i)}});
  }
  r["robots"] = std::move(robots);
  r["tracker_lines_ok"] = f.tracker.lines_ok;
  r["tracker_lines_bad"] = f.tracker.lines_bad;
  r["tracker_lines_stale"] = f.tracker.lines_stale;
  r["tracker_datagrams"] = f.tracker.datagrams;
  r["commands_forwarded"] = f.tracker.commands_forwarded;
  if (o.radio_range_m > 0) {
    r["radio"] = {{"range_m", o.radio_range_m},
                  {"taken", f.radio.taken},
                  {"refused", f.radio.refused},
                  {"delivered", f.radio.delivered},
                  {"overflowed", f.radio.overflowed}};
  } else {
    r["radio"] = nullptr;
  }

  ordered_json trajectories = ordered_json::array();
  const auto& all = f.driver->trajectories();
  for (size_t i = 0; i < all.size(); ++i) {
    ordered_json points = ordered_json::array();
    for (const TrajectoryPoint& p : all[i]) points.push_back({p.t_ms, p.x, p.y});
    trajectories.push_back({{"robot", i + 1}, {"points", std::move(points)}});
  }
  r["trajectories"] = std::move(trajectories);
  return r;
}

}  // namespace swarmproof::bridge
