// Daemon: swarmd's shell around one Robot. It moves data between the core
// (robot/robot.h) and the outside: DDS topics in, DDS topics out, the state
// directory on disk, the log. It decides nothing about the mission itself.
//
// Each iteration: take the announcements, performance records, poses, sensor events and peer
// messages that arrived; step the Robot; persist its state if it changed
// (before anything is sent, so nothing the swarm heard of is lost in a
// crash); log what happened; publish the Robot's messages in the partition
// of the robot's current cell; now and then publish a RobotStatus.
//
// Tree distribution (docs/security.md, "Tree distribution"): a MissionHead
// (the operator's signed head, without the tree) that passes
// CheckHeadAnnouncement and names a tree the robot lacks starts a TreeFetch:
// chunks are asked of the operator's push process (an admitted operator
// credential) and of peers that beacon that root, each reply checked against
// the signed root before it is kept; a peer whose chunk is refused is a
// forger for this tree (never asked again, logged). Once whole, the tree is
// accepted by AcceptFetchedTree's rules (updates carry progress as
// announcements do), saved with its head (mission.head) and the head, not
// the tree, republished. Every robot serves chunks of the tree it holds,
// within ChunkServer's budgets, to robots that ask.
//
// Performance records (receipt/performance_record.h): for each operation it
// performs, the robot signs a record with its credential key at the step's
// time, persists it (records.bin) and publishes it; it keeps and republishes
// every other robot's record it can check (for the mission it holds), so
// that `swarmctl receipt collect` finds a record while any robot that heard
// it lives. A restart republishes them all.
// With injected link faults (testing: options.link_faults), peer messages
// pass through LinkFaults first and are written when due, on the wall clock.
//
// Time: until the bridge's first Perception arrives the robot runs on the
// wall clock; from then on it runs on the bridge's clock. Each Perception of
// tick t is one controller step at the tick's time, answered by a
// MotionCommand of tick t (in lockstep the bridge waits for it); messages
// from peers arriving between ticks are handled at once, at the last tick's
// time. Which Perceptions are stepped on, and which clock is followed when a
// restarted bridge's starts behind, is robot/bridge_clock.h's policy.
//
// Thread-safety: one thread runs the daemon; Stop() may be called from a
// signal handler's thread.
#ifndef SWARMPROOF_DAEMON_SWARMD_DAEMON_H_
#define SWARMPROOF_DAEMON_SWARMD_DAEMON_H_

#include <atomic>
#include <chrono>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <tuple>
#include <vector>

#include "crypto/ed25519.h"
#include "platform/dds/chunk_reply_writers.h"
#include "platform/dds/codec.h"
#include "platform/dds/sealed_codec.h"
#include "platform/dds/entities.h"
#include "platform/dds/trust_link.h"
#include "platform/file_system.h"
#include "robot/bridge_clock.h"
#include "robot/robot.h"
#include "daemon/swarmd/state_store.h"
#include "daemon/swarmd/tampering.h"
#include "sync/cells.h"
#include "sync/chunk_server.h"
#include "sync/tree_fetch.h"
#include "sync/link_faults.h"
#include "trust/seal.h"
#include "util/rate_limit.h"

namespace swarmproof {

struct DaemonOptions {
  RobotId id = 0;
  uint32_t domain = 0;
  dds::NetworkConfig network;
  Ed25519PublicKey operator_key{};
  // This robot's credential and keys (platform/credentials.h): what it seals
  // everything it sends with, and opens what is sent to it with.
  Identity identity;
  // Peers' credentials believed from the start (swarmd --roster), each
  // already checked against operator_key.
  std::vector<Credential> roster;
  std::string state_dir;
  // Where state_dir is: the operating system's file system, unless a test
  // passes another. REQUIRES: not null, outlives the daemon.
  FileSystem* fs = FileSystem::Default();
  Position start_position;
  double cell_size_m = 1.0;  // REQUIRES: >= sync.comm_range_m
  uint64_t tick_ms = 100;
  uint64_t status_ms = 500;
  // Also a RobotStatus every this much of the bridge's time (0: only
  // status_ms), so that a view's trajectories do not depend on how fast a
  // lockstep run goes.
  uint64_t status_sim_ms = 0;
  RobotConfig robot;
  LinkFaultConfig link_faults;  // testing: injected into outgoing peer messages
  // A world profile's loss (swarmctl run --profile): each received peer
  // message (or only each beacon) is discarded with this probability, as the
  // in-process bus loses each delivery. Seeded from robot.seed and id.
  double receive_loss = 0;
  bool receive_loss_beacons_only = false;
  // swarmd --radio bridge: beacons, queries and replies travel by the
  // bridge's radio (in the MotionCommand out, in Perceptions in: only from
  // robots in range), not on their topics, which this daemon then neither
  // writes nor reads; what arrives is stepped on with the next Perception.
  // The bridge must relay (sim-bridge --radio-range), or the robot hears no
  // peer. Injected link faults (link_faults) do not apply to the radio.
  bool beacons_via_bridge = false;
  // Testing: null for an honest robot (always, in swarmd); else the tampered
  // robot's behaviour (daemon/swarmd/tampering.h).
  std::shared_ptr<Tampering> tampering;
};

class Daemon {
 public:
  static Result<std::unique_ptr<Daemon>> Create(DaemonOptions options);

