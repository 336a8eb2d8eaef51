#include "platform/dds/codec.h"

#include <cmath>
#include <cstdio>
#include <algorithm>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <span>

#include "platform/dds/wire_fields.h"

namespace swarmproof::dds {

// Builds Encoded<Wire> objects, which nobody else may (their invariants are
// the codec's).
struct EncodeAccess {
  template <typename Wire>
  static Encoded<Wire> Make() {
    return Encoded<Wire>();
  }
  template <typename Wire>
  static Wire& sample(Encoded<Wire>& encoded) {
    return encoded.sample_;
  }
  template <typename Wire>
  static std::vector<swarmproof_wire_Hash>& path_hashes(Encoded<Wire>& encoded) {
    return encoded.path_hashes_;
  }
  template <typename Wire>
  static PerceptionStorage& perception_storage(Encoded<Wire>& encoded) {
    return encoded.perception_;
  }
  template <typename Wire>
  static std::vector<swarmproof_wire_ProofExchange>& exchanges(Encoded<Wire>& encoded) {
    return encoded.exchanges_;
  }
  template <typename Wire>
  static std::vector<uint8_t>& bytes(Encoded<Wire>& encoded) {
    return encoded.bytes_;
  }
};

namespace {

std::string Bytes(size_t n) { return std::to_string(n) + (n == 1 ? " byte" : " bytes"); }

// A sequence's length within its bound and, when non-zero, a buffer to read.
// Checked before anything reads the buffer.
Status CheckSequence(std::string_view type, std::string_view field, uint32_t length, const void* buffer, size_t bound) {
  if (length > bound) {
    return Error{std::string(type) + ": " + std::string(field) + " has length " + std::to_string(length) +
                 ", above its bound of " + std::to_string(bound)};
  }
  if (length > 0 && buffer == nullptr) {
    return Error{std::string(type) + ": " + std::string(field) + " has length " + std::to_string(length) +
                 " but no buffer"};
  }
  return OkStatus();
}

bool IsDigestLength(size_t n) { return n == 32 || n == 64; }

// A digest: SHA-256 and SHA3-256 give 32 bytes, SHA-512 64.
Status CheckDigest(std::string_view type, std::string_view field, const swarmproof_wire_Hash& hash,
                   bool allow_empty = false) {
  if (Status s = CheckSequence(type, field, hash._length, hash._buffer, kMaxHashLength); !s.ok()) return s;
  if (allow_empty && hash._length == 0) return OkStatus();
  if (!IsDigestLength(hash._length)) {
    return Error{std::string(type) + ": " + std::string(field) + " is " + Bytes(hash._length) + ", not 32 or 64"};
  }
  return OkStatus();
}

// A hash that must have the same length as the message's root.
Status CheckSameLength(std::string_view type, std::string_view field, const swarmproof_wire_Hash& hash,
                       uint32_t root_length) {
  if (Status s = CheckSequence(type, field, hash._length, hash._buffer, kMaxHashLength); !s.ok()) return s;
  if (hash._length != root_length) {
    return Error{std::string(type) + ": " + std::string(field) + " is " + Bytes(hash._length) + " but root is " +
                 Bytes(root_length)};
  }
  return OkStatus();
}

Status CheckFinite(std::string_view type, std::string_view what, std::initializer_list<double> values) {
  for (double v : values) {
    if (!std::isfinite(v)) return Error{std::string(type) + ": " + std::string(what) + " is not finite"};
  }
  return OkStatus();
}

Status CheckPosition(std::string_view type, double x, double y) { return CheckFinite(type, "position", {x, y}); }

// REQUIRES: hash passed CheckSequence
Digest ToDigest(const swarmproof_wire_Hash& hash) {
  return Digest(std::span<const uint8_t>(hash._buffer, hash._length));
}

// A Hash sequence pointing at the digest's bytes; never freed by Cyclone
// (_release false).
swarmproof_wire_Hash BorrowHash(const Digest& digest) {
  const auto length = static_cast<uint32_t>(digest.size());
  return swarmproof_wire_Hash{length, length, const_cast<uint8_t*>(digest.data()), false};
}

dds_sequence_octet BorrowBytes(const std::vector<uint8_t>& bytes) {
  const auto length = static_cast<uint32_t>(bytes.size());
  return dds_sequence_octet{length, length, const_cast<uint8_t*>(bytes.data()), false};
}

// ---- Checks, shared by Decode (before reading) and Encode (on its output).
// Each described type's check begins with its shape (wire_fields.h): every
// sequence within its bound with a buffer, every text terminated; the rules
// below are on the values.

Status Check(const swarmproof_wire_Beacon& s) {
  if (Status st = CheckShape("Beacon", s); !st.ok()) return st;
  if (Status st = CheckDigest("Beacon", "root", s.root); !st.ok()) return st;
  return CheckPosition("Beacon", s.x, s.y);
}

Status Check(const swarmproof_wire_ProofQuery& s) {
  constexpr std::string_view kType = "ProofQuery";
  if (Status st = CheckShape(kType, s); !st.ok()) return st;
  if (Status st = CheckDigest(kType, "root", s.root); !st.ok()) return st;
  if (s.count == 0) return Error{"ProofQuery: count is 0"};
  if (s.count > kMaxProofsPerQuery) {
    return Error{"ProofQuery: count " + std::to_string(s.count) + " is above " + std::to_string(kMaxProofsPerQuery)};
  }
  if (s.start > std::numeric_limits<uint64_t>::max() - s.count) return Error{"ProofQuery: start + count overflows"};
  return CheckPosition(kType, s.x, s.y);
}

Status Check(const swarmproof_wire_ProofReply& s) {
  constexpr std::string_view kType = "ProofReply";
  if (Status st = CheckShape(kType, s); !st.ok()) return st;
  if (Status st = CheckDigest(kType, "root", s.root); !st.ok()) return st;
  const uint32_t n = s.root._length;
  if (s.kind > kMaxReplyKind) return Error{"ProofReply: kind " + std::to_string(s.kind) + " is unknown"};
  if (s.kind != static_cast<uint8_t>(ReplyKind::kProof)) {
    // A notice carries no hash at all.
    if (s.h_s._length != 0 || s.h_a._length != 0 || s.h_l._length != 0 || s.path._length != 0) {
      return Error{"ProofReply: a notice (kind " + std::to_string(s.kind) + ") carries hashes"};
    }
    if (s.size == 0) return Error{"ProofReply: size is 0"};
    if (s.index > s.size) {
      return Error{"ProofReply: a notice's index " + std::to_string(s.index) + " is above size " + std::to_string(s.size)};
    }
    return CheckPosition(kType, s.x, s.y);
  }
  if (Status st = CheckSameLength(kType, "h_s", s.h_s, n); !st.ok()) return st;
  if (Status st = CheckSameLength(kType, "h_a", s.h_a, n); !st.ok()) return st;
  if (s.h_l._length != 0 && s.h_l._length != n) {
    return Error{"ProofReply: h_l is " + Bytes(s.h_l._length) + ", neither empty nor the root's " + Bytes(n)};
  }
  if (s.size == 0) return Error{"ProofReply: size is 0"};
  if (s.index >= s.size) {
    return Error{"ProofReply: index " + std::to_string(s.index) + " is not below size " + std::to_string(s.size)};
  }
  for (uint32_t i = 0; i < s.path._length; ++i) {
    const std::string field = "path[" + std::to_string(i) + "]";
    if (Status st = CheckSameLength(kType, field, s.path._buffer[i], n); !st.ok()) return st;
  }
  return CheckPosition(kType, s.x, s.y);
}

Status Check(const swarmproof_wire_MissionAnnouncement& s) {
  constexpr std::string_view kType = "MissionAnnouncement";
  if (Status st = CheckDigest(kType, "root", s.root); !st.ok()) return st;
  if (Status st = CheckSequence(kType, "tree", s.tree._length, s.tree._buffer, kMaxTreeFileBytes); !st.ok()) return st;
  if (s.tree._length == 0) return Error{"MissionAnnouncement: tree is empty"};
  if (Status st = CheckSequence(kType, "signature", s.signature._length, s.signature._buffer, kSignatureLength);
      !st.ok()) {
    return st;
  }
  if (s.signature._length != 0 && s.signature._length != kSignatureLength) {
    return Error{"MissionAnnouncement: signature is " + Bytes(s.signature._length) + ", neither empty nor " +
                 Bytes(kSignatureLength)};
  }
  return CheckSequence(kType, "update", s.update._length, s.update._buffer, kMaxEncodedUpdateBytes);
}

Status Check(const swarmproof_wire_MissionHead& s) {
  constexpr std::string_view kType = "MissionHead";
  if (Status st = CheckDigest(kType, "root", s.root); !st.ok()) return st;
  if (!TreeSchemeFromByte(s.scheme)) return Error{"MissionHead: scheme " + std::to_string(s.scheme) + " is unknown"};
  const auto algorithm = HashAlgorithmFromByte(s.algorithm);
  if (!algorithm) return Error{"MissionHead: hash algorithm " + std::to_string(s.algorithm) + " is unknown"};
  if (s.root._length != DigestSize(*algorithm)) {
    return Error{"MissionHead: root is " + Bytes(s.root._length) + ", not a " +
                 std::string(HashAlgorithmName(*algorithm)) + " digest"};
  }
  if (s.size == 0) return Error{"MissionHead: size is 0"};
  if (Status st = CheckSequence(kType, "signature", s.signature._length, s.signature._buffer, kSignatureLength);
      !st.ok()) {
    return st;
  }
  if (s.signature._length != 0 && s.signature._length != kSignatureLength) {
    return Error{"MissionHead: signature is " + Bytes(s.signature._length) + ", neither empty nor " +
                 Bytes(kSignatureLength)};
  }
  return CheckSequence(kType, "update", s.update._length, s.update._buffer, kMaxEncodedUpdateBytes);
}

Status CheckChunkLog2(std::string_view type, uint8_t chunk_log2) {
  if (chunk_log2 > kMaxChunkLog2) {
    return Error{std::string(type) + ": chunk width 2^" + std::to_string(chunk_log2) + " is above 2^" +
                 std::to_string(kMaxChunkLog2)};
  }
  return OkStatus();
}

Status Check(const swarmproof_wire_ChunkRequest& s) {
  if (Status st = CheckShape("ChunkRequest", s); !st.ok()) return st;
  if (Status st = CheckDigest("ChunkRequest", "root", s.root); !st.ok()) return st;
  return CheckChunkLog2("ChunkRequest", s.chunk_log2);
}

Status Check(const swarmproof_wire_ChunkReply& s) {
  constexpr std::string_view kType = "ChunkReply";
  if (Status st = CheckShape(kType, s); !st.ok()) return st;
  if (Status st = CheckDigest(kType, "root", s.root); !st.ok()) return st;
  if (Status st = CheckChunkLog2(kType, s.chunk_log2); !st.ok()) return st;
  if (s.tree_size == 0) return Error{"ChunkReply: tree_size is 0"};
  const uint32_t n = s.root._length;
  if (s.leaves._length == 0 || s.leaves._length % n != 0) {
    return Error{"ChunkReply: leaves are " + Bytes(s.leaves._length) + ", not a whole number of " + Bytes(n) +
                 " digests"};
  }
  for (uint32_t i = 0; i < s.path._length; ++i) {
    const std::string field = "path[" + std::to_string(i) + "]";
    if (Status st = CheckSameLength(kType, field, s.path._buffer[i], n); !st.ok()) return st;
  }
  return OkStatus();
}

Status Check(const swarmproof_wire_RobotStatus& s) {
  constexpr std::string_view kType = "RobotStatus";
  if (Status st = CheckShape(kType, s); !st.ok()) return st;
  if (Status st = CheckDigest(kType, "root", s.root, /*allow_empty=*/true); !st.ok()) return st;
  if (Status st = CheckDigest(kType, "refused_root", s.refused_root, /*allow_empty=*/true); !st.ok()) return st;
  if (s.index > s.size) {
    return Error{"RobotStatus: index " + std::to_string(s.index) + " is above size " + std::to_string(s.size)};
  }
  // A time per accepted proof: more times than proofs is a lie.
  if (s.accepted_at_ms._length > s.proofs_received) {
    return Error{"RobotStatus: " + std::to_string(s.accepted_at_ms._length) + " acceptance times for " +
                 std::to_string(s.proofs_received) + " proofs received"};
  }
  if (s.exchanges._length > s.exchanges_total) {
    return Error{"RobotStatus: " + std::to_string(s.exchanges._length) + " exchanges listed of " +
                 std::to_string(s.exchanges_total) + " in all"};
  }
  if (s.controller_state > kMaxControllerState) {
    return Error{"RobotStatus: controller_state " + std::to_string(s.controller_state) + " is unknown"};
  }
  if (Status st = CheckFinite(kType, "theta", {s.theta}); !st.ok()) return st;
  if (s.sent_at_ms._length != s.sent_bytes._length) {
    return Error{"RobotStatus: " + std::to_string(s.sent_at_ms._length) + " send times but " +
                 std::to_string(s.sent_bytes._length) + " sizes"};
  }
  if (s.sent_at_ms._length > s.proofs_sent) {
    return Error{"RobotStatus: " + std::to_string(s.sent_at_ms._length) + " send times for " +
                 std::to_string(s.proofs_sent) + " proofs sent"};
  }
  return CheckPosition(kType, s.x, s.y);
}

Status Check(const swarmproof_wire_Pose& s) {
  if (Status st = CheckShape("Pose", s); !st.ok()) return st;
  return CheckFinite("Pose", "pose", {s.x, s.y, s.theta});
}

// A bounded string arrives as a char array, NUL-terminated inside (checked
// by its shape): valid UTF-8 up to the NUL.
Status CheckUtf8(std::string_view type, std::string_view field, const char* text) {
  if (IsValidUtf8(std::string_view(text))) return OkStatus();
  return Error{std::string(type) + ": " + std::string(field) + " is not valid UTF-8"};
}

Status Check(const swarmproof_wire_SensorEventContent& s) {
  if (Status st = CheckShape("SensorEvent", s); !st.ok()) return st;
  return CheckUtf8("SensorEvent", "sensor", s.sensor);
}

Status Check(const swarmproof_wire_MotionCommandContent& s) {
  if (Status st = CheckShape("MotionCommand", s); !st.ok()) return st;
  if (Status st = CheckFinite("MotionCommand", "command", {s.v, s.omega, s.x, s.y}); !st.ok()) return st;
  if (s.action > static_cast<uint32_t>(WorldAction::kStop)) {
    return Error{"MotionCommand: action " + std::to_string(s.action) + " is unknown"};
  }
  return CheckUtf8("MotionCommand", "colour", s.colour);
}

Status Check(const swarmproof_wire_PerceptionContent& s) {
  constexpr std::string_view kType = "Perception";
  if (Status st = CheckShape(kType, s); !st.ok()) return st;
  if (Status st = CheckFinite(kType, "pose", {s.x, s.y, s.theta, s.target_x, s.target_y, s.cell_size}); !st.ok()) return st;
  if (!(s.cell_size > 0)) return Error{"Perception: cell size is not positive"};
  for (uint32_t i = 0; i < s.obstacles._length; ++i) {
    const auto& o = s.obstacles._buffer[i];
    if (Status st = CheckFinite(kType, "obstacle", {o.distance, o.bearing}); !st.ok()) return st;
  }
  for (uint32_t i = 0; i < s.tasks._length; ++i) {
    const auto& t = s.tasks._buffer[i];
    if (Status st = CheckFinite(kType, "task", {t.x, t.y, t.distance, t.bearing}); !st.ok()) return st;
    if (Status st = CheckUtf8(kType, "task colour", t.colour); !st.ok()) return st;
  }
  if (Status st = CheckUtf8(kType, "carrying", s.carrying); !st.ok()) return st;
  return CheckUtf8(kType, "delivered", s.delivered);
}

Status Check(const swarmproof_wire_WorldStatus& s) { return CheckShape("WorldStatus", s); }

template <typename Wire>
Result<Encoded<Wire>> Checked(Encoded<Wire> encoded) {
  if (Status st = Check(encoded.sample()); !st.ok()) return Error{st.error()};
  return encoded;
}

}  // namespace

bool IsValidUtf8(std::string_view text) {
  size_t i = 0;
  while (i < text.size()) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x80) {
      ++i;
      continue;
    }
    size_t extra;
    uint32_t code_point;
    uint32_t min_code_point;
    if ((c & 0xe0) == 0xc0) {
      extra = 1;
      code_point = c & 0x1f;
      min_code_point = 0x80;
    } else if ((c & 0xf0) == 0xe0) {
      extra = 2;
      code_point = c & 0x0f;
      min_code_point = 0x800;
    } else if ((c & 0xf8) == 0xf0) {
      extra = 3;
      code_point = c & 0x07;
      min_code_point = 0x10000;
    } else {
      return false;  // a continuation byte first, or 0xf8..0xff
    }
    if (text.size() - i <= extra) return false;
    for (size_t k = 1; k <= extra; ++k) {
      const auto continuation = static_cast<unsigned char>(text[i + k]);
      if ((continuation & 0xc0) != 0x80) return false;
      code_point = (code_point << 6) | (continuation & 0x3f);
    }
    if (code_point < min_code_point) return false;                   // overlong
    if (code_point > 0x10ffff) return false;                         // beyond Unicode
    if (code_point >= 0xd800 && code_point <= 0xdfff) return false;  // surrogate
    i += extra + 1;
  }
  return true;
}

