// What `swarmctl view` and `swarmctl run --view` share: the samples an
// observer opened (RobotStatus, WorldStatus) turned into the view's, the
// simulator's task layout for a run's seed, and the loop that folds samples
// into the view's model and publishes a frame to the web server every
// frame_ms of wall time.
#ifndef SWARMPROOF_TOOLS_SWARMCTL_LIVE_VIEW_H_
#define SWARMPROOF_TOOLS_SWARMCTL_LIVE_VIEW_H_

#include <chrono>
#include <cstdint>
#include <memory>
#include <vector>

#include "mission/mission.h"
#include "platform/dds/codec.h"
#include "tools/swarmctl/view_server.h"
#include "view/arena.h"
#include "view/view_model.h"

namespace swarmproof::swarmctl {

view::RobotSample SampleOf(const dds::StatusReport& r);
view::WorldSample SampleOf(const dds::WorldStatusReport& w);

// The cells where `sim-bridge --seed seed --robots robots` puts a foraging
// mission's tasks (the world is a function of its seed): task k, colour k.
// Empty for any other mission, or when the world cannot be made.
std::vector<view::TaskCell> SimulatorTasks(const Mission& mission, size_t robots, uint64_t seed);

class LiveView {
 public:
  static Result<std::unique_ptr<LiveView>> Start(view::ArenaInfo arena, ViewServerOptions options);

  void Add(const dds::StatusReport& r) { model_.Apply(SampleOf(r)); }
  void Add(const dds::WorldStatusReport& w) { model_.Apply(SampleOf(w)); }
  // Publishes a frame when frame_ms passed since the last one (or `now`).
  void Tick(bool now = false);

  const view::ViewModel& model() const { return model_; }
  ViewServer& server() { return *server_; }

  static constexpr std::chrono::milliseconds kFrame{100};

 private:
  LiveView(view::ArenaInfo arena, std::unique_ptr<ViewServer> server)
      : model_(std::move(arena)), server_(std::move(server)) {}

  view::ViewModel model_;
  std::unique_ptr<ViewServer> server_;
  uint64_t cursor_ = 0;
  std::chrono::steady_clock::time_point last_frame_{};
};

}  // namespace swarmproof::swarmctl

#endif  // SWARMPROOF_TOOLS_SWARMCTL_LIVE_VIEW_H_
