// The sealed codec: the trust boundary on the wire. Every sample written is
// sealed (lib/trust/seal.h) and every sample taken is opened here before the
// core sees it, so nothing that fails its seal, or claims a sender other
// than the one who sealed it, gets past this file.
//
//   topic          seal      clear on the wire           in the box (encrypted)
//   Beacon         signed    all fields                  -
//   RobotStatus    signed    all fields                  -
//   WorldStatus    signed    all fields                  -
//   ProofQuery     MAC       all fields                  -
//   ProofReply     MAC       all fields                  -   (overheard: none, see TakeReplies)
//   Pose           MAC       all fields                  -
//   SensorEvent    box       robot                       SensorEventContent
//   Perception     box       robot                       PerceptionContent
//   MotionCommand  box       robot                       MotionCommandContent
//   ChunkRequest   MAC       all fields                  -
//   ChunkReply     MAC       all fields                  -   (by a robot or the operator's push)
//   Credential, Revocation, MissionAnnouncement, MissionHead: operator-signed already.
//   PerformanceRecord: robot-signed already (lib/receipt/performance_record.h).
//     The record's own signature, by the performer's credential key, is what
//     the customer checks offline, long after any seal's freshness matters;
//     a seal would be a second signature by the same key over the same
//     bytes. A replayed record is the same fact again and is dropped as a
//     duplicate. Any robot may write one (robots relay every record they
//     checked), with the signer's credential beside it, since the signer's
//     own Credential sample dies with it; a reader believes one only if the
//     credential its serial names is admitted (operator-signed, not
//     revoked), is a robot's, names
//     the record's robot, and made the signature: a record signed by
//     another robot than the one it names, or by a key no credential names,
//     is refused. Anyone may read: a record shows (h_s, h_a) of a performed
//     operation, which every proof reply already shows in clear, and who
//     performed it when, which beacons and statuses already show.
//
// What is signed or MACed is the message's canonical bytes (its fields in
// IDL order, little-endian, digests and strings length-prefixed, as
// platform/dds/wire_fields.h describes each type), not the CDR of the
// sample: DDS may re-encode a sample, the meaning must not move.
// A box's plaintext is the *Content type's fields in the same encoding,
// then zeros up to the length the content would have with every text field
// at its IDL bound: a box's length shows no colour, label or sensor
// reading (a Perception's still shows how many walls and tasks are in
// range, which the arena shows anyone). The zeros are checked on opening,
// so one content still has one encoding.
//
// Binding: a Beacon, ProofQuery, ProofReply, MotionCommand or RobotStatus
// must be sealed by the robot it names as its sender (`from`, `robot`); a
// Pose, SensorEvent or Perception is opened only by the robot it is for. A
// ChunkRequest or ChunkReply names sender and receiver by credential serial
// (`from`, `to`): it must be sealed by `from` and is opened only by `to`.
//
// Thread-safety: as the Sealer and Keyring passed in.
#ifndef SWARMPROOF_PLATFORM_DDS_SEALED_CODEC_H_
#define SWARMPROOF_PLATFORM_DDS_SEALED_CODEC_H_

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "platform/dds/codec.h"
#include "platform/dds/entities.h"
#include "receipt/performance_record.h"
#include "trust/credential.h"
#include "trust/revocation.h"
#include "trust/seal.h"