// ---- Decode

Result<Beacon> Decode(const swarmproof_wire_Beacon& s) {
  if (Status st = Check(s); !st.ok()) return Error{st.error()};
  Beacon m;
  m.from = s.from;
  m.root = ToDigest(s.root);
  m.index = s.index;
  m.position = {s.x, s.y};
  return m;
}

Result<ProofQuery> Decode(const swarmproof_wire_ProofQuery& s) {
  if (Status st = Check(s); !st.ok()) return Error{st.error()};
  ProofQuery m;
  m.from = s.from;
  m.to = s.to;
  m.root = ToDigest(s.root);
  m.query_id = s.query_id;
  m.start = s.start;
  m.count = s.count;
  m.position = {s.x, s.y};
  m.want_paths = s.want_paths;
  return m;
}

Result<ProofReply> Decode(const swarmproof_wire_ProofReply& s) {
  if (Status st = Check(s); !st.ok()) return Error{st.error()};
  ProofReply m;
  m.from = s.from;
  m.to = s.to;
  m.root = ToDigest(s.root);
  m.query_id = s.query_id;
  m.proof.evidence.h_s = ToDigest(s.h_s);
  m.proof.evidence.h_a = ToDigest(s.h_a);
  if (s.h_l._length != 0) m.proof.evidence.h_l = ToDigest(s.h_l);
  m.proof.inclusion.index = s.index;
  m.proof.inclusion.size = s.size;
  m.proof.inclusion.path.reserve(s.path._length);
  for (uint32_t i = 0; i < s.path._length; ++i) m.proof.inclusion.path.push_back(ToDigest(s.path._buffer[i]));
  m.position = {s.x, s.y};
  m.kind = static_cast<ReplyKind>(s.kind);
  m.retry_after_ms = s.retry_after_ms;
  return m;
}