  // Runs until Stop(). Returns the process exit code.
  int Run();
  void Stop();

 private:
  explicit Daemon(DaemonOptions options, dds::Domain domain, StateStore store);
  Status Init();
  // Takes back the held mission and state. A corrupt file is reported and
  // the robot starts without it (peers prove what was lost); a file that
  // cannot be read fails the start, touching nothing, since running on would
  // overwrite what may still be good on disk.
  Status Restore();
  void Iterate(uint64_t now_ms);
  void TakeAnnouncements();
  // Checks, keeps and relays the records other robots published.
  void TakeRecords();
  // Signs and keeps the record of operation k, performed at `now_ms`.
  void RecordPerformance(uint64_t k, uint64_t now_ms);
  // Keeps `r` (persisted, then published) if it is not held yet.
  void KeepRecord(const SignedRecord& r, bool own);
  // Believes the credentials and revocations the operator signed; keeps and
  // republishes a newer revocation list.
  void TakeTrust();
  dds::Receiver Me() const;
  // Counts and logs samples that did not pass the sealed codec.
  template <typename Batch>
  void CountDropped(const Batch& batch, const char* what);
  // Fills `received` with the peer messages taken and points in->received
  // at them, so `received` must outlive the step.
  // `heard`: the beacons the bridge's radio brought with this iteration's
  // perceptions.
  void TakeInputs(RobotInput* in, std::vector<PeerMessage>* received, const dds::Radio& heard);
  // By the bridge's radio: seals the step's peer messages for the next
  // MotionCommands (the latest beacon; queries and replies in order, as many
  // as each command holds, at most kMaxRadioQueue of each waiting).
  void SealRadioMessages(const RobotOutput& out);
  // Takes from the queue what the next MotionCommand carries.
  dds::Radio NextRadio();
  // The credential of a query's or reply's addressee, or null (counted as
  // unsendable) while it is not known.
  const Credential* PeerCredential(const PeerMessage& m);
  // Whether a received message is lost to options_.receive_loss.
  bool Lost(bool beacon);
  void MoveTo(const Position& p);
  void Publish(const RobotOutput& out);
  void WritePeer(const PeerMessage& m);
  void ReleaseDelayed();
  void LogEvents(const RobotOutput& out);
  void NoteExchange(const SyncEvent& e, uint64_t now_ms);
  void PublishStatus();
  void AcceptMission(const MissionAnnouncement& a, const AnnouncementVerdict& verdict);
  // Notes an announcement or head refused, for RobotStatus, and publishes it.
  void Refused(uint64_t version, const Digest& root, const std::string& why);
  // What AcceptMission and AcceptHead share: the tree and the progress
  // carried over, persisted, logged.
  void AdoptTree(uint64_t version, const AnnouncementVerdict& verdict);
  // The held mission's version and root (held_ or held_head_); 0 and empty
  // when none.
  std::optional<HeldMission> Held() const;
  uint64_t HeldVersion() const;
  // Writes the held announcement or head again (for robots that missed it).
  void Republish();
  // Tree distribution (daemon/swarmd/tree_distribution.cc).
  Status InitTreeDistribution(const dds::Place& here);
  Status RestoreHead();
  void TakeHeads();
  void StartFetch(const HeadAnnouncement& a, std::optional<HeldMission> held, uint64_t wall_ms);
  // Offers `serial` as a source when it beacons the root being fetched.
  void OfferSource(uint64_t serial, const Digest& root);
  void PollFetch(uint64_t wall_ms);
  void TakeChunkReplies(uint64_t wall_ms);
  void ServeChunks(uint64_t wall_ms);
  void AcceptHead(const HeadAnnouncement& a, const AnnouncementVerdict& verdict);
  // Sends the robot's command for `p`; its acknowledgement of a delivery
  // only if `persisted` (the step's state is on disk).
  void AnswerPerception(const dds::PerceptionReport& p, uint64_t bridge_serial, const RobotOutput& out,
                        bool persisted);
  // Writes the held command once the command writer has matched a reader.
  void FlushHeldCommand();
  void WriteCommand(const dds::MotionCommand& c, const Credential& bridge);
  // The perceptions that opened this iteration, with their sealers' serials:
  // first those held back for their sender's credential (see held_perceptions_), then
  // the new ones.
  // With each, the beacons it brought (beacons_via_bridge only).
  void TakePerceptions(uint64_t wall_ms, std::vector<dds::PerceptionReport>* out, std::vector<uint64_t>* serials,
                       std::vector<dds::Radio>* heard);
  uint64_t NowMs() const;

