#include "platform/dds/sealed_codec.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "util/byte_codec.h"

namespace swarmproof::dds {
namespace {

// ---- Canonical bytes, from samples the codec has checked.

void PutHash(ByteWriter& w, const swarmproof_wire_Hash& h) {
  w.U8(static_cast<uint8_t>(h._length));
  if (h._length > 0) w.Bytes(std::span<const uint8_t>(h._buffer, h._length));
}

void PutText(ByteWriter& w, const char* text) { w.String(std::string_view(text)); }

std::vector<uint8_t> Canonical(const swarmproof_wire_Beacon& s) {
  ByteWriter w;
  w.U32(s.from);
  PutHash(w, s.root);
  w.U64(s.index);
  w.F64(s.x);
  w.F64(s.y);
  return std::move(w).Finish();
}

std::vector<uint8_t> Canonical(const swarmproof_wire_ProofQuery& s) {
  ByteWriter w;
  w.U32(s.from);
  w.U32(s.to);
  PutHash(w, s.root);
  w.U32(s.query_id);
  w.U64(s.start);
  w.U32(s.count);
  w.F64(s.x);
  w.F64(s.y);
  w.U8(s.want_paths ? 1 : 0);
  return std::move(w).Finish();
}

// Who to whom, and which chunk of which tree: what a request and a reply
// both start with.
template <typename Wire>
ByteWriter ChunkPlace(const Wire& s) {
  ByteWriter w;
  w.U64(s.from);
  w.U64(s.to);
  PutHash(w, s.root);
  w.U8(s.chunk_log2);
  w.U64(s.index);
  return w;
}

std::vector<uint8_t> Canonical(const swarmproof_wire_ChunkRequest& s) { return ChunkPlace(s).Finish(); }

std::vector<uint8_t> Canonical(const swarmproof_wire_ChunkReply& s) {
  ByteWriter w = ChunkPlace(s);
  w.U64(s.tree_size);
  w.U32(s.leaves._length);
  if (s.leaves._length > 0) w.Bytes(std::span<const uint8_t>(s.leaves._buffer, s.leaves._length));
  w.U8(static_cast<uint8_t>(s.path._length));
  for (uint32_t i = 0; i < s.path._length; ++i) PutHash(w, s.path._buffer[i]);
  return std::move(w).Finish();
}

std::vector<uint8_t> Canonical(const swarmproof_wire_ProofReply& s) {
  ByteWriter w;
  w.U32(s.from);
  w.U32(s.to);
  PutHash(w, s.root);
  w.U32(s.query_id);
  w.U64(s.index);
  w.U64(s.size);
  PutHash(w, s.h_s);
  PutHash(w, s.h_a);
  PutHash(w, s.h_l);
  w.U8(static_cast<uint8_t>(s.path._length));
  for (uint32_t i = 0; i < s.path._length; ++i) PutHash(w, s.path._buffer[i]);
  w.F64(s.x);
  w.F64(s.y);
  w.U8(s.kind);
  w.U32(s.retry_after_ms);
  return std::move(w).Finish();
}

std::vector<uint8_t> Canonical(const swarmproof_wire_Pose& s) {
  ByteWriter w;
  w.U32(s.robot);
  w.U64(s.tick);
  w.F64(s.x);
  w.F64(s.y);
  w.F64(s.theta);
  return std::move(w).Finish();
}

std::vector<uint8_t> Canonical(const swarmproof_wire_RobotStatus& s) {
  ByteWriter w;
  w.U32(s.robot);
  w.U64(s.mission_version);
  PutHash(w, s.root);
  for (uint64_t v : {s.index, s.size}) w.U64(v);
  w.F64(s.x);
  w.F64(s.y);
  for (uint64_t v : {s.proofs_sent, s.proofs_received, s.proofs_rejected, s.paper_bytes_sent, s.bytes_sent,
                     s.operations_performed, s.messages_received, s.samples_refused, s.finished_ms}) {
    w.U64(v);
  }
  w.U32(s.accepted_at_ms._length);
  for (uint32_t i = 0; i < s.accepted_at_ms._length; ++i) w.U64(s.accepted_at_ms._buffer[i]);
  w.U64(s.refused_version);
  PutHash(w, s.refused_root);
  PutText(w, s.refused_reason);
  w.F64(s.theta);
  w.U32(s.controller_state);
  for (uint64_t v : {s.time_ms, s.suspensions, s.exchanges_total}) w.U64(v);
  w.U32(s.exchanges._length);
  for (uint32_t i = 0; i < s.exchanges._length; ++i) {
    const auto& e = s.exchanges._buffer[i];
    w.U32(e.prover);
    w.U64(e.index);
    w.U64(e.at_ms);
    w.U8(e.accepted ? 1 : 0);
  }
  for (uint64_t v : {s.proof_bytes_sent, s.overheard_accepted, s.notices_sent}) w.U64(v);
  // Each sequence by its own length: this runs before the sample is checked.
  w.U32(s.sent_at_ms._length);
  for (uint32_t i = 0; i < s.sent_at_ms._length; ++i) w.U64(s.sent_at_ms._buffer[i]);
  w.U32(s.sent_bytes._length);
  for (uint32_t i = 0; i < s.sent_bytes._length; ++i) w.U32(s.sent_bytes._buffer[i]);
  return std::move(w).Finish();
}

std::vector<uint8_t> Canonical(const swarmproof_wire_WorldStatus& s) {
  ByteWriter w;
  w.U64(s.tick);
  w.U64(s.time_ms);
  for (uint32_t v : {s.robots, s.robots_answering, s.deliveries, s.stopped}) w.U32(v);
  w.U8(s.time_cap_reached ? 1 : 0);
  return std::move(w).Finish();
}

// A checked PerceptionContent's fields, in IDL order (defined with the other
// contents, below).
std::vector<uint8_t> ContentBytesOf(const swarmproof_wire_PerceptionContent& s);

// The clear header of a box: which robot it concerns.
std::vector<uint8_t> BoxHeader(uint32_t robot) {
  ByteWriter w;
  w.U32(robot);
  return std::move(w).Finish();
}

// ---- Seals on the wire.

swarmproof_wire_Seal BorrowSeal(const Seal& seal) {
  const auto n = static_cast<uint32_t>(seal.tag.size());
  return swarmproof_wire_Seal{seal.signer, seal.session, seal.seq,
                              dds_sequence_octet{n, n, const_cast<uint8_t*>(seal.tag.data()), false}};
}

dds_sequence_octet BorrowBytes(const std::vector<uint8_t>& bytes) {
  const auto n = static_cast<uint32_t>(bytes.size());
  return dds_sequence_octet{n, n, const_cast<uint8_t*>(bytes.data()), false};
}

Result<Seal> SealOf(const swarmproof_wire_Seal& s, std::string_view type) {
  if (s.tag._length > kEd25519SignatureSize || (s.tag._length > 0 && s.tag._buffer == nullptr)) {
    return Error::Corruption(std::string(type) + ": seal tag of " + std::to_string(s.tag._length) +
                             " bytes is garbled");
  }
  Seal out{s.signer, s.session, s.seq, {}};
  if (s.tag._length > 0) out.tag.assign(s.tag._buffer, s.tag._buffer + s.tag._length);
  return out;
}

Result<std::span<const uint8_t>> BoxOf(const dds_sequence_octet& box, size_t bound, std::string_view type) {
  if (box._length > bound || (box._length > 0 && box._buffer == nullptr)) {
    return Error::Corruption(std::string(type) + ": box of " + std::to_string(box._length) + " bytes is garbled");
  }
  if (box._length == 0) return std::span<const uint8_t>();
  return std::span<const uint8_t>(box._buffer, box._length);
}

Error Garbled(const Error& e) { return Error::Corruption(e.message); }

// A refusal by the trust boundary, for TakeOpened's count (kMismatch).
Error Refused(std::string_view type, const Error& e) { return Error::Mismatch(std::string(type) + ": " + e.message); }

Status ClaimedBy(std::string_view type, const Sender& sender, uint32_t claimed) {
  if (sender.id == claimed) return OkStatus();
  return Error::Mismatch(std::string(type) + ": claims robot " + std::to_string(claimed) + " but is sealed by robot " +
                         std::to_string(sender.id));
}

template <typename Wire, typename Message>
Status SignAndWrite(Writer<Wire>& w, const Message& m, Sealer& sealer, Channel c) {
  auto encoded = Encode(m);
  if (!encoded.ok()) return encoded.failure();
  Wire sample = encoded->sample();  // shallow: still borrows from `encoded`
  auto seal = sealer.Sign(c, Canonical(sample));
  if (!seal.ok()) return seal.failure();
  sample.seal = BorrowSeal(*seal);
  return w.Write(sample);
}

template <typename Wire, typename Message>
Status MacAndWrite(Writer<Wire>& w, const Message& m, Sealer& sealer, const Credential& to, Channel c) {
  auto encoded = Encode(m);
  if (!encoded.ok()) return encoded.failure();
  Wire sample = encoded->sample();
  auto boxed = sealer.Box(c, to, Canonical(sample), {});
  if (!boxed.ok()) return boxed.failure();
  sample.seal = BorrowSeal(boxed->seal);
  return w.Write(sample);
}

// Wire samples of sealed messages, borrowing from them: valid while they live.
template <typename Wire, typename Sequence>
struct Borrowed {
  std::vector<Encoded<Wire>> encoded;
  std::vector<Wire> samples;

