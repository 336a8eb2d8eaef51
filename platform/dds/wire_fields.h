// The description of every sealed wire type: each field of the IDL struct
// (idl/swarmproof.idl), in IDL order, written once with its kind, its bound
// and the core message's field it carries. What a seal covers, and how a
// sample maps to its message, follow from it, so that a field cannot be
// added to the wire and left out of its signature, MAC or box:
//
//   FieldBytes(s)       the signed or MACed bytes of a Beacon, ProofQuery,
//                       ProofReply, Pose, ChunkRequest, ChunkReply,
//                       RobotStatus or WorldStatus sample; for a boxed
//                       sample (SensorEvent, Perception, MotionCommand),
//                       its clear fields, the header the box's tag covers;
//   BoxedBytes(s)       the plaintext of a box: a *Content sample's fields,
//                       then zeros up to PaddedSize(s), the length with
//                       every text field at its bound (sealed_codec.h says
//                       why); ParseBoxed, the inverse, refuses any byte
//                       string BoxedBytes would not have written;
//   CheckShape(type, s) every sequence within its bound with a buffer, every
//                       text ending within its array: what the codec checks
//                       first, before anything reads the sample;
//   Encode, Decode      (codec.cc) each field to and from the core message's,
//                       the one the description names.
//
// A description is a function template, `Fields(v, s)`, that calls one
// method of the visitor `v` per field, naming the field, its kind and bound
// and, last, the core message's field it carries (SWARMPROOF_CORE; none for
// the clear fields of a boxed sample, which no core message has):
//
//   v.Field(name, f, core)            a scalar: uint8_t, uint32_t, int32_t, uint64_t or double as
//                                     itself, little-endian (a double as its IEEE-754 bits), bool as
//                                     u8 0 or 1; the core's may be an enum or a wider integer
//   v.Hash(name, h, core)             a Hash (up to kMaxHashLength bytes): u8 length, the bytes; the
//                                     core's a Digest, or an optional one (empty: none)
//   v.Hashes(name, seq, bound, core)  a sequence of Hashes: u8 count, each as a Hash
//   v.Octets(name, seq, bound, core)  a sequence of octets: u32 length, the bytes
//   v.Seq(name, seq, bound, core)     any other sequence: u32 count, each element as a scalar, or
//                                     as a struct by its own Fields
//   v.Text(name, array, core[, fit])  a string<N> (char[N + 1]): u32 length, the bytes before the
//                                     NUL; the core's a string, or an optional one (empty: none)
//   v.Unsealed(name, f)               a field outside this sample's seal, in no bytes above: the
//                                     seal itself, a box's ciphertext, and what the bridge's radio
//                                     carries (each message holding its own seal)
//
// Every IDL field is listed, the unsealed ones included, so that a test can
// hold each description against the type's IDL descriptor
// (tests/platform/dds/sealed_fields_test.cc: every field listed with its
// bound, and every sealed field changes the bytes). The bytes are those of
// the wire format robots already sign: changing an encoding rule or the
// order of a description breaks every seal between builds
// (tests/platform/dds/wire_bytes_test.cc).
//
// The visitors read only what the lengths say: FieldBytes and BoxedBytes
// REQUIRE a sample that passed CheckShape (the codec's checks begin with it).
#ifndef SWARMPROOF_PLATFORM_DDS_WIRE_FIELDS_H_
#define SWARMPROOF_PLATFORM_DDS_WIRE_FIELDS_H_

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "platform/dds/codec.h"
#include "platform/dds/topics.h"
#include "util/byte_codec.h"

