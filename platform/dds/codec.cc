#include "platform/dds/codec.h"

#include <cmath>
#include <cstdio>
#include <algorithm>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <type_traits>
#include <utility>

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
  static std::vector<std::shared_ptr<void>>& kept(Encoded<Wire>& encoded) {
    return encoded.kept_;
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

// ---- Encode and Decode of the described types: each field between the
// wire sample and the core message, by the accessor its description names
// (wire_fields.h).

using Kept = std::vector<std::shared_ptr<void>>;

// Fills a wire sample from a core message. The sample borrows the message's
// digests, bytes and vectors of numbers; what the wire lays out otherwise (a
// path's Hash array, a Perception's tasks) is made in storage kept with the
// Encoded sample, whose heap blocks stay put when it moves. A value that
// does not fit its wire field (a count above its bound, an integer beyond
// its wire type, a text too long or holding a NUL) is the error: the wire
// lengths are 32 bits, so nothing may wrap.
template <typename Message>
class ToWire {
 public:
  ToWire(const Message& m, std::string_view type, Kept& kept) : m_(m), type_(type), kept_(kept) {}

  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }

  template <typename W, typename Core>
  void Field(const char* name, W& f, Core core) {
    const auto& v = core(m_);
    using V = std::remove_cvref_t<decltype(v)>;
    if constexpr (std::is_integral_v<V> && !std::is_same_v<V, bool>) {
      if (!std::in_range<W>(v)) return Fail(name, "is " + std::to_string(v) + ", beyond its wire type");
    }
    f = static_cast<W>(v);
  }
  template <typename Core>
  void Hash(const char*, swarmproof_wire_Hash& h, Core core) {
    const auto& d = core(m_);
    if constexpr (std::is_same_v<std::remove_cvref_t<decltype(d)>, std::optional<Digest>>) {
      if (d) h = BorrowHash(*d);
    } else {
      h = BorrowHash(d);
    }
  }
  template <typename Core>
  void Hashes(const char* name, dds_sequence_swarmproof_wire_Hash& seq, size_t bound, Core core) {
    const std::vector<Digest>& digests = core(m_);
    if (!Fits(name, digests.size(), bound)) return;
    std::vector<swarmproof_wire_Hash>& hashes = Keep<swarmproof_wire_Hash>(digests.size());
    for (size_t i = 0; i < digests.size(); ++i) hashes[i] = BorrowHash(digests[i]);
    const auto n = static_cast<uint32_t>(hashes.size());
    seq = {n, n, hashes.data(), false};
  }
  template <typename Core>
  void Octets(const char* name, dds_sequence_octet& seq, size_t bound, Core core) {
    const std::vector<uint8_t>& bytes = core(m_);
    if (Fits(name, bytes.size(), bound)) seq = BorrowBytes(bytes);
  }
  template <typename Sequence, typename Core>
  void Seq(const char* name, Sequence& seq, size_t bound, Core core) {
    using E = std::remove_cvref_t<decltype(*seq._buffer)>;
    const auto& items = core(m_);
    if (!Fits(name, items.size(), bound)) return;
    const auto n = static_cast<uint32_t>(items.size());
    if constexpr (std::is_arithmetic_v<E>) {
      seq = {n, n, const_cast<E*>(items.data()), false};
    } else {
      std::vector<E>& elements = Keep<E>(n);
      for (uint32_t i = 0; i < n && ok(); ++i) {
        ToWire<std::remove_cvref_t<decltype(items[i])>> element(items[i], type_, kept_);
        Fields(element, elements[i]);
        if (!element.ok()) error_ = element.error();
      }
      seq = {n, n, elements.data(), false};
    }
  }
  // An empty optional text is the empty string.
  template <size_t N, typename Core>
  void Text(const char* name, char (&text)[N], Core core, TextFit fit = TextFit::kWhole) {
    const auto& v = core(m_);
    std::string_view t;
    if constexpr (std::is_same_v<std::remove_cvref_t<decltype(v)>, std::optional<std::string>>) {
      if (!v) return;
      t = *v;
    } else {
      t = v;
    }
    if (fit == TextFit::kCut) {
      t = t.substr(0, N - 1);  // a NUL in it ends it early
    } else if (t.size() > N - 1) {
      return Fail(name, "is " + Bytes(t.size()) + ", above its bound of " + Bytes(N - 1));
    } else if (t.find('\0') != std::string_view::npos) {
      return Fail(name, "holds a NUL");
    }
    std::memcpy(text, t.data(), t.size());  // the rest is zero
  }
  template <typename T>
  void Unsealed(const char*, T&) {}

 private:
  bool Fits(const char* name, size_t size, size_t bound) {
    if (size <= bound) return ok();
    Fail(name, "has " + std::to_string(size) + " elements, above its bound of " + std::to_string(bound));
    return false;
  }
  void Fail(const char* name, const std::string& why) {
    if (ok()) error_ = std::string(type_) + ": " + name + " " + why;
  }
  template <typename E>
  std::vector<E>& Keep(size_t n) {
    auto store = std::make_shared<std::vector<E>>(n);
    kept_.push_back(store);
    return *store;
  }

  const Message& m_;
  std::string_view type_;
  Kept& kept_;
  std::string error_;
};