Result<MissionAnnouncement> Decode(const swarmproof_wire_MissionAnnouncement& s) {
  if (Status st = Check(s); !st.ok()) return Error{st.error()};
  MissionAnnouncement m;
  m.version = s.version;
  m.root = ToDigest(s.root);
  m.tree_file.assign(s.tree._buffer, s.tree._buffer + s.tree._length);
  if (s.signature._length != 0) m.signature.assign(s.signature._buffer, s.signature._buffer + s.signature._length);
  if (s.update._length != 0) {
    auto u = DecodeUpdate(std::span<const uint8_t>(s.update._buffer, s.update._length));
    if (!u.ok()) return Error{"MissionAnnouncement: " + u.error()};
    m.update = std::move(u).value();
  }
  return m;
}

Result<HeadAnnouncement> Decode(const swarmproof_wire_MissionHead& s) {
  if (Status st = Check(s); !st.ok()) return Error{st.error()};
  HeadAnnouncement m;
  m.version = s.version;
  m.head.scheme = *TreeSchemeFromByte(s.scheme);
  m.head.algorithm = *HashAlgorithmFromByte(s.algorithm);
  m.head.size = s.size;
  m.head.root = ToDigest(s.root);
  if (s.signature._length != 0) m.signature.assign(s.signature._buffer, s.signature._buffer + s.signature._length);
  if (s.update._length != 0) {
    auto u = DecodeUpdate(std::span<const uint8_t>(s.update._buffer, s.update._length));
    if (!u.ok()) return Error{"MissionHead: " + u.error()};
    m.update = std::move(u).value();
  }
  return m;
}

