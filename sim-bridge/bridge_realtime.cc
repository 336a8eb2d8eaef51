#include "sim-bridge/bridge.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <thread>

#include "sim-bridge/bridge_internal.h"

namespace swarmproof::bridge {

using std::chrono::milliseconds;

// Real time and tracker: one tick every tick_ms / speed of wall time, with
// the latest command each robot sent; no waiting.

void Bridge::RunRealtime() {
  const bool tracker = options_.mode == Mode::kTracker;
  const auto period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double, std::milli>(driver_.world().config().tick_ms / options_.speed));
  auto start = Clock::now();
  answers_.HeardAll(MsSinceStart(start));
  uint64_t k = 0;
  RateLimiter behind_log(1, 10000);
  auto publish_all = [&] {
    const uint64_t t = driver_.world().tick();
    if (t % options_.record_every == 0) driver_.SampleTrajectories();
    if (t % options_.status_every == 0) PublishStatus();
    radio_.NextRound();
    for (size_t i = 0; i < links_.size(); ++i) {
      // Tracker: a robot the tracker has not seen has no pose to report.
      if (!tracker_ || tracker_->seen(i)) Publish(i);
    }
  };
  if (tracker_) tracker_->Drain(NowMs());
  publish_all();
  while (!ShouldEnd()) {
    const auto next = start + period * static_cast<int64_t>(k + 1);
    while (!stop_.load(std::memory_order_relaxed)) {
      const auto now = Clock::now();
      DrainRealtime(now);
      if (now >= next) break;
      const auto left = std::chrono::duration_cast<milliseconds>(next - now) + milliseconds(1);
      if (auto woke = waitset_->Wait(std::min(left, kMaxBlock)); !woke.ok()) {
        spdlog::error("waiting for commands: {}", woke.error());
        std::this_thread::sleep_for(milliseconds(1));
      }
    }
    if (stop_.load(std::memory_order_relaxed)) return;
    const auto now = Clock::now();
    const uint64_t t = driver_.world().tick();
    for (size_t i : answers_.ExpireSilent(MsSinceStart(now))) {
      ++links_[i]->counters.timeouts;
      StoppedAnswering(i, "no command for " + std::to_string(options_.answer_timeout_ms) + " ms");
    }
    answering_last_tick_ = 0;
    for (size_t i = 0; i < links_.size(); ++i) {
      Link& link = *links_[i];
      answering_last_tick_ += link.heard_since_tick ? 1 : 0;
      link.heard_since_tick = false;
      for (const dds::MotionCommand& c : link.pending) ApplyAction(i, c);
      link.pending.clear();
      // A robot that stopped answering stands still rather than carrying on
      // with its last command.
      if (tracker || !answers_.answering(i) || !link.latest) {
        driver_.SetMotion(i, 0, 0);
      } else {
        driver_.SetMotion(i, link.latest->v, link.latest->omega);
      }
    }
    // Tracker mode: Step only advances the clock (and settles contacts,
    // which the next SetPose overrides); the real robots do the moving.
    driver_.Step();
    CheckpointIfDue();
    ++k;
    if (now - next > std::max<Clock::duration>(2 * period, kMaxBlock)) {
      // Far behind (a slow machine, a debugger): catch up by re-anchoring,
      // not by a burst of ticks. Jitter below that is caught up tick by tick.
      if (behind_log.Allow(static_cast<uint64_t>(std::chrono::duration_cast<milliseconds>(now - start).count()))) {
        spdlog::warn("tick {} is {} ms late: running slower than x{}", t,
                     std::chrono::duration_cast<milliseconds>(now - next).count(), options_.speed);
      }
      start = now - period * static_cast<int64_t>(k);
    }
    if (tracker_) tracker_->Drain(NowMs());
    publish_all();
  }
}

void Bridge::DrainRealtime(Clock::time_point now) {
  const uint64_t tick = driver_.world().tick();
  const uint64_t now_ms = MsSinceStart(now);
  for (auto& link_ptr : links_) {
    Link& link = *link_ptr;
    for (dds::MotionCommand& c : TakeCommands(link, now_ms)) {
      const LockstepTracker::Taken taken = answers_.TakeHeard(link.index, c.robot, c.tick, tick, now_ms);
      if (!Screened(link, c, taken, tick, now_ms)) continue;
      link.heard_since_tick = true;
      ++link.counters.answers;
      if (tracker_) tracker_->Forward(c, NowMs());
      // One action per robot and tick: a repeated answer must not take or
      // release twice.
      if (c.action != WorldAction::kNone && (!link.last_action_tick || c.tick > *link.last_action_tick)) {
        link.last_action_tick = c.tick;
        link.pending.push_back(c);
      }
      if (!link.latest || c.tick >= link.latest->tick) {
        link.latest = std::move(c);
      } else {
        ++link.counters.stale;  // reordered: its motion is older than the one held
      }
    }
  }
}

}  // namespace swarmproof::bridge
