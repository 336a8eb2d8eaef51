// The insider: the one attacker in tests/outsider that holds a real,
// operator-issued credential, and seals properly with lib/trust, but uses
// it where its role may not go (an observer or the bridge speaking as a
// robot, a robot speaking as the bridge), or after the operator revoked
// it. What it writes must be refused as kWrongRole or kRevoked, not merely
// as a bad tag.
#ifndef SWARMPROOF_TESTS_OUTSIDER_INSIDER_H_
#define SWARMPROOF_TESTS_OUTSIDER_INSIDER_H_

#include <chrono>
#include <string>

#include "tests/outsider/outsider.h"
#include "util/result.h"

namespace swarmproof::outsider {

struct InsiderOptions {
  std::string credential_dir;  // from `swarmctl enroll`
  // Also the channels the credential's role may use (for a revoked one:
  // everything it could still say is then refused as revoked).
  bool own_role = false;
  std::chrono::milliseconds period{200};
};

// Publishes the credential, then every period seals and writes a sample
// on each channel chosen, to each robot where the channel has one
// receiver, until `duration` has passed.
Status RunInsider(const dds::Participant& p, const Target& target, const InsiderOptions& o,
                  std::chrono::milliseconds duration, Tally* tally);

}  // namespace swarmproof::outsider

#endif  // SWARMPROOF_TESTS_OUTSIDER_INSIDER_H_