namespace swarmproof::dds {

// S is the wire type W, const or not: a description serves readers and
// writers alike.
template <typename S, typename W>
concept WireOf = std::is_same_v<std::remove_const_t<S>, W>;

// The field of the core message (lib/sync/messages.h, or codec.h's plain
// structs) that a wire field carries, for Encode and Decode: an accessor
// from the message to it.
#define SWARMPROOF_CORE(path) [](auto& m) -> auto& { return m.path; }

// What Encode does with a text longer than its bound: refuse the message,
// or cut the text (a log line, where the head is what matters).
enum class TextFit : uint8_t { kWhole, kCut };

// ---- The descriptions.

template <typename V, WireOf<swarmproof_wire_Beacon> S>
void Fields(V& v, S& s) {
  v.Field("from", s.from, SWARMPROOF_CORE(from));
  v.Hash("root", s.root, SWARMPROOF_CORE(root));
  v.Field("index", s.index, SWARMPROOF_CORE(index));
  v.Field("x", s.x, SWARMPROOF_CORE(position.x));
  v.Field("y", s.y, SWARMPROOF_CORE(position.y));
  v.Unsealed("seal", s.seal);
}

template <typename V, WireOf<swarmproof_wire_ProofQuery> S>
void Fields(V& v, S& s) {
  v.Field("from", s.from, SWARMPROOF_CORE(from));
  v.Field("to", s.to, SWARMPROOF_CORE(to));
  v.Hash("root", s.root, SWARMPROOF_CORE(root));
  v.Field("query_id", s.query_id, SWARMPROOF_CORE(query_id));
  v.Field("start", s.start, SWARMPROOF_CORE(start));
  v.Field("count", s.count, SWARMPROOF_CORE(count));
  v.Field("x", s.x, SWARMPROOF_CORE(position.x));
  v.Field("y", s.y, SWARMPROOF_CORE(position.y));
  v.Field("want_paths", s.want_paths, SWARMPROOF_CORE(want_paths));
  v.Unsealed("seal", s.seal);
}

template <typename V, WireOf<swarmproof_wire_ProofReply> S>
void Fields(V& v, S& s) {
  v.Field("from", s.from, SWARMPROOF_CORE(from));
  v.Field("to", s.to, SWARMPROOF_CORE(to));
  v.Hash("root", s.root, SWARMPROOF_CORE(root));
  v.Field("query_id", s.query_id, SWARMPROOF_CORE(query_id));
  v.Field("index", s.index, SWARMPROOF_CORE(proof.inclusion.index));
  v.Field("size", s.size, SWARMPROOF_CORE(proof.inclusion.size));
  v.Hash("h_s", s.h_s, SWARMPROOF_CORE(proof.evidence.h_s));
  v.Hash("h_a", s.h_a, SWARMPROOF_CORE(proof.evidence.h_a));
  v.Hash("h_l", s.h_l, SWARMPROOF_CORE(proof.evidence.h_l));
  v.Hashes("path", s.path, kMaxPathLength, SWARMPROOF_CORE(proof.inclusion.path));
  v.Field("x", s.x, SWARMPROOF_CORE(position.x));
  v.Field("y", s.y, SWARMPROOF_CORE(position.y));
  v.Field("kind", s.kind, SWARMPROOF_CORE(kind));
  v.Field("retry_after_ms", s.retry_after_ms, SWARMPROOF_CORE(retry_after_ms));
  v.Unsealed("seal", s.seal);
}

template <typename V, WireOf<swarmproof_wire_Pose> S>
void Fields(V& v, S& s) {
  v.Field("robot", s.robot, SWARMPROOF_CORE(robot));
  v.Field("tick", s.tick, SWARMPROOF_CORE(tick));
  v.Field("x", s.x, SWARMPROOF_CORE(position.x));
  v.Field("y", s.y, SWARMPROOF_CORE(position.y));
  v.Field("theta", s.theta, SWARMPROOF_CORE(theta));
  v.Unsealed("seal", s.seal);
}

template <typename V, WireOf<swarmproof_wire_ChunkRequest> S>
void Fields(V& v, S& s) {
  v.Field("from", s.from, SWARMPROOF_CORE(from));
  v.Field("to", s.to, SWARMPROOF_CORE(to));
  v.Hash("root", s.root, SWARMPROOF_CORE(root));
  v.Field("chunk_log2", s.chunk_log2, SWARMPROOF_CORE(chunk_log2));
  v.Field("index", s.index, SWARMPROOF_CORE(index));
  v.Unsealed("seal", s.seal);
}

template <typename V, WireOf<swarmproof_wire_ChunkReply> S>
void Fields(V& v, S& s) {
  v.Field("from", s.from, SWARMPROOF_CORE(from));
  v.Field("to", s.to, SWARMPROOF_CORE(to));
  v.Hash("root", s.root, SWARMPROOF_CORE(root));
  v.Field("chunk_log2", s.chunk_log2, SWARMPROOF_CORE(chunk.chunk_log2));
  v.Field("index", s.index, SWARMPROOF_CORE(chunk.index));
  v.Field("tree_size", s.tree_size, SWARMPROOF_CORE(chunk.tree_size));
  v.Octets("leaves", s.leaves, kMaxChunkLeafBytes, SWARMPROOF_CORE(chunk.leaves));
  v.Hashes("path", s.path, kMaxChunkPathLength, SWARMPROOF_CORE(chunk.path));
  v.Unsealed("seal", s.seal);
}

template <typename V, WireOf<swarmproof_wire_ProofExchange> S>
void Fields(V& v, S& s) {
  v.Field("prover", s.prover, SWARMPROOF_CORE(prover));
  v.Field("index", s.index, SWARMPROOF_CORE(index));
  v.Field("at_ms", s.at_ms, SWARMPROOF_CORE(at_ms));
  v.Field("accepted", s.accepted, SWARMPROOF_CORE(accepted));
}

template <typename V, WireOf<swarmproof_wire_RobotStatus> S>
void Fields(V& v, S& s) {
  v.Field("robot", s.robot, SWARMPROOF_CORE(robot));
  v.Field("mission_version", s.mission_version, SWARMPROOF_CORE(mission_version));
  v.Hash("root", s.root, SWARMPROOF_CORE(root));
  v.Field("index", s.index, SWARMPROOF_CORE(index));
  v.Field("size", s.size, SWARMPROOF_CORE(size));
  v.Field("x", s.x, SWARMPROOF_CORE(position.x));
  v.Field("y", s.y, SWARMPROOF_CORE(position.y));
  v.Field("proofs_sent", s.proofs_sent, SWARMPROOF_CORE(proofs_sent));
  v.Field("proofs_received", s.proofs_received, SWARMPROOF_CORE(proofs_received));
  v.Field("proofs_rejected", s.proofs_rejected, SWARMPROOF_CORE(proofs_rejected));
  v.Field("paper_bytes_sent", s.paper_bytes_sent, SWARMPROOF_CORE(paper_bytes_sent));
  v.Field("bytes_sent", s.bytes_sent, SWARMPROOF_CORE(bytes_sent));
  v.Field("operations_performed", s.operations_performed, SWARMPROOF_CORE(operations_performed));
  v.Field("messages_received", s.messages_received, SWARMPROOF_CORE(messages_received));
  v.Field("samples_refused", s.samples_refused, SWARMPROOF_CORE(samples_refused));
  v.Field("finished_ms", s.finished_ms, SWARMPROOF_CORE(finished_ms));
  v.Seq("accepted_at_ms", s.accepted_at_ms, kMaxAcceptedTimes, SWARMPROOF_CORE(accepted_at_ms));
  v.Field("refused_version", s.refused_version, SWARMPROOF_CORE(refused_version));
  v.Hash("refused_root", s.refused_root, SWARMPROOF_CORE(refused_root));
  v.Text("refused_reason", s.refused_reason, SWARMPROOF_CORE(refused_reason), TextFit::kCut);
  v.Field("theta", s.theta, SWARMPROOF_CORE(theta));
  v.Field("controller_state", s.controller_state, SWARMPROOF_CORE(controller_state));
  v.Field("time_ms", s.time_ms, SWARMPROOF_CORE(time_ms));
  v.Field("suspensions", s.suspensions, SWARMPROOF_CORE(suspensions));
  v.Field("exchanges_total", s.exchanges_total, SWARMPROOF_CORE(exchanges_total));
  v.Seq("exchanges", s.exchanges, kMaxStatusExchanges, SWARMPROOF_CORE(exchanges));
  v.Field("proof_bytes_sent", s.proof_bytes_sent, SWARMPROOF_CORE(proof_bytes_sent));
  v.Field("overheard_accepted", s.overheard_accepted, SWARMPROOF_CORE(overheard_accepted));
  v.Field("notices_sent", s.notices_sent, SWARMPROOF_CORE(notices_sent));
  v.Seq("sent_at_ms", s.sent_at_ms, kMaxAcceptedTimes, SWARMPROOF_CORE(sent_at_ms));
  v.Seq("sent_bytes", s.sent_bytes, kMaxAcceptedTimes, SWARMPROOF_CORE(sent_bytes));
  v.Unsealed("seal", s.seal);
}

template <typename V, WireOf<swarmproof_wire_WorldStatus> S>
void Fields(V& v, S& s) {
  v.Field("tick", s.tick, SWARMPROOF_CORE(tick));
  v.Field("time_ms", s.time_ms, SWARMPROOF_CORE(time_ms));
  v.Field("robots", s.robots, SWARMPROOF_CORE(robots));
  v.Field("robots_answering", s.robots_answering, SWARMPROOF_CORE(robots_answering));
  v.Field("deliveries", s.deliveries, SWARMPROOF_CORE(deliveries));
  v.Field("stopped", s.stopped, SWARMPROOF_CORE(stopped));
  v.Field("time_cap_reached", s.time_cap_reached, SWARMPROOF_CORE(time_cap_reached));
  v.Unsealed("seal", s.seal);
}

// The boxed types: the clear robot id, bound to the box as its header.
template <typename V, WireOf<swarmproof_wire_SensorEvent> S>
void Fields(V& v, S& s) {
  v.Field("robot", s.robot);
  v.Unsealed("seal", s.seal);
  v.Unsealed("box", s.box);
}

template <typename V, WireOf<swarmproof_wire_Perception> S>
void Fields(V& v, S& s) {
  v.Field("robot", s.robot);
  v.Unsealed("seal", s.seal);
  v.Unsealed("box", s.box);
  v.Unsealed("heard_beacons", s.heard_beacons);
  v.Unsealed("heard_queries", s.heard_queries);
  v.Unsealed("heard_replies", s.heard_replies);
}

template <typename V, WireOf<swarmproof_wire_MotionCommand> S>
void Fields(V& v, S& s) {
  v.Field("robot", s.robot);
  v.Unsealed("seal", s.seal);
  v.Unsealed("box", s.box);
  v.Unsealed("beacon", s.beacon);
  v.Unsealed("queries", s.queries);
  v.Unsealed("replies", s.replies);
}

// What the boxes hold.
template <typename V, WireOf<swarmproof_wire_SensorEventContent> S>
void Fields(V& v, S& s) {
  v.Field("robot", s.robot, SWARMPROOF_CORE(robot));
  v.Field("tick", s.tick, SWARMPROOF_CORE(tick));
  v.Text("sensor", s.sensor, SWARMPROOF_CORE(sensor));
}

template <typename V, WireOf<swarmproof_wire_SensedObstacle> S>
void Fields(V& v, S& s) {
  v.Field("distance", s.distance, SWARMPROOF_CORE(distance_m));
  v.Field("bearing", s.bearing, SWARMPROOF_CORE(bearing_rad));
}

template <typename V, WireOf<swarmproof_wire_SensedTask> S>
void Fields(V& v, S& s) {
  v.Text("colour", s.colour, SWARMPROOF_CORE(colour));
  v.Field("cell_x", s.cell_x, SWARMPROOF_CORE(cell.x));
  v.Field("cell_y", s.cell_y, SWARMPROOF_CORE(cell.y));
  v.Field("x", s.x, SWARMPROOF_CORE(centre.x()));
  v.Field("y", s.y, SWARMPROOF_CORE(centre.y()));
  v.Field("distance", s.distance, SWARMPROOF_CORE(distance_m));
  v.Field("bearing", s.bearing, SWARMPROOF_CORE(bearing_rad));
}

template <typename V, WireOf<swarmproof_wire_PerceptionContent> S>
void Fields(V& v, S& s) {
  v.Field("robot", s.robot, SWARMPROOF_CORE(robot));
  v.Field("tick", s.tick, SWARMPROOF_CORE(tick));
  v.Field("time_ms", s.time_ms, SWARMPROOF_CORE(time_ms));
  v.Field("x", s.x, SWARMPROOF_CORE(sense.perception.pose.x));
  v.Field("y", s.y, SWARMPROOF_CORE(sense.perception.pose.y));
  v.Field("theta", s.theta, SWARMPROOF_CORE(sense.perception.pose.theta));
  v.Field("cell_x", s.cell_x, SWARMPROOF_CORE(sense.perception.cell.x));
  v.Field("cell_y", s.cell_y, SWARMPROOF_CORE(sense.perception.cell.y));
  v.Field("in_target", s.in_target, SWARMPROOF_CORE(sense.perception.in_target));
  v.Seq("obstacles", s.obstacles, world::kObstacleCapacity, SWARMPROOF_CORE(sense.perception.obstacles));
  v.Seq("tasks", s.tasks, world::kVisibleTaskCapacity, SWARMPROOF_CORE(sense.perception.tasks));
  v.Text("carrying", s.carrying, SWARMPROOF_CORE(sense.carrying));
  v.Field("stopped", s.stopped, SWARMPROOF_CORE(sense.stopped));
  v.Text("delivered", s.delivered, SWARMPROOF_CORE(sense.delivered));
  v.Field("target_x", s.target_x, SWARMPROOF_CORE(sense.target_centre.x()));
  v.Field("target_y", s.target_y, SWARMPROOF_CORE(sense.target_centre.y()));
  v.Field("cell_size", s.cell_size, SWARMPROOF_CORE(sense.cell_size_m));
}

template <typename V, WireOf<swarmproof_wire_MotionCommandContent> S>
void Fields(V& v, S& s) {
  v.Field("robot", s.robot, SWARMPROOF_CORE(robot));
  v.Field("tick", s.tick, SWARMPROOF_CORE(tick));
  v.Field("v", s.v, SWARMPROOF_CORE(v));
  v.Field("omega", s.omega, SWARMPROOF_CORE(omega));
  v.Field("action", s.action, SWARMPROOF_CORE(action));
  v.Text("colour", s.colour, SWARMPROOF_CORE(colour));
  v.Field("x", s.x, SWARMPROOF_CORE(point.x));
  v.Field("y", s.y, SWARMPROOF_CORE(point.y));
  v.Field("ack", s.ack, SWARMPROOF_CORE(acknowledge));
}

// ---- The encoding, from the descriptions.

// Writes the sealed fields of a checked sample.
class FieldWriter {
 public:
  void Field(const char*, uint8_t v, const auto&...) { w_.U8(v); }
  void Field(const char*, bool v, const auto&...) { w_.U8(v ? 1 : 0); }
  void Field(const char*, uint32_t v, const auto&...) { w_.U32(v); }
  void Field(const char*, int32_t v, const auto&...) { w_.I32(v); }
  void Field(const char*, uint64_t v, const auto&...) { w_.U64(v); }
  void Field(const char*, double v, const auto&...) { w_.F64(v); }
  void Hash(const char*, const swarmproof_wire_Hash& h, const auto&...) {
    w_.U8(static_cast<uint8_t>(h._length));
    if (h._length > 0) w_.Bytes(std::span<const uint8_t>(h._buffer, h._length));
  }
  void Hashes(const char* name, const dds_sequence_swarmproof_wire_Hash& seq, size_t, const auto&...) {
    w_.U8(static_cast<uint8_t>(seq._length));
    for (uint32_t i = 0; i < seq._length; ++i) Hash(name, seq._buffer[i]);
  }
  void Octets(const char*, const dds_sequence_octet& seq, size_t, const auto&...) {
    w_.U32(seq._length);
    if (seq._length > 0) w_.Bytes(std::span<const uint8_t>(seq._buffer, seq._length));
  }
  template <typename Sequence>
  void Seq(const char* name, const Sequence& seq, size_t, const auto&...) {
    w_.U32(seq._length);
    for (uint32_t i = 0; i < seq._length; ++i) Element(name, seq._buffer[i]);
  }
  template <size_t N>
  void Text(const char*, const char (&text)[N], const auto&...) {
    w_.String(std::string_view(text, strnlen(text, N)));
  }
  template <typename T>
  void Unsealed(const char*, const T&) {}

