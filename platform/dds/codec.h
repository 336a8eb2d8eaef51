// The codec between DDS wire samples (the C structs idlc generates from
// idl/swarmproof.idl) and the core's messages (lib/sync/messages.h) or the
// daemon's own plain structs below.
//
// Decoding is where untrusted bytes become typed messages, so it refuses,
// with a one-line reason, every sample that breaks a bound or a size the
// core relies on: a hash of a length other than 32 or 64, a proof whose
// hashes differ in length, a path longer than kMaxPathLength, a position that
// is NaN or infinite, an empty or oversize query, an index outside its tree,
// a sensor string that is not UTF-8, a status with more acceptance times
// than accepted proofs... It reads only what the lengths allow:
// a sample whose lengths are garbled (a length above its IDL bound, a
// non-zero length with no buffer) is refused before any buffer is read. It
// does not verify proofs: that is the core's job, with the tree.
//
// The sealed wire types map field by field, as their descriptions in
// platform/dds/wire_fields.h say; the operator's signed types
// (MissionAnnouncement, MissionHead) by hand here.
//
// Encoding produces samples that borrow the message's bytes (no copy of
// digests, paths or tree files): an Encoded<Wire> is valid only while the
// message it came from is alive and unchanged. Encoding checks its output
// with the decoder's checks, so what it produces always decodes; a message
// the decoder would refuse is refused at encoding instead.
#ifndef SWARMPROOF_PLATFORM_DDS_CODEC_H_
#define SWARMPROOF_PLATFORM_DDS_CODEC_H_

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "crypto/digest.h"
#include "merkle/chunk_proof.h"
#include "mission/announcement.h"
#include "robot/controller.h"
#include "platform/dds/entities.h"
#include "platform/dds/topics.h"
#include "sync/messages.h"
#include "util/result.h"