  DaemonOptions options_;
  dds::Domain domain_;
  StateStore store_;
  Robot robot_;
  std::optional<MissionAnnouncement> held_;
  // The held mission's signed head, when it came as one (held_ is then unset).
  std::optional<HeadAnnouncement> held_head_;
  // A head checked and accepted for fetching, the fetch of its tree, and what
  // was held when it was checked (for AcceptFetchedTree's update rules).
  struct Fetching {
    HeadAnnouncement head;
    std::optional<HeldMission> held;
    TreeFetch fetch;
    uint64_t started_ms = 0;
  };
  std::optional<Fetching> fetching_;
  ChunkServer chunk_server_;
  uint64_t forged_chunks_ = 0;
  // The last announcement refused, for RobotStatus (what `swarmctl push` reads).
  uint64_t refused_version_ = 0;
  Digest refused_root_;
  std::string refused_reason_;
  Position position_;
  Cell cell_;
  std::atomic<bool> stop_{false};
  std::chrono::steady_clock::time_point start_;
  uint64_t last_status_ms_ = 0;
  uint64_t steps_ = 0;         // Iterate() calls, for the log
  uint64_t cell_changes_ = 0;  // MoveTo() into another cell, for the log
  // When the held announcement was last republished because a peer in range
  // beacons another root (it may have missed an update; DDS's transient-local
  // history alone did not always reach a robot restarted meanwhile).
  std::optional<uint64_t> republished_ms_;
  uint64_t garbled_ = 0;
  BridgeClock clock_;  // the wall's until the first Perception, then the bridge's
  uint64_t finished_ms_ = 0;
  std::vector<uint64_t> accepted_at_ms_;  // robot time of each proof accepted, the first kMaxAcceptedTimes
  // For `swarmctl view` (RobotStatus): the heading from the last Perception,
  // the robot's time, peers suspended, and the latest proofs judged.
  double theta_ = 0;
  uint64_t now_ms_ = 0;
  uint64_t last_status_sim_ms_ = 0;
  uint64_t suspensions_ = 0;
  uint64_t exchanges_total_ = 0;
  std::deque<dds::StatusReport::Exchange> exchanges_;  // the latest kMaxStatusExchanges
  std::vector<uint64_t> sent_at_ms_;      // robot time of each proof sent, the first kMaxAcceptedTimes
  std::vector<uint32_t> sent_bytes_;      // and its proof bytes
  uint64_t sent_recorded_ = 0;            // proofs sent that the two above have seen
  std::optional<LinkFaults> link_faults_;  // set when options_.link_faults.any()
  world::Rng loss_rng_;                     // options_.receive_loss's draws
  uint64_t lost_ = 0;                       // received messages discarded by it
  Sealer sealer_;
  Keyring keyring_;
  uint64_t refused_ = 0;      // samples that failed the trust boundary
  // Log lines of what an outsider can send in floods: a few per window,
  // each with the count so far.
  RateLimiter refused_log_;
  RateLimiter garbled_log_;
  std::map<std::string, RateLimiter> garbled_logs_;  // by kind of sample: CountDropped's `what`
  RateLimiter rejected_log_;  // announcements and heads refused
  uint64_t rejected_ = 0;
  // Refusals that publish a status at once (Refused()): one per 100 ms.
  RateLimiter refusal_status_{1, 100};
  uint64_t unsendable_ = 0;   // messages to robots whose credential is not known yet
  uint64_t seal_bytes_sent_ = 0;  // what the seals added to the core's wire bytes
  // Perceptions from a sender whose credential had not arrived yet: the
  // bridge's credential and its first perception travel on different topics
  // and may arrive in either order, and a robot that dropped its first
  // perception would miss a lockstep tick. Each is tried again, after the
  // credentials of the next iterations, for kHoldMs; at most kMaxHeld are
  // kept (an outsider's stream of them only ever costs this much).
  struct HeldPerception {
    uint32_t robot = 0;
    Seal seal;
    std::vector<uint8_t> box;
    dds::Radio heard;
    uint64_t held_at_ms = 0;
  };
  // beacons_via_bridge: what the next MotionCommands carry, and counts of
  // messages sent, heard and dropped from a full queue that way (logged at
  // stop).
  static constexpr size_t kMaxRadioQueue = 256;
  std::optional<dds::SealedBeacon> radio_beacon_;
  std::deque<dds::SealedQuery> radio_queries_;
  std::deque<dds::SealedReply> radio_replies_;
  uint64_t radio_sent_ = 0;
  uint64_t radio_heard_ = 0;
  uint64_t radio_dropped_ = 0;
  static constexpr size_t kMaxHeld = 8;
  static constexpr uint64_t kHoldMs = 2000;
  std::vector<HeldPerception> held_perceptions_;
  // The newest command, while no reader of our commands is matched: the
  // bridge's is discovered after its Perception writer when a hundred
  // processes discover each other at once, and a command written before
  // is lost (volatile), which in lockstep costs the bridge its whole answer
  // timeout. Its radio messages stay queued until it is written.
  struct HeldCommand {
    dds::MotionCommand command;
    uint64_t bridge_serial = 0;
    uint64_t held_at_ms = 0;
  };
  std::optional<HeldCommand> held_command_;
  // Performance records held (own and relayed), by (root, robot, operation),
  // and others' records heard before any mission was (checked once one is;
  // at most kMaxPendingRecords, the oldest dropped).
  std::vector<SignedRecord> records_;
  std::set<std::tuple<std::string, uint32_t, uint64_t>> record_keys_;
  std::deque<SignedRecord> pending_records_;
  static constexpr size_t kMaxPendingRecords = 256;
  bool state_unsaved_ = false;          // the last save failed: no acknowledgement until one succeeds
  std::set<std::string> acknowledged_;  // deliveries acknowledged, for logging each once