  std::vector<uint8_t> Finish() && { return std::move(w_).Finish(); }

 private:
  template <typename E>
  void Element(const char* name, const E& e) {
    if constexpr (std::is_arithmetic_v<E>) {
      Field(name, e);
    } else {
      Fields(*this, e);
    }
  }
  ByteWriter w_;
};

// The length FieldWriter would write for a sample with every text field at
// its bound (and every sequence at its own length).
class PaddedSizer {
 public:
  template <typename T>
  void Field(const char*, T, const auto&...) {
    static_assert(sizeof(bool) == 1);
    size_ += sizeof(T);
  }
  void Hash(const char*, const swarmproof_wire_Hash& h, const auto&...) { size_ += 1 + h._length; }
  void Hashes(const char* name, const dds_sequence_swarmproof_wire_Hash& seq, size_t, const auto&...) {
    size_ += 1;
    for (uint32_t i = 0; i < seq._length; ++i) Hash(name, seq._buffer[i]);
  }
  void Octets(const char*, const dds_sequence_octet& seq, size_t, const auto&...) { size_ += 4 + seq._length; }
  template <typename Sequence>
  void Seq(const char* name, const Sequence& seq, size_t, const auto&...) {
    size_ += 4;
    for (uint32_t i = 0; i < seq._length; ++i) {
      if constexpr (std::is_arithmetic_v<std::remove_reference_t<decltype(*seq._buffer)>>) {
        Field(name, seq._buffer[i]);
      } else {
        Fields(*this, seq._buffer[i]);
      }
    }
  }
  template <size_t N>
  void Text(const char*, const char (&)[N], const auto&...) {
    size_ += 4 + (N - 1);
  }
  template <typename T>
  void Unsealed(const char*, const T&) {}