Result<ChunkRequest> Decode(const swarmproof_wire_ChunkRequest& s) {
  if (Status st = Check(s); !st.ok()) return Error{st.error()};
  return ChunkRequest{s.from, s.to, ToDigest(s.root), s.chunk_log2, s.index};
}

Result<ChunkReply> Decode(const swarmproof_wire_ChunkReply& s) {
  if (Status st = Check(s); !st.ok()) return Error{st.error()};
  ChunkReply m;
  m.from = s.from;
  m.to = s.to;
  m.root = ToDigest(s.root);
  m.chunk.chunk_log2 = s.chunk_log2;
  m.chunk.index = s.index;
  m.chunk.tree_size = s.tree_size;
  m.chunk.leaves.assign(s.leaves._buffer, s.leaves._buffer + s.leaves._length);
  m.chunk.path.reserve(s.path._length);
  for (uint32_t i = 0; i < s.path._length; ++i) m.chunk.path.push_back(ToDigest(s.path._buffer[i]));
  return m;
}

Result<StatusReport> Decode(const swarmproof_wire_RobotStatus& s) {
  if (Status st = Check(s); !st.ok()) return Error{st.error()};
  StatusReport m;
  m.robot = s.robot;
  m.mission_version = s.mission_version;
  m.root = ToDigest(s.root);
  m.index = s.index;
  m.size = s.size;
  m.position = {s.x, s.y};
  m.proofs_sent = s.proofs_sent;
  m.proofs_received = s.proofs_received;
  m.proofs_rejected = s.proofs_rejected;
  m.paper_bytes_sent = s.paper_bytes_sent;
  m.bytes_sent = s.bytes_sent;
  m.operations_performed = s.operations_performed;
  m.messages_received = s.messages_received;
  m.samples_refused = s.samples_refused;
  m.finished_ms = s.finished_ms;
  // Cyclone delivers an empty sequence with no buffer.
  if (s.accepted_at_ms._length > 0) {
    m.accepted_at_ms.assign(s.accepted_at_ms._buffer, s.accepted_at_ms._buffer + s.accepted_at_ms._length);
  }
  m.refused_version = s.refused_version;
  m.refused_root = ToDigest(s.refused_root);
  m.refused_reason = s.refused_reason;
  m.theta = s.theta;
  m.controller_state = s.controller_state;
  m.time_ms = s.time_ms;
  m.suspensions = s.suspensions;
  m.exchanges_total = s.exchanges_total;
  m.exchanges.reserve(s.exchanges._length);
  for (uint32_t i = 0; i < s.exchanges._length; ++i) {
    const auto& e = s.exchanges._buffer[i];
    m.exchanges.push_back({e.prover, e.index, e.at_ms, e.accepted});
  }
  m.proof_bytes_sent = s.proof_bytes_sent;
  m.overheard_accepted = s.overheard_accepted;
  m.notices_sent = s.notices_sent;
  if (s.sent_at_ms._length > 0) {
    m.sent_at_ms.assign(s.sent_at_ms._buffer, s.sent_at_ms._buffer + s.sent_at_ms._length);
    m.sent_bytes.assign(s.sent_bytes._buffer, s.sent_bytes._buffer + s.sent_bytes._length);
  }
  return m;
}

