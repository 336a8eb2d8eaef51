// Credential directories: what `swarmctl enroll` writes for one participant
// and what swarmd, sim-bridge and swarmctl read back with `--credential DIR`.
//
//   DIR/credential     the operator-signed credential (lib/trust/credential.h)
//   DIR/signing.key    the participant's Ed25519 key, PEM, mode 0600
//   DIR/agreement.key  the participant's X25519 key, PEM, mode 0600
//   DIR/operator.pub   the operator's public key, PEM: whom to believe
//
// Enrolling never overwrites: a directory that already holds any of these
// files is refused.
#ifndef SWARMPROOF_PLATFORM_CREDENTIALS_H_
#define SWARMPROOF_PLATFORM_CREDENTIALS_H_

#include <optional>
#include <string>
#include <vector>

#include "crypto/ed25519.h"
#include "trust/credential.h"
#include "util/result.h"

namespace swarmproof {

struct EnrollRequest {
  Role role = Role::kRobot;
  uint32_t id = 0;
  uint64_t serial = 0;
  uint64_t not_before_ms = 0;  // Unix time
  uint64_t not_after_ms = 0;
};

// Makes the participant's keys, has the operator sign its credential, and
// writes the four files into `dir` (created if missing).
Result<Credential> Enroll(const std::string& dir, const EnrollRequest& request, const Ed25519PrivateKey& operator_key);

// The same credential and keys, in memory only: for a process that is its
// own certificate authority's client for as long as it runs (swarmctl push
// mints a short-lived operator credential; nothing is written).
Result<Identity> MintIdentity(const EnrollRequest& request, const Ed25519PrivateKey& operator_key);

struct LoadedIdentity {
  Identity identity;
  Ed25519PublicKey operator_key{};
};

// Reads `dir` back and checks it: the credential is the operator's (the one
// in DIR/operator.pub), valid at `now_unix_ms`, of `expected_role` (and id,
// when given), and the keys are the ones it names. Each failure is one line
// naming the directory.
Result<LoadedIdentity> LoadIdentity(const std::string& dir, uint64_t now_unix_ms, Role expected_role,
                                    std::optional<uint32_t> expected_id = std::nullopt);

// A roster: the credentials of a swarm's participants, given to each at
// start so that it believes its peers before their credentials arrive over
// DDS (with a hundred participants starting at once that took minutes:
// docs/scale.md). `dir` holds one credential directory per participant, as
// `swarmctl run` writes them (DIR/NAME/credential; only that public file is
// read). Every credential must be signed by `operator_key` and valid at
// `now_unix_ms`: the first that is not is an error naming its file, as is a
// roster without any. A roster adds belief only: a credential still arrives
// and is checked over DDS as before, and revocations still apply.
inline constexpr const char* kRosterOptionHelp =
    "The credentials of the swarm's participants, one directory each (DIR/NAME/credential, as `swarmctl run` writes "
    "them), believed from the start rather than only once they arrive over DDS; each must be the operator's";
Result<std::vector<Credential>> LoadRoster(const std::string& dir, const Ed25519PublicKey& operator_key,
                                           uint64_t now_unix_ms);

// Unix time now, ms: what validity periods are checked against.
uint64_t UnixNowMs();

// A session for a process starting now (lib/trust/seal.h's SessionOf, with
// random bits from OpenSSL).
uint64_t NewSession();

}  // namespace swarmproof

#endif  // SWARMPROOF_PLATFORM_CREDENTIALS_H_
