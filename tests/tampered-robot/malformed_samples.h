// MalformedSamples: peer-message samples that break the rules the codec
// (platform/dds/codec.h) enforces, written straight to DDS by a daemon started
// with `swarmd-tampered --adversary malformed`, to test that honest daemons refuse each
// one with a reason and never crash. Each sample breaks one rule: a hash of
// the wrong length or above its IDL bound, an empty or oversize query, a
// query whose range overflows, a proof whose index is outside its tree, a
// zero tree size, a path above its bound or with a hash of another length,
// a position that is NaN or infinite.
//
// The samples point into storage this object owns: it can be neither copied
// nor moved, and its samples are valid while it lives.
//
// Thread-safety: none.
#ifndef SWARMPROOF_TESTS_TAMPERED_ROBOT_MALFORMED_SAMPLES_H_
#define SWARMPROOF_TESTS_TAMPERED_ROBOT_MALFORMED_SAMPLES_H_

#include <deque>
#include <string>
#include <variant>
#include <vector>

#include "platform/dds/topics.h"
#include "crypto/digest.h"
#include "sync/messages.h"

namespace swarmproof {

struct MalformedSample {
  std::string what;  // the rule it breaks
  std::variant<swarmproof_wire_Beacon, swarmproof_wire_ProofQuery, swarmproof_wire_ProofReply> sample;
};

class MalformedSamples {
 public:
  // Samples from robot `from` at `at`, on the mission with root `root` and
  // n operations (so that only the broken rule is wrong).
  MalformedSamples(RobotId from, const Digest& root, uint64_t n, Position at);
  MalformedSamples(const MalformedSamples&) = delete;
  MalformedSamples& operator=(const MalformedSamples&) = delete;

  const std::vector<MalformedSample>& samples() const { return samples_; }

 private:
  swarmproof_wire_Hash Bytes(size_t length, uint8_t fill);
  swarmproof_wire_Hash Copy(const Digest& d);

  std::deque<std::vector<uint8_t>> bytes_;               // what the Hash samples point to
  std::deque<std::vector<swarmproof_wire_Hash>> paths_;  // what the paths point to
  std::vector<MalformedSample> samples_;
};

}  // namespace swarmproof

#endif  // SWARMPROOF_TESTS_TAMPERED_ROBOT_MALFORMED_SAMPLES_H_