Result<Pose> Decode(const swarmproof_wire_Pose& s) {
  if (Status st = Check(s); !st.ok()) return Error{st.error()};
  return Pose{s.robot, s.tick, {s.x, s.y}, s.theta};
}

Result<SensorEvent> Decode(const swarmproof_wire_SensorEventContent& s) {
  if (Status st = Check(s); !st.ok()) return Error{st.error()};
  return SensorEvent{s.robot, s.tick, std::string(s.sensor)};  // NUL-terminated: checked
}

Result<PerceptionReport> Decode(const swarmproof_wire_PerceptionContent& s) {
  if (Status st = Check(s); !st.ok()) return Error{st.error()};
  PerceptionReport m;
  m.robot = s.robot;
  m.tick = s.tick;
  m.time_ms = s.time_ms;
  world::Perception& p = m.sense.perception;
  p.pose = {s.x, s.y, s.theta};
  p.cell = {static_cast<int>(s.cell_x), static_cast<int>(s.cell_y)};
  p.in_target = s.in_target;
  for (uint32_t i = 0; i < s.obstacles._length; ++i) {
    world::Obstacle o;
    o.distance_m = s.obstacles._buffer[i].distance;
    o.bearing_rad = s.obstacles._buffer[i].bearing;
    p.obstacles.push_back(o);
  }
  for (uint32_t i = 0; i < s.tasks._length; ++i) {
    const auto& t = s.tasks._buffer[i];
    world::VisibleTask v;
    v.colour = t.colour;
    v.cell = {static_cast<int>(t.cell_x), static_cast<int>(t.cell_y)};
    v.centre = {t.x, t.y};
    v.distance_m = t.distance;
    v.bearing_rad = t.bearing;
    p.tasks.push_back(v);
  }
  if (s.carrying[0] != '\0') m.sense.carrying = std::string(s.carrying);
  m.sense.stopped = s.stopped;
  if (s.delivered[0] != '\0') m.sense.delivered = std::string(s.delivered);
  m.sense.target_centre = {s.target_x, s.target_y};
  m.sense.cell_size_m = s.cell_size;
  return m;
}

Result<WorldStatusReport> Decode(const swarmproof_wire_WorldStatus& s) {
  return WorldStatusReport{s.tick, s.time_ms, s.robots, s.robots_answering, s.deliveries, s.stopped, s.time_cap_reached};
}

Result<MotionCommand> Decode(const swarmproof_wire_MotionCommandContent& s) {
  if (Status st = Check(s); !st.ok()) return Error{st.error()};
  return MotionCommand{s.robot, s.tick, s.v, s.omega, static_cast<WorldAction>(s.action), std::string(s.colour),
                       {s.x, s.y}, s.ack};
}

