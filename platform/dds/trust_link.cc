#include "platform/dds/trust_link.h"

#include "platform/dds/contract.h"

namespace swarmproof::dds {

Result<TrustLink> TrustLink::Open(const Participant& participant, Keyring& keyring, const Options& options,
                                  uint64_t now_unix_ms) {
  TrustLink t;
  for (Status s : {Emplace(t.credential_topic_, Topic<swarmproof_wire_Credential>::Create(participant), "credential topic"),
                   Emplace(t.revocation_topic_, Topic<swarmproof_wire_Revocation>::Create(participant), "revocation topic")}) {
    if (!s.ok()) return s.failure();
  }
  for (Status s : {Emplace(t.credentials_, ContractReader(*t.credential_topic_), "credential reader"),
                   Emplace(t.revocations_, ContractReader(*t.revocation_topic_), "revocation reader")}) {
    if (!s.ok()) return s.failure();
  }
  if (options.republishes_revocations) {
    if (Status s = Emplace(t.revocation_writer_, ContractWriter(*t.revocation_topic_), "revocation writer"); !s.ok()) {
      return s.failure();
    }
  }
  if (options.own) {
    if (auto own = keyring.Admit(*options.own, now_unix_ms); !own.ok()) return own.failure();
    if (options.publish_own) {
      if (Status s = Emplace(t.own_writer_, ContractWriter(*t.credential_topic_), "credential writer"); !s.ok()) {
        return s.failure();
      }
      if (Status s = WriteCredential(*t.own_writer_, *options.own); !s.ok()) return s.failure();
    }
  }
  return t;
}

TrustUpdates TrustLink::Take(Keyring& keyring, uint64_t now_unix_ms) {
  return TakeTrustUpdates(*credentials_, *revocations_, keyring, now_unix_ms);
}

Status TrustLink::Republish(const Revocation& r) {
  if (!revocation_writer_) return Error::InvalidArgument("this participant republishes no revocations");
  return WriteRevocation(*revocation_writer_, r);
}

Status TrustLink::AttachTo(WaitSet& waitset) {
  if (Status s = waitset.Attach(*credentials_); !s.ok()) return s;
  return waitset.Attach(*revocations_);
}

}  // namespace swarmproof::dds