namespace swarmproof::dds {

inline constexpr size_t kMaxSensorBoxBytes = 512;       // sequence<octet, 512> box
inline constexpr size_t kMaxPerceptionBoxBytes = 4096;  // sequence<octet, 4096> box
inline constexpr size_t kMaxCommandBoxBytes = 256;      // sequence<octet, 256> box

// Writing: encode, seal, write. The boxed kinds need the receiver's
// credential (from the writer's Keyring).
Status WriteSealed(Writer<swarmproof_wire_Beacon>& w, const Beacon& m, Sealer& sealer);
Status WriteSealed(Writer<swarmproof_wire_RobotStatus>& w, const StatusReport& m, Sealer& sealer);
Status WriteSealed(Writer<swarmproof_wire_WorldStatus>& w, const WorldStatusReport& m, Sealer& sealer);
Status WriteSealed(Writer<swarmproof_wire_ProofQuery>& w, const ProofQuery& m, Sealer& sealer, const Credential& to);
Status WriteSealed(Writer<swarmproof_wire_ProofReply>& w, const ProofReply& m, Sealer& sealer, const Credential& to);
Status WriteSealed(Writer<swarmproof_wire_Pose>& w, const Pose& m, Sealer& sealer, const Credential& to);
Status WriteSealed(Writer<swarmproof_wire_SensorEvent>& w, const SensorEvent& m, Sealer& sealer, const Credential& to);
Status WriteSealed(Writer<swarmproof_wire_Perception>& w, const PerceptionReport& m, Sealer& sealer,
                   const Credential& to);
Status WriteSealed(Writer<swarmproof_wire_MotionCommand>& w, const MotionCommand& m, Sealer& sealer,
                   const Credential& to);

// The bridge's radio (docs/scale.md). A robot that talks
// through the bridge seals its beacons, queries and replies as it would for
// their topics and puts them in its MotionCommand; the bridge relays them,
// unopened, in the Perceptions of the robots within range; each of those
// opens them as if they came on their topics, with the same checks (seal,
// sender, replay window, hearing range, addressee). Neither sample's own
// seal covers them: each message's signature or MAC is what vouches for it,
// so a relay can drop a message but not forge or alter one.
inline constexpr size_t kMaxHeardBeacons = 64;    // Perception: sequence<Beacon, 64> heard_beacons
inline constexpr size_t kMaxHeardQueries = 64;    // sequence<ProofQuery, 64> heard_queries
inline constexpr size_t kMaxHeardReplies = 64;    // sequence<ProofReply, 64> heard_replies
inline constexpr size_t kMaxCommandBeacons = 1;   // MotionCommand: sequence<Beacon, 1> beacon
inline constexpr size_t kMaxCommandQueries = 16;  // sequence<ProofQuery, 16> queries
inline constexpr size_t kMaxCommandReplies = 32;  // sequence<ProofReply, 32> replies

// A message with its seal, kept whole so that it can travel on unopened.
template <typename Message>
struct Sealed {
  Message message;
  Seal seal;
};
using SealedBeacon = Sealed<Beacon>;
using SealedQuery = Sealed<ProofQuery>;
using SealedReply = Sealed<ProofReply>;

// What one sample carries by the radio.
struct Radio {
  std::vector<SealedBeacon> beacons;
  std::vector<SealedQuery> queries;
  std::vector<SealedReply> replies;

  size_t size() const { return beacons.size() + queries.size() + replies.size(); }
  void clear() {
    beacons.clear();
    queries.clear();
    replies.clear();
  }
};

// Seals for the radio: the Beacon topic's signature, the ProofQuery and
// ProofReply topics' MAC to `to`, each at the next sequence number.
Result<SealedBeacon> SealBeacon(const Beacon& m, Sealer& sealer);
Result<SealedQuery> SealQuery(const ProofQuery& m, Sealer& sealer, const Credential& to);
Result<SealedReply> SealReply(const ProofReply& m, Sealer& sealer, const Credential& to);
// REQUIRES: the radio within the Perception's bounds (else kInvalidArgument).
Status WriteSealed(Writer<swarmproof_wire_Perception>& w, const PerceptionReport& m, Sealer& sealer,
                   const Credential& to, const Radio& heard);
// REQUIRES: the radio within the MotionCommand's bounds (else kInvalidArgument).
Status WriteSealed(Writer<swarmproof_wire_MotionCommand>& w, const MotionCommand& m, Sealer& sealer,
                   const Credential& to, const Radio& radio);
// What a sample carries by the radio, decoded (the codec's checks and the
// seals' shape), no seal checked yet. A garbled message is counted and left
// out; lengths beyond an IDL bound garble that whole sequence.
struct RadioBatch : Radio {
  size_t garbled = 0;
  std::string last_garbled;
};
RadioBatch RadioOf(const swarmproof_wire_Perception& s);
RadioBatch RadioOf(const swarmproof_wire_MotionCommand& s);
Status WriteSealed(Writer<swarmproof_wire_ChunkRequest>& w, const ChunkRequest& m, Sealer& sealer,
                   const Credential& to);
Status WriteSealed(Writer<swarmproof_wire_ChunkReply>& w, const ChunkReply& m, Sealer& sealer, const Credential& to);
Status WriteCredential(Writer<swarmproof_wire_Credential>& w, const Credential& c);
Status WriteRevocation(Writer<swarmproof_wire_Revocation>& w, const Revocation& r);
// A record travels with its signer's credential (see the table above).
Status WritePerformanceRecord(Writer<swarmproof_wire_PerformanceRecord>& w, const PerformanceRecord& r,
                              const Credential& signer);

// The operator-signed types decode only; the reader checks the signature
// with its Keyring (Admit, Revoke).
Result<Credential> Decode(const swarmproof_wire_Credential& sample);
Result<Revocation> Decode(const swarmproof_wire_Revocation& sample);
// Decodes only (kCorruption): the carried credential is not checked;
// CheckRecordSigner checks the signatures.
Result<SignedRecord> Decode(const swarmproof_wire_PerformanceRecord& sample);

inline constexpr size_t kMaxPerformanceRecordBytes = 512;  // sequence<octet, 512> bytes

// The record's signer, as a reader must check it (see the table above): the
// credential the keyring believes under the record's serial, else the one
// carried, once the keyring admits it (operator-signed, valid now, not
// revoked). kNotFound when neither is believed, kMismatch when the record is
// not that robot's or not by its key.
Result<const Credential*> CheckRecordSigner(const SignedRecord& s, Keyring& keyring, uint64_t now_unix_ms);

// What a participant learned from the Credential and Revocation topics, once
// applied to its Keyring: revocations first, so that a credential revoked in
// the same batch is never admitted.
struct TrustUpdates {
  std::vector<Credential> admitted;     // new to the keyring
  std::vector<Revocation> revocations;  // applied (newer than the list held)
  size_t garbled = 0;                   // did not decode
  size_t refused = 0;                   // not the operator's, not valid now, revoked
  std::string last_refusal;             // of either kind
};
TrustUpdates TakeTrustUpdates(Reader<swarmproof_wire_Credential>& credentials,
                              Reader<swarmproof_wire_Revocation>& revocations, Keyring& keyring, uint64_t now_unix_ms);

// Who is opening: the receiving participant's id (robots) and credential
// serial, and the wall clock that credentials' validity is checked against.
struct Receiver {
  Receiver() = default;
  Receiver(uint32_t id_in, uint64_t serial_in, uint64_t now_unix_ms_in)
      : id(id_in), serial(serial_in), now_unix_ms(now_unix_ms_in) {}

