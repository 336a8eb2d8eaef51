// Tampering: the seam through which a test-only program turns a Daemon into
// an attacker (tests/tampered-robot: swarmd-tampered). swarmd never installs
// one, and links no attack code: the build refuses production code that
// depends on the test-only component (cmake/swarmproof.cmake).
//
// A Tampering replaces the robot's step and may write raw samples of its own
// (samples the codec would refuse, say) straight to the peer topics. The
// daemon around it stays the honest one: the same DDS, state and logs.
//
// Thread-safety: called from the daemon's thread only.
#ifndef SWARMPROOF_DAEMON_SWARMD_TAMPERING_H_
#define SWARMPROOF_DAEMON_SWARMD_TAMPERING_H_

#include <cstdint>
#include <string>

#include "merkle/chunk_proof.h"
#include "platform/dds/entities.h"
#include "platform/dds/topics.h"
#include "robot/robot.h"

namespace swarmproof {

// The daemon's writers of the peer topics, in the robot's current cell.
struct PeerWriters {
  // All three null with swarmd --radio bridge (no peer topics).
  dds::Writer<swarmproof_wire_Beacon>* beacon = nullptr;
  dds::Writer<swarmproof_wire_ProofQuery>* query = nullptr;
  dds::Writer<swarmproof_wire_ProofReply>* reply = nullptr;
};

class Tampering {
 public:
  virtual ~Tampering() = default;

  // The configuration the tampered robot runs with, from the honest one.
  virtual RobotConfig Configure(RobotConfig config) const { return config; }
  // One step in place of robot.Step(in, out).
  virtual void Step(Robot& robot, const RobotInput& in, RobotOutput* out) = 0;
  // After each step's messages are sent (the robot holds a mission).
  virtual void AfterPublish(const PeerWriters& writers, const Robot& robot, const Position& at, uint64_t wall_ms) {
    (void)writers, (void)robot, (void)at, (void)wall_ms;
  }
  // After the robot's MotionCommand carrying `action` was written to the
  // bridge, before the next Perception is taken.
  virtual void AfterCommand(WorldAction action) { (void)action; }
  // Before a chunk of `tree` is sent to a robot that asked for it.
  virtual void TamperChunk(const MerkleTree& tree, TreeChunk* chunk) { (void)tree, (void)chunk; }
  // What it does, logged at start, and what it did, logged at stop.
  virtual std::string Describe() const = 0;
  virtual std::string Summary() const = 0;
};

}  // namespace swarmproof

#endif  // SWARMPROOF_DAEMON_SWARMD_TAMPERING_H_