  size_t size() const { return size_; }

 private:
  size_t size_ = 0;
};

// Reads what FieldWriter wrote into a sample whose sequences point into
// storage the reader owns: the sample is valid while the reader lives. Reads
// only what the bytes hold, and refuses (ok() false) a length beyond them,
// a text longer than its bound or holding a NUL (the sample would not be
// the reading of these bytes), a boolean other than 0 or 1 (one content,
// one encoding), and a count above kMaxElements before anything is
// allocated for it; the codec's checks then hold the counts to their IDL
// bounds.
class FieldReader {
 public:
  static constexpr uint32_t kMaxElements = 64;

  explicit FieldReader(std::span<const uint8_t> bytes) : r_(bytes) {}

  bool ok() const { return ok_ && r_.ok(); }
  // Whether everything after what was read is zero.
  bool RestIsZero() {
    auto rest = r_.Bytes(r_.remaining());
    return std::all_of(rest.begin(), rest.end(), [](uint8_t b) { return b == 0; });
  }

  void Field(const char*, uint8_t& v, const auto&...) { v = r_.U8(); }
  void Field(const char*, bool& v, const auto&...) {
    const uint8_t b = r_.U8();
    v = b == 1;
    if (b > 1) ok_ = false;
  }
  void Field(const char*, uint32_t& v, const auto&...) { v = r_.U32(); }
  void Field(const char*, int32_t& v, const auto&...) { v = r_.I32(); }
  void Field(const char*, uint64_t& v, const auto&...) { v = r_.U64(); }
  void Field(const char*, double& v, const auto&...) { v = r_.F64(); }
  void Hash(const char*, swarmproof_wire_Hash& h, const auto&...) {
    const uint32_t n = r_.U8();
    if (!ok() || n > kMaxHashLength || !r_.Has(n)) return Fail();
    h = {n, n, Store<uint8_t>(r_.Bytes(n)), false};
  }
  void Hashes(const char* name, dds_sequence_swarmproof_wire_Hash& seq, size_t bound, const auto&...) {
    const uint32_t n = r_.U8();
    if (!ok() || n > bound) return Fail();
    swarmproof_wire_Hash* hashes = Allocate<swarmproof_wire_Hash>(n);
    for (uint32_t i = 0; i < n; ++i) Hash(name, hashes[i]);
    seq = {n, n, hashes, false};
  }
  void Octets(const char*, dds_sequence_octet& seq, size_t bound, const auto&...) {
    const uint32_t n = r_.U32();
    if (!ok() || n > bound || !r_.Has(n)) return Fail();
    seq = {n, n, Store<uint8_t>(r_.Bytes(n)), false};
  }
  template <typename Sequence>
  void Seq(const char* name, Sequence& seq, size_t, const auto&...) {
    using E = std::remove_reference_t<decltype(*seq._buffer)>;
    const uint32_t n = r_.U32();
    if (!ok() || n > kMaxElements) return Fail();
    E* elements = Allocate<E>(n);
    for (uint32_t i = 0; i < n && ok(); ++i) {
      if constexpr (std::is_arithmetic_v<E>) {
        Field(name, elements[i]);
      } else {
        Fields(*this, elements[i]);
      }
    }
    seq = {n, n, elements, false};
  }
  template <size_t N>
  void Text(const char*, char (&text)[N], const auto&...) {
    const uint32_t n = r_.U32();
    if (!ok() || n >= N || !r_.Has(n)) return Fail();
    auto b = r_.Bytes(n);
    if (std::find(b.begin(), b.end(), uint8_t{0}) != b.end()) return Fail();
    if (n > 0) std::memcpy(text, b.data(), n);
    text[n] = '\0';
  }
  template <typename T>
  void Unsealed(const char*, T&) {}

