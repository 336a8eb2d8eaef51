#include "tools/swarmctl/live_view.h"

#include <utility>

#include "world/world.h"

namespace swarmproof::swarmctl {

view::RobotSample SampleOf(const dds::StatusReport& r) {
  view::RobotSample s;
  s.robot = r.robot;
  s.time_ms = r.time_ms;
  s.x = r.position.x;
  s.y = r.position.y;
  s.theta = r.theta;
  s.index = r.index;
  s.size = r.size;
  s.state = r.controller_state;
  s.performed = r.operations_performed;
  s.proofs_sent = r.proofs_sent;
  s.accepted = r.proofs_received;
  s.rejected = r.proofs_rejected;
  s.suspensions = r.suspensions;
  s.messages_received = r.messages_received;
  s.finished_ms = r.finished_ms;
  s.hash_bytes = static_cast<uint32_t>(r.root.size());
  s.exchanges_total = r.exchanges_total;
  for (const auto& e : r.exchanges) s.exchanges.push_back({e.prover, e.index, e.at_ms, e.accepted});
  return s;
}

view::WorldSample SampleOf(const dds::WorldStatusReport& w) {
  return {w.tick, w.time_ms, w.robots, w.stopped, w.time_cap_reached};
}

std::vector<view::TaskCell> SimulatorTasks(const Mission& mission, size_t robots, uint64_t seed) {
  std::vector<view::TaskCell> cells;
  if (mission.kind != MissionKind::kForaging || robots == 0) return cells;
  auto world = world::World::Create(world::WorldConfig{}, robots, mission.colours, seed);
  if (!world.ok()) return cells;
  for (const world::Task& t : world->tasks()) cells.push_back({t.cell.x, t.cell.y});
  return cells;
}

Result<std::unique_ptr<LiveView>> LiveView::Start(view::ArenaInfo arena, ViewServerOptions options) {
  auto server = ViewServer::Start(std::move(options));
  if (!server.ok()) return server.failure();
  return std::unique_ptr<LiveView>(new LiveView(std::move(arena), std::move(server).value()));
}

void LiveView::Tick(bool now) {
  const auto t = std::chrono::steady_clock::now();
  if (!now && t - last_frame_ < kFrame) return;
  last_frame_ = t;
  const std::string frame = model_.Frame(&cursor_).dump();
  server_->Publish(frame, [this] { return model_.Snapshot().dump(); });
}

}  // namespace swarmproof::swarmctl
