#include "trust/credential.h"

#include <algorithm>

#include "util/byte_codec.h"

namespace swarmproof {
namespace {

constexpr char kMagic[] = "SPC1";
constexpr char kContext[] = "swarmproof-credential-v1";

void WriteFields(ByteWriter& w, const Credential& c) {
  w.Raw(std::string_view(kMagic, 4));
  w.U8(static_cast<uint8_t>(c.role));
  w.U32(c.id);
  w.U64(c.serial);
  w.Bytes(c.signing_key);
  w.Bytes(c.agreement_key);
  w.U64(c.not_before_ms);
  w.U64(c.not_after_ms);
}

template <size_t N>
void ReadArray(ByteReader& r, std::array<uint8_t, N>& out) {
  for (auto& b : out) b = r.U8();
}

}  // namespace

std::string_view RoleName(Role role) {
  switch (role) {
    case Role::kRobot: return "robot";
    case Role::kBridge: return "bridge";
    case Role::kObserver: return "observer";
    case Role::kOperator: return "operator";
  }
  return "unknown";
}

std::optional<Role> RoleFromName(std::string_view name) {
  for (Role r : {Role::kRobot, Role::kBridge, Role::kObserver}) {
    if (RoleName(r) == name) return r;
  }
  return std::nullopt;
}

std::string Credential::Describe() const {
  std::string who(RoleName(role));
  if (role == Role::kRobot) who += " " + std::to_string(id);
  return who + " (serial " + std::to_string(serial) + ")";
}

std::vector<uint8_t> CredentialSignedBytes(const Credential& c) {
  ByteWriter w;
  w.Raw(std::string_view(kContext, sizeof kContext));  // with its NUL
  WriteFields(w, c);
  return std::move(w).Finish();
}

Result<Credential> IssueCredential(Credential c, const Ed25519PrivateKey& operator_key) {
  if (c.not_before_ms > c.not_after_ms) return Error::InvalidArgument("credential validity ends before it starts");
  auto sig = Ed25519Sign(operator_key, CredentialSignedBytes(c));
  if (!sig.ok()) return sig.failure();
  c.signature = std::move(sig).value();
  return c;
}

std::vector<uint8_t> EncodeCredential(const Credential& c) {
  ByteWriter w;
  WriteFields(w, c);
  std::vector<uint8_t> sig = c.signature;
  sig.resize(kEd25519SignatureSize, 0);
  w.Bytes(sig);
  return std::move(w).Finish();
}

Result<Credential> DecodeCredential(std::span<const uint8_t> bytes) {
  if (bytes.size() != kCredentialSize) {
    return Error::Corruption("credential is " + std::to_string(bytes.size()) + " bytes, not " +
                             std::to_string(kCredentialSize));
  }
  if (!std::equal(bytes.begin(), bytes.begin() + 4, kMagic)) return Error::Corruption("not a swarmproof credential");
  ByteReader r(bytes.subspan(4));
  Credential c;
  const uint8_t role = r.U8();
  if (role < 1 || role > 4) return Error::Corruption("credential role " + std::to_string(role) + " is unknown");
  c.role = static_cast<Role>(role);
  c.id = r.U32();
  c.serial = r.U64();
  ReadArray(r, c.signing_key);
  ReadArray(r, c.agreement_key);
  c.not_before_ms = r.U64();
  c.not_after_ms = r.U64();
  c.signature.resize(kEd25519SignatureSize);
  for (auto& b : c.signature) b = r.U8();
  if (!r.ok()) return Error::Corruption("credential is truncated");
  return c;
}

Status CheckCredential(const Credential& c, const Ed25519PublicKey& operator_key, uint64_t now_unix_ms) {
  if (!Ed25519Verify(operator_key, CredentialSignedBytes(c), c.signature)) {
    return Error::Mismatch("credential of " + c.Describe() + " is not signed by this operator");
  }
  if (now_unix_ms < c.not_before_ms) {
    return Error::InvalidArgument("credential of " + c.Describe() + " is not valid until " +
                                  std::to_string(c.not_before_ms) + " ms (Unix time)");
  }
  if (now_unix_ms > c.not_after_ms) {
    return Error::InvalidArgument("credential of " + c.Describe() + " expired at " + std::to_string(c.not_after_ms) +
                                  " ms (Unix time)");
  }
  return OkStatus();
}

Status CheckIdentity(const Identity& identity) {
  auto signing = Ed25519PublicKeyOf(identity.signing_key);
  if (!signing.ok() || *signing != identity.credential.signing_key) {
    return Error::Mismatch("the signing key is not the one credential of " + identity.credential.Describe() + " names");
  }
  auto agreement = X25519PublicKeyOf(identity.agreement_key);
  if (!agreement.ok() || *agreement != identity.credential.agreement_key) {
    return Error::Mismatch("the agreement key is not the one credential of " + identity.credential.Describe() +
                           " names");
  }
  return OkStatus();
}

}  // namespace swarmproof
