// TrustLink: one participant's part in the swarm's trust on the wire. It
// owns the Credential and Revocation topics, a reader of each and, as the
// participant needs them, the writers of its own credential and of the
// revocation lists it holds. Every process that seals or opens samples (a
// robot's daemon, the bridge, the operator's tree server, swarmctl's
// observers) has exactly one.
//
// What it believes is the caller's Keyring's business: Take() hands the
// keyring what arrived (TakeTrustUpdates: operator-signed credentials and
// newer revocation lists, the rest counted), and touches nothing else.
//
// Invariants: the writer of its own credential is transient-local, so a
// participant that joins later still gets it while this one lives; its
// credential is believed by its own keyring before it is published.
//
// Thread-safety: none; it belongs to its process's loop.
#ifndef SWARMPROOF_PLATFORM_DDS_TRUST_LINK_H_
#define SWARMPROOF_PLATFORM_DDS_TRUST_LINK_H_

#include <cstdint>
#include <optional>

#include "platform/dds/entities.h"
#include "platform/dds/sealed_codec.h"
#include "trust/credential.h"
#include "trust/revocation.h"
#include "trust/seal.h"
#include "util/result.h"

namespace swarmproof::dds {

class TrustLink {
 public:
  struct Options {
    // Believed by the keyring at once and, when `publish_own`, published.
    std::optional<Credential> own;
    bool publish_own = true;
    // Robots keep and republish the newest revocation list, so that it
    // outlives the operator's tool (Republish()).
    bool republishes_revocations = false;
  };

  // REQUIRES: `participant` outlives the TrustLink; `keyring` is the one the
  // caller opens samples with.
  static Result<TrustLink> Open(const Participant& participant, Keyring& keyring, const Options& options,
                                uint64_t now_unix_ms);

  // What arrived since the last call, given to `keyring`.
  TrustUpdates Take(Keyring& keyring, uint64_t now_unix_ms);

  // Writes `r` again. REQUIRES: opened with republishes_revocations.
  Status Republish(const Revocation& r);

  // Wakes `waitset` when a credential or revocation arrives.
  Status AttachTo(WaitSet& waitset);

  // The writer of the participant's own credential (matched readers and
  // acknowledgements tell who holds it), or null when it publishes none.
  Writer<swarmproof_wire_Credential>* own_writer() { return own_writer_ ? &*own_writer_ : nullptr; }

 private:
  TrustLink() = default;

  // Declared before the endpoints, so destroyed after them.
  std::optional<Topic<swarmproof_wire_Credential>> credential_topic_;
  std::optional<Topic<swarmproof_wire_Revocation>> revocation_topic_;
  std::optional<Reader<swarmproof_wire_Credential>> credentials_;
  std::optional<Reader<swarmproof_wire_Revocation>> revocations_;
  std::optional<Writer<swarmproof_wire_Credential>> own_writer_;
  std::optional<Writer<swarmproof_wire_Revocation>> revocation_writer_;
};

}  // namespace swarmproof::dds

#endif  // SWARMPROOF_PLATFORM_DDS_TRUST_LINK_H_