  Sequence sequence() {
    const auto n = static_cast<uint32_t>(samples.size());
    return {n, n, samples.empty() ? nullptr : samples.data(), false};
  }
};

template <typename Wire, typename Sequence, typename Message>
Result<Borrowed<Wire, Sequence>> Borrow(const std::vector<Sealed<Message>>& sealed) {
  Borrowed<Wire, Sequence> out;
  out.encoded.reserve(sealed.size());
  out.samples.reserve(sealed.size());
  for (const Sealed<Message>& m : sealed) {
    auto e = Encode(m.message);
    if (!e.ok()) return e.failure();
    out.encoded.push_back(std::move(e).value());
    Wire sample = out.encoded.back().sample();
    sample.seal = BorrowSeal(m.seal);
    out.samples.push_back(sample);
  }
  return out;
}

// The radio's three sequences of one sample, borrowed.
struct BorrowedRadio {
  Borrowed<swarmproof_wire_Beacon, dds_sequence_swarmproof_wire_Beacon> beacons;
  Borrowed<swarmproof_wire_ProofQuery, dds_sequence_swarmproof_wire_ProofQuery> queries;
  Borrowed<swarmproof_wire_ProofReply, dds_sequence_swarmproof_wire_ProofReply> replies;
};

Result<BorrowedRadio> BorrowRadio(const Radio& radio) {
  BorrowedRadio out;
  auto b = Borrow<swarmproof_wire_Beacon, dds_sequence_swarmproof_wire_Beacon>(radio.beacons);
  if (!b.ok()) return b.failure();
  auto q = Borrow<swarmproof_wire_ProofQuery, dds_sequence_swarmproof_wire_ProofQuery>(radio.queries);
  if (!q.ok()) return q.failure();
  auto r = Borrow<swarmproof_wire_ProofReply, dds_sequence_swarmproof_wire_ProofReply>(radio.replies);
  if (!r.ok()) return r.failure();
  out.beacons = std::move(b).value();
  out.queries = std::move(q).value();
  out.replies = std::move(r).value();
  return out;
}

// Refuses a radio beyond a sample's bounds.
Status RadioFits(const Radio& radio, size_t beacons, size_t queries, size_t replies, std::string_view type) {
  if (radio.beacons.size() <= beacons && radio.queries.size() <= queries && radio.replies.size() <= replies) {
    return OkStatus();
  }
  return Error::InvalidArgument(std::string(type) + ": " + std::to_string(radio.beacons.size()) + " beacons, " +
                                std::to_string(radio.queries.size()) + " queries, " +
                                std::to_string(radio.replies.size()) + " replies by radio; at most " +
                                std::to_string(beacons) + ", " + std::to_string(queries) + ", " +
                                std::to_string(replies));
}

template <typename Wire>
Status BoxAndWrite(Writer<Wire>& w, uint32_t robot, std::vector<uint8_t> plaintext, size_t bound, Sealer& sealer,
                   const Credential& to, Channel c, const Radio* radio = nullptr) {
  if (plaintext.size() > bound) {
    return Error::InvalidArgument(std::string(ChannelName(c)) + ": content of " + std::to_string(plaintext.size()) +
                                  " bytes does not fit its box");
  }
  auto boxed = sealer.Box(c, to, BoxHeader(robot), plaintext);
  if (!boxed.ok()) return boxed.failure();
  Wire sample{};
  sample.robot = robot;
  sample.seal = BorrowSeal(boxed->seal);
  sample.box = BorrowBytes(boxed->ciphertext);
  if constexpr (std::is_same_v<Wire, swarmproof_wire_Perception> || std::is_same_v<Wire, swarmproof_wire_MotionCommand>) {
    if (radio == nullptr || radio->size() == 0) return w.Write(sample);
    auto borrowed = BorrowRadio(*radio);
    if (!borrowed.ok()) return borrowed.failure();
    if constexpr (std::is_same_v<Wire, swarmproof_wire_Perception>) {
      sample.heard_beacons = borrowed->beacons.sequence();
      sample.heard_queries = borrowed->queries.sequence();
      sample.heard_replies = borrowed->replies.sequence();
    } else {
      sample.beacon = borrowed->beacons.sequence();
      sample.queries = borrowed->queries.sequence();
      sample.replies = borrowed->replies.sequence();
    }
    return w.Write(sample);
  } else {
    (void)radio;
    return w.Write(sample);
  }
}

template <typename Message, typename Wire>
Result<Opened<Message>> OpenSigned(const Wire& s, Keyring& k, const Receiver& r, Channel c, std::string_view type) {
  auto decoded = Decode(s);
  if (!decoded.ok()) return Garbled(decoded.failure());
  auto seal = SealOf(s.seal, type);
  if (!seal.ok()) return seal.failure();
  auto sender = k.CheckSigned(c, *seal, Canonical(s), r.now_unix_ms);
  if (!sender.ok()) return Refused(type, sender.failure());
  return Opened<Message>{std::move(decoded).value(), *sender};
}

template <typename Message, typename Wire>
Result<Opened<Message>> OpenMac(const Wire& s, Keyring& k, const Receiver& r, Channel c, std::string_view type) {
  auto decoded = Decode(s);
  if (!decoded.ok()) return Garbled(decoded.failure());
  auto seal = SealOf(s.seal, type);
  if (!seal.ok()) return seal.failure();
  auto opened = k.OpenBox(c, *seal, r.serial, Canonical(s), {}, r.now_unix_ms);
  if (!opened.ok()) return Refused(type, opened.failure());
  return Opened<Message>{std::move(decoded).value(), opened->sender};
}

template <typename Wire>
Result<Keyring::Opened> OpenContent(const Wire& s, Keyring& k, const Receiver& r, size_t bound, Channel c,
                                    std::string_view type) {
  auto seal = SealOf(s.seal, type);
  if (!seal.ok()) return seal.failure();
  auto box = BoxOf(s.box, bound, type);
  if (!box.ok()) return box.failure();
  auto opened = k.OpenBox(c, *seal, r.serial, BoxHeader(s.robot), *box, r.now_unix_ms);
  if (!opened.ok()) return Refused(type, opened.failure());
  return opened;
}

// Chunk traffic is addressed by credential serial (the operator's push
// process has no robot id), and must be sealed by the serial it names.
template <typename Message, typename Wire>
Result<Opened<Message>> OpenChunkTraffic(const Wire& s, Keyring& k, const Receiver& r, Channel c,
                                         std::string_view type) {
  if (s.to != r.serial) return Error::NotFound(std::string(type) + ": for serial " + std::to_string(s.to));
  auto o = OpenMac<Message>(s, k, r, c, type);
  if (!o.ok()) return o;
  if (o->sender.serial != o->message.from) {
    return Error::Mismatch(std::string(type) + ": claims serial " + std::to_string(o->message.from) +
                           " but was sealed by serial " + std::to_string(o->sender.serial));
  }
  return o;
}

}  // namespace

Result<Opened<ChunkRequest>> Open(const swarmproof_wire_ChunkRequest& s, Keyring& k, const Receiver& r) {
  return OpenChunkTraffic<ChunkRequest>(s, k, r, Channel::kChunkRequest, "ChunkRequest");
}

Result<Opened<ChunkReply>> Open(const swarmproof_wire_ChunkReply& s, Keyring& k, const Receiver& r) {
  return OpenChunkTraffic<ChunkReply>(s, k, r, Channel::kChunkReply, "ChunkReply");
}

namespace {

// ---- Box plaintexts.

// A string field of a *Content type: refused when it would not fit the IDL
// bound with its NUL, or holds a NUL (a C string would end there, and the
// content would not be the encoding of what it decodes to).
bool TakeText(ByteReader& r, char* out, size_t size) {
  const uint32_t n = r.U32();
  if (!r.ok() || n >= size || !r.Has(n)) return false;
  auto b = r.Bytes(n);
  if (std::find(b.begin(), b.end(), uint8_t{0}) != b.end()) return false;
  if (n > 0) std::memcpy(out, b.data(), n);
  out[n] = '\0';
  return true;
}

// A boolean: 0 or 1, nothing else, so that one content has one encoding.
bool TakeBool(ByteReader& r, bool* out) {
  const uint8_t v = r.U8();
  *out = v == 1;
  return r.ok() && v <= 1;
}

Error BadContent(std::string_view type) { return Error::Corruption(std::string(type) + ": box content is garbled"); }

// Padding: a box is as long as its content would be with every text field
// at its IDL bound, so that its length tells a listener nothing of which
// colour, label or sensor reading it holds. What is left to see is what
// the padded size depends on: the number of walls and tasks in a
// Perception (the arena shows them to anyone).
constexpr size_t kTextField = 4;  // a text field's length prefix
constexpr size_t kPaddedSensorEvent = 4 + 8 + kTextField + kMaxSensorLength;
constexpr size_t kPaddedMotionCommand = 4 + 8 + 8 + 8 + 4 + kTextField + kMaxColourLength + 8 + 8 + 1;
constexpr size_t kPaddedObstacle = 16;
constexpr size_t kPaddedTask = kTextField + kMaxColourLength + 4 + 4 + 4 * 8;
constexpr size_t kPaddedPerceptionFixed = 4 + 8 + 8 + 3 * 8 + 4 + 4 + 1 + 4 + 4 + 2 * (kTextField + kMaxColourLength) +
                                          1 + 3 * 8;
size_t PaddedPerception(size_t obstacles, size_t tasks) {
  return kPaddedPerceptionFixed + obstacles * kPaddedObstacle + tasks * kPaddedTask;
}

std::vector<uint8_t> PaddedTo(ByteWriter w, size_t size) {
  std::vector<uint8_t> out = std::move(w).Finish();
  if (out.size() < size) out.resize(size, 0);
  return out;
}

// The rest of a content: zeros up to `size` in all, and nothing more.
bool TakePadding(ByteReader& r, size_t total, size_t size) {
  if (!r.ok() || total != size) return false;
  auto rest = r.Bytes(r.remaining());
  return std::all_of(rest.begin(), rest.end(), [](uint8_t b) { return b == 0; });
}

}  // namespace

// ---- Writing.

Status WriteSealed(Writer<swarmproof_wire_Beacon>& w, const Beacon& m, Sealer& sealer) {
  return SignAndWrite(w, m, sealer, Channel::kBeacon);
}
Status WriteSealed(Writer<swarmproof_wire_RobotStatus>& w, const StatusReport& m, Sealer& sealer) {
  return SignAndWrite(w, m, sealer, Channel::kRobotStatus);
}
Status WriteSealed(Writer<swarmproof_wire_WorldStatus>& w, const WorldStatusReport& m, Sealer& sealer) {
  return SignAndWrite(w, m, sealer, Channel::kWorldStatus);
}
Status WriteSealed(Writer<swarmproof_wire_ProofQuery>& w, const ProofQuery& m, Sealer& sealer, const Credential& to) {
  return MacAndWrite(w, m, sealer, to, Channel::kProofQuery);
}
Status WriteSealed(Writer<swarmproof_wire_ProofReply>& w, const ProofReply& m, Sealer& sealer, const Credential& to) {
  return MacAndWrite(w, m, sealer, to, Channel::kProofReply);
}
Status WriteSealed(Writer<swarmproof_wire_ChunkRequest>& w, const ChunkRequest& m, Sealer& sealer,
                   const Credential& to) {
  return MacAndWrite(w, m, sealer, to, Channel::kChunkRequest);
}
Status WriteSealed(Writer<swarmproof_wire_ChunkReply>& w, const ChunkReply& m, Sealer& sealer, const Credential& to) {
  return MacAndWrite(w, m, sealer, to, Channel::kChunkReply);
}
Status WriteSealed(Writer<swarmproof_wire_Pose>& w, const Pose& m, Sealer& sealer, const Credential& to) {
  return MacAndWrite(w, m, sealer, to, Channel::kPose);
}
Status WriteSealed(Writer<swarmproof_wire_SensorEvent>& w, const SensorEvent& m, Sealer& sealer, const Credential& to) {
  if (auto checked = Encode(m); !checked.ok()) return checked.failure();
  return BoxAndWrite(w, m.robot, ContentBytes(m), kMaxSensorBoxBytes, sealer, to, Channel::kSensorEvent);
}
Status WriteSealed(Writer<swarmproof_wire_Perception>& w, const PerceptionReport& m, Sealer& sealer,
                   const Credential& to) {
  return WriteSealed(w, m, sealer, to, Radio{});
}
Status WriteSealed(Writer<swarmproof_wire_Perception>& w, const PerceptionReport& m, Sealer& sealer,
                   const Credential& to, const Radio& heard) {
  if (auto fits = RadioFits(heard, kMaxHeardBeacons, kMaxHeardQueries, kMaxHeardReplies, "Perception"); !fits.ok()) {
    return fits;
  }
  auto checked = Encode(m);
  if (!checked.ok()) return checked.failure();
  return BoxAndWrite(w, m.robot, ContentBytesOf(checked->sample()), kMaxPerceptionBoxBytes, sealer, to,
                     Channel::kPerception, &heard);
}
Status WriteSealed(Writer<swarmproof_wire_MotionCommand>& w, const MotionCommand& m, Sealer& sealer,
                   const Credential& to) {
  return WriteSealed(w, m, sealer, to, Radio{});
}
Status WriteSealed(Writer<swarmproof_wire_MotionCommand>& w, const MotionCommand& m, Sealer& sealer,
                   const Credential& to, const Radio& radio) {
  if (auto fits = RadioFits(radio, kMaxCommandBeacons, kMaxCommandQueries, kMaxCommandReplies, "MotionCommand");
      !fits.ok()) {
    return fits;
  }
  if (auto checked = Encode(m); !checked.ok()) return checked.failure();
  return BoxAndWrite(w, m.robot, ContentBytes(m), kMaxCommandBoxBytes, sealer, to, Channel::kMotionCommand, &radio);
}

Result<SealedBeacon> SealBeacon(const Beacon& m, Sealer& sealer) {
  auto encoded = Encode(m);
  if (!encoded.ok()) return encoded.failure();
  auto seal = sealer.Sign(Channel::kBeacon, Canonical(encoded->sample()));
  if (!seal.ok()) return seal.failure();
  return SealedBeacon{m, std::move(seal).value()};
}

namespace {

template <typename Message>
Result<Sealed<Message>> MacSealed(const Message& m, Sealer& sealer, const Credential& to, Channel c) {
  auto encoded = Encode(m);
  if (!encoded.ok()) return encoded.failure();
  auto boxed = sealer.Box(c, to, Canonical(encoded->sample()), {});
  if (!boxed.ok()) return boxed.failure();
  return Sealed<Message>{m, std::move(boxed->seal)};
}

// One of a sample's radio sequences, decoded into `out`.
template <typename Message, typename Sequence>
void DecodeRadio(const Sequence& seq, size_t bound, std::string_view type, std::string_view what,
                 std::vector<Sealed<Message>>* out, RadioBatch* batch) {
  if (seq._length > bound || (seq._length > 0 && seq._buffer == nullptr)) {
    ++batch->garbled;
    batch->last_garbled = std::string(type) + ": " + std::to_string(seq._length) + " " + std::string(what) +
                          " by radio, garbled";
    return;
  }
  for (uint32_t i = 0; i < seq._length; ++i) {
    auto m = Decode(seq._buffer[i]);
    auto seal = m.ok() ? SealOf(seq._buffer[i].seal, what) : Result<Seal>(m.failure());
    if (!seal.ok()) {
      ++batch->garbled;
      batch->last_garbled = std::string(type) + ": one of its " + std::string(what) + ": " + seal.error();
      continue;
    }
    out->push_back(Sealed<Message>{std::move(m).value(), std::move(seal).value()});
  }
}

}  // namespace

Result<SealedQuery> SealQuery(const ProofQuery& m, Sealer& sealer, const Credential& to) {
  return MacSealed(m, sealer, to, Channel::kProofQuery);
}
Result<SealedReply> SealReply(const ProofReply& m, Sealer& sealer, const Credential& to) {
  return MacSealed(m, sealer, to, Channel::kProofReply);
}

RadioBatch RadioOf(const swarmproof_wire_Perception& s) {
  RadioBatch b;
  DecodeRadio(s.heard_beacons, kMaxHeardBeacons, "Perception", "beacons", &b.beacons, &b);
  DecodeRadio(s.heard_queries, kMaxHeardQueries, "Perception", "queries", &b.queries, &b);
  DecodeRadio(s.heard_replies, kMaxHeardReplies, "Perception", "replies", &b.replies, &b);
  return b;
}
RadioBatch RadioOf(const swarmproof_wire_MotionCommand& s) {
  RadioBatch b;
  DecodeRadio(s.beacon, kMaxCommandBeacons, "MotionCommand", "beacons", &b.beacons, &b);
  DecodeRadio(s.queries, kMaxCommandQueries, "MotionCommand", "queries", &b.queries, &b);
  DecodeRadio(s.replies, kMaxCommandReplies, "MotionCommand", "replies", &b.replies, &b);
  return b;
}

Status WriteCredential(Writer<swarmproof_wire_Credential>& w, const Credential& c) {
  const std::vector<uint8_t> bytes = EncodeCredential(c);
  swarmproof_wire_Credential sample{c.serial, BorrowBytes(bytes)};
  return w.Write(sample);
}

Status WriteRevocation(Writer<swarmproof_wire_Revocation>& w, const Revocation& r) {
  swarmproof_wire_Revocation sample{};
  sample.version = r.version;
  const auto n = static_cast<uint32_t>(r.serials.size());
  sample.serials = {n, n, const_cast<uint64_t*>(r.serials.data()), false};
  sample.signature = BorrowBytes(r.signature);
  return w.Write(sample);
}

Status WritePerformanceRecord(Writer<swarmproof_wire_PerformanceRecord>& w, const PerformanceRecord& r,
                              const Credential& signer) {
  const std::vector<uint8_t> bytes = EncodePerformanceRecord(r);
  const std::vector<uint8_t> credential = EncodeCredential(signer);
  if (bytes.size() > kMaxPerformanceRecordBytes) return Error{"PerformanceRecord: too large"};
  swarmproof_wire_PerformanceRecord sample{r.robot, r.index, BorrowBytes(bytes), BorrowBytes(credential)};
  return w.Write(sample);
}

Result<SignedRecord> Decode(const swarmproof_wire_PerformanceRecord& s) {
  if (s.bytes._length > kMaxPerformanceRecordBytes || s.bytes._buffer == nullptr ||
      s.credential._length != kCredentialSize || s.credential._buffer == nullptr) {
    return Error::Corruption("PerformanceRecord: garbled lengths");
  }
  auto r = DecodePerformanceRecord(std::span<const uint8_t>(s.bytes._buffer, s.bytes._length));
  if (!r.ok()) return Error::Corruption("PerformanceRecord: " + r.error());
  if (r->robot != s.robot || r->index != s.index) {
    return Error::Corruption("PerformanceRecord: keyed by another robot or operation than it holds");
  }
  auto c = DecodeCredential(std::span<const uint8_t>(s.credential._buffer, s.credential._length));
  if (!c.ok()) return Error::Corruption("PerformanceRecord: its credential: " + c.error());
  return SignedRecord{std::move(r).value(), std::move(c).value()};
}

Result<const Credential*> CheckRecordSigner(const SignedRecord& s, Keyring& keyring, uint64_t now_unix_ms) {
  const Credential* c = keyring.BySerial(s.record.serial);
  if (c == nullptr && s.signer.serial == s.record.serial && !keyring.IsRevoked(s.signer.serial)) {
    if (keyring.Admit(s.signer, now_unix_ms).ok()) c = keyring.BySerial(s.record.serial);
  }
  if (c == nullptr) return Error::NotFound("no believed credential has serial " + std::to_string(s.record.serial));
  if (auto st = CheckPerformanceRecord(s.record, *c); !st.ok()) return st.failure();
  return c;
}

Result<Credential> Decode(const swarmproof_wire_Credential& s) {
  if (s.bytes._length != kCredentialSize || s.bytes._buffer == nullptr) {
    return Error::Corruption("Credential: " + std::to_string(s.bytes._length) + " bytes, not " +
                             std::to_string(kCredentialSize));
  }
  auto c = DecodeCredential(std::span<const uint8_t>(s.bytes._buffer, s.bytes._length));
  if (!c.ok()) return Error::Corruption("Credential: " + c.error());
  if (c->serial != s.serial) return Error::Corruption("Credential: keyed by another serial than it holds");
  return c;
}

Result<Revocation> Decode(const swarmproof_wire_Revocation& s) {
  if (s.serials._length > kMaxRevokedSerials || (s.serials._length > 0 && s.serials._buffer == nullptr) ||
      s.signature._length != kEd25519SignatureSize || s.signature._buffer == nullptr) {
    return Error::Corruption("Revocation: garbled lengths");
  }
  Revocation r;
  r.version = s.version;
  if (s.serials._length > 0) r.serials.assign(s.serials._buffer, s.serials._buffer + s.serials._length);
  r.signature.assign(s.signature._buffer, s.signature._buffer + s.signature._length);
  return r;
}

TrustUpdates TakeTrustUpdates(Reader<swarmproof_wire_Credential>& credentials,
                              Reader<swarmproof_wire_Revocation>& revocations, Keyring& keyring, uint64_t now_unix_ms) {
  TrustUpdates u;
  auto refuse = [&u](size_t* count, const std::string& why) {
    ++*count;
    u.last_refusal = why;
  };
  (void)revocations.TakeEach(4, [&](const swarmproof_wire_Revocation& s) {
    auto r = Decode(s);
    if (!r.ok()) return refuse(&u.garbled, r.error());
    auto applied = keyring.Revoke(*r);
    if (!applied.ok()) return refuse(&u.refused, "Revocation: " + applied.error());
    if (*applied) u.revocations.push_back(std::move(r).value());
  });
  (void)credentials.TakeEach(64, [&](const swarmproof_wire_Credential& s) {
    auto c = Decode(s);
    if (!c.ok()) return refuse(&u.garbled, c.error());
    auto admitted = keyring.Admit(*c, now_unix_ms);
    if (!admitted.ok()) return refuse(&u.refused, "Credential: " + admitted.error());
    if (*admitted) u.admitted.push_back(std::move(c).value());
  });
  return u;
}

// ---- Opening.

bool Receiver::BeyondHearing(double x, double y) const {
  if (!hearing_at) return false;
  // NaN or infinite claims are beyond: !(d <= range) holds for them.
  return !(std::hypot(x - hearing_at->x, y - hearing_at->y) <= hearing_range_m);
}

Result<Opened<Beacon>> Open(const swarmproof_wire_Beacon& s, Keyring& k, const Receiver& r) {
  if (r.BeyondHearing(s.x, s.y)) return Error::NotFound("Beacon: from beyond hearing range");
  auto o = OpenSigned<Beacon>(s, k, r, Channel::kBeacon, "Beacon");
  if (!o.ok()) return o;
  if (auto c = ClaimedBy("Beacon", o->sender, o->message.from); !c.ok()) return c.failure();
  return o;
}

Result<Opened<Beacon>> Open(const SealedBeacon& b, Keyring& k, const Receiver& r) {
  auto e = Encode(b.message);
  if (!e.ok()) return Garbled(e.failure());
  swarmproof_wire_Beacon sample = e->sample();
  sample.seal = BorrowSeal(b.seal);
  return Open(sample, k, r);
}

Result<Opened<ProofQuery>> Open(const SealedQuery& q, Keyring& k, const Receiver& r) {
  auto e = Encode(q.message);
  if (!e.ok()) return Garbled(e.failure());
  swarmproof_wire_ProofQuery sample = e->sample();
  sample.seal = BorrowSeal(q.seal);
  return Open(sample, k, r);
}

Result<Opened<StatusReport>> Open(const swarmproof_wire_RobotStatus& s, Keyring& k, const Receiver& r) {
  auto o = OpenSigned<StatusReport>(s, k, r, Channel::kRobotStatus, "RobotStatus");
  if (!o.ok()) return o;
  if (auto c = ClaimedBy("RobotStatus", o->sender, o->message.robot); !c.ok()) return c.failure();
  return o;
}

Result<Opened<WorldStatusReport>> Open(const swarmproof_wire_WorldStatus& s, Keyring& k, const Receiver& r) {
  return OpenSigned<WorldStatusReport>(s, k, r, Channel::kWorldStatus, "WorldStatus");
}

Result<Opened<ProofQuery>> Open(const swarmproof_wire_ProofQuery& s, Keyring& k, const Receiver& r) {
  if (s.to != r.id) return Error::NotFound("ProofQuery: for robot " + std::to_string(s.to));
  auto o = OpenMac<ProofQuery>(s, k, r, Channel::kProofQuery, "ProofQuery");
  if (!o.ok()) return o;
  if (auto c = ClaimedBy("ProofQuery", o->sender, o->message.from); !c.ok()) return c.failure();
  return o;
}

Result<Opened<ProofReply>> Open(const swarmproof_wire_ProofReply& s, Keyring& k, const Receiver& r) {
  if (s.to != r.id) return Error::NotFound("ProofReply: for robot " + std::to_string(s.to));
  auto o = OpenMac<ProofReply>(s, k, r, Channel::kProofReply, "ProofReply");
  if (!o.ok()) return o;
  if (auto c = ClaimedBy("ProofReply", o->sender, o->message.from); !c.ok()) return c.failure();
  return o;
}

Result<Opened<Pose>> Open(const swarmproof_wire_Pose& s, Keyring& k, const Receiver& r) {
  if (s.robot != r.id) return Error::NotFound("Pose: for robot " + std::to_string(s.robot));
  return OpenMac<Pose>(s, k, r, Channel::kPose, "Pose");
}

Result<Opened<SensorEvent>> Open(const swarmproof_wire_SensorEvent& s, Keyring& k, const Receiver& r) {
  if (s.robot != r.id) return Error::NotFound("SensorEvent: for robot " + std::to_string(s.robot));
  auto opened = OpenContent(s, k, r, kMaxSensorBoxBytes, Channel::kSensorEvent, "SensorEvent");
  if (!opened.ok()) return opened.failure();
  auto m = ParseSensorEventContent(opened->plaintext);
  if (!m.ok()) return m.failure();
  if (m->robot != s.robot) return Error::Corruption("SensorEvent: the box is for another robot than the sample");
  return Opened<SensorEvent>{std::move(m).value(), opened->sender};
}

Result<Opened<PerceptionReport>> Open(const swarmproof_wire_Perception& s, Keyring& k, const Receiver& r) {
  if (s.robot != r.id) return Error::NotFound("Perception: for robot " + std::to_string(s.robot));
  auto opened = OpenContent(s, k, r, kMaxPerceptionBoxBytes, Channel::kPerception, "Perception");
  if (!opened.ok()) return opened.failure();
  auto m = ParsePerceptionContent(opened->plaintext);
  if (!m.ok()) return m.failure();
  if (m->robot != s.robot) return Error::Corruption("Perception: the box is for another robot than the sample");
  return Opened<PerceptionReport>{std::move(m).value(), opened->sender};
}

Result<Opened<MotionCommand>> Open(const swarmproof_wire_MotionCommand& s, Keyring& k, const Receiver& r) {
  auto opened = OpenContent(s, k, r, kMaxCommandBoxBytes, Channel::kMotionCommand, "MotionCommand");
  if (!opened.ok()) return opened.failure();
  auto m = ParseMotionCommandContent(opened->plaintext);
  if (!m.ok()) return m.failure();
  if (m->robot != s.robot) return Error::Corruption("MotionCommand: the box is for another robot than the sample");
  if (auto c = ClaimedBy("MotionCommand", opened->sender, m->robot); !c.ok()) return c.failure();
  return Opened<MotionCommand>{std::move(m).value(), opened->sender};
}

std::vector<uint8_t> CanonicalBytes(const swarmproof_wire_Beacon& s) { return Canonical(s); }
std::vector<uint8_t> CanonicalBytes(const swarmproof_wire_ProofQuery& s) { return Canonical(s); }
std::vector<uint8_t> CanonicalBytes(const swarmproof_wire_ProofReply& s) { return Canonical(s); }
std::vector<uint8_t> CanonicalBytes(const swarmproof_wire_Pose& s) { return Canonical(s); }
std::vector<uint8_t> CanonicalBytes(const swarmproof_wire_ChunkRequest& s) { return Canonical(s); }
std::vector<uint8_t> CanonicalBytes(const swarmproof_wire_ChunkReply& s) { return Canonical(s); }
std::vector<uint8_t> CanonicalBytes(const swarmproof_wire_RobotStatus& s) { return Canonical(s); }
std::vector<uint8_t> CanonicalBytes(const swarmproof_wire_WorldStatus& s) { return Canonical(s); }

// ---- Contents: the *Content types' fields, in IDL order.

std::vector<uint8_t> ContentBytes(const SensorEvent& m) {
  ByteWriter w;
  w.U32(m.robot);
  w.U64(m.tick);
  w.String(m.sensor);
  return PaddedTo(std::move(w), kPaddedSensorEvent);
}

std::vector<uint8_t> ContentBytes(const MotionCommand& m) {
  ByteWriter w;
  w.U32(m.robot);
  w.U64(m.tick);
  w.F64(m.v);
  w.F64(m.omega);
  w.U32(static_cast<uint32_t>(m.action));
  w.String(m.colour);
  w.F64(m.point.x);
  w.F64(m.point.y);
  w.U8(m.acknowledge ? 1 : 0);
  return PaddedTo(std::move(w), kPaddedMotionCommand);
}

std::vector<uint8_t> ContentBytes(const PerceptionReport& m) {
  // Through the typed content, so that the box holds exactly what the
  // PerceptionContent type can (e.g. no obstacle kinds).
  auto encoded = Encode(m);
  if (!encoded.ok()) return {};  // WriteSealed refuses it first
  return ContentBytesOf(encoded->sample());
}

namespace {

std::vector<uint8_t> ContentBytesOf(const swarmproof_wire_PerceptionContent& s) {
  ByteWriter w;
  w.U32(s.robot);
  w.U64(s.tick);
  w.U64(s.time_ms);
  for (double v : {s.x, s.y, s.theta}) w.F64(v);
  w.I32(s.cell_x);
  w.I32(s.cell_y);
  w.U8(s.in_target ? 1 : 0);
  w.U32(s.obstacles._length);
  for (uint32_t i = 0; i < s.obstacles._length; ++i) {
    w.F64(s.obstacles._buffer[i].distance);
    w.F64(s.obstacles._buffer[i].bearing);
  }
  w.U32(s.tasks._length);
  for (uint32_t i = 0; i < s.tasks._length; ++i) {
    const swarmproof_wire_SensedTask& t = s.tasks._buffer[i];
    PutText(w, t.colour);
    w.I32(t.cell_x);
    w.I32(t.cell_y);
    for (double v : {t.x, t.y, t.distance, t.bearing}) w.F64(v);
  }
  PutText(w, s.carrying);
  w.U8(s.stopped ? 1 : 0);
  PutText(w, s.delivered);
  for (double v : {s.target_x, s.target_y, s.cell_size}) w.F64(v);
  return PaddedTo(std::move(w), PaddedPerception(s.obstacles._length, s.tasks._length));
}

}  // namespace

Result<SensorEvent> ParseSensorEventContent(std::span<const uint8_t> bytes) {
  ByteReader r(bytes);
  swarmproof_wire_SensorEventContent s{};
  s.robot = r.U32();
  s.tick = r.U64();
  if (!TakeText(r, s.sensor, sizeof s.sensor) || !TakePadding(r, bytes.size(), kPaddedSensorEvent)) {
    return BadContent("SensorEvent");
  }
  auto m = Decode(s);
  if (!m.ok()) return Garbled(m.failure());
  return m;
}

Result<MotionCommand> ParseMotionCommandContent(std::span<const uint8_t> bytes) {
  ByteReader r(bytes);
  swarmproof_wire_MotionCommandContent s{};
  s.robot = r.U32();
  s.tick = r.U64();
  s.v = r.F64();
  s.omega = r.F64();
  s.action = r.U32();
  if (!TakeText(r, s.colour, sizeof s.colour)) return BadContent("MotionCommand");
  s.x = r.F64();
  s.y = r.F64();
  if (!TakeBool(r, &s.ack) || !TakePadding(r, bytes.size(), kPaddedMotionCommand)) return BadContent("MotionCommand");
  auto m = Decode(s);
  if (!m.ok()) return Garbled(m.failure());
  return m;
}

Result<PerceptionReport> ParsePerceptionContent(std::span<const uint8_t> bytes) {
  ByteReader r(bytes);
  swarmproof_wire_PerceptionContent s{};
  s.robot = r.U32();
  s.tick = r.U64();
  s.time_ms = r.U64();
  s.x = r.F64();
  s.y = r.F64();
  s.theta = r.F64();
  s.cell_x = r.I32();
  s.cell_y = r.I32();
  if (!TakeBool(r, &s.in_target)) return BadContent("Perception");
  // Counts are bounded before anything is allocated for them; the decoder
  // below then checks them against the IDL bounds.
  const uint32_t obstacles = r.U32();
  if (!r.ok() || obstacles > 64 || !r.Has(size_t{obstacles} * 16)) return BadContent("Perception");
  std::vector<swarmproof_wire_SensedObstacle> obstacle_store(obstacles);
  for (auto& o : obstacle_store) {
    o.distance = r.F64();
    o.bearing = r.F64();
  }
  const uint32_t tasks = r.U32();
  if (!r.ok() || tasks > 64) return BadContent("Perception");
  std::vector<swarmproof_wire_SensedTask> task_store(tasks);
  for (auto& t : task_store) {
    if (!TakeText(r, t.colour, sizeof t.colour)) return BadContent("Perception");
    t.cell_x = r.I32();
    t.cell_y = r.I32();
    t.x = r.F64();
    t.y = r.F64();
    t.distance = r.F64();
    t.bearing = r.F64();
  }
  if (!TakeText(r, s.carrying, sizeof s.carrying)) return BadContent("Perception");
  if (!TakeBool(r, &s.stopped)) return BadContent("Perception");
  if (!TakeText(r, s.delivered, sizeof s.delivered)) return BadContent("Perception");
  s.target_x = r.F64();
  s.target_y = r.F64();
  s.cell_size = r.F64();
  if (!TakePadding(r, bytes.size(), PaddedPerception(obstacles, tasks))) return BadContent("Perception");
  s.obstacles = {obstacles, obstacles, obstacle_store.data(), false};
  s.tasks = {tasks, tasks, task_store.data(), false};
  auto m = Decode(s);
  if (!m.ok()) return Garbled(m.failure());
  return m;
}

Result<ReplyBatch> TakeReplies(Reader<swarmproof_wire_ProofReply>& reader, size_t max, Keyring& keyring,
                               const Receiver& receiver) {
  ReplyBatch batch;
  Result<size_t> taken = reader.TakeEach(
      max, [&](const swarmproof_wire_ProofReply& sample) { AddReply(batch, sample, keyring, receiver); });
  if (!taken.ok()) return Error{taken.error()};
  return batch;
}

void AddReply(ReplyBatch& batch, const swarmproof_wire_ProofReply& sample, Keyring& keyring,
              const Receiver& receiver) {
  if (sample.to != receiver.id) {
    if (receiver.BeyondHearing(sample.x, sample.y)) {
      ++batch.not_for_us;
      return;
    }
    auto decoded = Decode(sample);
    if (!decoded.ok()) {
      ++batch.garbled;
      batch.last_garbled = decoded.error();
    } else if (decoded->kind == ReplyKind::kProof) {
      batch.overheard.push_back(std::move(decoded).value());
    } else {
      ++batch.not_for_us;
    }
    return;
  }
  AddOpened<ProofReply>(batch, Open(sample, keyring, receiver));
}

void AddReply(ReplyBatch& batch, const SealedReply& reply, Keyring& keyring, const Receiver& receiver) {
  auto e = Encode(reply.message);
  if (!e.ok()) {
    ++batch.garbled;
    batch.last_garbled = e.error();
    return;
  }
  swarmproof_wire_ProofReply sample = e->sample();
  sample.seal = BorrowSeal(reply.seal);
  AddReply(batch, sample, keyring, receiver);
}

}  // namespace swarmproof::dds