  // Declared after domain_ so that they are destroyed before it.
  std::optional<dds::Topic<swarmproof_wire_Beacon>> beacon_topic_;
  std::optional<dds::Topic<swarmproof_wire_ProofQuery>> query_topic_;
  std::optional<dds::Topic<swarmproof_wire_ProofReply>> reply_topic_;
  std::optional<dds::Topic<swarmproof_wire_MissionAnnouncement>> mission_topic_;
  std::optional<dds::Topic<swarmproof_wire_Pose>> pose_topic_;
  std::optional<dds::Topic<swarmproof_wire_SensorEvent>> sensor_topic_;
  std::optional<dds::Topic<swarmproof_wire_RobotStatus>> status_topic_;
  std::optional<dds::Topic<swarmproof_wire_Perception>> perception_topic_;
  std::optional<dds::Topic<swarmproof_wire_MotionCommand>> command_topic_;
  std::optional<dds::Writer<swarmproof_wire_MotionCommand>> command_writer_;
  std::optional<dds::Reader<swarmproof_wire_Perception>> perception_reader_;
  std::optional<dds::Writer<swarmproof_wire_Beacon>> beacon_writer_;
  std::optional<dds::Writer<swarmproof_wire_ProofQuery>> query_writer_;
  std::optional<dds::Writer<swarmproof_wire_ProofReply>> reply_writer_;
  std::optional<dds::Writer<swarmproof_wire_MissionAnnouncement>> mission_writer_;
  std::optional<dds::Writer<swarmproof_wire_RobotStatus>> status_writer_;
  std::optional<dds::Reader<swarmproof_wire_Beacon>> beacon_reader_;
  std::optional<dds::Reader<swarmproof_wire_ProofQuery>> query_reader_;
  std::optional<dds::Reader<swarmproof_wire_ProofReply>> reply_reader_;
  std::optional<dds::Reader<swarmproof_wire_MissionAnnouncement>> mission_reader_;
  std::optional<dds::Reader<swarmproof_wire_Pose>> pose_reader_;
  std::optional<dds::Reader<swarmproof_wire_SensorEvent>> sensor_reader_;
  std::optional<dds::TrustLink> trust_;
  std::optional<dds::Topic<swarmproof_wire_PerformanceRecord>> record_topic_;
  std::optional<dds::Writer<swarmproof_wire_PerformanceRecord>> record_writer_;
  std::optional<dds::Reader<swarmproof_wire_PerformanceRecord>> record_reader_;
  std::optional<dds::Topic<swarmproof_wire_MissionHead>> head_topic_;
  std::optional<dds::Writer<swarmproof_wire_MissionHead>> head_writer_;
  std::optional<dds::Reader<swarmproof_wire_MissionHead>> head_reader_;
  std::optional<dds::Topic<swarmproof_wire_ChunkRequest>> chunk_request_topic_;
  std::optional<dds::Writer<swarmproof_wire_ChunkRequest>> chunk_request_writer_;
  std::optional<dds::Reader<swarmproof_wire_ChunkRequest>> chunk_request_reader_;
  std::optional<dds::Topic<swarmproof_wire_ChunkReply>> chunk_reply_topic_;
  std::optional<dds::ChunkReplyWriters> chunk_reply_writers_;
  std::optional<dds::Reader<swarmproof_wire_ChunkReply>> chunk_reply_reader_;
  std::optional<dds::WaitSet> waitset_;
};

}  // namespace swarmproof

#endif  // SWARMPROOF_DAEMON_SWARMD_DAEMON_H_
