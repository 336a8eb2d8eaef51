#include "tools/swarmctl/trust_io.h"

#include "platform/credentials.h"
#include "platform/keys.h"

namespace swarmproof::swarmctl {

Result<SwarmTrust> SwarmTrust::Open(const dds::Participant& participant, const Ed25519PublicKey& operator_key,
                                    uint32_t domain, std::optional<Identity> self) {
  SwarmTrust t(Keyring(operator_key, domain, self), self);
  auto ct = dds::Topic<swarmproof_wire_Credential>::Create(participant);
  auto rt = dds::Topic<swarmproof_wire_Revocation>::Create(participant);
  if (!ct.ok()) return ct.failure();
  if (!rt.ok()) return rt.failure();
  t.credential_topic_.emplace(std::move(ct).value());
  t.revocation_topic_.emplace(std::move(rt).value());
  auto cr = dds::ContractReader(*t.credential_topic_);
  auto rr = dds::ContractReader(*t.revocation_topic_);
  if (!cr.ok()) return cr.failure();
  if (!rr.ok()) return rr.failure();
  t.credentials_.emplace(std::move(cr).value());
  t.revocations_.emplace(std::move(rr).value());
  if (self) {
    if (auto own = t.keyring_.Admit(self->credential, UnixNowMs()); !own.ok()) return own.failure();
  }
  return t;
}

void SwarmTrust::Poll() {
  const dds::TrustUpdates u = dds::TakeTrustUpdates(*credentials_, *revocations_, keyring_, UnixNowMs());
  refused_ += u.garbled + u.refused;
}

dds::Receiver SwarmTrust::Me() const {
  return dds::Receiver{self_ ? self_->credential.id : 0, self_ ? self_->credential.serial : 0, UnixNowMs()};
}

Result<Ed25519PublicKey> ObserverOperatorKey(const std::string& operator_key_path, const std::string& credential_dir) {
  if (!operator_key_path.empty()) return ReadPublicKeyPem(operator_key_path);
  if (!credential_dir.empty()) return ReadPublicKeyPem(credential_dir + "/operator.pub");
  return Error::InvalidArgument(
      "--operator-key or --credential is needed: statuses count only when sealed by robots the operator enrolled");
}

}  // namespace swarmproof::swarmctl
