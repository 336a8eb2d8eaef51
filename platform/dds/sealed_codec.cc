#include "platform/dds/sealed_codec.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "platform/dds/wire_fields.h"
#include "util/byte_codec.h"

namespace swarmproof::dds {
namespace {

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
Status SignAndWrite(Writer<Wire>& w, const Message& m, Sealer& sealer) {
  constexpr Channel c = ChannelOf<Wire, SealKind::kSigned>();
  auto encoded = Encode(m);
  if (!encoded.ok()) return encoded.failure();
  Wire sample = encoded->sample();  // shallow: still borrows from `encoded`
  auto seal = sealer.Sign(c, FieldBytes(sample));
  if (!seal.ok()) return seal.failure();
  sample.seal = BorrowSeal(*seal);
  return w.Write(sample);
}

template <typename Wire, typename Message>
Status MacAndWrite(Writer<Wire>& w, const Message& m, Sealer& sealer, const Credential& to) {
  constexpr Channel c = ChannelOf<Wire, SealKind::kMac>();
  auto encoded = Encode(m);
  if (!encoded.ok()) return encoded.failure();
  Wire sample = encoded->sample();
  auto boxed = sealer.Box(c, to, FieldBytes(sample), {});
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
                   const Credential& to, const Radio* radio = nullptr) {
  constexpr Channel c = ChannelOf<Wire, SealKind::kBox>();
  if (plaintext.size() > bound) {
    return Error::InvalidArgument(std::string(ChannelName(c)) + ": content of " + std::to_string(plaintext.size()) +
                                  " bytes does not fit its box");
  }
  Wire sample{};
  sample.robot = robot;
  auto boxed = sealer.Box(c, to, FieldBytes(sample), plaintext);
  if (!boxed.ok()) return boxed.failure();
  sample.seal = BorrowSeal(boxed->seal);
  sample.box = BorrowBytes(boxed->ciphertext);
  if constexpr (std::is_same_v<Wire, swarmproof_wire_Perception> ||
                std::is_same_v<Wire, swarmproof_wire_MotionCommand>) {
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
Result<Opened<Message>> OpenSigned(const Wire& s, Keyring& k, const Receiver& r, std::string_view type) {
  constexpr Channel c = ChannelOf<Wire, SealKind::kSigned>();
  auto decoded = Decode(s);
  if (!decoded.ok()) return Garbled(decoded.failure());
  auto seal = SealOf(s.seal, type);
  if (!seal.ok()) return seal.failure();
  auto sender = k.CheckSigned(c, *seal, FieldBytes(s), r.now_unix_ms);
  if (!sender.ok()) return Refused(type, sender.failure());
  return Opened<Message>{std::move(decoded).value(), *sender};
}

template <typename Message, typename Wire>
Result<Opened<Message>> OpenMac(const Wire& s, Keyring& k, const Receiver& r, std::string_view type) {
  constexpr Channel c = ChannelOf<Wire, SealKind::kMac>();
  auto decoded = Decode(s);
  if (!decoded.ok()) return Garbled(decoded.failure());
  auto seal = SealOf(s.seal, type);
  if (!seal.ok()) return seal.failure();
  auto opened = k.OpenBox(c, *seal, r.serial, FieldBytes(s), {}, r.now_unix_ms);
  if (!opened.ok()) return Refused(type, opened.failure());
  return Opened<Message>{std::move(decoded).value(), opened->sender};
}

template <typename Wire>
Result<Keyring::Opened> OpenContent(const Wire& s, Keyring& k, const Receiver& r, size_t bound, std::string_view type) {
  constexpr Channel c = ChannelOf<Wire, SealKind::kBox>();
  auto seal = SealOf(s.seal, type);
  if (!seal.ok()) return seal.failure();
  auto box = BoxOf(s.box, bound, type);
  if (!box.ok()) return box.failure();
  auto opened = k.OpenBox(c, *seal, r.serial, FieldBytes(s), *box, r.now_unix_ms);
  if (!opened.ok()) return Refused(type, opened.failure());
  return opened;
}

// Chunk traffic is addressed by credential serial (the operator's push
// process has no robot id), and must be sealed by the serial it names.
template <typename Message, typename Wire>
Result<Opened<Message>> OpenChunkTraffic(const Wire& s, Keyring& k, const Receiver& r, std::string_view type) {
  if (s.to != r.serial) return Error::NotFound(std::string(type) + ": for serial " + std::to_string(s.to));
  auto o = OpenMac<Message>(s, k, r, type);
  if (!o.ok()) return o;
  if (o->sender.serial != o->message.from) {
    return Error::Mismatch(std::string(type) + ": claims serial " + std::to_string(o->message.from) +
                           " but was sealed by serial " + std::to_string(o->sender.serial));
  }
  return o;
}

}  // namespace

Result<Opened<ChunkRequest>> Open(const swarmproof_wire_ChunkRequest& s, Keyring& k, const Receiver& r) {
  return OpenChunkTraffic<ChunkRequest>(s, k, r, "ChunkRequest");
}

Result<Opened<ChunkReply>> Open(const swarmproof_wire_ChunkReply& s, Keyring& k, const Receiver& r) {
  return OpenChunkTraffic<ChunkReply>(s, k, r, "ChunkReply");
}

namespace {

// ---- Box plaintexts (platform/dds/wire_fields.h).

Error BadContent(std::string_view type) { return Error::Corruption(std::string(type) + ": box content is garbled"); }

// The plaintext of a message's box, or empty when the codec refuses the
// message (WriteSealed refuses it first).
template <typename Message>
std::vector<uint8_t> ContentOf(const Message& m) {
  auto encoded = Encode(m);
  if (!encoded.ok()) return {};
  return BoxedBytes(encoded->sample());
}

// A box's plaintext, parsed and then decoded with the codec's checks.
template <typename Content>
auto ParseContent(std::span<const uint8_t> bytes, std::string_view type)
    -> Result<std::decay_t<decltype(Decode(std::declval<const Content&>()).value())>> {
  FieldReader reader(bytes);
  Content s{};
  if (!ParseBoxed(bytes, reader, &s)) return BadContent(type);
  auto m = Decode(s);
  if (!m.ok()) return Garbled(m.failure());
  return m;
}

}  // namespace

// ---- Writing.

Status WriteSealed(Writer<swarmproof_wire_Beacon>& w, const Beacon& m, Sealer& sealer) {
  return SignAndWrite(w, m, sealer);
}
Status WriteSealed(Writer<swarmproof_wire_RobotStatus>& w, const StatusReport& m, Sealer& sealer) {
  return SignAndWrite(w, m, sealer);
}
Status WriteSealed(Writer<swarmproof_wire_WorldStatus>& w, const WorldStatusReport& m, Sealer& sealer) {
  return SignAndWrite(w, m, sealer);
}
Status WriteSealed(Writer<swarmproof_wire_ProofQuery>& w, const ProofQuery& m, Sealer& sealer, const Credential& to) {
  return MacAndWrite(w, m, sealer, to);
}
Status WriteSealed(Writer<swarmproof_wire_ProofReply>& w, const ProofReply& m, Sealer& sealer, const Credential& to) {
  return MacAndWrite(w, m, sealer, to);
}
Status WriteSealed(Writer<swarmproof_wire_ChunkRequest>& w, const ChunkRequest& m, Sealer& sealer,
                   const Credential& to) {
  return MacAndWrite(w, m, sealer, to);
}
Status WriteSealed(Writer<swarmproof_wire_ChunkReply>& w, const ChunkReply& m, Sealer& sealer, const Credential& to) {
  return MacAndWrite(w, m, sealer, to);
}
Status WriteSealed(Writer<swarmproof_wire_Pose>& w, const Pose& m, Sealer& sealer, const Credential& to) {
  return MacAndWrite(w, m, sealer, to);
}
Status WriteSealed(Writer<swarmproof_wire_SensorEvent>& w, const SensorEvent& m, Sealer& sealer, const Credential& to) {
  auto checked = Encode(m);
  if (!checked.ok()) return checked.failure();
  return BoxAndWrite(w, m.robot, BoxedBytes(checked->sample()), kMaxSensorBoxBytes, sealer, to);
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
  return BoxAndWrite(w, m.robot, BoxedBytes(checked->sample()), kMaxPerceptionBoxBytes, sealer, to, &heard);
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
  auto checked = Encode(m);
  if (!checked.ok()) return checked.failure();
  return BoxAndWrite(w, m.robot, BoxedBytes(checked->sample()), kMaxCommandBoxBytes, sealer, to, &radio);
}

Result<SealedBeacon> SealBeacon(const Beacon& m, Sealer& sealer) {
  auto encoded = Encode(m);
  if (!encoded.ok()) return encoded.failure();
  auto seal = sealer.Sign(ChannelOf<swarmproof_wire_Beacon, SealKind::kSigned>(), FieldBytes(encoded->sample()));
  if (!seal.ok()) return seal.failure();
  return SealedBeacon{m, std::move(seal).value()};
}

namespace {

template <typename Message>
Result<Sealed<Message>> MacSealed(const Message& m, Sealer& sealer, const Credential& to) {
  auto encoded = Encode(m);
  if (!encoded.ok()) return encoded.failure();
  constexpr Channel c = ChannelOf<std::decay_t<decltype(encoded->sample())>, SealKind::kMac>();
  auto boxed = sealer.Box(c, to, FieldBytes(encoded->sample()), {});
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
  return MacSealed(m, sealer, to);
}
Result<SealedReply> SealReply(const ProofReply& m, Sealer& sealer, const Credential& to) {
  return MacSealed(m, sealer, to);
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
  auto o = OpenSigned<Beacon>(s, k, r, "Beacon");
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
  auto o = OpenSigned<StatusReport>(s, k, r, "RobotStatus");
  if (!o.ok()) return o;
  if (auto c = ClaimedBy("RobotStatus", o->sender, o->message.robot); !c.ok()) return c.failure();
  return o;
}

Result<Opened<WorldStatusReport>> Open(const swarmproof_wire_WorldStatus& s, Keyring& k, const Receiver& r) {
  return OpenSigned<WorldStatusReport>(s, k, r, "WorldStatus");
}

Result<Opened<ProofQuery>> Open(const swarmproof_wire_ProofQuery& s, Keyring& k, const Receiver& r) {
  if (s.to != r.id) return Error::NotFound("ProofQuery: for robot " + std::to_string(s.to));
  auto o = OpenMac<ProofQuery>(s, k, r, "ProofQuery");
  if (!o.ok()) return o;
  if (auto c = ClaimedBy("ProofQuery", o->sender, o->message.from); !c.ok()) return c.failure();
  return o;
}

Result<Opened<ProofReply>> Open(const swarmproof_wire_ProofReply& s, Keyring& k, const Receiver& r) {
  if (s.to != r.id) return Error::NotFound("ProofReply: for robot " + std::to_string(s.to));
  auto o = OpenMac<ProofReply>(s, k, r, "ProofReply");
  if (!o.ok()) return o;
  if (auto c = ClaimedBy("ProofReply", o->sender, o->message.from); !c.ok()) return c.failure();
  return o;
}

Result<Opened<Pose>> Open(const swarmproof_wire_Pose& s, Keyring& k, const Receiver& r) {
  if (s.robot != r.id) return Error::NotFound("Pose: for robot " + std::to_string(s.robot));
  return OpenMac<Pose>(s, k, r, "Pose");
}

Result<Opened<SensorEvent>> Open(const swarmproof_wire_SensorEvent& s, Keyring& k, const Receiver& r) {
  if (s.robot != r.id) return Error::NotFound("SensorEvent: for robot " + std::to_string(s.robot));
  auto opened = OpenContent(s, k, r, kMaxSensorBoxBytes, "SensorEvent");
  if (!opened.ok()) return opened.failure();
  auto m = ParseSensorEventContent(opened->plaintext);
  if (!m.ok()) return m.failure();
  if (m->robot != s.robot) return Error::Corruption("SensorEvent: the box is for another robot than the sample");
  return Opened<SensorEvent>{std::move(m).value(), opened->sender};
}

Result<Opened<PerceptionReport>> Open(const swarmproof_wire_Perception& s, Keyring& k, const Receiver& r) {
  if (s.robot != r.id) return Error::NotFound("Perception: for robot " + std::to_string(s.robot));
  auto opened = OpenContent(s, k, r, kMaxPerceptionBoxBytes, "Perception");
  if (!opened.ok()) return opened.failure();
  auto m = ParsePerceptionContent(opened->plaintext);
  if (!m.ok()) return m.failure();
  if (m->robot != s.robot) return Error::Corruption("Perception: the box is for another robot than the sample");
  return Opened<PerceptionReport>{std::move(m).value(), opened->sender};
}

Result<Opened<MotionCommand>> Open(const swarmproof_wire_MotionCommand& s, Keyring& k, const Receiver& r) {
  auto opened = OpenContent(s, k, r, kMaxCommandBoxBytes, "MotionCommand");
  if (!opened.ok()) return opened.failure();
  auto m = ParseMotionCommandContent(opened->plaintext);
  if (!m.ok()) return m.failure();
  if (m->robot != s.robot) return Error::Corruption("MotionCommand: the box is for another robot than the sample");
  if (auto c = ClaimedBy("MotionCommand", opened->sender, m->robot); !c.ok()) return c.failure();
  return Opened<MotionCommand>{std::move(m).value(), opened->sender};
}

std::vector<uint8_t> CanonicalBytes(const swarmproof_wire_Beacon& s) { return FieldBytes(s); }
std::vector<uint8_t> CanonicalBytes(const swarmproof_wire_ProofQuery& s) { return FieldBytes(s); }
std::vector<uint8_t> CanonicalBytes(const swarmproof_wire_ProofReply& s) { return FieldBytes(s); }
std::vector<uint8_t> CanonicalBytes(const swarmproof_wire_Pose& s) { return FieldBytes(s); }
std::vector<uint8_t> CanonicalBytes(const swarmproof_wire_ChunkRequest& s) { return FieldBytes(s); }
std::vector<uint8_t> CanonicalBytes(const swarmproof_wire_ChunkReply& s) { return FieldBytes(s); }
std::vector<uint8_t> CanonicalBytes(const swarmproof_wire_RobotStatus& s) { return FieldBytes(s); }
std::vector<uint8_t> CanonicalBytes(const swarmproof_wire_WorldStatus& s) { return FieldBytes(s); }

// ---- Contents: the *Content types' fields, as wire_fields.h describes them.

std::vector<uint8_t> ContentBytes(const SensorEvent& m) { return ContentOf(m); }
std::vector<uint8_t> ContentBytes(const MotionCommand& m) { return ContentOf(m); }
std::vector<uint8_t> ContentBytes(const PerceptionReport& m) { return ContentOf(m); }

Result<SensorEvent> ParseSensorEventContent(std::span<const uint8_t> bytes) {
  return ParseContent<swarmproof_wire_SensorEventContent>(bytes, "SensorEvent");
}
Result<MotionCommand> ParseMotionCommandContent(std::span<const uint8_t> bytes) {
  return ParseContent<swarmproof_wire_MotionCommandContent>(bytes, "MotionCommand");
}
Result<PerceptionReport> ParsePerceptionContent(std::span<const uint8_t> bytes) {
  return ParseContent<swarmproof_wire_PerceptionContent>(bytes, "Perception");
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