// Fills a core message from a wire sample that passed its Check.
template <typename Message>
class FromWire {
 public:
  explicit FromWire(Message& m) : m_(m) {}

  template <typename W, typename Core>
  void Field(const char*, const W& f, Core core) {
    auto& v = core(m_);
    v = static_cast<std::remove_cvref_t<decltype(v)>>(f);
  }
  template <typename Core>
  void Hash(const char*, const swarmproof_wire_Hash& h, Core core) {
    auto& d = core(m_);
    if constexpr (std::is_same_v<std::remove_cvref_t<decltype(d)>, std::optional<Digest>>) {
      if (h._length != 0) d = ToDigest(h);
    } else {
      d = ToDigest(h);
    }
  }
  template <typename Core>
  void Hashes(const char*, const dds_sequence_swarmproof_wire_Hash& seq, size_t, Core core) {
    std::vector<Digest>& digests = core(m_);
    digests.reserve(seq._length);
    for (uint32_t i = 0; i < seq._length; ++i) digests.push_back(ToDigest(seq._buffer[i]));
  }
  template <typename Core>
  void Octets(const char*, const dds_sequence_octet& seq, size_t, Core core) {
    std::vector<uint8_t>& bytes = core(m_);
    if (seq._length > 0) bytes.assign(seq._buffer, seq._buffer + seq._length);
  }
  template <typename Sequence, typename Core>
  void Seq(const char*, const Sequence& seq, size_t, Core core) {
    using E = std::remove_cvref_t<decltype(*seq._buffer)>;
    auto& items = core(m_);
    if constexpr (std::is_arithmetic_v<E>) {
      // Cyclone delivers an empty sequence with no buffer.
      if (seq._length > 0) items.assign(seq._buffer, seq._buffer + seq._length);
    } else {
      for (uint32_t i = 0; i < seq._length; ++i) {
        std::remove_cvref_t<decltype(items[0])> item{};
        FromWire<decltype(item)> element(item);
        Fields(element, seq._buffer[i]);
        items.push_back(std::move(item));
      }
    }
  }
  template <size_t N, typename Core>
  void Text(const char*, const char (&text)[N], Core core, TextFit = TextFit::kWhole) {
    auto& v = core(m_);
    if constexpr (std::is_same_v<std::remove_cvref_t<decltype(v)>, std::optional<std::string>>) {
      if (text[0] != '\0') v = std::string(text);
    } else {
      v = text;  // NUL-terminated: checked
    }
  }
  template <typename T>
  void Unsealed(const char*, const T&) {}

 private:
  Message& m_;
};

template <typename Message, typename Wire>
Result<Message> DecodeDescribed(const Wire& s) {
  if (Status st = Check(s); !st.ok()) return Error{st.error()};
  Message m;
  FromWire<Message> v(m);
  Fields(v, s);
  return m;
}

