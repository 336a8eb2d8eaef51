#include "sim-bridge/world_driver.h"

#include <algorithm>
#include <charconv>
#include <utility>

#include "world/world_snapshot.h"

namespace swarmproof::bridge {
namespace {

// The wire's colour bound (string<32> in idl/swarmproof.idl).
constexpr size_t kMaxColourBytes = sizeof(swarmproof_wire_SensedTask::colour) - 1;
static_assert(kMaxColourBytes == dds::kMaxColourLength);

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> Split(std::string_view s, char sep) {
  std::vector<std::string_view> parts;
  while (true) {
    const size_t at = s.find(sep);
    parts.push_back(s.substr(0, at));
    if (at == std::string_view::npos) return parts;
    s.remove_prefix(at + 1);
  }
}

Result<std::string> CheckColour(std::string_view raw) {
  const std::string_view c = Trim(raw);
  if (c.empty()) return Error{"empty colour name"};
  if (c.size() > kMaxColourBytes) {
    return Error{"colour \"" + std::string(c) + "\" is longer than " + std::to_string(kMaxColourBytes) + " bytes"};
  }
  for (const char ch : c) {
    if (ch == ',' || ch == ';' || ch == '@' || static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) {
      return Error{"colour \"" + std::string(c) + "\" has a separator or control character"};
    }
  }
  if (!dds::IsValidUtf8(c)) return Error{"colour name is not valid UTF-8"};
  return std::string(c);
}

Result<int> CellCoordinate(std::string_view raw) {
  const std::string_view s = Trim(raw);
  int v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size()) {
    return Error{"\"" + std::string(raw) + "\" is not an integer cell coordinate"};
  }
  return v;
}

}  // namespace

Result<std::vector<std::string>> ParseColours(std::string_view text) {
  std::vector<std::string> colours;
  if (Trim(text).empty()) return colours;
  for (std::string_view part : Split(text, ',')) {
    Result<std::string> c = CheckColour(part);
    if (!c.ok()) return c.failure();
    if (std::find(colours.begin(), colours.end(), *c) != colours.end()) return Error{"colour " + *c + " is repeated"};
    colours.push_back(std::move(c).value());
  }
  return colours;
}

Result<std::vector<world::TaskPlacement>> ParseTasks(std::string_view text) {
  std::vector<world::TaskPlacement> tasks;
  if (Trim(text).empty()) return tasks;
  for (std::string_view item : Split(text, ';')) {
    if (Trim(item).empty()) continue;  // tolerate a trailing ';'
    const size_t at = item.find('@');
    if (at == std::string_view::npos) return Error{"task \"" + std::string(item) + "\" is not colour@x,y"};
    Result<std::string> colour = CheckColour(item.substr(0, at));
    if (!colour.ok()) return colour.failure();
    const std::vector<std::string_view> xy = Split(item.substr(at + 1), ',');
    if (xy.size() != 2) return Error{"task \"" + std::string(item) + "\" is not colour@x,y"};
    Result<int> x = CellCoordinate(xy[0]);
    Result<int> y = CellCoordinate(xy[1]);
    if (!x.ok()) return x.failure();
    if (!y.ok()) return y.failure();
    for (const auto& t : tasks) {
      if (t.colour == *colour) return Error{"colour " + *colour + " is repeated"};
    }
    tasks.push_back({std::move(colour).value(), world::Cell{*x, *y}});
  }
  return tasks;
}

Result<WorldDriver> WorldDriver::Create(const WorldSetup& setup) {
  if (setup.robots == 0) return Error{"a world needs at least one robot"};
  if (!setup.tasks.empty() && !setup.colours.empty()) return Error{"give task colours or task cells, not both"};
  Result<world::World> w = setup.tasks.empty()
                               ? world::World::Create(setup.config, setup.robots, setup.colours, setup.seed)
                               : world::World::CreateWithTasks(setup.config, setup.robots, setup.tasks, setup.seed);
  if (!w.ok()) return Error{"world: " + w.error()};
  return WorldDriver(std::move(w).value());
}

WorldDriver::WorldDriver(world::World w)
    : world_(std::move(w)),
      motions_(world_.robot_count()),
      visible_(world_.robot_count(), 1),
      trajectories_(world_.robot_count()) {}

void WorldDriver::Perceive(size_t index, dds::PerceptionReport* out) const {
  out->robot = static_cast<RobotId>(index + 1);
  out->tick = world_.tick();
  out->time_ms = world_.time_ms();
  Sense& s = out->sense;
  SenseOf(world_, index, &s);
  // Hidden robots are no obstacles: filter in place, keeping the order.
  auto& obstacles = s.perception.obstacles;
  size_t keep = 0;
  for (size_t k = 0; k < obstacles.size(); ++k) {
    const world::Obstacle& o = obstacles[k];
    if (o.kind == world::ObstacleKind::kRobot && !visible_[o.robot]) continue;
    if (keep != k) obstacles[keep] = o;
    ++keep;
  }
  while (obstacles.size() > keep) obstacles.pop_back();
}

