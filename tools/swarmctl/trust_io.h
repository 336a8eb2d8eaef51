// What swarmctl's observers (status, run) and its bridge-role tools (inject)
// need of the trust boundary: the credentials the swarm publishes, believed
// when the operator signed them, and a count of what failed the boundary.
#ifndef SWARMPROOF_TOOLS_SWARMCTL_TRUST_IO_H_
#define SWARMPROOF_TOOLS_SWARMCTL_TRUST_IO_H_

#include <optional>
#include <string>

#include "platform/dds/contract.h"
#include "platform/dds/entities.h"
#include "platform/dds/sealed_codec.h"
#include "platform/dds/trust_link.h"
#include "trust/seal.h"

namespace swarmproof::swarmctl {

class SwarmTrust {
 public:
  // REQUIRES: `participant` outlives the SwarmTrust. `self`, when given, is
  // believed, and published when `publish_self` (a bridge-role tool, whose
  // boxes the robots must open).
  static Result<SwarmTrust> Open(const dds::Participant& participant, const Ed25519PublicKey& operator_key,
                                 uint32_t domain, std::optional<Identity> self = std::nullopt,
                                 bool publish_self = false);

  // Takes the credentials and revocations that arrived.
  void Poll();
  Keyring& keyring() { return keyring_; }
  dds::Receiver Me() const;
  // Credentials, revocations and samples refused at the boundary (counted
  // by the caller through Refused()), and garbled ones.
  uint64_t refused() const { return refused_; }
  template <typename Batch>
  void Count(const Batch& b) {
    refused_ += b.refused + b.garbled;
  }

 private:
  SwarmTrust(Keyring keyring, std::optional<Identity> self) : keyring_(std::move(keyring)), self_(std::move(self)) {}

  Keyring keyring_;
  std::optional<Identity> self_;
  std::optional<dds::TrustLink> link_;
  uint64_t refused_ = 0;
};

// The operator's public key for an observer: from --operator-key (PEM), or
// from the operator.pub of a --credential directory; one of them is needed.
Result<Ed25519PublicKey> ObserverOperatorKey(const std::string& operator_key_path, const std::string& credential_dir);

}  // namespace swarmproof::swarmctl

#endif  // SWARMPROOF_TOOLS_SWARMCTL_TRUST_IO_H_