template <typename Wire, typename Message>
Result<Encoded<Wire>> EncodeDescribed(const Message& m, std::string_view type) {
  auto encoded = EncodeAccess::Make<Wire>();
  ToWire<Message> v(m, type, EncodeAccess::kept(encoded));
  Fields(v, EncodeAccess::sample(encoded));
  if (!v.ok()) return Error{v.error()};
  return Checked(std::move(encoded));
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

Result<Beacon> Decode(const swarmproof_wire_Beacon& s) { return DecodeDescribed<Beacon>(s); }

Result<ProofQuery> Decode(const swarmproof_wire_ProofQuery& s) { return DecodeDescribed<ProofQuery>(s); }

Result<ProofReply> Decode(const swarmproof_wire_ProofReply& s) { return DecodeDescribed<ProofReply>(s); }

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

Result<ChunkRequest> Decode(const swarmproof_wire_ChunkRequest& s) { return DecodeDescribed<ChunkRequest>(s); }

Result<ChunkReply> Decode(const swarmproof_wire_ChunkReply& s) { return DecodeDescribed<ChunkReply>(s); }

Result<StatusReport> Decode(const swarmproof_wire_RobotStatus& s) { return DecodeDescribed<StatusReport>(s); }

Result<Pose> Decode(const swarmproof_wire_Pose& s) { return DecodeDescribed<Pose>(s); }

Result<SensorEvent> Decode(const swarmproof_wire_SensorEventContent& s) { return DecodeDescribed<SensorEvent>(s); }

Result<PerceptionReport> Decode(const swarmproof_wire_PerceptionContent& s) {
  return DecodeDescribed<PerceptionReport>(s);
}

Result<WorldStatusReport> Decode(const swarmproof_wire_WorldStatus& s) { return DecodeDescribed<WorldStatusReport>(s); }

Result<MotionCommand> Decode(const swarmproof_wire_MotionCommandContent& s) {
  return DecodeDescribed<MotionCommand>(s);
}

// ---- Encode

Result<Encoded<swarmproof_wire_Beacon>> Encode(const Beacon& m) {
  return EncodeDescribed<swarmproof_wire_Beacon>(m, "Beacon");
}

Result<Encoded<swarmproof_wire_ProofQuery>> Encode(const ProofQuery& m) {
  return EncodeDescribed<swarmproof_wire_ProofQuery>(m, "ProofQuery");
}

Result<Encoded<swarmproof_wire_ProofReply>> Encode(const ProofReply& m) {
  return EncodeDescribed<swarmproof_wire_ProofReply>(m, "ProofReply");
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
  return EncodeDescribed<swarmproof_wire_ChunkRequest>(m, "ChunkRequest");
}

Result<Encoded<swarmproof_wire_ChunkReply>> Encode(const ChunkReply& m) {
  return EncodeDescribed<swarmproof_wire_ChunkReply>(m, "ChunkReply");
}

Result<Encoded<swarmproof_wire_RobotStatus>> Encode(const StatusReport& m) {
  return EncodeDescribed<swarmproof_wire_RobotStatus>(m, "RobotStatus");
}

Result<Encoded<swarmproof_wire_Pose>> Encode(const Pose& m) { return EncodeDescribed<swarmproof_wire_Pose>(m, "Pose"); }

Result<Encoded<swarmproof_wire_SensorEventContent>> Encode(const SensorEvent& m) {
  return EncodeDescribed<swarmproof_wire_SensorEventContent>(m, "SensorEvent");
}

Result<Encoded<swarmproof_wire_MotionCommandContent>> Encode(const MotionCommand& m) {
  return EncodeDescribed<swarmproof_wire_MotionCommandContent>(m, "MotionCommand");
}

Result<Encoded<swarmproof_wire_PerceptionContent>> Encode(const PerceptionReport& m) {
  return EncodeDescribed<swarmproof_wire_PerceptionContent>(m, "Perception");
}

Result<Encoded<swarmproof_wire_WorldStatus>> Encode(const WorldStatusReport& m) {
  return EncodeDescribed<swarmproof_wire_WorldStatus>(m, "WorldStatus");
}

}  // namespace swarmproof::dds
