#include "sim-bridge/bridge.h"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "platform/credentials.h"
#include "sim-bridge/bridge_internal.h"

namespace swarmproof::bridge {

using std::chrono::milliseconds;

// Lockstep: tick by tick, each robot's answer waited for (bridge.h,
// "Lockstep protocol").

void Bridge::RunLockstep() {
  std::vector<size_t> all(links_.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = i;
  std::vector<size_t> one(1);
  while (!ShouldEnd()) {
    const uint64_t t = driver_.world().tick();
    if (t % options_.record_every == 0) driver_.SampleTrajectories();
    if (t % options_.status_every == 0) PublishStatus();
    radio_.NextRound();
    bool served = true;
    if (options_.sequential) {
      for (size_t i = 0; i < links_.size() && served; ++i) {
        one[0] = i;
        served = Serve(one);
      }
    } else {
      served = Serve(all);
    }
    if (!served) return;  // stopped mid-tick: the tick is not done
    answering_last_tick_ = static_cast<uint32_t>(answers_.answered_count());
    driver_.Step();
    CheckpointIfDue();
  }
}

bool Bridge::Serve(const std::vector<size_t>& group) {
  const uint64_t t = driver_.world().tick();
  for (size_t i : group) {
    links_[i]->answer.reset();
    Publish(i);
  }
  answers_.Begin(t, group, NowMs());
  while (true) {
    DrainLockstep();
    if (!answers_.Waiting()) break;
    if (stop_.load(std::memory_order_relaxed)) return false;
    const uint64_t now = NowMs();
    if (answers_.PastDeadline(now)) {
      for (size_t i : answers_.Expire()) {
        ++links_[i]->counters.timeouts;
        StoppedAnswering(i, "no answer to tick " + std::to_string(t) + " within " +
                                std::to_string(options_.answer_timeout_ms) + " ms");
      }
      break;
    }
    const milliseconds left(answers_.deadline_ms() - now + 1);
    if (auto woke = waitset_->Wait(std::min(left, kMaxBlock)); !woke.ok()) {
      spdlog::error("waiting for commands: {}", woke.error());
      std::this_thread::sleep_for(milliseconds(1));  // never spin on a broken wait set
    }
  }
  // In robot order, as the in-process runner: the action, then the motion
  // for the coming Step. A robot without an answer stands still.
  for (size_t i : group) {
    Link& link = *links_[i];
    const dds::MotionCommand command = link.answer ? *link.answer : ZeroCommand(link.id, t);
    ApplyAction(i, command);
    driver_.SetMotion(i, command.v, command.omega);
  }
  return true;
}

// The commands robot `link` sent that decoded; samples the codec refused are
// counted and logged (rate-limited). Which of them count is answers_'s.
std::vector<dds::MotionCommand> Bridge::TakeCommands(Link& link, uint64_t now_ms) {
  const dds::Receiver me{0, options_.identity.credential.serial, UnixNowMs()};
  dds::OpenedBatch<dds::MotionCommand> opened;
  Result<size_t> taken = link.commands->TakeEach(kTakeBatch, [&](const swarmproof_wire_MotionCommand& sample) {
    auto o = dds::Open(sample, keyring_, me);
    const bool ok = o.ok();
    dds::AddOpened(opened, std::move(o));
    // Only what comes with a command robot `link` sealed is relayed.
    if (ok && radio_.on()) {
      const world::Pose at = driver_.world().pose(link.index);
      radio_.Take(sample, link.id, link.index, opened.messages.back().sender.serial, at.x, at.y, me, now_ms);
    }
  });
  if (!taken.ok()) {
    if (link.refusal_log.Allow(now_ms)) spdlog::warn("robot {}: taking commands: {}", link.id, taken.error());
    return {};
  }
  dds::OpenedBatch<dds::MotionCommand>* batch = &opened;
  if (batch->garbled + batch->refused > 0) {
    link.counters.refused += batch->garbled + batch->refused;
    trust_refused_ += batch->refused;
    if (link.refusal_log.Allow(now_ms)) {
      spdlog::warn("robot {}: {} command(s) refused: {}", link.id, batch->garbled + batch->refused,
                   batch->refused > 0 ? batch->last_refusal : batch->last_garbled);
    }
  }
  std::vector<dds::MotionCommand> out;
  out.reserve(batch->messages.size());
  for (auto& o : batch->messages) out.push_back(std::move(o.message));
  return out;
}


bool Bridge::Screened(Link& link, const dds::MotionCommand& c, const LockstepTracker::Taken& taken, uint64_t tick,
                      uint64_t now_ms) {
  switch (taken.verdict) {
    case LockstepTracker::Verdict::kForeign:
      ++link.counters.refused;
      if (link.refusal_log.Allow(now_ms)) {
        spdlog::warn("robot {}'s partition carried a command signed robot {}: refused", link.id, c.robot);
      }
      return false;
    case LockstepTracker::Verdict::kAhead:
      ++link.counters.ahead;
      spdlog::debug("robot {}: command for tick {} while at tick {}: ignored", link.id, c.tick, tick);
      return false;
    case LockstepTracker::Verdict::kAnswer:
    case LockstepTracker::Verdict::kStale:
      break;
  }
  if (taken.came_back) AnswersAgain(link.index, c.tick);
  return true;
}

void Bridge::DrainLockstep() {
  const uint64_t now_ms = NowMs();
  const uint64_t tick = driver_.world().tick();
  for (auto& link_ptr : links_) {
    Link& link = *link_ptr;
    for (dds::MotionCommand& c : TakeCommands(link, now_ms)) {
      const LockstepTracker::Taken taken = answers_.Take(link.index, c.robot, c.tick);
      if (!Screened(link, c, taken, tick, now_ms)) continue;
      if (taken.verdict == LockstepTracker::Verdict::kAnswer) {
        ++link.counters.answers;
        link.answer = std::move(c);
      } else {
        ++link.counters.stale;
        spdlog::trace("robot {}: stale command for tick {} at tick {}", link.id, c.tick, tick);
      }
    }
  }
}

}  // namespace swarmproof::bridge