namespace swarmproof::dds {

// Bounds from the IDL that the codec enforces.
inline constexpr size_t kMaxHashLength = 64;           // typedef sequence<octet, 64> Hash
inline constexpr size_t kMaxSensorLength = 256;        // string<256> sensor
inline constexpr size_t kMaxTreeFileBytes = 33554560;  // sequence<octet, 33554560> tree
inline constexpr size_t kSignatureLength = 64;         // Ed25519
inline constexpr size_t kMaxColourLength = 32;         // string<32> colour
inline constexpr size_t kMaxAcceptedTimes = 256;       // sequence<unsigned long long, 256> accepted_at_ms
inline constexpr size_t kMaxRefusalLength = 128;       // string<128> refused_reason
inline constexpr size_t kMaxStatusExchanges = 16;      // sequence<ProofExchange, 16> exchanges
inline constexpr uint32_t kMaxControllerState = 6;
inline constexpr size_t kMaxChunkLeafBytes = 262144;  // sequence<octet, 262144> leaves
inline constexpr size_t kMaxChunkPathLength = 24;     // sequence<Hash, 24> path     // RobotStatus.controller_state: 0 none, State + 1
static_assert(kMaxHashLength == kMaxDigestSize);
static_assert(sizeof(swarmproof_wire_SensorEventContent::sensor) == kMaxSensorLength + 1);
static_assert(sizeof(swarmproof_wire_RobotStatus::refused_reason) == kMaxRefusalLength + 1);

// What a daemon reports about itself (wire type RobotStatus). `root` is empty
// while the daemon has no mission yet.
struct StatusReport {
  RobotId robot = 0;
  uint64_t mission_version = 0;
  Digest root;
  uint64_t index = 0;  // operations [0, index) are done
  uint64_t size = 0;   // operations in the mission
  Position position;
  uint64_t proofs_sent = 0;
  uint64_t proofs_received = 0;
  uint64_t proofs_rejected = 0;
  uint64_t paper_bytes_sent = 0;
  uint64_t bytes_sent = 0;
  uint64_t operations_performed = 0;
  uint64_t messages_received = 0;  // from other robots, before any check
  uint64_t samples_refused = 0;    // that failed the trust boundary
  uint64_t finished_ms = 0;        // when this robot performed the last operation (0: it did not)
  // The robot's time of each proof it accepted, in the order accepted: all
  // of them, or the first kMaxAcceptedTimes when proofs_received is larger.
  // At most kMaxAcceptedTimes entries, and never more than proofs_received.
  std::vector<uint64_t> accepted_at_ms;
  // The last announcement refused (version 0, empty root: none) and why; the
  // encoder cuts the reason to kMaxRefusalLength bytes.
  uint64_t refused_version = 0;
  Digest refused_root;
  std::string refused_reason;
  // For `swarmctl view`, secret-free: heading (rad), controller state (0
  // none, else Controller::State + 1, at most kMaxControllerState), the
  // robot's time, the peers suspended so far, and the latest proofs judged
  // as verifier (at most kMaxStatusExchanges, oldest first; the last is
  // number exchanges_total, so exchanges.size() <= exchanges_total).
  double theta = 0;
  uint32_t controller_state = 0;
  uint64_t time_ms = 0;
  uint64_t suspensions = 0;
  struct Exchange {
    RobotId prover = 0;
    uint64_t index = 0;
    uint64_t at_ms = 0;
    bool accepted = false;
  };
  uint64_t exchanges_total = 0;
  std::vector<Exchange> exchanges;
  uint64_t proof_bytes_sent = 0;
  uint64_t overheard_accepted = 0;
  uint64_t notices_sent = 0;
  // The robot's time and proof bytes of each proof it sent, as accepted_at_ms.
  std::vector<uint64_t> sent_at_ms;
  std::vector<uint32_t> sent_bytes;
};

// From the bridge: where robot `robot` is at simulation tick `tick`.
struct Pose {
  RobotId robot = 0;
  uint64_t tick = 0;
  Position position;
  double theta = 0;  // heading, rad
};

// From the bridge: what robot `robot` senses at tick `tick`.
struct SensorEvent {
  RobotId robot = 0;
  uint64_t tick = 0;
  std::string sensor;  // UTF-8, no NUL, at most kMaxSensorLength bytes
};

// To the bridge: robot `robot`'s wheel command and action, answering tick
// `tick` (lib/robot/controller.h's Control).
struct MotionCommand {
  RobotId robot = 0;
  uint64_t tick = 0;
  double v = 0;      // forward speed, m/s
  double omega = 0;  // turn rate, rad/s
  WorldAction action = WorldAction::kNone;
  std::string colour;  // for kTake; at most kMaxColourLength bytes
  Position point;      // for kStop
  bool acknowledge = false;  // Control::acknowledge: the delivery is in the robot's persisted state
};

// From the bridge: what robot `robot` senses at tick `tick`.
struct PerceptionReport {
  RobotId robot = 0;
  uint64_t tick = 0;
  uint64_t time_ms = 0;
  Sense sense;
};

// From the bridge: the world's clock and what happened, for `swarmctl run`.
struct WorldStatusReport {
  uint64_t tick = 0;
  uint64_t time_ms = 0;
  uint32_t robots = 0;
  uint32_t robots_answering = 0;
  uint32_t deliveries = 0;
  uint32_t stopped = 0;
  bool time_cap_reached = false;
};

// The operator's signed mission travels as the core's MissionAnnouncement
// (lib/mission/announcement.h). `signature` is empty for an unsigned
// announcement (robots refuse it) or kSignatureLength bytes.
using swarmproof::MissionAnnouncement;

// The operator's signed tree head (wire type MissionHead) travels as the
// core's HeadAnnouncement. The codec checks the bytes (a digest of the
// algorithm's size, a known scheme and algorithm, n >= 1, a signature empty
// or whole); the signature and the bounds on n are the core's
// (CheckHeadAnnouncement).
using swarmproof::HeadAnnouncement;

// A request for chunk `index` of width 2^chunk_log2 (at most kMaxChunkLog2)
// of the tree with `root`, from the asker's credential serial to the
// holder's.
struct ChunkRequest {
  uint64_t from = 0;
  uint64_t to = 0;
  Digest root;
  unsigned chunk_log2 = 0;
  uint64_t index = 0;
};

// A chunk answering one. The codec checks only sizes (leaves in whole
// digests of the root's size, within kMaxChunkLeafBytes; at most
// kMaxChunkPathLength path digests of that size); whether it is the signed
// tree's is CheckChunk's (merkle/chunk_proof.h).
struct ChunkReply {
  uint64_t from = 0;
  uint64_t to = 0;
  Digest root;
  TreeChunk chunk;
};

// A wire sample ready for Writer<Wire>::Write, borrowing the bytes of the
// message it was encoded from. Move-only: what the sample points to that the
// message does not hold (a ProofReply's array of path Hashes, a
// Perception's obstacles and tasks) lives in heap blocks kept here, which a
// move keeps in place.

template <typename Wire>
class Encoded {
 public:
  Encoded(Encoded&&) noexcept = default;
  Encoded& operator=(Encoded&&) noexcept = default;
  Encoded(const Encoded&) = delete;
  Encoded& operator=(const Encoded&) = delete;

  const Wire& sample() const { return sample_; }

