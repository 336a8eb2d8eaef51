#include "tools/swarmctl/trust_io.h"

#include "platform/credentials.h"
#include "platform/keys.h"

namespace swarmproof::swarmctl {

Result<SwarmTrust> SwarmTrust::Open(const dds::Participant& participant, const Ed25519PublicKey& operator_key,
                                    uint32_t domain, std::optional<Identity> self, bool publish_self) {
  SwarmTrust t(Keyring(operator_key, domain, self), self);
  dds::TrustLink::Options options;
  if (self) options.own = self->credential;
  options.publish_own = publish_self;
  if (Status s = dds::Emplace(t.link_, dds::TrustLink::Open(participant, t.keyring_, options, UnixNowMs()), "trust link");
      !s.ok()) {
    return s.failure();
  }
  return t;
}

void SwarmTrust::Poll() {
  const dds::TrustUpdates u = link_->Take(keyring_, UnixNowMs());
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
