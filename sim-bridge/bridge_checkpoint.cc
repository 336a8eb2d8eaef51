#include "sim-bridge/bridge.h"

#include <spdlog/spdlog.h>

#include "sim-bridge/checkpoint.h"
#include "world/world_snapshot.h"

#include "sim-bridge/bridge_internal.h"

namespace swarmproof::bridge {

using std::chrono::milliseconds;

Status Bridge::ResumeFromCheckpoint() {
  const std::string& path = options_.checkpoint_path;
  if (path.empty()) return OkStatus();
  FileSystem& fs = *options_.fs;
  if (options_.resume == Resume::kNo) {
    const Result<bool> exists = fs.Exists(path);
    if (exists.ok() && *exists) spdlog::warn("{} exists and will be overwritten: --resume carries on from it", path);
    return OkStatus();
  }
  auto refuse = [&](const std::string& why) -> Status {
    if (options_.resume == Resume::kRequired) return Error{"cannot resume from " + path + ": " + why};
    const Status moved = fs.Rename(path, path + ".corrupt");
    spdlog::error("checkpoint {} refused: {}; {}; starting fresh", path, why,
                  moved.ok() ? "moved aside to " + path + ".corrupt" : "could not move it aside (" + moved.error() + ")");
    return OkStatus();
  };
  Result<std::optional<Checkpoint>> read = ReadCheckpointFile(fs, path);
  // A file that could not be read may be sound: neither moved aside nor, by
  // starting fresh, overwritten.
  if (!read.ok() && !read.Is(ErrorCode::kCorruption)) return read.failure().Wrapped("cannot resume from " + path + ": ");
  if (!read.ok()) return refuse(read.error());
  if (!read->has_value()) {
    if (options_.resume == Resume::kRequired) return Error::NotFound("cannot resume: no checkpoint at " + path);
    spdlog::info("no checkpoint at {}: starting fresh", path);
    return OkStatus();
  }
  Checkpoint* c = &**read;
  if (c->robots.size() != links_.size()) {
    return refuse("it is of " + std::to_string(c->robots.size()) + " robots, this bridge has " +
                  std::to_string(links_.size()));
  }
  if (Status s = driver_.Restore(c->world, std::move(c->driver)); !s.ok()) return refuse(s.error());
  for (size_t i = 0; i < links_.size(); ++i) links_[i]->counters = c->robots[i];
  if (tracker_) tracker_->RestoreCounters(c->tracker);
  resumed_at_ticks_ = std::move(c->resumed_at_ticks);
  const world::World& w = driver_.world();
  resumed_at_ticks_.push_back(w.tick());
  spdlog::info("resumed from checkpoint {} at tick {} ({:.1f} s simulated): {} takes, {} deliveries, {} robots "
               "stopped; resume {} of this run",
               path, w.tick(), w.time_s(), w.takes().size(), w.deliveries().size(), driver_.stopped_count(),
               resumed_at_ticks_.size());
  return OkStatus();
}

void Bridge::CheckpointIfDue() {
  if (options_.checkpoint_path.empty()) return;
  if (!world_changed_ && driver_.world().tick() % options_.checkpoint_every != 0) return;
  if (Status s = WriteCheckpoint(); !s.ok()) {
    // The run goes on: a stale checkpoint costs work, stopping would cost more.
    if (checkpoint_log_.Allow(NowMs())) spdlog::error("cannot write the checkpoint: {}", s.error());
  }
}

Status Bridge::WriteCheckpoint() {
  Checkpoint c;
  c.world = world::EncodeWorldSnapshot(driver_.world());
  c.driver = driver_.memory();
  for (const auto& link : links_) c.robots.push_back(link->counters);
  c.tracker = tracker_ ? tracker_->counters() : TrackerCounters{};
  c.resumed_at_ticks = resumed_at_ticks_;
  if (Status s = WriteCheckpointFile(*options_.fs, options_.checkpoint_path, c); !s.ok()) return s;
  world_changed_ = false;
  spdlog::debug("checkpoint at tick {}", driver_.world().tick());
  return OkStatus();
}

}  // namespace swarmproof::bridge