 private:
  Encoded() = default;
  friend struct EncodeAccess;
  Wire sample_{};
  std::vector<std::shared_ptr<void>> kept_;
  std::vector<uint8_t> bytes_;  // a MissionAnnouncement's or MissionHead's encoded update
};

// Decoding: a copy of the sample's contents that owns its memory, or why the
// sample is refused.
Result<Beacon> Decode(const swarmproof_wire_Beacon& sample);
Result<ProofQuery> Decode(const swarmproof_wire_ProofQuery& sample);
Result<ProofReply> Decode(const swarmproof_wire_ProofReply& sample);
Result<MissionAnnouncement> Decode(const swarmproof_wire_MissionAnnouncement& sample);
Result<HeadAnnouncement> Decode(const swarmproof_wire_MissionHead& sample);
Result<ChunkRequest> Decode(const swarmproof_wire_ChunkRequest& sample);
Result<ChunkReply> Decode(const swarmproof_wire_ChunkReply& sample);
Result<StatusReport> Decode(const swarmproof_wire_RobotStatus& sample);
Result<Pose> Decode(const swarmproof_wire_Pose& sample);
Result<SensorEvent> Decode(const swarmproof_wire_SensorEventContent& sample);
Result<MotionCommand> Decode(const swarmproof_wire_MotionCommandContent& sample);
Result<PerceptionReport> Decode(const swarmproof_wire_PerceptionContent& sample);
Result<WorldStatusReport> Decode(const swarmproof_wire_WorldStatus& sample);

// Encoding. The rvalue overloads are deleted: the sample would borrow from a
// temporary.
Result<Encoded<swarmproof_wire_Beacon>> Encode(const Beacon& message);
Result<Encoded<swarmproof_wire_ProofQuery>> Encode(const ProofQuery& message);
Result<Encoded<swarmproof_wire_ProofReply>> Encode(const ProofReply& message);
Result<Encoded<swarmproof_wire_MissionAnnouncement>> Encode(const MissionAnnouncement& message);
Result<Encoded<swarmproof_wire_MissionHead>> Encode(const HeadAnnouncement& message);
Result<Encoded<swarmproof_wire_ChunkRequest>> Encode(const ChunkRequest& message);
Result<Encoded<swarmproof_wire_ChunkReply>> Encode(const ChunkReply& message);
Result<Encoded<swarmproof_wire_RobotStatus>> Encode(const StatusReport& message);
Result<Encoded<swarmproof_wire_Pose>> Encode(const Pose& message);
Result<Encoded<swarmproof_wire_SensorEventContent>> Encode(const SensorEvent& message);
Result<Encoded<swarmproof_wire_MotionCommandContent>> Encode(const MotionCommand& message);
Result<Encoded<swarmproof_wire_PerceptionContent>> Encode(const PerceptionReport& message);
Result<Encoded<swarmproof_wire_WorldStatus>> Encode(const WorldStatusReport& message);
void Encode(const Beacon&&) = delete;
void Encode(const ProofQuery&&) = delete;
void Encode(const ProofReply&&) = delete;
void Encode(const MissionAnnouncement&&) = delete;
void Encode(const StatusReport&&) = delete;
void Encode(const HeadAnnouncement&&) = delete;
void Encode(const ChunkRequest&&) = delete;
void Encode(const ChunkReply&&) = delete;

// True iff `text` is well-formed UTF-8 (no overlong forms, surrogates or
// code points above U+10FFFF).
bool IsValidUtf8(std::string_view text);

// Encodes and writes one message.
template <typename Wire, typename Message>
Status EncodeAndWrite(Writer<Wire>& writer, const Message& message) {
  Result<Encoded<Wire>> encoded = Encode(message);
  if (!encoded.ok()) return Error{encoded.error()};
  return writer.Write(encoded->sample());
}

// What TakeDecoded returns: the samples that decoded, and how many did not,
// with the last reason.
template <typename Message>
struct DecodedBatch {
  std::vector<Message> messages;
  size_t refused = 0;
  std::string last_refusal;
};

// Takes up to `max` samples (zero-copy) and decodes each.
// REQUIRES: max >= 1
template <typename Wire>
auto TakeDecoded(Reader<Wire>& reader, size_t max)
    -> Result<DecodedBatch<std::decay_t<decltype(Decode(std::declval<const Wire&>()).value())>>> {
  using Message = std::decay_t<decltype(Decode(std::declval<const Wire&>()).value())>;
  DecodedBatch<Message> batch;
  Result<size_t> taken = reader.TakeEach(max, [&batch](const Wire& sample) {
    Result<Message> decoded = Decode(sample);
    if (decoded.ok()) {
      batch.messages.push_back(std::move(decoded).value());
    } else {
      ++batch.refused;
      batch.last_refusal = decoded.error();
    }
  });
  if (!taken.ok()) return Error{taken.error()};
  return batch;
}

}  // namespace swarmproof::dds

#endif  // SWARMPROOF_PLATFORM_DDS_CODEC_H_
