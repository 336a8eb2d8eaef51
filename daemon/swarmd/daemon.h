// Daemon: swarmd's shell around one Robot. It moves data between the core
// (robot/robot.h) and the outside: DDS topics in, DDS topics out, the state
// directory on disk, the log. It decides nothing about the mission itself.
//
// It is a composition of parts, each owning its endpoints and state
// (docs/architecture.md, "Processes built from parts"): the PeerLink
// (beacons, queries, replies), the BridgeLink (perceptions and commands, the
// bridge's clock), the RecordBook (performance records), the StatusReporter
// (RobotStatus), the TrustLink (credentials, revocations) and the
// DropCounter. The Daemon itself holds the Robot, the state store and the
// mission: announcements, heads, and the fetch and serving of a tree in
// chunks (tree_distribution.cc).
//
// Each iteration: flush a held answer; take credentials, announcements,
// heads, chunks and records; take this tick's Perception and the peer
// messages; step the Robot; persist its state if it changed (before
// anything is sent, so nothing the swarm heard of is lost in a crash);
// answer the Perception; record what was performed; log; send the Robot's
// messages; now and then publish a RobotStatus.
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
#include "daemon/swarmd/bridge_link.h"
#include "daemon/swarmd/drop_counter.h"
#include "daemon/swarmd/peer_link.h"
#include "daemon/swarmd/record_book.h"
#include "daemon/swarmd/state_store.h"
#include "daemon/swarmd/status_reporter.h"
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
  // Believes the credentials and revocations the operator signed; keeps and
  // republishes a newer revocation list.
  void TakeTrust();
  dds::Receiver Me() const;
  // Fills `received` with the peer messages taken and points in->received
  // at them, so `received` must outlive the step; takes the poses and sensor
  // readings too. `heard`: what the bridge's radio brought with this
  // iteration's perceptions.
  void TakeInputs(RobotInput* in, std::vector<PeerMessage>* received, const dds::Radio& heard, uint64_t wall_ms);
  void MoveTo(const Position& p);
  void LogEvents(const RobotOutput& out);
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
  Position position_;
  Cell cell_;
  std::atomic<bool> stop_{false};
  std::chrono::steady_clock::time_point start_;
  uint64_t steps_ = 0;         // Iterate() calls, for the log
  uint64_t cell_changes_ = 0;  // MoveTo() into another cell, for the log
  // When the held announcement was last republished because a peer in range
  // beacons another root (it may have missed an update; DDS's transient-local
  // history alone did not always reach a robot restarted meanwhile).
  std::optional<uint64_t> republished_ms_;
  // For RobotStatus: the heading from the last Perception, and the robot's
  // time when it follows the bridge's clock (0 before).
  double theta_ = 0;
  uint64_t now_ms_ = 0;
  Sealer sealer_;
  Keyring keyring_;
  DropCounter drops_;  // samples refused at the trust boundary or garbled, by every part
  RateLimiter rejected_log_;  // announcements and heads refused
  uint64_t rejected_ = 0;

  bool state_unsaved_ = false;          // the last save failed: no acknowledgement until one succeeds

  // The parts, and the mission's endpoints; declared after domain_ so that
  // they are destroyed before it.
  std::optional<PeerLink> peers_;
  std::optional<BridgeLink> bridge_;
  std::optional<dds::Topic<swarmproof_wire_MissionAnnouncement>> mission_topic_;
  std::optional<dds::Writer<swarmproof_wire_MissionAnnouncement>> mission_writer_;
  std::optional<StatusReporter> status_;
  std::optional<dds::Reader<swarmproof_wire_MissionAnnouncement>> mission_reader_;
  std::optional<dds::TrustLink> trust_;
  std::optional<RecordBook> records_;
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
