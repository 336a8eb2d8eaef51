#include "platform/credentials.h"
#include "sim-bridge/bridge.h"

#include <spdlog/spdlog.h>

#include <spdlog/fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>

#include "platform/command_line.h"
#include "platform/dds/contract.h"
#include "platform/file_io.h"
#include "sim-bridge/checkpoint.h"
#include "sim-bridge/record.h"
#include "util/rate_limit.h"
#include "world/world_snapshot.h"

namespace swarmproof::bridge {
namespace {

using std::chrono::milliseconds;

// The longest the loop blocks without looking at the stop flag.
constexpr milliseconds kMaxBlock(100);
// How many samples one drain takes from a reader; the wait set wakes again
// if more are left.
constexpr size_t kTakeBatch = 16;
// The largest UDP payload; a datagram cannot be longer.
constexpr size_t kMaxDatagramBytes = 65507;
// Datagrams read per tick at most, so a flood cannot starve the tick loop.
constexpr size_t kMaxDatagramsPerTick = 100000;

// A garbage line, made fit for a log line: printable ASCII, at most 80 chars.
std::string Printable(std::string_view s) {
  std::string out;
  for (const char c : s.substr(0, 80)) out.push_back(c >= 0x20 && c < 0x7f ? c : '?');
  if (s.size() > 80) out += "...";
  return out;
}

dds::MotionCommand ZeroCommand(RobotId robot, uint64_t tick) {
  dds::MotionCommand c;
  c.robot = robot;
  c.tick = tick;
  return c;
}

}  // namespace

std::string_view ModeName(Mode mode) {
  switch (mode) {
    case Mode::kLockstep: return "lockstep";
    case Mode::kRealtime: return "realtime";
    case Mode::kTracker: return "tracker";
  }
  return "lockstep";
}

// One robot as the bridge sees it.
struct Bridge::Link {
  RobotId id = 0;
  size_t index = 0;
  std::optional<dds::Writer<swarmproof_wire_Perception>> perception;
  std::optional<dds::Reader<swarmproof_wire_MotionCommand>> commands;
  // Whether it answers, and which of its commands count, is answers_'s.
  // Lockstep: the answer to the tick being served (the one answers_ counted).
  std::optional<dds::MotionCommand> answer;
  // Realtime and tracker: the command with the highest tick so far (its
  // motion is used every tick), the actions not applied yet (arrival order),
  // and whether the robot was heard since the last tick.
  std::optional<dds::MotionCommand> latest;
  std::vector<dds::MotionCommand> pending;
  std::optional<uint64_t> last_action_tick;
  bool heard_since_tick = false;
  // Tracker: the newest pose, once the tracker has reported one.
  std::optional<TrackerPose> pose;
  // Reused for this robot's every Perception: Perceive then allocates
  // nothing in steady state (one per robot, not one for all, so that the
  // colour a robot carries keeps its buffer from tick to tick).
  dds::PerceptionReport scratch;
  RobotCounters counters;
  RateLimiter refusal_log;
  RateLimiter action_log;
  RateLimiter publish_log;
};

Bridge::Bridge(BridgeOptions options, WorldDriver driver)
    : options_(std::move(options)),
      driver_(std::move(driver)),
      answers_(driver_.robots(), options_.answer_timeout_ms),
      sealer_(options_.identity, options_.domain, NewSession()),
      keyring_(options_.operator_key, options_.domain, options_.identity) {}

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
  if (!driver.ok()) return Error{driver.error()};
  std::unique_ptr<Bridge> bridge(new Bridge(std::move(options), std::move(driver).value()));
  if (Status s = bridge->Open(); !s.ok()) return Error{s.error()};
  if (Status s = bridge->ResumeFromCheckpoint(); !s.ok()) return s.failure();
  return bridge;
}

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
  tracker_ = c->tracker;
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
  c.tracker = tracker_;
  c.resumed_at_ticks = resumed_at_ticks_;
  if (Status s = WriteCheckpointFile(*options_.fs, options_.checkpoint_path, c); !s.ok()) return s;
  world_changed_ = false;
  spdlog::debug("checkpoint at tick {}", driver_.world().tick());
  return OkStatus();
}