 private:
  void Fail() { ok_ = false; }
  template <typename E>
  E* Allocate(uint32_t n) {
    auto store = std::make_shared<std::vector<E>>(n);
    kept_.push_back(store);
    return n == 0 ? nullptr : store->data();
  }
  template <typename E>
  E* Store(std::span<const uint8_t> bytes) {
    E* out = Allocate<E>(static_cast<uint32_t>(bytes.size()));
    if (!bytes.empty()) std::memcpy(out, bytes.data(), bytes.size());
    return out;
  }

  ByteReader r_;
  bool ok_ = true;
  std::vector<std::shared_ptr<void>> kept_;
};

// Checks what every reader of a sample relies on before it reads one: each
// sequence within its bound and, when not empty, with a buffer; each text
// NUL-terminated within its array. The first failure is kept, named by
// field. What a field's value must be beyond that is the codec's Check.
class ShapeChecker {
 public:
  explicit ShapeChecker(std::string_view type) : type_(type) {}

  template <typename T>
  void Field(const char*, const T&, const auto&...) {}
  void Hash(std::string_view name, const swarmproof_wire_Hash& h, const auto&...) {
    Bounded(name, h._length, h._buffer, kMaxHashLength);
  }
  void Hashes(const char* name, const dds_sequence_swarmproof_wire_Hash& seq, size_t bound, const auto&...) {
    if (!Bounded(name, seq._length, seq._buffer, bound)) return;
    for (uint32_t i = 0; i < seq._length; ++i) Hash(std::string(name) + "[" + std::to_string(i) + "]", seq._buffer[i]);
  }
  void Octets(const char* name, const dds_sequence_octet& seq, size_t bound, const auto&...) {
    Bounded(name, seq._length, seq._buffer, bound);
  }
  template <typename Sequence>
  void Seq(const char* name, const Sequence& seq, size_t bound, const auto&...) {
    using E = std::remove_cvref_t<decltype(*seq._buffer)>;
    if (!Bounded(name, seq._length, seq._buffer, bound)) return;
    if constexpr (!std::is_arithmetic_v<E>) {
      for (uint32_t i = 0; i < seq._length && ok(); ++i) Fields(*this, seq._buffer[i]);
    }
  }
  template <size_t N>
  void Text(const char* name, const char (&text)[N], const auto&...) {
    if (ok() && std::memchr(text, '\0', N) == nullptr) Fail(name, "is not NUL-terminated within its bound");
  }
  template <typename T>
  void Unsealed(const char*, const T&) {}

  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }

