// BridgeLink: swarmd's side of the bridge (the sim-bridge's world or a
// motion tracker): Perceptions in, each stepped on at most once and
// answered by a MotionCommand of its tick; poses and sensor events in (a
// tracker's, `swarmctl inject`'s).
//
// Time: until the bridge's first Perception the robot runs on the wall
// clock, from then on on the bridge's. Which Perceptions are stepped on, and
// which clock is followed when a restarted bridge's starts behind, is
// robot/bridge_clock.h's policy; this part applies it.
//
// Owns: the Perception, MotionCommand, Pose and SensorEvent topics and
// endpoints (in the robot's own partition); the bridge clock; Perceptions
// held for their sender's credential; the answer held until a reader of
// the commands is matched; which deliveries were acknowledged (logged once).
// May touch: the sealer and keyring it is given, the drop counter, and the
// peer link's radio queue (what a command carries by the radio).
#ifndef SWARMPROOF_DAEMON_SWARMD_BRIDGE_LINK_H_
#define SWARMPROOF_DAEMON_SWARMD_BRIDGE_LINK_H_

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "daemon/swarmd/drop_counter.h"
#include "daemon/swarmd/peer_link.h"
#include "daemon/swarmd/tampering.h"
#include "platform/dds/entities.h"
#include "platform/dds/sealed_codec.h"
#include "robot/bridge_clock.h"
#include "robot/robot.h"
#include "trust/seal.h"

namespace swarmproof {

class BridgeLink {
 public:
  // REQUIRES: everything pointed to outlives the link; `tampering` may be null.
  static Result<BridgeLink> Open(const dds::Participant& participant, RobotId id, bool via_bridge, Sealer* sealer,
                                 Keyring* keyring, DropCounter* drops, Tampering* tampering);
  // Wakes `waitset` when a Perception, pose or sensor event arrives.
  Status AttachTo(dds::WaitSet& waitset);

  // This iteration's tick: the newest Perception the clock accepts, the
  // serial of the bridge that sealed it, and what the radio brought with
  // every accepted one (a skipped tick's messages are still news).
  struct Tick {
    std::optional<dds::PerceptionReport> perception;
    uint64_t bridge_serial = 0;
    dds::Radio heard;
  };
  Tick TakeTick(const dds::Receiver& me, uint64_t wall_ms);
  // The poses taken, oldest first; and the sensor readings taken, appended.
  std::vector<Position> TakePoses(const dds::Receiver& me, uint64_t wall_ms);
  void TakeSensed(const dds::Receiver& me, std::vector<std::string>* sensed, uint64_t wall_ms);

  // Answers `p` with the step's command to the bridge that sent it, boxed;
  // its acknowledgement of a delivery only if `persisted` (the step's state
  // is on disk). `progress`: (i, n) for the log.
  void Answer(const dds::PerceptionReport& p, uint64_t bridge_serial, const RobotOutput& out, bool persisted,
              std::pair<uint64_t, uint64_t> progress, PeerLink& peers, uint64_t wall_ms);
  // Writes the held answer once a reader of the commands has matched.
  void FlushHeld(PeerLink& peers, uint64_t wall_ms);
  bool holding() const { return held_command_.has_value(); }

  uint64_t Now(uint64_t wall_ms) const { return clock_.Now(wall_ms); }
  bool following_bridge() const { return clock_.following_bridge(); }

 private:
  BridgeLink(RobotId id, bool via_bridge, Sealer* sealer, Keyring* keyring, DropCounter* drops, Tampering* tampering)
      : id_(id), via_bridge_(via_bridge), sealer_(sealer), keyring_(keyring), drops_(drops), tampering_(tampering) {}
  // The perceptions that opened, with their sealers' serials: first those
  // held back for their sender's credential, then the new ones; with each,
  // what it carried by the radio.
  void TakePerceptions(const dds::Receiver& me, uint64_t wall_ms, std::vector<dds::PerceptionReport>* out,
                       std::vector<uint64_t>* serials, std::vector<dds::Radio>* heard);
  void WriteCommand(const dds::MotionCommand& c, const Credential& bridge, PeerLink& peers);

  RobotId id_;
  bool via_bridge_;
  Sealer* sealer_;
  Keyring* keyring_;
  DropCounter* drops_;
  Tampering* tampering_;
  BridgeClock clock_;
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
  std::set<std::string> acknowledged_;  // deliveries acknowledged, for logging each once
  // Declared last: the endpoints go before the state they serve.
  std::optional<dds::Topic<swarmproof_wire_Perception>> perception_topic_;
  std::optional<dds::Topic<swarmproof_wire_MotionCommand>> command_topic_;
  std::optional<dds::Topic<swarmproof_wire_Pose>> pose_topic_;
  std::optional<dds::Topic<swarmproof_wire_SensorEvent>> sensor_topic_;
  std::optional<dds::Reader<swarmproof_wire_Perception>> perception_reader_;
  std::optional<dds::Writer<swarmproof_wire_MotionCommand>> command_writer_;
  std::optional<dds::Reader<swarmproof_wire_Pose>> pose_reader_;
  std::optional<dds::Reader<swarmproof_wire_SensorEvent>> sensor_reader_;
};

}  // namespace swarmproof

#endif  // SWARMPROOF_DAEMON_SWARMD_BRIDGE_LINK_H_