Status Bridge::Open() {
  Result<dds::Domain> domain = dds::Domain::Create(options_.domain, options_.network);
  if (!domain.ok()) return Error{"DDS domain " + std::to_string(options_.domain) + ": " + domain.error()};
  domain_.emplace(std::move(domain).value());
  const dds::Participant& p = domain_->participant();
  auto perception_topic = dds::Topic<swarmproof_wire_Perception>::Create(p);
  auto command_topic = dds::Topic<swarmproof_wire_MotionCommand>::Create(p);
  auto status_topic = dds::Topic<swarmproof_wire_WorldStatus>::Create(p);
  if (!perception_topic.ok()) return Error{perception_topic.error()};
  if (!command_topic.ok()) return Error{command_topic.error()};
  if (!status_topic.ok()) return Error{status_topic.error()};
  perception_topic_.emplace(std::move(perception_topic).value());
  command_topic_.emplace(std::move(command_topic).value());
  status_topic_.emplace(std::move(status_topic).value());
  auto status_writer = dds::ContractWriter(*status_topic_);
  if (!status_writer.ok()) return Error{status_writer.error()};
  status_writer_.emplace(std::move(status_writer).value());
  auto waitset = dds::WaitSet::Create(p);
  if (!waitset.ok()) return Error{waitset.error()};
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
    if (Status s = waitset_->Attach(*link->commands); !s.ok()) return Error{s.error()};
    links_.push_back(std::move(link));
  }

  if (options_.mode == Mode::kTracker) {
    // DDS domain d uses UDP ports 7400 + 250 d .. + 249 (the first is its
    // multicast discovery port): a tracker there would receive RTPS traffic,
    // or fail to bind.
    const uint32_t dds_low = 7400 + 250 * options_.domain;
    for (const HostPort* hp : {&options_.tracker_listen, &options_.command_to}) {
      if (hp->port >= dds_low && hp->port < dds_low + 250) {
        spdlog::warn("UDP {} is in DDS domain {}'s port range {}..{}: pick another tracker port if DDS misbehaves",
                     hp->ToString(), options_.domain, dds_low, dds_low + 249);
      }
    }
    auto listen = UdpSocket::Bind(options_.tracker_listen);
    if (!listen.ok()) return Error{"--tracker-listen: " + listen.error()};
    tracker_socket_.emplace(std::move(listen).value());
    auto send = UdpSocket::SendingTo(options_.command_to);
    if (!send.ok()) return Error{"--command-to: " + send.error()};
    command_socket_.emplace(std::move(send).value());
    // Until the tracker reports a robot, its world pose is a random
    // placement: no one must see it there.
    for (size_t i = 0; i < driver_.robots(); ++i) driver_.SetVisible(i, false);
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
  if (tracker_socket_) {
    auto local = tracker_socket_->LocalAddress();
    spdlog::info("tracker: poses from udp {}, commands to udp {}",
                 local.ok() ? local->ToString() : options_.tracker_listen.ToString(), options_.command_to.ToString());
  }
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
                 options_.radio_range_m, radio_.taken, radio_.refused, radio_.delivered, radio_.overflowed);
  }
  for (const auto& link : links_) {
    const RobotCounters& k = link->counters;
    spdlog::info("robot {}: {} answers, {} stale, {} refused, {} timeouts, {} comebacks, {} refused actions", link->id,
                 k.answers, k.stale, k.refused, k.timeouts, k.comebacks, k.action_failures);
  }
  if (options_.mode == Mode::kTracker) {
    spdlog::info("tracker: {} lines ok ({} stale), {} bad, {} datagrams; {} commands forwarded", tracker_.lines_ok,
                 tracker_.lines_stale, tracker_.lines_bad, tracker_.datagrams, tracker_.commands_forwarded);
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

// ---- Lockstep

void Bridge::RunLockstep() {
  std::vector<size_t> all(links_.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = i;
  std::vector<size_t> one(1);
  while (!ShouldEnd()) {
    const uint64_t t = driver_.world().tick();
    if (t % options_.record_every == 0) driver_.SampleTrajectories();
    if (t % options_.status_every == 0) PublishStatus();
    NextRadioRound();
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
    if (ok && options_.radio_range_m > 0) TakeRadio(link, sample, opened.messages.back().sender.serial, now_ms);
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

void Bridge::TakeRadio(Link& link, const swarmproof_wire_MotionCommand& sample, uint64_t serial, uint64_t now_ms) {
  if (sample.beacon._length + sample.queries._length + sample.replies._length == 0) return;
  dds::RadioBatch r = dds::RadioOf(sample);
  radio_.refused += r.garbled;
  std::string why = r.last_garbled;
  // Beacons are checked here as well as by every receiver, so that the
  // bridge passes on none the commanding robot did not sign: no one can use
  // it to spread another's beacons, or a forged one, to the swarm.
  const dds::Receiver me{0, options_.identity.credential.serial, UnixNowMs()};
  const world::Pose at = driver_.world().pose(link.index);
  for (dds::SealedBeacon& b : r.beacons) {
    auto o = dds::Open(b, keyring_, me);
    if (!o.ok() || o->sender.id != link.id || o->sender.role != Role::kRobot) {
      ++radio_.refused;
      why = o.ok() ? "a beacon signed by robot " + std::to_string(o->sender.id) : o.error();
      continue;
    }
    ++radio_.taken;
    radio_next_.beacons.push_back({link.index, at.x, at.y, std::move(b)});
  }
  auto keep = [&](auto& list, auto& out, const char* what) {
    for (auto& m : list) {
      if (m.message.from != link.id || m.seal.signer != serial) {
        ++radio_.refused;
        why = std::string(what) + " from robot " + std::to_string(m.message.from) + ", sealed by serial " +
              std::to_string(m.seal.signer);
        continue;
      }
      ++radio_.taken;
      out.push_back({link.index, at.x, at.y, std::move(m)});
    }
  };
  keep(r.queries, radio_next_.queries, "a query");
  keep(r.replies, radio_next_.replies, "a reply");
  if (!why.empty() && radio_log_.Allow(now_ms)) {
    spdlog::warn("robot {}'s command carried a message not relayed: {}", link.id, why);
  }
}

void Bridge::NextRadioRound() {
  std::swap(radio_now_, radio_next_);
  radio_next_.beacons.clear();
  radio_next_.queries.clear();
  radio_next_.replies.clear();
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

// ---- Real time and tracker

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
    NextRadioRound();
    for (size_t i = 0; i < links_.size(); ++i) {
      // Tracker: a robot the tracker has not seen has no pose to report.
      if (!tracker || links_[i]->pose) Publish(i);
    }
  };
  if (tracker) DrainTracker();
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
    if (tracker) DrainTracker();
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
      if (options_.mode == Mode::kTracker) Forward(c);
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

void Bridge::DrainTracker() {
  const world::World& w = driver_.world();
  const TrackerBounds bounds{links_.size(), w.arena().side_m(), w.config().robot_radius_m()};
  RateLimiter& bad_log = tracker_log_;
  const uint64_t now_ms = NowMs();
  for (size_t n = 0; n < kMaxDatagramsPerTick; ++n) {
    bool truncated = false;
    auto got = tracker_socket_->Receive(kMaxDatagramBytes, &truncated);
    if (!got.ok()) {
      if (bad_log.Allow(now_ms)) spdlog::warn("tracker socket: {}", got.error());
      break;
    }
    if (!*got) break;
    ++tracker_.datagrams;
    if (truncated) {
      ++tracker_.lines_bad;
      if (bad_log.Allow(now_ms)) spdlog::warn("tracker: datagram above {} bytes refused", kMaxDatagramBytes);
      continue;
    }
    for (std::string_view line : SplitLines(**got)) {
      Result<TrackerPose> pose = ParseTrackerLine(line, bounds);
      if (!pose.ok()) {
        ++tracker_.lines_bad;
        uint64_t suppressed = 0;
        if (bad_log.Allow(now_ms, &suppressed)) {
          spdlog::warn("tracker line refused ({}): {}{}", pose.error(), Printable(line),
                       suppressed > 0 ? " (and " + std::to_string(suppressed) + " more before)" : "");
        }
        continue;
      }
      ++tracker_.lines_ok;
      if (!pose->versioned && !unversioned_logged_) {
        unversioned_logged_ = true;
        spdlog::info("tracker: pose lines without \"version\", read as version {} (docs/tracker-protocol.md)",
                     kTrackerProtocolVersion);
      }
      Link& link = *links_[pose->robot - 1];
      if (link.pose && pose->t_ms < link.pose->t_ms) {
        ++tracker_.lines_stale;  // reordered on the way: keep the newer
        continue;
      }
      if (!link.pose) {
        spdlog::info("robot {}: first pose from the tracker ({:.3f}, {:.3f}, {:.3f} rad)", link.id, pose->x, pose->y,
                     pose->theta);
        driver_.SetVisible(link.index, true);
      }
      link.pose = *pose;
    }
  }
  for (const auto& link : links_) {
    if (!link->pose) continue;
    if (Status s = driver_.SetPose(link->index, {link->pose->x, link->pose->y, link->pose->theta}); !s.ok()) {
      // Cannot happen: ParseTrackerLine checks what SetPose checks.
      spdlog::error("robot {}: tracker pose refused by the world: {}", link->id, s.error());
    }
  }
}

void Bridge::Forward(const dds::MotionCommand& c) {
  if (Status s = command_socket_->Send(FormatCommandLine(c)); !s.ok()) {
    ++tracker_.forward_errors;
    if (forward_log_.Allow(NowMs())) spdlog::warn("forwarding robot {}'s command: {}", c.robot, s.error());
    return;
  }
  ++tracker_.commands_forwarded;
}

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
  heard_scratch_.clear();
  if (options_.radio_range_m > 0) {
    const auto& me = link.scratch.sense.perception.pose;
    auto gather = [&](const auto& round, auto& out, size_t bound, auto addressed) {
      for (const auto& m : round) {
        if (m.sender == index || !addressed(m.message.message) ||
            !(std::hypot(m.x - me.x, m.y - me.y) <= options_.radio_range_m)) {
          continue;
        }
        if (out.size() == bound) {
          ++radio_.overflowed;
          continue;
        }
        out.push_back(m.message);
      }
    };
    auto anyone = [](const auto&) { return true; };
    gather(radio_now_.beacons, heard_scratch_.beacons, dds::kMaxHeardBeacons, anyone);
    gather(radio_now_.queries, heard_scratch_.queries, dds::kMaxHeardQueries,
           [&](const ProofQuery& q) { return q.to == link.id; });
    gather(radio_now_.replies, heard_scratch_.replies, dds::kMaxHeardReplies, anyone);
    radio_.delivered += heard_scratch_.size();
  }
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
  if (options_.mode == Mode::kTracker) Forward(ZeroCommand(link.id, driver_.world().tick()));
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
  facts.tracker = tracker_;
  facts.radio = radio_;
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