// ---- Encode

Result<Encoded<swarmproof_wire_Beacon>> Encode(const Beacon& m) {
  auto encoded = EncodeAccess::Make<swarmproof_wire_Beacon>();
  auto& s = EncodeAccess::sample(encoded);
  s.from = m.from;
  s.root = BorrowHash(m.root);
  s.index = m.index;
  s.x = m.position.x;
  s.y = m.position.y;
  return Checked(std::move(encoded));
}

Result<Encoded<swarmproof_wire_ProofQuery>> Encode(const ProofQuery& m) {
  auto encoded = EncodeAccess::Make<swarmproof_wire_ProofQuery>();
  auto& s = EncodeAccess::sample(encoded);
  s.from = m.from;
  s.to = m.to;
  s.root = BorrowHash(m.root);
  s.query_id = m.query_id;
  s.start = m.start;
  s.count = m.count;
  s.x = m.position.x;
  s.y = m.position.y;
  s.want_paths = m.want_paths;
  return Checked(std::move(encoded));
}

Result<Encoded<swarmproof_wire_ProofReply>> Encode(const ProofReply& m) {
  const std::vector<Digest>& path = m.proof.inclusion.path;
  if (path.size() > kMaxPathLength) {
    return Error{"ProofReply: path has " + std::to_string(path.size()) + " hashes, above " +
                 std::to_string(kMaxPathLength)};
  }
  auto encoded = EncodeAccess::Make<swarmproof_wire_ProofReply>();
  auto& s = EncodeAccess::sample(encoded);
  std::vector<swarmproof_wire_Hash>& hashes = EncodeAccess::path_hashes(encoded);
  hashes.reserve(path.size());
  for (const Digest& d : path) hashes.push_back(BorrowHash(d));
  s.from = m.from;
  s.to = m.to;
  s.root = BorrowHash(m.root);
  s.query_id = m.query_id;
  s.index = m.proof.inclusion.index;
  s.size = m.proof.inclusion.size;
  s.h_s = BorrowHash(m.proof.evidence.h_s);
  s.h_a = BorrowHash(m.proof.evidence.h_a);
  if (m.proof.evidence.h_l) s.h_l = BorrowHash(*m.proof.evidence.h_l);
  const auto length = static_cast<uint32_t>(hashes.size());
  // The vector's heap buffer, which stays put when `encoded` is moved.
  s.path = dds_sequence_swarmproof_wire_Hash{length, length, hashes.data(), false};
  s.x = m.position.x;
  s.y = m.position.y;
  s.kind = static_cast<uint8_t>(m.kind);
  s.retry_after_ms = m.retry_after_ms;
  return Checked(std::move(encoded));
}

Result<Encoded<swarmproof_wire_MissionAnnouncement>> Encode(const MissionAnnouncement& m) {
  // Checked here too: the wire lengths are 32 bits.
  if (m.tree_file.size() > kMaxTreeFileBytes) {
    return Error{"MissionAnnouncement: tree is " + Bytes(m.tree_file.size()) + ", above " + Bytes(kMaxTreeFileBytes)};
  }
  if (m.signature.size() > kSignatureLength) {
    return Error{"MissionAnnouncement: signature is " + Bytes(m.signature.size()) + ", above " +
                 Bytes(kSignatureLength)};
  }
  auto encoded = EncodeAccess::Make<swarmproof_wire_MissionAnnouncement>();
  auto& s = EncodeAccess::sample(encoded);
  s.version = m.version;
  s.root = BorrowHash(m.root);
  s.tree = BorrowBytes(m.tree_file);
  s.signature = BorrowBytes(m.signature);
  if (m.update) {
    // Moving the vector keeps its heap buffer in place, so the borrow holds.
    EncodeAccess::bytes(encoded) = EncodeUpdate(*m.update);
    s.update = BorrowBytes(EncodeAccess::bytes(encoded));
  }
  return Checked(std::move(encoded));
}

Result<Encoded<swarmproof_wire_MissionHead>> Encode(const HeadAnnouncement& m) {
  if (m.signature.size() > kSignatureLength) {
    return Error{"MissionHead: signature is " + Bytes(m.signature.size()) + ", above " + Bytes(kSignatureLength)};
  }
  auto encoded = EncodeAccess::Make<swarmproof_wire_MissionHead>();
  auto& s = EncodeAccess::sample(encoded);
  s.version = m.version;
  s.scheme = static_cast<uint8_t>(m.head.scheme);
  s.algorithm = static_cast<uint8_t>(m.head.algorithm);
  s.size = m.head.size;
  s.root = BorrowHash(m.head.root);
  s.signature = BorrowBytes(m.signature);
  if (m.update) {
    EncodeAccess::bytes(encoded) = EncodeUpdate(*m.update);
    s.update = BorrowBytes(EncodeAccess::bytes(encoded));
  }
  return Checked(std::move(encoded));
}

Result<Encoded<swarmproof_wire_ChunkRequest>> Encode(const ChunkRequest& m) {
  if (m.chunk_log2 > kMaxChunkLog2) return Error{"ChunkRequest: chunk width above 2^" + std::to_string(kMaxChunkLog2)};
  auto encoded = EncodeAccess::Make<swarmproof_wire_ChunkRequest>();
  auto& s = EncodeAccess::sample(encoded);
  s.from = m.from;
  s.to = m.to;
  s.root = BorrowHash(m.root);
  s.chunk_log2 = static_cast<uint8_t>(m.chunk_log2);
  s.index = m.index;
  return Checked(std::move(encoded));
}

