// PeerLink: how swarmd talks to the other robots: beacons, proof queries and
// proof replies, either on their DDS topics (each sealed by the sealed
// codec: beacons signed, queries and replies MACed to their addressee) or by
// the bridge's radio (sealed alike, carried in the next MotionCommands and
// heard in Perceptions: swarmd --radio bridge), never both.
//
// Owns: the Beacon, ProofQuery and ProofReply topics, writers and readers
// (only the beacon reader by the radio), their partitions as the robot
// moves between cells;
// the radio's queue; injected link faults (testing) and the world profile's
// receive loss with its seeded random stream; what the seals added to the
// core's wire bytes.
// May touch: the sealer and the keyring it is given (sealing, opening,
// peers' credentials), the drop counter.
#ifndef SWARMPROOF_DAEMON_SWARMD_PEER_LINK_H_
#define SWARMPROOF_DAEMON_SWARMD_PEER_LINK_H_

#include <cstdint>
#include <deque>
#include <optional>
#include <utility>
#include <vector>

#include "daemon/swarmd/drop_counter.h"
#include "daemon/swarmd/tampering.h"
#include "platform/dds/entities.h"
#include "platform/dds/sealed_codec.h"
#include "robot/robot.h"
#include "sync/cells.h"
#include "sync/link_faults.h"
#include "trust/seal.h"
#include "util/rng.h"

namespace swarmproof {

class PeerLink {
 public:
  struct Config {
    bool via_bridge = false;         // the bridge's radio, no peer topics
    LinkFaultConfig link_faults;     // testing: injected into outgoing messages (topics only)
    double receive_loss = 0;         // each received message (or beacon) lost with this probability
    bool receive_loss_beacons_only = false;
    uint64_t loss_seed = 0;
  };
  // REQUIRES: `participant`, `sealer`, `keyring` and `drops` outlive the link.
  static Result<PeerLink> Open(const dds::Participant& participant, const dds::Place& here, const Config& config,
                               Sealer* sealer, Keyring* keyring, DropCounter* drops);

  // The peer messages that arrived on the topics and, by the radio, `heard`,
  // appended to `received`, after the receive loss. Returns each beacon's
  // sealer and root, lost or not (a possible source of a tree being fetched).
  std::vector<std::pair<uint64_t, Digest>> Take(const dds::Receiver& me, const dds::Radio& heard,
                                                std::vector<PeerMessage>* received, uint64_t wall_ms);
  // By the radio: seals a step's messages into the queue NextRadio()
  // empties (at most kMaxRadioQueue queries and replies wait, the oldest
  // dropped first). Nothing on the topics.
  void QueueForRadio(const RobotOutput& out);
  // On the topics: writes a step's messages (through the link faults, if
  // any), then those the link faults hold that are due. Nothing by the radio.
  void Send(const RobotOutput& out, uint64_t wall_ms);
  std::optional<uint64_t> NextDueMs() const;
  // Wakes `waitset` when a query or reply arrives on the topics (beacons do
  // not wake the loop: they are only stepped on, and a step comes with each
  // perception or tick; woken by every beacon, a daemon that hears a whole
  // swarm stepped once per beacon too, docs/scale.md).
  Status AttachTo(dds::WaitSet& waitset);

  // By the radio: what the next MotionCommand carries (the latest beacon;
  // queries and replies in order, as many as a command holds), and then
  // whether that command was written.
  dds::Radio NextRadio();
  void RadioWritten(size_t messages, bool ok);

  // The robot is now in cell `c`: the endpoints the contract puts in cells
  // follow it (Cyclone 0.10 cannot repartition in place: they are made anew,
  // and every participant hears of it, so only those move).
  void MoveTo(const Cell& c, RobotId id);

  // The writers a tampered robot may write raw samples to (all null by the radio).
  PeerWriters writers();
  uint64_t seal_bytes_sent() const { return seal_bytes_sent_; }
  // What it did, for the log at stop.
  void LogSummary() const;

 private:
  PeerLink(const Config& config, Sealer* sealer, Keyring* keyring, DropCounter* drops);
  void Write(const PeerMessage& m);
  void SealForRadio(const PeerMessage& m);
  // The credential of a query's or reply's addressee, or null (counted as
  // unsendable) while it is not known.
  const Credential* Addressee(const PeerMessage& m);
  // Whether a received message is lost to the profile's receive loss.
  bool Lost(bool beacon);

  static constexpr size_t kMaxRadioQueue = 256;
  Config config_;
  Sealer* sealer_;
  Keyring* keyring_;
  DropCounter* drops_;
  std::optional<LinkFaults> link_faults_;
  world::Rng loss_rng_;
  uint64_t lost_ = 0;
  uint64_t unsendable_ = 0;
  uint64_t seal_bytes_sent_ = 0;
  std::optional<dds::SealedBeacon> radio_beacon_;
  std::deque<dds::SealedQuery> radio_queries_;
  std::deque<dds::SealedReply> radio_replies_;
  uint64_t radio_sent_ = 0;
  uint64_t radio_heard_ = 0;
  uint64_t radio_dropped_ = 0;
  // Declared last: the endpoints go before the state they serve.
  std::optional<dds::Topic<swarmproof_wire_Beacon>> beacon_topic_;
  std::optional<dds::Topic<swarmproof_wire_ProofQuery>> query_topic_;
  std::optional<dds::Topic<swarmproof_wire_ProofReply>> reply_topic_;
  std::optional<dds::Writer<swarmproof_wire_Beacon>> beacon_writer_;
  std::optional<dds::Writer<swarmproof_wire_ProofQuery>> query_writer_;
  std::optional<dds::Writer<swarmproof_wire_ProofReply>> reply_writer_;
  std::optional<dds::Reader<swarmproof_wire_Beacon>> beacon_reader_;
  std::optional<dds::Reader<swarmproof_wire_ProofQuery>> query_reader_;
  std::optional<dds::Reader<swarmproof_wire_ProofReply>> reply_reader_;
};

}  // namespace swarmproof

#endif  // SWARMPROOF_DAEMON_SWARMD_PEER_LINK_H_
