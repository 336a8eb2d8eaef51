// Bridge: the sim-bridge process's main object. It owns the WORLD and
// nothing else (it never sees the mission tree): it tells each robot over
// DDS what it senses (Perception), takes back what each robot does
// (MotionCommand), applies the actions to the world and advances it. Three
// modes:
//
//   lockstep  (default) tick t: publish Perception(t) to every robot; wait
//             until every answering robot has sent MotionCommand(tick = t),
//             or answer_timeout; apply the actions in robot order; Step.
//             As fast as the robots answer. See "Lockstep protocol" below.
//   realtime  (--speed X) one tick every tick_ms / X wall ms, with the latest
//             command each robot sent; no waiting.
//   tracker   (--tracker) the real set-up: poses come from a motion tracker
//             as JSON lines over UDP (sim-bridge/tracker_line.h) and are put
//             into the world each tick (no kinematics); Perceptions and
//             actions as in realtime; every MotionCommand is forwarded as a
//             JSON line over UDP to the robots' motor driver.
//
// Lockstep protocol (what swarmd must do):
//   1. Start-up: the bridge waits (up to wait_robots_ms) until, for every
//      robot N, its Perception writer in "robot.N" has matched a reader and
//      its MotionCommand reader in "robot.N" has matched a writer. Robots not
//      matched by then start as "not answering".
//   2. Tick t: the bridge writes Perception{robot N, tick t, time_ms =
//      t * tick_ms, ...} to every robot (answering or not), at once in
//      parallel mode, or robot by robot in sequential mode (--sequential:
//      robot N+1 is sensed after robot N's action, exactly the in-process
//      runner's order).
//   3. Robot N answers with MotionCommand{robot N, tick t, ...}, written in
//      "robot.N". The robot field must equal N (else the sample is refused);
//      a tick above t is ignored; a tick below t (stale) is ignored, except
//      that it brings a not-answering robot back.
//   4. The bridge waits for the answers of the answering robots only, up to
//      answer_timeout_ms after it wrote Perception(t) (in sequential mode,
//      after it wrote that robot's). A robot that misses the deadline gets a
//      zero command (v = omega = 0, no action) for t and is marked not
//      answering: it is no longer waited for, so a dead robot cannot stall
//      the swarm. Any later answer (tick <= current tick) marks it answering
//      again: it is used if its tick is the current one, and waited for from
//      then on. Both transitions are logged.
//   5. Actions are applied in robot order (take, release, drop, stop at the
//      point with World::StopAt's 0.05 m tolerance), then World::Step with
//      the commands; t + 1. One answer per robot and tick: the first counts.
//   Steps 3 and 4 (which robots answer, which commands count) are decided by
//   LockstepTracker (lib/lockstep/lockstep_tracker.h), on the bridge's
//   milliseconds since Run() started; the bridge moves the samples and logs.
//
// The radio (--radio-range, sim-bridge/README.md): the beacons, queries and
// replies robots put in their commands of one round (lockstep: tick t; real
// time: since the last Perceptions) go, in the Perceptions of the next, to
// the other robots within range of where their senders were when the bridge
// took them (a query only to its addressee); only what TakeRadio checks as
// the commanding robot's is kept.
//
// Checkpoints (--checkpoint, sim-bridge/checkpoint.h): written after a
// tick's Step and before the next Perception, every checkpoint_every ticks,
// after any tick with an action the world accepted, and on exit; --resume
// restores the world, the driver's memory and the counters from one before
// the first tick, and the loop carries on from its tick.
//
// Invariants: the world advances only in Run's loop; a command's action is
// applied at most once; a robot's answer is taken only from its own
// partition and only with its own id; a dead robot is never driven by a
// stale command (in realtime, a robot silent for answer_timeout_ms gets zero
// motion); the record (if asked for) is written on every way out of Run.
//
// Thread-safety: Run() on one thread; Stop() from anywhere, including a
// signal handler (it only sets an atomic flag; the loop looks at it at least
// every 100 ms).
#ifndef SWARMPROOF_SIM_BRIDGE_BRIDGE_H_
#define SWARMPROOF_SIM_BRIDGE_BRIDGE_H_

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "lockstep/lockstep_tracker.h"
#include "platform/dds/codec.h"
#include "platform/dds/config.h"
#include "platform/dds/sealed_codec.h"
#include "platform/dds/entities.h"
#include "platform/dds/trust_link.h"
#include "platform/file_system.h"
#include "sim-bridge/radio_relay.h"
#include "sim-bridge/tracker_line.h"
#include "sim-bridge/tracker_link.h"
#include "sim-bridge/udp.h"
#include "sim-bridge/world_driver.h"
#include "trust/seal.h"
#include "util/rate_limit.h"
#include "util/result.h"

