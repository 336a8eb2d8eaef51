#include "receipt/performance_record.h"

#include <string>

#include "crypto/framed_file.h"
#include "util/byte_codec.h"

namespace swarmproof {
namespace {

constexpr char kDomainTag[] = "swarmproof-performance-record-v1";  // sizeof includes the 0x00
// Its signature guards a record, and a records file's checksum the records
// it holds: a record has no checksum of its own.
constexpr FrameFormat kRecordFrame{
    .magic = "SPR1", .checksum = false, .kind = "performance record", .name = "performance record"};
constexpr FrameFormat kFileFrame{.magic = "SWPRECS1", .kind = "records file", .name = "records file"};
constexpr size_t kMaxRecordsInFile = size_t{1} << 24;  // a tree's operations at most

void PutDigest(ByteWriter& w, const Digest& d) {
  w.U8(static_cast<uint8_t>(d.size()));
  w.Bytes(d.span());
}

bool GetDigest(ByteReader& r, Digest* d) {
  const uint8_t n = r.U8();
  if (n == 0 || n > kMaxDigestSize) return false;
  const auto b = r.Bytes(n);
  if (!r.ok()) return false;
  *d = Digest(b);
  return true;
}

void PutBody(ByteWriter& w, const PerformanceRecord& r) {
  PutDigest(w, r.root);
  w.U64(r.size);
  w.U64(r.index);
  w.U32(r.robot);
  w.U64(r.serial);
  w.U64(r.at_ms);
  PutDigest(w, r.evidence.h_s);
  PutDigest(w, r.evidence.h_a);
  w.U8(r.evidence.h_l ? 1 : 0);
  if (r.evidence.h_l) PutDigest(w, *r.evidence.h_l);
}

}  // namespace

std::vector<uint8_t> PerformanceRecordSignedBytes(const PerformanceRecord& r) {
  ByteWriter w;
  w.Bytes(std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(kDomainTag), sizeof kDomainTag));
  PutBody(w, r);
  return std::move(w).Finish();
}

Result<PerformanceRecord> SignPerformanceRecord(PerformanceRecord r, const Ed25519PrivateKey& key) {
  auto sig = Ed25519Sign(key, PerformanceRecordSignedBytes(r));
  if (!sig.ok()) return sig.failure();
  r.signature = std::move(sig).value();
  return r;
}

Status CheckPerformanceRecord(const PerformanceRecord& r, const Credential& performer) {
  if (performer.role != Role::kRobot) {
    return Error::Mismatch("signed under " + performer.Describe() + ", which is not a robot's credential");
  }
  if (performer.serial != r.serial || performer.id != r.robot) {
    return Error::Mismatch("names robot " + std::to_string(r.robot) + " (serial " + std::to_string(r.serial) +
                           ") but is checked against " + performer.Describe());
  }
  if (!Ed25519Verify(performer.signing_key, PerformanceRecordSignedBytes(r), r.signature)) {
    return Error::Mismatch("the signature is not by " + performer.Describe() + "'s key");
  }
  return OkStatus();
}

std::vector<uint8_t> EncodePerformanceRecord(const PerformanceRecord& r) {
  ByteWriter w = BeginFrame(kRecordFrame);
  PutBody(w, r);
  w.Bytes(r.signature);
  return EndFrame(kRecordFrame, std::move(w));
}

Result<PerformanceRecord> DecodePerformanceRecord(std::span<const uint8_t> bytes) {
  if (bytes.size() > kMaxPerformanceRecordSize) {
    return Error::Corruption("performance record of " + std::to_string(bytes.size()) + " bytes, above " +
                             std::to_string(kMaxPerformanceRecordSize));
  }
  const auto frame = Unframe(kRecordFrame, bytes);
  if (!frame.ok()) return frame.failure();
  ByteReader in(frame->payload);
  PerformanceRecord r;
  bool digests = GetDigest(in, &r.root);
  r.size = in.U64();
  r.index = in.U64();
  r.robot = in.U32();
  r.serial = in.U64();
  r.at_ms = in.U64();
  digests = digests && GetDigest(in, &r.evidence.h_s) && GetDigest(in, &r.evidence.h_a);
  const uint8_t has_l = in.U8();
  if (has_l > 1) return Error::Corruption("performance record: location flag " + std::to_string(has_l));
  if (has_l == 1) {
    Digest l;
    digests = digests && GetDigest(in, &l);
    r.evidence.h_l = l;
  }
  if (!in.ok() || !digests) return Error::Corruption("performance record: truncated or a bad digest length");
  const size_t h = r.root.size();
  if (r.evidence.h_s.size() != h || r.evidence.h_a.size() != h || (r.evidence.h_l && r.evidence.h_l->size() != h)) {
    return Error::Corruption("performance record: digests of different sizes");
  }
  if (r.size == 0 || r.index >= r.size) {
    return Error::Corruption("performance record: operation " + std::to_string(r.index) + " of a tree of " +
                             std::to_string(r.size));
  }
  if (in.remaining() != kEd25519SignatureSize) {
    return Error::Corruption("performance record: signature of " + std::to_string(in.remaining()) + " bytes, not " +
                             std::to_string(kEd25519SignatureSize));
  }
  const auto sig = in.Bytes(kEd25519SignatureSize);
  r.signature.assign(sig.begin(), sig.end());
  return r;
}

std::vector<uint8_t> EncodeRecordFile(std::span<const SignedRecord> records) {
  ByteWriter w = BeginFrame(kFileFrame);
  w.U32(static_cast<uint32_t>(records.size()));
  for (const SignedRecord& r : records) {
    const std::vector<uint8_t> b = EncodePerformanceRecord(r.record);
    w.U32(static_cast<uint32_t>(b.size() + kCredentialSize));
    w.Bytes(b);
    w.Bytes(EncodeCredential(r.signer));
  }
  return EndFrame(kFileFrame, std::move(w));
}

Result<std::vector<SignedRecord>> DecodeRecordFile(std::span<const uint8_t> bytes) {
  const auto frame = Unframe(kFileFrame, bytes, /*count*/ 4);
  if (!frame.ok()) return frame.failure();
  ByteReader in(frame->payload);
  const uint32_t count = in.U32();
  if (count > kMaxRecordsInFile) return Error::Corruption("records file: " + std::to_string(count) + " records");
  std::vector<SignedRecord> out;
  for (uint32_t i = 0; i < count; ++i) {
    const uint32_t n = in.U32();
    if (!in.Has(n) || n < kCredentialSize) return Error::Corruption("records file: truncated at record " + std::to_string(i));
    const auto entry = in.Bytes(n);
    auto r = DecodePerformanceRecord(entry.first(n - kCredentialSize));
    if (!r.ok()) return r.failure().Wrapped("records file: record " + std::to_string(i) + ": ");
    auto c = DecodeCredential(entry.last(kCredentialSize));
    if (!c.ok()) return c.failure().Wrapped("records file: record " + std::to_string(i) + "'s credential: ");
    out.push_back({std::move(r).value(), std::move(c).value()});
  }
  if (!in.ok() || in.remaining() != 0) return Error::Corruption("records file: trailing bytes");
  return out;
}

}  // namespace swarmproof