  uint32_t id = 0;
  uint64_t serial = 0;
  uint64_t now_unix_ms = 0;
  // Where the receiver is and how far it hears, when it wants what comes from
  // farther away dropped before any seal is checked: a beacon, or an
  // overheard reply, whose claimed position is beyond `hearing_range_m` of
  // `hearing_at` is not for us (kNotFound), as the core would drop it by the
  // same distance (SyncEngine, "out of range") after the costlier check.
  // Dropping on an unchecked claim is safe: a liar who places itself far
  // away only silences itself, and one who claims to be near must still
  // pass the seal. Unset: everything is opened (a robot still fetching its
  // tree takes any beacon sender as a source, wherever it is).
  std::optional<Position> hearing_at;
  double hearing_range_m = 0;

  // Whether a sender claiming to be at (x, y) is beyond hearing.
  bool BeyondHearing(double x, double y) const;
};

template <typename Message>
struct Opened {
  Message message;
  Sender sender;
};

// Opening one sample: kCorruption when it does not decode (garbled),
// kNotFound when it is addressed to someone else, kMismatch when its seal or
// its sender does not check (counted by the Keyring, by reason).
Result<Opened<Beacon>> Open(const swarmproof_wire_Beacon& s, Keyring& k, const Receiver& r);
Result<Opened<StatusReport>> Open(const swarmproof_wire_RobotStatus& s, Keyring& k, const Receiver& r);
Result<Opened<WorldStatusReport>> Open(const swarmproof_wire_WorldStatus& s, Keyring& k, const Receiver& r);
Result<Opened<ProofQuery>> Open(const swarmproof_wire_ProofQuery& s, Keyring& k, const Receiver& r);
Result<Opened<ProofReply>> Open(const swarmproof_wire_ProofReply& s, Keyring& k, const Receiver& r);
Result<Opened<Pose>> Open(const swarmproof_wire_Pose& s, Keyring& k, const Receiver& r);
Result<Opened<SensorEvent>> Open(const swarmproof_wire_SensorEvent& s, Keyring& k, const Receiver& r);
Result<Opened<PerceptionReport>> Open(const swarmproof_wire_Perception& s, Keyring& k, const Receiver& r);
Result<Opened<MotionCommand>> Open(const swarmproof_wire_MotionCommand& s, Keyring& k, const Receiver& r);
Result<Opened<ChunkRequest>> Open(const swarmproof_wire_ChunkRequest& s, Keyring& k, const Receiver& r);
Result<Opened<ChunkReply>> Open(const swarmproof_wire_ChunkReply& s, Keyring& k, const Receiver& r);
// Messages that came by the radio, opened as their topics' are.
Result<Opened<Beacon>> Open(const SealedBeacon& b, Keyring& k, const Receiver& r);
Result<Opened<ProofQuery>> Open(const SealedQuery& q, Keyring& k, const Receiver& r);

// The signed or MACed bytes of a checked sample of each signed and MACed
// type (see the top of this file), exposed for the tests and fuzzers.
std::vector<uint8_t> CanonicalBytes(const swarmproof_wire_Beacon& s);
std::vector<uint8_t> CanonicalBytes(const swarmproof_wire_ProofQuery& s);
std::vector<uint8_t> CanonicalBytes(const swarmproof_wire_ProofReply& s);
std::vector<uint8_t> CanonicalBytes(const swarmproof_wire_Pose& s);
std::vector<uint8_t> CanonicalBytes(const swarmproof_wire_ChunkRequest& s);
std::vector<uint8_t> CanonicalBytes(const swarmproof_wire_ChunkReply& s);
std::vector<uint8_t> CanonicalBytes(const swarmproof_wire_RobotStatus& s);
std::vector<uint8_t> CanonicalBytes(const swarmproof_wire_WorldStatus& s);

// The plaintexts of the boxes, exposed for the tests and fuzzers.
std::vector<uint8_t> ContentBytes(const SensorEvent& m);
std::vector<uint8_t> ContentBytes(const PerceptionReport& m);
std::vector<uint8_t> ContentBytes(const MotionCommand& m);
Result<SensorEvent> ParseSensorEventContent(std::span<const uint8_t> bytes);
Result<PerceptionReport> ParsePerceptionContent(std::span<const uint8_t> bytes);
Result<MotionCommand> ParseMotionCommandContent(std::span<const uint8_t> bytes);

// What TakeOpened returns: the samples that passed, and how many did not.
template <typename Message>
struct OpenedBatch {
  std::vector<Opened<Message>> messages;
  size_t garbled = 0;     // did not decode
  size_t refused = 0;     // failed the trust boundary
  size_t not_for_us = 0;  // addressed to another participant
  std::string last_garbled;
  std::string last_refusal;
};

// Files one opening's outcome in `batch`.
template <typename Message>
void AddOpened(OpenedBatch<Message>& batch, Result<Opened<Message>> opened) {
  if (opened.ok()) {
    batch.messages.push_back(std::move(opened).value());
  } else if (opened.Is(ErrorCode::kNotFound)) {
    ++batch.not_for_us;
  } else if (opened.Is(ErrorCode::kCorruption)) {
    ++batch.garbled;
    batch.last_garbled = opened.error();
  } else {
    ++batch.refused;
    batch.last_refusal = opened.error();
  }
}

// Takes up to `max` samples (zero-copy) and opens each.
// REQUIRES: max >= 1
template <typename Wire>
auto TakeOpened(Reader<Wire>& reader, size_t max, Keyring& keyring, const Receiver& receiver)
    -> Result<OpenedBatch<std::decay_t<decltype(Open(std::declval<const Wire&>(), keyring, receiver)->message)>>> {
  using Message = std::decay_t<decltype(Open(std::declval<const Wire&>(), keyring, receiver)->message)>;
  OpenedBatch<Message> batch;
  Result<size_t> taken =
      reader.TakeEach(max, [&](const Wire& sample) { AddOpened(batch, Open(sample, keyring, receiver)); });
  if (!taken.ok()) return Error{taken.error()};
  return batch;
}

// Replies. Those addressed to this robot are opened as TakeOpened opens
// them (MAC, sender). A proof addressed to another robot is decoded (the
// codec's checks) but cannot be authenticated: only the two robots of a link
// hold its key. It goes to `overheard`, for the core to check against its
// own tree (SyncEngine applies one only when it is its very next operation,
// never judges a peer by one, and bounds how many it checks); a notice
// addressed to another is of no use and is counted as not for us.
struct ReplyBatch : OpenedBatch<ProofReply> {
  std::vector<ProofReply> overheard;
};
// REQUIRES: max >= 1
Result<ReplyBatch> TakeReplies(Reader<swarmproof_wire_ProofReply>& reader, size_t max, Keyring& keyring,
                               const Receiver& receiver);
// Files one reply, from the topic or the radio, in `batch` as TakeReplies does.
void AddReply(ReplyBatch& batch, const swarmproof_wire_ProofReply& sample, Keyring& keyring, const Receiver& receiver);
void AddReply(ReplyBatch& batch, const SealedReply& reply, Keyring& keyring, const Receiver& receiver);

}  // namespace swarmproof::dds

#endif  // SWARMPROOF_PLATFORM_DDS_SEALED_CODEC_H_