dds::PerceptionReport WorldDriver::Perceive(size_t index) const {
  dds::PerceptionReport r;
  Perceive(index, &r);
  return r;
}

Status WorldDriver::ApplyAction(size_t index, const dds::MotionCommand& c) {
  // The same rules as RunSwarm's tick (robot/world_actions.h).
  const bool was_stopped = world_.stopped(index);
  Status s = ApplyWorldAction(world_, index, c.acknowledge, c.action, c.colour, c.point.x, c.point.y);
  if (c.action == WorldAction::kStop && s.ok() && !was_stopped) {
    const world::Pose p = world_.pose(index);
    stops_.push_back({world_.tick(), static_cast<RobotId>(index + 1), p.x, p.y});
  }
  return s;
}

void WorldDriver::SetMotion(size_t index, double v, double omega) { motions_[index] = {v, omega}; }

void WorldDriver::SetAllMotionsToZero() { std::fill(motions_.begin(), motions_.end(), world::MotionCommand{}); }

void WorldDriver::Step() { world_.Step(motions_); }

Status WorldDriver::SetPose(size_t index, const world::Pose& pose) { return world_.SetPose(index, pose); }

void WorldDriver::SetVisible(size_t index, bool visible) { visible_[index] = visible ? 1 : 0; }

void WorldDriver::SampleTrajectories() {
  if (sampled_at_ms_ == world_.time_ms()) return;  // one sample per instant
  sampled_at_ms_ = world_.time_ms();
  for (size_t i = 0; i < world_.robot_count(); ++i) {
    // A hidden robot's pose is a placeholder (tracker mode, not seen yet).
    if (!visible_[i]) continue;
    const world::Pose p = world_.pose(i);
    trajectories_[i].push_back({world_.time_ms(), p.x, p.y});
  }
}

DriverMemory WorldDriver::memory() const { return DriverMemory{stops_, trajectories_, visible_, sampled_at_ms_}; }

Status WorldDriver::Restore(std::span<const uint8_t> world_snapshot, DriverMemory memory) {
  world::World w = world_;
  if (Status s = world::RestoreWorldSnapshot(world_snapshot, &w); !s.ok()) return s;
  const size_t n = w.robot_count();
  if (memory.trajectories.size() != n || memory.visible.size() != n) {
    return Error{"the checkpoint has " + std::to_string(memory.trajectories.size()) + " robots' trajectories for a " +
                 std::to_string(n) + "-robot world"};
  }
  for (size_t i = 0; i < n; ++i) {
    if (memory.visible[i] > 1) return Error{"the checkpoint's visibility of robot " + std::to_string(i + 1) + " is malformed"};
    uint64_t last = 0;
    for (const TrajectoryPoint& p : memory.trajectories[i]) {
      if (p.t_ms < last || p.t_ms > w.time_ms()) {
        return Error{"the checkpoint's trajectory of robot " + std::to_string(i + 1) + " is out of time order"};
      }
      last = p.t_ms;
    }
  }
  if (memory.sampled_at_ms && *memory.sampled_at_ms > w.time_ms()) {
    return Error{"the checkpoint's last sample is after the world's time"};
  }
  std::vector<uint8_t> has_stop(n, 0);
  uint64_t last = 0;
  for (const StopEvent& s : memory.stops) {
    if (s.robot < 1 || s.robot > n) return Error{"the checkpoint has a stop of robot " + std::to_string(s.robot) + ", which does not exist"};
    const size_t i = s.robot - 1;
    if (has_stop[i]++ || !w.stopped(i)) {
      return Error{"the checkpoint's stops do not match the world's stopped robots (robot " + std::to_string(s.robot) + ")"};
    }
    if (s.tick < last || s.tick > w.tick()) return Error{"the checkpoint's stops are out of tick order"};
    last = s.tick;
  }
  world_ = std::move(w);
  std::fill(motions_.begin(), motions_.end(), world::MotionCommand{});
  visible_ = std::move(memory.visible);
  stops_ = std::move(memory.stops);
  trajectories_ = std::move(memory.trajectories);
  sampled_at_ms_ = memory.sampled_at_ms;
  return OkStatus();
}

size_t WorldDriver::stopped_count() const {
  size_t n = 0;
  for (size_t i = 0; i < world_.robot_count(); ++i) n += world_.stopped(i) ? 1 : 0;
  return n;
}

}  // namespace swarmproof::bridge
