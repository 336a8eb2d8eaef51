#include "sim-bridge/bridge.h"

#include <spdlog/spdlog.h>

#include <spdlog/fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>

#include "platform/command_line.h"
#include "platform/credentials.h"
#include "platform/dds/contract.h"
#include "platform/file_io.h"
#include "sim-bridge/bridge_internal.h"
#include "sim-bridge/record.h"
#include "util/rate_limit.h"

namespace swarmproof::bridge {

using std::chrono::milliseconds;

std::string_view ModeName(Mode mode) {
  switch (mode) {
    case Mode::kLockstep: return "lockstep";
    case Mode::kRealtime: return "realtime";
    case Mode::kTracker: return "tracker";
  }
  return "lockstep";
}

Bridge::Bridge(BridgeOptions options, WorldDriver driver)
    : options_(std::move(options)),
      driver_(std::move(driver)),
      answers_(driver_.robots(), options_.answer_timeout_ms),
      sealer_(options_.identity, options_.domain, NewSession()),
      keyring_(options_.operator_key, options_.domain, options_.identity),
      radio_(options_.radio_range_m, &keyring_) {}

Bridge::~Bridge() = default;

Result<std::unique_ptr<Bridge>> Bridge::Create(BridgeOptions options) {
  if (options.domain > dds::Domain::kMaxDomainId) {
    return Error{"--domain must be 0.." + std::to_string(dds::Domain::kMaxDomainId)};
  }
  if (!(options.speed > 0) || !std::isfinite(options.speed)) return Error{"--speed must be a positive number"};
  if (auto s = CheckIdentity(options.identity); !s.ok()) return s.failure();
  if (options.identity.credential.role != Role::kBridge) {
    return Error{"the credential is " + options.identity.credential.Describe() + "'s, not a bridge's"};
  }
  if (options.answer_timeout_ms == 0) return Error{"--answer-timeout-ms must be at least 1"};
  if (options.record_every == 0) return Error{"--record-every must be at least 1"};
  if (options.status_every == 0) return Error{"the status period must be at least 1 tick"};
  if (options.time_cap_ms == 0) return Error{"the time cap must be positive"};
  if (options.world.robots == 0) return Error{"--robots must be at least 1"};
  if (options.world.robots > std::numeric_limits<RobotId>::max()) return Error{"--robots is too large"};
  if (options.checkpoint_every == 0) return Error{"--checkpoint-every must be at least 1"};
  if (options.resume != Resume::kNo && options.checkpoint_path.empty()) return Error{"resuming needs --checkpoint FILE"};
  Result<WorldDriver> driver = WorldDriver::Create(options.world);
  if (!driver.ok()) return driver.failure();
  std::unique_ptr<Bridge> bridge(new Bridge(std::move(options), std::move(driver).value()));
  if (Status s = bridge->Open(); !s.ok()) return s.failure();
  if (Status s = bridge->ResumeFromCheckpoint(); !s.ok()) return s.failure();
  return bridge;
}

Status Bridge::Open() {
  Result<dds::Domain> domain = dds::Domain::Create(options_.domain, options_.network);
  if (!domain.ok()) return Error{"DDS domain " + std::to_string(options_.domain) + ": " + domain.error()};
  domain_.emplace(std::move(domain).value());
  const dds::Participant& p = domain_->participant();
  auto perception_topic = dds::Topic<swarmproof_wire_Perception>::Create(p);
  auto command_topic = dds::Topic<swarmproof_wire_MotionCommand>::Create(p);
  auto status_topic = dds::Topic<swarmproof_wire_WorldStatus>::Create(p);
  if (!perception_topic.ok()) return perception_topic.failure();
  if (!command_topic.ok()) return command_topic.failure();
  if (!status_topic.ok()) return status_topic.failure();
  perception_topic_.emplace(std::move(perception_topic).value());
  command_topic_.emplace(std::move(command_topic).value());
  status_topic_.emplace(std::move(status_topic).value());
  auto status_writer = dds::ContractWriter(*status_topic_);
  if (!status_writer.ok()) return status_writer.failure();
  status_writer_.emplace(std::move(status_writer).value());
  auto waitset = dds::WaitSet::Create(p);
  if (!waitset.ok()) return waitset.failure();
  waitset_.emplace(std::move(waitset).value());
  // Ours, for the robots (kept by the transient-local writer for late joiners).
  if (Status s = dds::Emplace(trust_, dds::TrustLink::Open(p, keyring_, {options_.identity.credential}, UnixNowMs()),
                              "trust link");
      !s.ok()) {
    return s;
  }
  if (auto admitted = keyring_.AdmitRoster(options_.roster, UnixNowMs()); !admitted.ok()) return admitted.failure();

  // One writer and one reader per robot: a writer in robot N's partition
  // reaches robot N only, and a reader per partition tells us for sure which
  // robot a command came from.
  for (size_t i = 0; i < driver_.robots(); ++i) {
    auto link = std::make_unique<Link>();
    link->id = static_cast<RobotId>(i + 1);
    link->index = i;
    auto writer = dds::ContractWriter(*perception_topic_, dds::Place{.robot = link->id});
    if (!writer.ok()) return Error{"robot " + std::to_string(link->id) + ": " + writer.error()};
    link->perception.emplace(std::move(writer).value());
    auto reader = dds::ContractReader(*command_topic_, dds::Place{.robot = link->id});
    if (!reader.ok()) return Error{"robot " + std::to_string(link->id) + ": " + reader.error()};
    link->commands.emplace(std::move(reader).value());
    if (Status s = waitset_->Attach(*link->commands); !s.ok()) return s.failure();
    links_.push_back(std::move(link));
  }

  if (options_.mode == Mode::kTracker) {
    auto tracker = TrackerLink::Open(options_.tracker_listen, options_.command_to, options_.domain, &driver_);
    if (!tracker.ok()) return tracker.failure();
    tracker_.emplace(std::move(tracker).value());
  }
  return OkStatus();
}

bool Bridge::ShouldEnd() const {
  if (stop_.load(std::memory_order_relaxed)) return true;
  const world::World& w = driver_.world();
  if (w.time_ms() >= options_.time_cap_ms) return true;
  return options_.max_ticks && w.tick() >= *options_.max_ticks;
}

size_t Bridge::WaitForRobots() {
  const auto start = Clock::now();
  // Discovery takes longer the more robots there are: the wait gives up
  // only after --wait-robots-ms with no robot newly matched.
  auto deadline = start + milliseconds(options_.wait_robots_ms);
  size_t fewest_missing = links_.size() + 1;
  auto next_log = start + std::chrono::seconds(2);
  std::vector<RobotId> missing;
  while (true) {
    missing.clear();
    TakeTrust();
    // The robots must also hold our credential before the first tick, or
    // they refuse our first perceptions (unknown signer) and miss tick 0:
    // every robot has a credential reader, so at least as many readers
    // matched as robots, and each has acknowledged our credential.
    const auto credential_readers = trust_->own_writer()->MatchedCount();
    const bool credential_out = !options_.roster.empty() ||
                                (credential_readers.ok() && *credential_readers >= links_.size() &&
                                 dds_wait_for_acks(trust_->own_writer()->handle(), DDS_MSECS(200)) == DDS_RETCODE_OK);
    for (const auto& link : links_) {
      const auto readers = link->perception->MatchedCount();
      const auto writers = link->commands->MatchedCount();
      // Matched, and its credential believed: perceptions are sealed to it.
      const bool matched = readers.ok() && *readers >= 1 && writers.ok() && *writers >= 1 &&
                           keyring_.Find(Role::kRobot, link->id) != nullptr;
      if (!matched) missing.push_back(link->id);
    }
    const auto now = Clock::now();
    const auto waited_ms = std::chrono::duration_cast<milliseconds>(now - start).count();
    if (missing.empty() && credential_out) {
      spdlog::info("all {} robots are matched and enrolled (after {} ms)", links_.size(), waited_ms);
      return links_.size();
    }
    if (stop_.load(std::memory_order_relaxed)) return links_.size() - missing.size();
    if (missing.size() < fewest_missing) {
      fewest_missing = missing.size();
      deadline = now + milliseconds(options_.wait_robots_ms);
    }
    if (now >= deadline) {
      if (!credential_out) spdlog::warn("after {} ms, not every robot has acknowledged the bridge's credential", waited_ms);
      spdlog::warn("after {} ms, {} of {} robots are not matched ({}): they start as not answering", waited_ms,
                   missing.size(), links_.size(), fmt::join(missing, ", "));
      for (RobotId id : missing) answers_.MarkSilent(id - 1);
      return links_.size() - missing.size();
    }
    if (now >= next_log) {
      spdlog::info("waiting for robots: {} of {} matched; missing {}{}", links_.size() - missing.size(), links_.size(),
                   fmt::join(missing, ", "), credential_out ? "" : "; the bridge's credential not yet acknowledged by all");
      next_log = now + std::chrono::seconds(2);
    }
    std::this_thread::sleep_for(milliseconds(20));
  }
}

int Bridge::Run() {
  started_ = Clock::now();
  spdlog::info("{} mode, {} robots, seed {}, tick {} ms, time cap {} ms{}", ModeName(options_.mode), links_.size(),
               options_.world.seed, driver_.world().config().tick_ms, options_.time_cap_ms,
               options_.mode == Mode::kLockstep ? (options_.sequential ? ", sequential" : ", parallel")
                                                : ", speed x" + std::to_string(options_.speed));
  for (const world::Task& t : driver_.world().tasks()) {
    spdlog::info("task {} at cell ({}, {})", t.colour, t.cell.x, t.cell.y);
  }
  if (tracker_) tracker_->LogStart();
  // With no robot at all there is nothing to simulate: running the whole
  // time cap and reporting success would be a false one. (A tracker's poses,
  // or a fixed --max-ticks, are worth recording without robots.)
  const size_t joined = WaitForRobots();
  world_started_ = Clock::now();
  const bool nobody = joined == 0 && !stop_.load(std::memory_order_relaxed) && options_.mode != Mode::kTracker &&
                      !options_.max_ticks;
  if (nobody) {
    spdlog::error("no robot joined within --wait-robots-ms {} ms: nothing to simulate, stopping",
                  options_.wait_robots_ms);
  } else if (options_.mode == Mode::kLockstep) {
    RunLockstep();
  } else {
    RunRealtime();
  }
  const world::World& w = driver_.world();
  const std::string stopped_by = nobody                                 ? "no_robots"
                                 : stop_.load(std::memory_order_relaxed) ? "signal"
                                 : w.time_ms() >= options_.time_cap_ms   ? "time_cap"
                                                                         : "max_ticks";
  // The final pose (unless the last sample is of this very time).
  driver_.SampleTrajectories();
  // The last status goes out a few times: it is best effort, and an observer
  // (swarmctl run) decides from it that the run is over.
  for (int k = 0; k < 3; ++k) {
    PublishStatus();
    std::this_thread::sleep_for(milliseconds(20));
  }
  const double wall_s = std::chrono::duration<double>(Clock::now() - started_).count();
  spdlog::info("stopped ({}) at tick {}, {:.1f} s simulated, {:.1f} s wall: {} deliveries, {} robots stopped",
               stopped_by, w.tick(), w.time_s(), wall_s, w.deliveries().size(), driver_.stopped_count());
  if (options_.radio_range_m > 0) {
    spdlog::info("radio ({} m): {} beacons taken, {} refused, {} deliveries, {} left out (full perceptions)",
                 radio_.range_m(), radio_.counters().taken, radio_.counters().refused, radio_.counters().delivered,
                 radio_.counters().overflowed);
  }
  for (const auto& link : links_) {
    const RobotCounters& k = link->counters;
    spdlog::info("robot {}: {} answers, {} stale, {} refused, {} timeouts, {} comebacks, {} refused actions", link->id,
                 k.answers, k.stale, k.refused, k.timeouts, k.comebacks, k.action_failures);
  }
  if (tracker_) {
    const TrackerCounters& t = tracker_->counters();
    spdlog::info("tracker: {} lines ok ({} stale), {} bad, {} datagrams; {} commands forwarded", t.lines_ok,
                 t.lines_stale, t.lines_bad, t.datagrams, t.commands_forwarded);
  }
  int rc = nobody ? kExitNegative : kExitOk;
  if (!options_.checkpoint_path.empty()) {
    if (Status s = WriteCheckpoint(); !s.ok()) {
      spdlog::error("cannot write the checkpoint: {}", s.error());
      rc = kExitUsage;  // an output that cannot be written (platform/command_line.h)
    } else {
      spdlog::info("checkpoint at tick {} written to {}", w.tick(), options_.checkpoint_path);
    }
  }
  if (!options_.record_path.empty()) {
    if (Status s = WriteRecord(stopped_by); !s.ok()) {
      spdlog::error("cannot write the record: {}", s.error());
      return kExitUsage;
    }
    spdlog::info("record written to {}", options_.record_path);
  }
  return rc;
}

void Bridge::TakeTrust() {
  const dds::TrustUpdates u = trust_->Take(keyring_, UnixNowMs());
  for (const Revocation& r : u.revocations) {
    spdlog::warn("operator's revocation version {}: {} serial(s) no longer believed", r.version, r.serials.size());
  }
  for (const Credential& c : u.admitted) spdlog::info("believing {} from now on", c.Describe());
  if (u.garbled + u.refused > 0) {
    trust_refused_ += u.garbled + u.refused;
    if (trust_log_.Allow(NowMs())) spdlog::warn("refused a credential or revocation: {}", u.last_refusal);
  }
}

// Counts a command answers_ did not take (foreign or ahead); true if it did.
// ---- Shared

void Bridge::Publish(size_t index) {
  Link& link = *links_[index];
  driver_.Perceive(index, &link.scratch);
  const Credential* robot = keyring_.Find(Role::kRobot, link.id);
  if (robot == nullptr) {
    TakeTrust();
    robot = keyring_.Find(Role::kRobot, link.id);
  }
  if (robot == nullptr) {
    // Not enrolled, or not heard from yet: nobody else may read its perception.
    if (link.publish_log.Allow(NowMs())) spdlog::info("robot {}: no credential yet; not publishing to it", link.id);
    return;
  }
  // The radio: every message of the round from another robot within range
  // (a query only to the robot it asks).
  const auto& at = link.scratch.sense.perception.pose;
  radio_.Gather(index, link.id, at.x, at.y, &heard_scratch_);
  if (Status s = dds::WriteSealed(*link.perception, link.scratch, sealer_, *robot, heard_scratch_); !s.ok()) {
    if (link.publish_log.Allow(NowMs())) {
      spdlog::warn("robot {}: cannot publish Perception({}): {}", link.id, link.scratch.tick, s.error());
    }
  }
}

void Bridge::PublishStatus() {
  const world::World& w = driver_.world();
  dds::WorldStatusReport r;
  r.tick = w.tick();
  r.time_ms = w.time_ms();
  r.robots = static_cast<uint32_t>(links_.size());
  r.robots_answering = answering_last_tick_;
  r.deliveries = static_cast<uint32_t>(w.deliveries().size());
  r.stopped = static_cast<uint32_t>(driver_.stopped_count());
  r.time_cap_reached = w.time_ms() >= options_.time_cap_ms;
  TakeTrust();
  if (Status s = dds::WriteSealed(*status_writer_, r, sealer_); !s.ok()) spdlog::warn("WorldStatus: {}", s.error());
}

void Bridge::StoppedAnswering(size_t index, const std::string& why) {
  // answers_ has marked it; this is what the bridge does about it.
  Link& link = *links_[index];
  link.latest.reset();
  spdlog::warn("robot {} stopped answering at tick {} ({}): it stands still and is not waited for until it answers "
               "again",
               link.id, driver_.world().tick(), why);
  // A real robot keeps executing its last wheel command: tell it to stop.
  if (tracker_) tracker_->Forward(ZeroCommand(link.id, driver_.world().tick()), NowMs());
}

void Bridge::AnswersAgain(size_t index, uint64_t tick) {
  Link& link = *links_[index];
  ++link.counters.comebacks;
  spdlog::info("robot {} answers again at tick {} (its command for tick {}): waited for from now on", link.id,
               driver_.world().tick(), tick);
}

void Bridge::ApplyAction(size_t index, const dds::MotionCommand& c) {
  if (c.action == WorldAction::kNone && !c.acknowledge) return;
  Link& link = *links_[index];
  if (c.acknowledge) {
    if (const auto pending = driver_.world().unacknowledged(index)) {
      spdlog::info("robot {} acknowledged its delivery of {} (tick {})", link.id,
                   driver_.world().tasks()[pending->task].colour, pending->tick);
      world_changed_ = true;
    }
  }
  if (c.action == WorldAction::kNone) {
    (void)driver_.ApplyAction(index, c);
    return;
  }
  const bool carried = driver_.world().carried_task(index).has_value();
  const Status s = driver_.ApplyAction(index, c);
  // Dropping nothing changes nothing; any other accepted action does.
  if (s.ok() && (c.action != WorldAction::kDrop || carried)) world_changed_ = true;
  const uint64_t t = driver_.world().tick();
  if (!s.ok()) {
    ++link.counters.action_failures;
    if (link.action_log.Allow(NowMs())) {
      spdlog::debug("robot {}: {} at tick {} refused by the world: {}", link.id, ActionName(c.action), t, s.error());
    }
    return;
  }
  switch (c.action) {
    case WorldAction::kTake: spdlog::info("robot {} took {} at tick {}", link.id, c.colour, t); break;
    case WorldAction::kRelease: {
      const auto& d = driver_.world().deliveries().back();
      spdlog::info("robot {} delivered {} at tick {} ({} of {} tasks)", link.id, d.colour, t,
                   driver_.world().deliveries().size(), driver_.world().tasks().size());
      break;
    }
    case WorldAction::kDrop: spdlog::debug("robot {} dropped what it carried at tick {}", link.id, t); break;
    case WorldAction::kStop: spdlog::info("robot {} stopped at ({:.3f}, {:.3f}) at tick {}", link.id, c.point.x, c.point.y, t); break;
    case WorldAction::kNone: break;
  }
}

uint64_t Bridge::NowMs() const { return MsSinceStart(Clock::now()); }

uint64_t Bridge::MsSinceStart(Clock::time_point t) const {
  return static_cast<uint64_t>(std::chrono::duration_cast<milliseconds>(t - started_).count());
}

Status Bridge::WriteRecord(const std::string& stopped_by) const {
  RecordFacts facts;
  facts.options = &options_;
  facts.driver = &driver_;
  for (const auto& link : links_) facts.robots.push_back(link->counters);
  facts.tracker = tracker_ ? tracker_->counters() : TrackerCounters{};
  facts.radio = radio_.counters();
  facts.stopped_by = stopped_by;
  facts.resumed_at_ticks = resumed_at_ticks_;
  const auto now = Clock::now();
  facts.wall_s = std::chrono::duration<double>(now - started_).count();
  if (world_started_) {
    facts.robots_matched_s = std::chrono::duration<double>(*world_started_ - started_).count();
    facts.world_wall_s = std::chrono::duration<double>(now - *world_started_).count();
  }
  const std::string text = BuildRecord(facts).dump() + "\n";
  return WriteFileAtomic(*options_.fs, options_.record_path,
                         std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(text.data()), text.size()));
}

}  // namespace swarmproof::bridge
