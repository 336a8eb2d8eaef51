// The Forger: writes one made-up sample of each wire type on demand, with a
// seal the outsider invented (a signer it names, a session and sequence it
// chooses, a tag of random bytes or of its own key's signature), and boxes
// of bytes it made up. It has no key the operator issued, so none of these
// can open; what the tests measure is that they are refused and cost the
// swarm little.
//
// The signer named is either the honest sender's serial (so the receiver
// goes as far as checking the signature or the MAC: the expensive path) or
// one nobody was issued (refused at the first look), alternately.
#ifndef SWARMPROOF_TESTS_OUTSIDER_FORGER_H_
#define SWARMPROOF_TESTS_OUTSIDER_FORGER_H_

#include <string>
#include <vector>

#include "crypto/ed25519.h"
#include "tests/outsider/outsider.h"

namespace swarmproof::outsider {

class Forger {
 public:
  // `fresh_sessions`: a new session on every sample, so that each boxed one
  // makes the receiver derive a link key (X25519) before the MAC fails: the
  // most a forged box can cost it.
  static Result<Forger> Open(const dds::Participant& p, const Target& target, bool fresh_sessions, Tally* tally);

  // The mission's root, once the operator's announcement or head is heard
  // (it is public), so that forged beacons, proofs and chunks name the real
  // mission.
  void LearnRoot();

  void SensorEvent(uint32_t robot, const std::string& label);
  // A Perception claiming a session and sequence far in the future.
  void PerceptionAhead(uint32_t robot);
  void Pose(uint32_t robot);
  void MotionCommand(uint32_t robot);
  void Beacon(uint32_t from);
  void Query(uint32_t from, uint32_t to);
  // A proof of operation `index` of `from`'s making: random hashes and path.
  void Reply(uint32_t from, uint32_t to, uint64_t index);
  // "Robot `robot` has finished": index = size = the mission's, at 1 s.
  void FinishedStatus(uint32_t robot);
  // "Every delivery is made".
  void WorldDone();
  // A mission head of a newer version, for a tree that does not exist,
  // unsigned or signed with the outsider's own key.
  void Head();
  // A request for a chunk, claimed by robot `from` (serial = id), to `to`.
  void ChunkRequest(uint64_t from, uint64_t to);
  // A made-up chunk (random leaves and path, of the mission's real root)
  // to the asker `to`, claimed by holder `from`.
  void ChunkReply(uint64_t from, uint64_t to, uint64_t index);

  Forger(Forger&&) = default;

 private:
  Forger(const Target& target, bool fresh_sessions, Tally* tally);
  // The seal of the next sample claimed by `honest_serial` (or by nobody).
  swarmproof_wire_Seal NextSeal(uint64_t honest_serial, std::vector<uint8_t>* tag, size_t tag_size);
  bool SelfSigned() { return (count_ & 2) != 0; }
  // A SensorEvent, Perception or MotionCommand with `box` for its box.
  template <typename Wire>
  void WriteBoxed(Pipe<Wire>& pipe, const char* kind, uint32_t robot, uint64_t honest_serial,
                  std::vector<uint8_t> box, bool ahead);

  Target target_;
  bool fresh_sessions_;
  Tally* tally_;
  Noise noise_;
  uint64_t session_;
  uint64_t seq_ = 0;
  uint64_t count_ = 0;
  Ed25519PrivateKey own_key_{};  // the outsider's own: signs its "self-signed" samples
  std::vector<uint8_t> root_;
  Pipe<swarmproof_wire_MissionAnnouncement> mission_;
  Pipe<swarmproof_wire_Beacon> beacon_;
  Pipe<swarmproof_wire_ProofQuery> query_;
  Pipe<swarmproof_wire_ProofReply> reply_;
  Pipe<swarmproof_wire_Pose> pose_;
  Pipe<swarmproof_wire_SensorEvent> sensor_;
  Pipe<swarmproof_wire_Perception> perception_;
  Pipe<swarmproof_wire_MotionCommand> command_;
  Pipe<swarmproof_wire_RobotStatus> robot_status_;
  Pipe<swarmproof_wire_WorldStatus> world_status_;
  Pipe<swarmproof_wire_MissionHead> head_;
  Pipe<swarmproof_wire_ChunkRequest> chunk_request_;
  Pipe<swarmproof_wire_ChunkReply> chunk_reply_;
};

}  // namespace swarmproof::outsider

#endif  // SWARMPROOF_TESTS_OUTSIDER_FORGER_H_
