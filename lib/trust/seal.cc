#include "trust/seal.h"

#include "crypto/x25519.h"
#include "util/byte_codec.h"

namespace swarmproof {
namespace {

constexpr char kSealContext[] = "swarmproof-seal-v1";
constexpr char kLinkSalt[] = "swarmproof-link-v1";

std::vector<uint8_t> Header(uint32_t domain, Channel c, uint64_t signer, uint64_t session, uint64_t seq) {
  ByteWriter w;
  w.Raw(std::string_view(kSealContext, sizeof kSealContext));
  w.U32(domain);
  w.U8(static_cast<uint8_t>(c));
  w.U64(signer);
  w.U64(session);
  w.U64(seq);
  return std::move(w).Finish();
}

std::vector<uint8_t> SignedBytes(uint32_t domain, Channel c, const Seal& s, std::span<const uint8_t> body) {
  std::vector<uint8_t> out = Header(domain, c, s.signer, s.session, s.seq);
  out.insert(out.end(), body.begin(), body.end());
  return out;
}

std::vector<uint8_t> BoxAad(uint32_t domain, Channel c, const Seal& s, uint64_t to, std::span<const uint8_t> header) {
  std::vector<uint8_t> out = Header(domain, c, s.signer, s.session, s.seq);
  ByteWriter w;
  w.U64(to);
  w.Bytes(header);
  std::vector<uint8_t> tail = std::move(w).Finish();
  out.insert(out.end(), tail.begin(), tail.end());
  return out;
}

AeadNonce NonceOf(Channel c, uint64_t seq) {
  AeadNonce n{};
  for (int i = 0; i < 8; ++i) n[i] = static_cast<uint8_t>(seq >> (8 * i));
  n[8] = static_cast<uint8_t>(c);
  return n;
}

Result<AeadKey> LinkKeyFrom(const SharedSecret& shared, uint32_t domain, uint64_t sender, uint64_t receiver,
                            uint64_t session) {
  ByteWriter info;
  info.U32(domain);
  info.U64(sender);
  info.U64(receiver);
  info.U64(session);
  const std::vector<uint8_t> i = std::move(info).Finish();
  const auto* salt = reinterpret_cast<const uint8_t*>(kLinkSalt);
  return HkdfSha256(std::span(salt, sizeof kLinkSalt - 1), shared, i);
}

Result<AeadKey> LinkKey(const X25519PrivateKey& mine, const X25519PublicKey& theirs, uint32_t domain,
                        uint64_t sender, uint64_t receiver, uint64_t session) {
  auto shared = X25519Agree(mine, theirs);
  if (!shared.ok()) return shared.failure();
  return LinkKeyFrom(*shared, domain, sender, receiver, session);
}

}  // namespace

std::string_view SealRefusalName(SealRefusal r) {
  switch (r) {
    case SealRefusal::kUnknownSigner: return "unknown signer";
    case SealRefusal::kRevoked: return "revoked";
    case SealRefusal::kExpired: return "credential not valid now";
    case SealRefusal::kWrongRole: return "wrong role";
    case SealRefusal::kBadTag: return "bad signature or MAC";
    case SealRefusal::kReplayed: return "replayed or stale";
    case SealRefusal::kNotForUs: return "not for us";
    case SealRefusal::kMalformed: return "malformed seal";
  }
  return "unknown";
}

// --- Sealer -----------------------------------------------------------------

Sealer::Sealer(Identity identity, uint32_t domain, uint64_t session)
    : identity_(std::move(identity)), domain_(domain), session_(session) {}

Result<Seal> Sealer::Sign(Channel c, std::span<const uint8_t> body) {
  if (!signer_) {
    auto signer = Ed25519Signer::Create(identity_.signing_key);
    if (!signer.ok()) return signer.failure();
    signer_.emplace(std::move(signer).value());
  }
  Seal s{identity_.credential.serial, session_, NextSeq(c), {}};
  auto sig = signer_->Sign(SignedBytes(domain_, c, s, body));
  if (!sig.ok()) return sig.failure();
  s.tag = std::move(sig).value();
  return s;
}

Result<Sealer::Boxed> Sealer::Box(Channel c, const Credential& to, std::span<const uint8_t> header,
                                  std::span<const uint8_t> plaintext) {
  auto it = link_keys_.find(to.serial);
  if (it == link_keys_.end()) {
    auto key = LinkKey(identity_.agreement_key, to.agreement_key, domain_, identity_.credential.serial, to.serial,
                       session_);
    if (!key.ok()) return key.failure().Wrapped("link key for " + to.Describe() + ": ");
    it = link_keys_.emplace(to.serial, *key).first;
  }
  Boxed b;
  b.seal = Seal{identity_.credential.serial, session_, NextSeq(c), {}};
  auto sealed = AeadSeal(it->second, NonceOf(c, b.seal.seq), BoxAad(domain_, c, b.seal, to.serial, header), plaintext);
  if (!sealed.ok()) return sealed.failure();
  std::vector<uint8_t>& out = *sealed;
  b.seal.tag.assign(out.end() - static_cast<std::ptrdiff_t>(kAeadTagSize), out.end());
  out.resize(out.size() - kAeadTagSize);
  b.ciphertext = std::move(out);
  return b;
}

// --- Keyring ----------------------------------------------------------------

Keyring::Keyring(Ed25519PublicKey operator_key, uint32_t domain, std::optional<Identity> self)
    : operator_key_(operator_key), domain_(domain), self_(std::move(self)) {}

Result<bool> Keyring::Admit(const Credential& c, uint64_t now_unix_ms) {
  if (revoked_.contains(c.serial)) return Error::Mismatch("credential of " + c.Describe() + " is revoked");
  if (auto s = CheckCredential(c, operator_key_, now_unix_ms); !s.ok()) return s.failure();
  auto [it, inserted] = by_serial_.try_emplace(c.serial, c);
  if (!inserted && CredentialSignedBytes(it->second) != CredentialSignedBytes(c)) {
    return Error::Mismatch("two credentials with serial " + std::to_string(c.serial) + ": keeping the first");
  }
  return inserted;
}

Result<size_t> Keyring::AdmitRoster(std::span<const Credential> roster, uint64_t now_unix_ms) {
  size_t fresh = 0;
  for (const Credential& c : roster) {
    auto admitted = Admit(c, now_unix_ms);
    if (!admitted.ok()) return admitted.failure().Wrapped("roster: " + c.Describe() + ": ");
    fresh += *admitted ? 1 : 0;
  }
  return fresh;
}

Result<bool> Keyring::Revoke(const Revocation& r) {
  if (auto s = CheckRevocation(r, operator_key_); !s.ok()) return s.failure();
  if (r.version <= revocation_version_) return false;
  revocation_version_ = r.version;
  for (uint64_t serial : r.serials) {
    revoked_.insert(serial);
    by_serial_.erase(serial);
    verifiers_.erase(serial);
    shared_.erase(serial);
  }
  return true;
}

const Credential* Keyring::Find(Role role, uint32_t id) const {
  const Credential* best = nullptr;
  for (const auto& [serial, c] : by_serial_) {
    if (c.role == role && c.id == id && (best == nullptr || c.serial > best->serial)) best = &c;
  }
  return best;
}

const Credential* Keyring::BySerial(uint64_t serial) const {
  auto it = by_serial_.find(serial);
  return it == by_serial_.end() ? nullptr : &it->second;
}

std::vector<uint64_t> Keyring::Serials(Role role) const {
  std::vector<uint64_t> out;
  for (const auto& [serial, c] : by_serial_) {
    if (c.role == role) out.push_back(serial);
  }
  return out;
}

uint64_t Keyring::refused_total() const {
  uint64_t n = 0;
  for (size_t i = 0; i < kSealRefusalCount; ++i) {
    if (i != static_cast<size_t>(SealRefusal::kNotForUs)) n += refused_[i];
  }
  return n;
}

Error Keyring::Refuse(SealRefusal r, std::string detail) {
  ++refused_[static_cast<size_t>(r)];
  return Error::Mismatch(std::string(SealRefusalName(r)) + ": " + detail);
}

Result<const Credential*> Keyring::Signer(Channel c, const Seal& seal, uint64_t now_unix_ms) {
  if (revoked_.contains(seal.signer)) {
    return Refuse(SealRefusal::kRevoked, "serial " + std::to_string(seal.signer) + " was revoked");
  }
  auto it = by_serial_.find(seal.signer);
  if (it == by_serial_.end()) {
    return Refuse(SealRefusal::kUnknownSigner, "no credential with serial " + std::to_string(seal.signer));
  }
  const Credential& cred = it->second;
  if (now_unix_ms < cred.not_before_ms || now_unix_ms > cred.not_after_ms) {
    return Refuse(SealRefusal::kExpired, cred.Describe());
  }
  if (!MaySend(cred.role, c)) {
    return Refuse(SealRefusal::kWrongRole, cred.Describe() + " may not send " + std::string(ChannelName(c)));
  }
  return &cred;
}

Status Keyring::Fresh(Channel c, const Seal& seal) {
  Window& w = windows_[{seal.signer, static_cast<uint8_t>(c)}];
  if (seal.session < w.session) return Refuse(SealRefusal::kReplayed, "from an earlier session of the sender");
  if (seal.session > w.session) w = Window{seal.session, 0, 0};
  if (seal.seq == 0) return Refuse(SealRefusal::kReplayed, "sequence number 0");
  if (seal.seq > w.highest) {
    const uint64_t shift = seal.seq - w.highest;
    w.seen = shift >= 64 ? 0 : w.seen << shift;
    w.seen |= 1;
    w.highest = seal.seq;
    return OkStatus();
  }
  const uint64_t back = w.highest - seal.seq;
  if (back >= 64) return Refuse(SealRefusal::kReplayed, "older than the replay window");
  if ((w.seen >> back) & 1) return Refuse(SealRefusal::kReplayed, "sequence number " + std::to_string(seal.seq) + " seen");
  w.seen |= uint64_t{1} << back;
  return OkStatus();
}

Result<const SharedSecret*> Keyring::SharedWith(const Credential& cred) {
  auto it = shared_.find(cred.serial);
  if (it == shared_.end()) {
    auto shared = X25519Agree(self_->agreement_key, cred.agreement_key);
    ++agreements_;
    if (!shared.ok()) return shared.failure().Wrapped(cred.Describe() + ": ");
    it = shared_.emplace(cred.serial, *shared).first;
  }
  return &it->second;
}

void Keyring::KeepLinkKey(std::pair<uint64_t, uint64_t> link, const AeadKey& key) {
  if (link_keys_.size() >= kMaxLinkKeys) {
    // A scan, not an ordered index: keys are kept once per sender session,
    // which is rare next to the boxes opened under them.
    auto oldest = link_keys_.begin();
    for (auto i = link_keys_.begin(); i != link_keys_.end(); ++i) {
      if (i->second.used < oldest->second.used) oldest = i;
    }
    link_keys_.erase(oldest);
  }
  link_keys_.emplace(link, LinkKeyEntry{key, ++use_clock_});
}

Result<Sender> Keyring::CheckSigned(Channel c, const Seal& seal, std::span<const uint8_t> body, uint64_t now_unix_ms) {
  if (!IsSigned(c)) return Refuse(SealRefusal::kMalformed, std::string(ChannelName(c)) + " is boxed, not signed");
  if (seal.tag.size() != kEd25519SignatureSize) {
    return Refuse(SealRefusal::kMalformed, "signature of " + std::to_string(seal.tag.size()) + " bytes");
  }
  auto cred = Signer(c, seal, now_unix_ms);
  if (!cred.ok()) return cred.failure();
  auto verifier = verifiers_.find(seal.signer);
  if (verifier == verifiers_.end()) {
    auto v = Ed25519Verifier::Create((*cred)->signing_key);
    if (!v.ok()) return Refuse(SealRefusal::kBadTag, (*cred)->Describe() + ": " + v.error());
    verifier = verifiers_.emplace(seal.signer, std::move(v).value()).first;
  }
  if (!verifier->second.Verify(SignedBytes(domain_, c, seal, body), seal.tag)) {
    return Refuse(SealRefusal::kBadTag, "signature claimed by " + (*cred)->Describe());
  }
  if (auto s = Fresh(c, seal); !s.ok()) return s.failure();
  return Sender{(*cred)->role, (*cred)->id, (*cred)->serial};
}

Result<Keyring::Opened> Keyring::OpenBox(Channel c, const Seal& seal, uint64_t to_serial,
                                         std::span<const uint8_t> header, std::span<const uint8_t> ciphertext,
                                         uint64_t now_unix_ms) {
  if (IsSigned(c)) return Refuse(SealRefusal::kMalformed, std::string(ChannelName(c)) + " is signed, not boxed");
  if (!self_ || to_serial != self_->credential.serial) {
    return Refuse(SealRefusal::kNotForUs, "addressed to serial " + std::to_string(to_serial));
  }
  if (seal.tag.size() != kAeadTagSize) {
    return Refuse(SealRefusal::kMalformed, "MAC of " + std::to_string(seal.tag.size()) + " bytes");
  }
  auto cred = Signer(c, seal, now_unix_ms);
  if (!cred.ok()) return cred.failure();
  const std::pair<uint64_t, uint64_t> link{seal.signer, seal.session};
  auto it = link_keys_.find(link);
  AeadKey key;
  if (it != link_keys_.end()) {
    key = it->second.key;
  } else {
    auto shared = SharedWith(**cred);
    if (!shared.ok()) return Refuse(SealRefusal::kBadTag, shared.error());
    auto derived = LinkKeyFrom(**shared, domain_, seal.signer, to_serial, seal.session);
    ++derivations_;
    if (!derived.ok()) return Refuse(SealRefusal::kBadTag, derived.error());
    key = *derived;
  }
  std::vector<uint8_t> sealed(ciphertext.begin(), ciphertext.end());
  sealed.insert(sealed.end(), seal.tag.begin(), seal.tag.end());
  auto opened = AeadOpen(key, NonceOf(c, seal.seq), BoxAad(domain_, c, seal, to_serial, header), sealed);
  if (!opened.ok()) return Refuse(SealRefusal::kBadTag, "box claimed by " + (*cred)->Describe());
  // Kept only now that a box opened under it: a forger's sessions are never
  // kept, and so never displace a genuine link's key.
  if (it != link_keys_.end()) {
    it->second.used = ++use_clock_;
  } else {
    KeepLinkKey(link, key);
  }
  if (auto s = Fresh(c, seal); !s.ok()) return s.failure();
  return Opened{Sender{(*cred)->role, (*cred)->id, (*cred)->serial}, std::move(opened).value()};
}

}  // namespace swarmproof