 private:
  bool Bounded(std::string_view name, uint32_t length, const void* buffer, size_t bound) {
    if (!ok()) return false;
    if (length > bound) {
      Fail(name, "has length " + std::to_string(length) + ", above its bound of " + std::to_string(bound));
    } else if (length > 0 && buffer == nullptr) {
      Fail(name, "has length " + std::to_string(length) + " but no buffer");
    }
    return ok();
  }
  void Fail(std::string_view name, const std::string& why) {
    error_ = std::string(type_) + ": " + std::string(name) + " " + why;
  }

  std::string_view type_;
  std::string error_;
};

// Whether a sample's shape is sound (ShapeChecker), else why not.
template <typename Wire>
Status CheckShape(std::string_view type, const Wire& s) {
  ShapeChecker c(type);
  Fields(c, s);
  if (!c.ok()) return Error{c.error()};
  return OkStatus();
}

// The sealed fields of a checked sample, as the seal covers them.
template <typename Wire>
std::vector<uint8_t> FieldBytes(const Wire& s) {
  FieldWriter w;
  Fields(w, s);
  return std::move(w).Finish();
}

template <typename Wire>
size_t PaddedSize(const Wire& s) {
  PaddedSizer p;
  Fields(p, s);
  return p.size();
}

// A box's plaintext: the content's fields, then zeros up to PaddedSize.
template <typename Content>
std::vector<uint8_t> BoxedBytes(const Content& s) {
  std::vector<uint8_t> out = FieldBytes(s);
  out.resize(std::max(out.size(), PaddedSize(s)), 0);
  return out;
}

// Reads a box's plaintext into `s` (borrowing from `reader`): true iff the
// bytes are exactly what BoxedBytes writes for the sample read.
template <typename Content>
bool ParseBoxed(std::span<const uint8_t> bytes, FieldReader& reader, Content* s) {
  Fields(reader, *s);
  return reader.ok() && bytes.size() == PaddedSize(*s) && reader.RestIsZero();
}

}  // namespace swarmproof::dds

#endif  // SWARMPROOF_PLATFORM_DDS_WIRE_FIELDS_H_
