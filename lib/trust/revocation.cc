#include "trust/revocation.h"

#include "util/byte_codec.h"

namespace swarmproof {
namespace {

constexpr char kContext[] = "swarmproof-revocation-v1";

void WriteFields(ByteWriter& w, uint64_t version, std::span<const uint64_t> serials) {
  w.U64(version);
  w.U32(static_cast<uint32_t>(serials.size()));
  for (uint64_t s : serials) w.U64(s);
}

}  // namespace

std::vector<uint8_t> RevocationSignedBytes(uint64_t version, std::span<const uint64_t> serials) {
  ByteWriter w;
  w.Raw(std::string_view(kContext, sizeof kContext));
  WriteFields(w, version, serials);
  return std::move(w).Finish();
}

Result<Revocation> SignRevocation(uint64_t version, std::vector<uint64_t> serials, const Ed25519PrivateKey& operator_key) {
  if (serials.size() > kMaxRevokedSerials) {
    return Error::InvalidArgument("a revocation lists at most " + std::to_string(kMaxRevokedSerials) + " serials");
  }
  auto sig = Ed25519Sign(operator_key, RevocationSignedBytes(version, serials));
  if (!sig.ok()) return sig.failure();
  return Revocation{version, std::move(serials), std::move(sig).value()};
}

Status CheckRevocation(const Revocation& r, const Ed25519PublicKey& operator_key) {
  if (r.serials.size() > kMaxRevokedSerials) return Error::InvalidArgument("revocation lists too many serials");
  if (!Ed25519Verify(operator_key, RevocationSignedBytes(r.version, r.serials), r.signature)) {
    return Error::Mismatch("revocation version " + std::to_string(r.version) + " is not signed by this operator");
  }
  return OkStatus();
}

std::vector<uint8_t> EncodeRevocation(const Revocation& r) {
  ByteWriter w;
  WriteFields(w, r.version, r.serials);
  w.Bytes(r.signature);
  return std::move(w).Finish();
}

Result<Revocation> DecodeRevocation(std::span<const uint8_t> bytes) {
  ByteReader r(bytes);
  Revocation out;
  out.version = r.U64();
  const uint32_t count = r.U32();
  if (!r.ok() || count > kMaxRevokedSerials || !r.Has(size_t{count} * 8 + kEd25519SignatureSize)) {
    return Error::Corruption("revocation is truncated or lists too many serials");
  }
  out.serials.resize(count);
  for (auto& s : out.serials) s = r.U64();
  out.signature.resize(kEd25519SignatureSize);
  for (auto& b : out.signature) b = r.U8();
  if (!r.ok() || r.remaining() != 0) return Error::Corruption("revocation has trailing bytes");
  return out;
}

}  // namespace swarmproof