namespace swarmproof::bridge {

enum class Mode { kLockstep, kRealtime, kTracker };
std::string_view ModeName(Mode mode);

// What to do with an existing checkpoint at start (sim-bridge/checkpoint.h).
enum class Resume {
  kNo,        // start fresh (the file is overwritten by the first checkpoint)
  kRequired,  // carry on from it; a missing or refused file is an error: exit
  kOrFresh,   // carry on from it if it is there and sound; otherwise (a
              // refused file is reported and moved aside to FILE.corrupt)
              // start fresh
};
// In either resuming mode a checkpoint that cannot be read (an I/O error,
// not a refusal) is an error: exit, leaving it in place, since starting
// fresh would overwrite a file that may be sound.

struct BridgeOptions {
  uint32_t domain = 0;
  // The bridge's credential and keys (platform/credentials.h) and the
  // operator whose credentials it believes: perceptions are boxed to each
  // robot's credential, and only commands sealed by that robot count.
  Identity identity;
  Ed25519PublicKey operator_key{};
  // The participants' credentials believed from the start (sim-bridge
  // --roster); the robots, given the same roster, believe the bridge's, so
  // the start does not wait for them to acknowledge it over DDS.
  std::vector<Credential> roster;
  dds::NetworkConfig network;
  WorldSetup world;
  std::string mission_kind = "foraging";  // for the record: what the world was set up for
  Mode mode = Mode::kLockstep;
  bool sequential = false;     // lockstep: serve robots one at a time, in order
  double speed = 1.0;          // realtime and tracker: wall ms per tick = tick_ms / speed
  uint64_t time_cap_ms = 5100 * 1000;  // exact; WorldConfig's cap is whole seconds
  uint32_t answer_timeout_ms = 2000;
  uint32_t wait_robots_ms = 60000;
  std::string record_path;     // empty: no record
  uint64_t record_every = 10;  // ticks between trajectory samples
  std::optional<uint64_t> max_ticks;
  uint64_t status_every = 10;  // ticks between WorldStatus samples
  std::string checkpoint_path;     // empty: no checkpoints
  uint64_t checkpoint_every = 50;  // ticks; also after any tick with an accepted action, and on exit
  Resume resume = Resume::kNo;
  // The radio (swarmd --radio bridge): a beacon a robot puts in its
  // MotionCommand goes, in the Perceptions of the next round, to every other
  // robot within this range (m) of where the sender was when the bridge took
  // it, as the in-process bus delivers (lib/sim/swarm_sim.h). 0: no radio.
  double radio_range_m = 0;
  HostPort tracker_listen{"127.0.0.1", 7900};
  HostPort command_to{"127.0.0.1", 7901};
  // Where the checkpoint and the record are read and written: the operating
  // system's, unless a test passes another. REQUIRES: not null, outlives the
  // bridge.
  FileSystem* fs = FileSystem::Default();
};

// Per robot counters, for logs and the record.
struct RobotCounters {
  uint64_t answers = 0;    // commands used (lockstep: tick == current)
  uint64_t stale = 0;      // commands for an earlier tick, ignored
  uint64_t ahead = 0;      // commands for a later tick, ignored
  uint64_t refused = 0;    // samples the codec or the trust boundary refused, or with another robot's id
  uint64_t timeouts = 0;   // times it was marked not answering
  uint64_t comebacks = 0;  // times it answered again after that
  uint64_t action_failures = 0;  // actions the world refused
};


class Bridge {
 public:
  static Result<std::unique_ptr<Bridge>> Create(BridgeOptions options);
  ~Bridge();