Result<Encoded<swarmproof_wire_ChunkReply>> Encode(const ChunkReply& m) {
  // Checked here too: the wire lengths are 32 bits and the width 8.
  if (m.chunk.leaves.size() > kMaxChunkLeafBytes || m.chunk.path.size() > kMaxChunkPathLength ||
      m.chunk.chunk_log2 > kMaxChunkLog2) {
    return Error{"ChunkReply: " + Bytes(m.chunk.leaves.size()) + " of leaves and " +
                 std::to_string(m.chunk.path.size()) + " path hashes do not fit the wire's bounds"};
  }
  auto encoded = EncodeAccess::Make<swarmproof_wire_ChunkReply>();
  auto& s = EncodeAccess::sample(encoded);
  std::vector<swarmproof_wire_Hash>& hashes = EncodeAccess::path_hashes(encoded);
  hashes.reserve(m.chunk.path.size());
  for (const Digest& d : m.chunk.path) hashes.push_back(BorrowHash(d));
  const auto length = static_cast<uint32_t>(hashes.size());
  s.from = m.from;
  s.to = m.to;
  s.root = BorrowHash(m.root);
  s.chunk_log2 = static_cast<uint8_t>(m.chunk.chunk_log2);
  s.index = m.chunk.index;
  s.tree_size = m.chunk.tree_size;
  s.leaves = BorrowBytes(m.chunk.leaves);
  s.path = dds_sequence_swarmproof_wire_Hash{length, length, hashes.data(), false};
  return Checked(std::move(encoded));
}

Result<Encoded<swarmproof_wire_RobotStatus>> Encode(const StatusReport& m) {
  auto encoded = EncodeAccess::Make<swarmproof_wire_RobotStatus>();
  auto& s = EncodeAccess::sample(encoded);
  s.robot = m.robot;
  s.mission_version = m.mission_version;
  s.root = BorrowHash(m.root);
  s.index = m.index;
  s.size = m.size;
  s.x = m.position.x;
  s.y = m.position.y;
  s.proofs_sent = m.proofs_sent;
  s.proofs_received = m.proofs_received;
  s.proofs_rejected = m.proofs_rejected;
  s.paper_bytes_sent = m.paper_bytes_sent;
  s.bytes_sent = m.bytes_sent;
  s.operations_performed = m.operations_performed;
  s.messages_received = m.messages_received;
  s.samples_refused = m.samples_refused;
  s.finished_ms = m.finished_ms;
  // Checked here too: the wire length is 32 bits.
  if (m.accepted_at_ms.size() > kMaxAcceptedTimes) {
    return Error{"RobotStatus: " + std::to_string(m.accepted_at_ms.size()) + " acceptance times, above " +
                 std::to_string(kMaxAcceptedTimes)};
  }
  const auto times = static_cast<uint32_t>(m.accepted_at_ms.size());
  s.accepted_at_ms = dds_sequence_unsigned_long_long{times, times, const_cast<uint64_t*>(m.accepted_at_ms.data()), false};
  s.refused_version = m.refused_version;
  s.refused_root = BorrowHash(m.refused_root);
  // A reason is a log line: cut, not refused, and a NUL ends it early.
  const std::string_view reason(m.refused_reason.data(), std::min(m.refused_reason.size(), kMaxRefusalLength));
  std::memcpy(s.refused_reason, reason.data(), reason.size());  // the rest is zero
  s.theta = m.theta;
  s.controller_state = m.controller_state;
  s.time_ms = m.time_ms;
  s.suspensions = m.suspensions;
  s.exchanges_total = m.exchanges_total;
  if (m.exchanges.size() > kMaxStatusExchanges) {
    return Error{"RobotStatus: " + std::to_string(m.exchanges.size()) + " exchanges, above " +
                 std::to_string(kMaxStatusExchanges)};
  }
  // The wire's layout, not the core's: the sample owns a copy, kept with it.
  auto& wire = EncodeAccess::exchanges(encoded);
  for (const auto& e : m.exchanges) wire.push_back({e.prover, e.index, e.at_ms, e.accepted});
  const auto count = static_cast<uint32_t>(wire.size());
  s.exchanges = dds_sequence_swarmproof_wire_ProofExchange{count, count, wire.data(), false};
  s.proof_bytes_sent = m.proof_bytes_sent;
  s.overheard_accepted = m.overheard_accepted;
  s.notices_sent = m.notices_sent;
  if (m.sent_at_ms.size() > kMaxAcceptedTimes || m.sent_bytes.size() != m.sent_at_ms.size()) {
    return Error{"RobotStatus: " + std::to_string(m.sent_at_ms.size()) + " send times and " +
                 std::to_string(m.sent_bytes.size()) + " sizes (at most " + std::to_string(kMaxAcceptedTimes) +
                 ", the same number)"};
  }
  const auto sends = static_cast<uint32_t>(m.sent_at_ms.size());
  s.sent_at_ms = dds_sequence_unsigned_long_long{sends, sends, const_cast<uint64_t*>(m.sent_at_ms.data()), false};
  s.sent_bytes = dds_sequence_unsigned_long{sends, sends, const_cast<uint32_t*>(m.sent_bytes.data()), false};
  return Checked(std::move(encoded));
}

