#include "world/world_snapshot.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <string>

#include "crypto/framed_file.h"
#include "util/byte_codec.h"

namespace swarmproof::world {
namespace {

constexpr uint32_t kVersion = 2;
constexpr uint32_t kVersionWithoutAcks = 1;  // still read
constexpr FrameFormat kFrame{.magic = "SWPWORLD",
                             .version_field = FrameVersion::kU32,
                             .version = kVersion,
                             .oldest_version = kVersionWithoutAcks,
                             .kind = "world snapshot",
                             .name = "world snapshot"};
// Bytes per serialized item, to refuse counts the input cannot hold before
// allocating for them.
constexpr size_t kRobotBytes = 3 * 8 + 1 + 4;
constexpr size_t kTaskStateBytes = 1 + 8;
constexpr size_t kEventBytes = 3 * 8;
constexpr size_t kPendingBytes = 4 + 8;
constexpr size_t kTaskIdentityMinBytes = 4 + 2 * 4;

void WriteIdentity(const World& w, ByteWriter& out) {
  const WorldConfig& c = w.config();
  out.U64(w.robot_count());
  out.F64(c.arena.side_m);
  out.I32(c.arena.cells_per_side);
  out.I32(c.arena.target.x);
  out.I32(c.arena.target.y);
  out.F64(c.robot_diameter_m);
  out.F64(c.max_speed_mps);
  out.F64(c.wheel_base_m);
  out.U32(c.tick_ms);
  out.F64(c.obstacle_range_m);
  out.F64(c.vision_range_m);
  out.U64(c.max_sensed_obstacles);
  out.U64(c.max_visible_tasks);
  out.I32(c.collision_iterations);
  out.F64(c.collision_slop_m);
  out.U64(w.tasks().size());
  for (const Task& t : w.tasks()) {
    out.String(t.colour);
    out.I32(t.cell.x);
    out.I32(t.cell.y);
  }
}

void WriteEvents(const std::vector<TaskEvent>& events, ByteWriter& out) {
  out.U64(events.size());
  for (const TaskEvent& e : events) {
    out.U64(e.tick);
    out.U64(e.robot);
    out.U64(e.task);
  }
}

// Compares one identity field read from the snapshot with this world's.
template <typename T>
Status Same(const char* what, const T& snapshot, const T& here) {
  if (std::memcmp(&snapshot, &here, sizeof(T)) == 0) return OkStatus();
  return Error::Mismatch(std::string("the snapshot is of another world: its ") + what + " is " + std::to_string(snapshot) +
                         ", this world's " + std::to_string(here));
}

Status CheckIdentity(ByteReader& in, const World& w) {
  const WorldConfig& c = w.config();
  Status s = OkStatus();
#define SNAPSHOT_SAME(what, read, here) \
  if (s = Same(what, read, here); !s.ok()) return s
  SNAPSHOT_SAME("robot count", in.U64(), uint64_t{w.robot_count()});
  SNAPSHOT_SAME("arena side (m)", in.F64(), c.arena.side_m);
  SNAPSHOT_SAME("cells per side", in.I32(), c.arena.cells_per_side);
  SNAPSHOT_SAME("target x", in.I32(), c.arena.target.x);
  SNAPSHOT_SAME("target y", in.I32(), c.arena.target.y);
  SNAPSHOT_SAME("robot diameter (m)", in.F64(), c.robot_diameter_m);
  SNAPSHOT_SAME("top speed (m/s)", in.F64(), c.max_speed_mps);
  SNAPSHOT_SAME("wheel base (m)", in.F64(), c.wheel_base_m);
  SNAPSHOT_SAME("tick (ms)", in.U32(), c.tick_ms);
  SNAPSHOT_SAME("obstacle range (m)", in.F64(), c.obstacle_range_m);
  SNAPSHOT_SAME("vision range (m)", in.F64(), c.vision_range_m);
  SNAPSHOT_SAME("max sensed obstacles", in.U64(), uint64_t{c.max_sensed_obstacles});
  SNAPSHOT_SAME("max visible tasks", in.U64(), uint64_t{c.max_visible_tasks});
  SNAPSHOT_SAME("collision iterations", in.I32(), c.collision_iterations);
  SNAPSHOT_SAME("collision slop (m)", in.F64(), c.collision_slop_m);
  SNAPSHOT_SAME("task count", in.U64(), uint64_t{w.tasks().size()});
#undef SNAPSHOT_SAME
  for (const Task& t : w.tasks()) {
    if (!in.Has(kTaskIdentityMinBytes)) return Error::Corruption("the snapshot ends inside its task list");
    const std::string colour = in.String();
    const Cell cell{in.I32(), in.I32()};
    if (!in.ok()) return Error::Corruption("the snapshot ends inside its task list");
    if (colour != t.colour || !(cell == t.cell)) {
      return Error::Mismatch("the snapshot is of another world: it has task " + colour + " at " + ToString(cell) +
                             " where this world has " + t.colour + " at " + ToString(t.cell));
    }
  }
  if (!in.ok()) return Error::Corruption("the snapshot ends inside its identity");
  return OkStatus();
}

Result<std::vector<TaskEvent>> ReadEvents(ByteReader& in, const char* what, const World& w, uint64_t tick) {
  const uint64_t count = in.U64();
  if (!in.ok() || count > in.remaining() / kEventBytes) {
    return Error::Corruption(std::string("the snapshot's ") + what + " list is longer than the snapshot");
  }
  std::vector<TaskEvent> events;
  events.reserve(static_cast<size_t>(count));
  uint64_t last = 0;
  for (uint64_t k = 0; k < count; ++k) {
    TaskEvent e;
    e.tick = in.U64();
    const uint64_t robot = in.U64();
    const uint64_t task = in.U64();
    const std::string where = std::string(what) + " " + std::to_string(k);
    if (robot >= w.robot_count()) return Error::Corruption("the snapshot's " + where + " names no robot");
    if (task >= w.tasks().size()) return Error::Corruption("the snapshot's " + where + " names no task");
    if (e.tick > tick) return Error::Corruption("the snapshot's " + where + " is after the snapshot's tick");
    if (e.tick < last) return Error::Corruption(std::string("the snapshot's ") + what + " are out of order");
    last = e.tick;
    e.robot = static_cast<size_t>(robot);
    e.task = static_cast<size_t>(task);
    e.colour = w.tasks()[e.task].colour;
    events.push_back(std::move(e));
  }
  return events;
}

}  // namespace

std::vector<uint8_t> EncodeWorldSnapshot(const World& w) {
  ByteWriter out = BeginFrame(kFrame);
  WriteIdentity(w, out);
  out.U64(w.tick());
  out.U64(w.blocked_moves());
  for (size_t i = 0; i < w.robot_count(); ++i) {
    const Pose p = w.pose(i);
    out.F64(p.x);
    out.F64(p.y);
    out.F64(p.theta);
    out.U8(w.stopped(i) ? 1 : 0);
    const auto carried = w.carried_task(i);
    out.I32(carried ? static_cast<int32_t>(*carried) : -1);
  }
  for (const Task& t : w.tasks()) {
    out.U8(t.delivered_tick ? 1 : 0);
    out.U64(t.delivered_tick.value_or(0));
  }
  WriteEvents(w.takes(), out);
  WriteEvents(w.deliveries(), out);
  for (size_t i = 0; i < w.robot_count(); ++i) {
    const auto pending = w.unacknowledged(i);
    out.I32(pending ? static_cast<int32_t>(pending->task) : -1);
    out.U64(pending ? pending->tick : 0);
  }
  return EndFrame(kFrame, std::move(out));
}

Status RestoreWorldSnapshot(std::span<const uint8_t> bytes, World* w) {
  const auto frame = Unframe(kFrame, bytes);
  if (!frame.ok()) return frame.failure();
  const uint32_t version = frame->version;
  ByteReader in(frame->payload);
  if (Status s = CheckIdentity(in, *w); !s.ok()) return s;

  const size_t robots = w->robot_count();
  const size_t tasks = w->tasks().size();
  const uint64_t tick = in.U64();
  const uint64_t blocked = in.U64();
  if (!in.Has(robots * kRobotBytes + tasks * kTaskStateBytes)) return Error::Corruption("the snapshot ends inside its state");
  if (tick > UINT64_MAX / w->config().tick_ms) return Error::Corruption("the snapshot's tick is out of range");
  const double lo = w->radius_;
  const double hi = w->arena_.side_m() - w->radius_;
  std::vector<Pose> poses(robots);
  std::vector<uint8_t> stopped(robots);
  std::vector<int32_t> carried(robots);
  for (size_t i = 0; i < robots; ++i) {
    Pose& p = poses[i];
    p.x = in.F64();
    p.y = in.F64();
    p.theta = in.F64();
    stopped[i] = in.U8();
    carried[i] = in.I32();
    const std::string who = "robot " + std::to_string(i);
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.theta)) {
      return Error::Corruption("the snapshot's " + who + " has a pose that is not finite");
    }
    if (p.x < lo || p.x > hi || p.y < lo || p.y > hi) return Error::Corruption("the snapshot puts " + who + " into a wall");
    if (!(std::abs(p.theta) <= std::numbers::pi)) return Error::Corruption("the snapshot's " + who + " has a heading out of [-pi, pi]");
    if (stopped[i] > 1) return Error::Corruption("the snapshot's " + who + " has a malformed stopped flag");
    if (carried[i] < -1 || carried[i] >= static_cast<int64_t>(tasks)) {
      return Error::Corruption("the snapshot's " + who + " carries a task that does not exist");
    }
  }
  std::vector<std::optional<uint64_t>> delivered(tasks);
  for (size_t t = 0; t < tasks; ++t) {
    const uint8_t flag = in.U8();
    const uint64_t at = in.U64();
    if (flag > 1 || (flag == 0 && at != 0)) return Error::Corruption("the snapshot's task " + std::to_string(t) + " is malformed");
    if (flag == 1 && at > tick) return Error::Corruption("the snapshot's task " + std::to_string(t) + " is delivered after its tick");
    if (flag == 1) delivered[t] = at;
  }
  auto takes = ReadEvents(in, "takes", *w, tick);
  if (!takes.ok()) return takes.failure();
  auto deliveries = ReadEvents(in, "deliveries", *w, tick);
  if (!deliveries.ok()) return deliveries.failure();
  std::vector<std::optional<PendingDelivery>> pending(robots);
  if (version >= kVersion) {
    if (!in.Has(robots * kPendingBytes)) return Error::Corruption("the snapshot ends inside its state");
    for (size_t i = 0; i < robots; ++i) {
      const int32_t task = in.I32();
      const uint64_t at = in.U64();
      if (task == -1 && at == 0) continue;
      // It must be one of this robot's deliveries, of that task at that tick.
      const bool known = task >= 0 && std::any_of(deliveries->begin(), deliveries->end(), [&](const TaskEvent& d) {
        return d.robot == i && d.task == static_cast<size_t>(task) && d.tick == at;
      });
      if (!known) {
        return Error::Corruption("the snapshot's robot " + std::to_string(i) +
                                 " owes an acknowledgement of a delivery it did not make");
      }
      pending[i] = PendingDelivery{static_cast<size_t>(task), at};
    }
  }
  if (!in.ok()) return Error::Corruption("the snapshot ends inside its state");
  if (in.remaining() != 0) return Error::Corruption("the snapshot has trailing bytes");
  // Every delivered task was delivered once, at its delivery tick, and
  // nothing else was.
  std::vector<uint8_t> seen(tasks, 0);
  for (const TaskEvent& d : *deliveries) {
    if (seen[d.task]++ || delivered[d.task] != d.tick) {
      return Error::Corruption("the snapshot's deliveries do not match its tasks' delivery ticks");
    }
  }
  for (size_t t = 0; t < tasks; ++t) {
    if (delivered[t] && !seen[t]) return Error::Corruption("the snapshot's deliveries do not match its tasks' delivery ticks");
  }

  w->tick_ = tick;
  w->blocked_moves_ = blocked;
  w->poses_ = std::move(poses);
  for (size_t i = 0; i < w->poses_.size(); ++i) w->Reindex(i);
  w->stopped_ = std::move(stopped);
  w->carried_ = std::move(carried);
  for (size_t t = 0; t < tasks; ++t) w->tasks_[t].delivered_tick = delivered[t];
  w->takes_ = std::move(takes).value();
  w->deliveries_ = std::move(deliveries).value();
  w->unacknowledged_ = std::move(pending);
  return OkStatus();
}

}  // namespace swarmproof::world
