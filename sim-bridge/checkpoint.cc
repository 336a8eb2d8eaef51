#include "sim-bridge/checkpoint.h"

#include <string>

#include "crypto/framed_file.h"
#include "platform/file_io.h"
#include "util/byte_codec.h"

namespace swarmproof::bridge {
namespace {

constexpr FrameFormat kFrame{.magic = "SWPBRCKP",
                             .version_field = FrameVersion::kU32,
                             .version = 1,
                             .oldest_version = 1,
                             .kind = "sim-bridge checkpoint",
                             .name = "checkpoint"};
constexpr size_t kStopBytes = 8 + 4 + 2 * 8;
constexpr size_t kPointBytes = 3 * 8;
constexpr size_t kCounters = 7;

void WriteCounters(const RobotCounters& k, ByteWriter& out) {
  for (uint64_t v : {k.answers, k.stale, k.ahead, k.refused, k.timeouts, k.comebacks, k.action_failures}) out.U64(v);
}

RobotCounters ReadCounters(ByteReader& in) {
  RobotCounters k;
  for (uint64_t* v : {&k.answers, &k.stale, &k.ahead, &k.refused, &k.timeouts, &k.comebacks, &k.action_failures}) {
    *v = in.U64();
  }
  return k;
}

}  // namespace

std::vector<uint8_t> EncodeCheckpoint(const Checkpoint& c) {
  ByteWriter out = BeginFrame(kFrame);
  out.Blob(c.world);
  const size_t robots = c.robots.size();
  out.U32(static_cast<uint32_t>(robots));
  out.U64(c.driver.stops.size());
  for (const StopEvent& s : c.driver.stops) {
    out.U64(s.tick);
    out.U32(s.robot);
    out.F64(s.x);
    out.F64(s.y);
  }
  for (size_t i = 0; i < robots; ++i) {
    const auto& points = c.driver.trajectories[i];
    out.U64(points.size());
    for (const TrajectoryPoint& p : points) {
      out.U64(p.t_ms);
      out.F64(p.x);
      out.F64(p.y);
    }
    out.U8(c.driver.visible[i]);
    WriteCounters(c.robots[i], out);
  }
  out.U8(c.driver.sampled_at_ms ? 1 : 0);
  out.U64(c.driver.sampled_at_ms.value_or(0));
  const TrackerCounters& t = c.tracker;
  for (uint64_t v : {t.lines_ok, t.lines_bad, t.lines_stale, t.datagrams, t.commands_forwarded, t.forward_errors}) {
    out.U64(v);
  }
  out.U64(c.resumed_at_ticks.size());
  for (uint64_t tick : c.resumed_at_ticks) out.U64(tick);
  return EndFrame(kFrame, std::move(out));
}

Result<Checkpoint> DecodeCheckpoint(std::span<const uint8_t> bytes) {
  const auto frame = Unframe(kFrame, bytes);
  if (!frame.ok()) return frame.failure();
  ByteReader in(frame->payload);
  Checkpoint c;
  const auto world = in.Blob();
  c.world.assign(world.begin(), world.end());
  const uint32_t robots = in.U32();
  const uint64_t stops = in.U64();
  if (!in.ok() || stops > in.remaining() / kStopBytes) return Error::Corruption("the checkpoint's stop list is longer than the file");
  for (uint64_t k = 0; k < stops; ++k) {
    StopEvent s;
    s.tick = in.U64();
    s.robot = in.U32();
    s.x = in.F64();
    s.y = in.F64();
    c.driver.stops.push_back(s);
  }
  // Each robot takes at least its empty trajectory, its flag and counters.
  if (!in.Has(0) || robots > in.remaining() / (8 + 1 + 8 * kCounters)) {
    return Error::Corruption("the checkpoint's robot list is longer than the file");
  }
  for (uint32_t i = 0; i < robots; ++i) {
    const uint64_t points = in.U64();
    if (!in.ok() || points > in.remaining() / kPointBytes) {
      return Error::Corruption("the checkpoint's trajectory of robot " + std::to_string(i + 1) + " is longer than the file");
    }
    std::vector<TrajectoryPoint> trajectory;
    trajectory.reserve(static_cast<size_t>(points));
    for (uint64_t k = 0; k < points; ++k) {
      TrajectoryPoint p;
      p.t_ms = in.U64();
      p.x = in.F64();
      p.y = in.F64();
      trajectory.push_back(p);
    }
    c.driver.trajectories.push_back(std::move(trajectory));
    const uint8_t visible = in.U8();
    if (visible > 1) return Error::Corruption("the checkpoint's visibility of robot " + std::to_string(i + 1) + " is malformed");
    c.driver.visible.push_back(visible);
    c.robots.push_back(ReadCounters(in));
  }
  const uint8_t sampled = in.U8();
  const uint64_t sampled_at = in.U64();
  if (sampled > 1) return Error::Corruption("the checkpoint's sample time is malformed");
  if (sampled) c.driver.sampled_at_ms = sampled_at;
  TrackerCounters& t = c.tracker;
  for (uint64_t* v : {&t.lines_ok, &t.lines_bad, &t.lines_stale, &t.datagrams, &t.commands_forwarded,
                      &t.forward_errors}) {
    *v = in.U64();
  }
  const uint64_t resumes = in.U64();
  if (!in.ok() || resumes > in.remaining() / 8) return Error::Corruption("the checkpoint's resume list is longer than the file");
  for (uint64_t k = 0; k < resumes; ++k) c.resumed_at_ticks.push_back(in.U64());
  if (!in.ok()) return Error::Corruption("the checkpoint ends early");
  if (in.remaining() != 0) return Error::Corruption("the checkpoint has trailing bytes");
  return c;
}

Status WriteCheckpointFile(FileSystem& fs, const std::string& path, const Checkpoint& c) {
  return WriteFileAtomic(fs, path, EncodeCheckpoint(c));
}

Result<std::optional<Checkpoint>> ReadCheckpointFile(FileSystem& fs, const std::string& path) {
  // A checkpoint holds the world, a few counters and the trajectories: a
  // generous bound, so a wrong path cannot make us read a disk image.
  constexpr size_t kMaxCheckpointBytes = size_t{1} << 30;
  auto bytes = fs.ReadFile(path, kMaxCheckpointBytes);
  if (bytes.Is(ErrorCode::kNotFound)) return std::optional<Checkpoint>();
  if (!bytes.ok()) return bytes.failure();
  auto c = DecodeCheckpoint(*bytes);
  if (!c.ok()) return c.failure();
  return std::optional<Checkpoint>(std::move(c).value());
}

}  // namespace swarmproof::bridge