Result<Encoded<swarmproof_wire_Pose>> Encode(const Pose& m) {
  auto encoded = EncodeAccess::Make<swarmproof_wire_Pose>();
  auto& s = EncodeAccess::sample(encoded);
  s.robot = m.robot;
  s.tick = m.tick;
  s.x = m.position.x;
  s.y = m.position.y;
  s.theta = m.theta;
  return Checked(std::move(encoded));
}

Result<Encoded<swarmproof_wire_SensorEventContent>> Encode(const SensorEvent& m) {
  // The wire's char array cannot tell these apart from a shorter string, so
  // they are refused here rather than silently truncated.
  if (m.sensor.size() > kMaxSensorLength) {
    return Error{"SensorEvent: sensor is " + Bytes(m.sensor.size()) + ", above " + Bytes(kMaxSensorLength)};
  }
  if (m.sensor.find('\0') != std::string::npos) return Error{"SensorEvent: sensor contains a NUL"};
  auto encoded = EncodeAccess::Make<swarmproof_wire_SensorEventContent>();
  auto& s = EncodeAccess::sample(encoded);
  s.robot = m.robot;
  s.tick = m.tick;
  std::memcpy(s.sensor, m.sensor.data(), m.sensor.size());  // the rest is zero
  return Checked(std::move(encoded));
}

Result<Encoded<swarmproof_wire_MotionCommandContent>> Encode(const MotionCommand& m) {
  auto encoded = EncodeAccess::Make<swarmproof_wire_MotionCommandContent>();
  auto& s = EncodeAccess::sample(encoded);
  s.robot = m.robot;
  s.tick = m.tick;
  s.v = m.v;
  s.omega = m.omega;
  s.action = static_cast<uint32_t>(m.action);
  if (m.colour.size() > kMaxColourLength || m.colour.find('\0') != std::string::npos) {
    return Error{"MotionCommand: colour is longer than " + Bytes(kMaxColourLength) + " or holds a NUL"};
  }
  std::memcpy(s.colour, m.colour.data(), m.colour.size());
  s.x = m.point.x;
  s.y = m.point.y;
  s.ack = m.acknowledge;
  return Checked(std::move(encoded));
}

Result<Encoded<swarmproof_wire_PerceptionContent>> Encode(const PerceptionReport& m) {
  auto encoded = EncodeAccess::Make<swarmproof_wire_PerceptionContent>();
  auto& s = EncodeAccess::sample(encoded);
  const world::Perception& p = m.sense.perception;
  s.robot = m.robot;
  s.tick = m.tick;
  s.time_ms = m.time_ms;
  s.x = p.pose.x;
  s.y = p.pose.y;
  s.theta = p.pose.theta;
  s.cell_x = p.cell.x;
  s.cell_y = p.cell.y;
  s.in_target = p.in_target;
  auto copy_string = [](char* dst, size_t size, const std::string& src) -> bool {
    if (src.size() >= size || src.find('\0') != std::string::npos) return false;
    std::memcpy(dst, src.data(), src.size());
    return true;
  };
  // The sequences point into storage the Encoded object owns.
  auto& store = EncodeAccess::perception_storage(encoded);
  store.obstacles.resize(p.obstacles.size());
  for (size_t i = 0; i < p.obstacles.size(); ++i) store.obstacles[i] = {p.obstacles[i].distance_m, p.obstacles[i].bearing_rad};
  store.tasks.assign(p.tasks.size(), swarmproof_wire_SensedTask{});
  for (size_t i = 0; i < p.tasks.size(); ++i) {
    const world::VisibleTask& t = p.tasks[i];
    auto& w = store.tasks[i];
    if (!copy_string(w.colour, sizeof w.colour, t.colour)) return Error{"Perception: task colour too long"};
    w.cell_x = t.cell.x;
    w.cell_y = t.cell.y;
    w.x = t.centre.x();
    w.y = t.centre.y();
    w.distance = t.distance_m;
    w.bearing = t.bearing_rad;
  }
  s.obstacles = {static_cast<uint32_t>(store.obstacles.size()), static_cast<uint32_t>(store.obstacles.size()),
                 store.obstacles.data(), false};
  s.tasks = {static_cast<uint32_t>(store.tasks.size()), static_cast<uint32_t>(store.tasks.size()), store.tasks.data(),
             false};
  if (m.sense.carrying && !copy_string(s.carrying, sizeof s.carrying, *m.sense.carrying)) {
    return Error{"Perception: carried colour too long"};
  }
  s.stopped = m.sense.stopped;
  if (m.sense.delivered && !copy_string(s.delivered, sizeof s.delivered, *m.sense.delivered)) {
    return Error{"Perception: delivered colour too long"};
  }
  s.target_x = m.sense.target_centre.x();
  s.target_y = m.sense.target_centre.y();
  s.cell_size = m.sense.cell_size_m;
  return Checked(std::move(encoded));
}

Result<Encoded<swarmproof_wire_WorldStatus>> Encode(const WorldStatusReport& m) {
  auto encoded = EncodeAccess::Make<swarmproof_wire_WorldStatus>();
  auto& s = EncodeAccess::sample(encoded);
  s.tick = m.tick;
  s.time_ms = m.time_ms;
  s.robots = m.robots;
  s.robots_answering = m.robots_answering;
  s.deliveries = m.deliveries;
  s.stopped = m.stopped;
  s.time_cap_reached = m.time_cap_reached;
  return Checked(std::move(encoded));
}

}  // namespace swarmproof::dds