  // Runs until the time cap, max_ticks or Stop(); writes the checkpoint and
  // the record. Returns the process exit code: 0, or 1 when the record or
  // the last checkpoint could not be written.
  int Run();
  // Async-signal-safe: a store to a lock-free atomic.
  void Stop() { stop_.store(true, std::memory_order_relaxed); }
  static_assert(std::atomic<bool>::is_always_lock_free);

 private:
  struct Link;
  using Clock = std::chrono::steady_clock;

  explicit Bridge(BridgeOptions options, WorldDriver driver);
  Status Open();

  bool ShouldEnd() const;
  // How many robots joined (matched, enrolled) by --wait-robots-ms.
  size_t WaitForRobots();
  void RunLockstep();
  void RunRealtime();
  // Lockstep: publish to, wait for and apply the actions of the robots in
  // `group` (all robots, or one in sequential mode). False if stopped.
  bool Serve(const std::vector<size_t>& group);
  std::vector<dds::MotionCommand> TakeCommands(Link& link, uint64_t now_ms);
  bool Screened(Link& link, const dds::MotionCommand& command, const LockstepTracker::Taken& taken, uint64_t tick,
                uint64_t now_ms);
  void DrainLockstep();
  void DrainRealtime(Clock::time_point now);
  void Publish(size_t index);
  // Believes the credentials and revocations the operator signed.
  void TakeTrust();
  void PublishStatus();
  // What the bridge does when answers_ says robot `index` stopped answering,
  // or answers again (its command for `tick`).
  void StoppedAnswering(size_t index, const std::string& why);
  void AnswersAgain(size_t index, uint64_t tick);
  void ApplyAction(size_t index, const dds::MotionCommand& command);
  Status WriteRecord(const std::string& stopped_by) const;
  // Restores the world, the driver's memory and the counters from the
  // checkpoint file, as options_.resume says.
  Status ResumeFromCheckpoint();
  // After a Step: a checkpoint if one is due (see checkpoint.h).
  void CheckpointIfDue();
  Status WriteCheckpoint();
  // Milliseconds since Run() started: the rate limiters' and answers_' time.
  uint64_t NowMs() const;
  uint64_t MsSinceStart(Clock::time_point t) const;

  BridgeOptions options_;
  WorldDriver driver_;
  LockstepTracker answers_;  // which robots answer, which commands count
  std::atomic<bool> stop_{false};

  // DDS, in dependency order: the domain outlives the topics, which outlive
  // the endpoints (links_), destroyed first.
  std::optional<dds::Domain> domain_;
  std::optional<dds::Topic<swarmproof_wire_Perception>> perception_topic_;
  std::optional<dds::Topic<swarmproof_wire_MotionCommand>> command_topic_;
  std::optional<dds::Topic<swarmproof_wire_WorldStatus>> status_topic_;
  std::optional<dds::Writer<swarmproof_wire_WorldStatus>> status_writer_;
  std::optional<dds::TrustLink> trust_;
  std::optional<dds::WaitSet> waitset_;
  std::vector<std::unique_ptr<Link>> links_;

  std::optional<TrackerLink> tracker_;  // tracker mode only

  bool world_changed_ = false;     // an action changed the world since the last checkpoint
  std::vector<uint64_t> resumed_at_ticks_;
  RateLimiter checkpoint_log_;
  uint32_t answering_last_tick_ = 0;
  Clock::time_point started_;
  // When the wait for the robots ended (the world's first tick): the wall
  // time before it is discovery's, after it the world's (the record's
  // robots_matched_s and world_wall_s).
  std::optional<Clock::time_point> world_started_;
  dds::Radio heard_scratch_;  // one robot's share of the radio's round, reused
  Sealer sealer_;
  Keyring keyring_;
  uint64_t trust_refused_ = 0;  // credentials, revocations and samples refused at the trust boundary
  RateLimiter trust_log_;
  RadioRelay radio_;  // after the keyring, which it checks beacons with
};

}  // namespace swarmproof::bridge

#endif  // SWARMPROOF_SIM_BRIDGE_BRIDGE_H_
