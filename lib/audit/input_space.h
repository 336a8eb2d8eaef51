// Input spaces: the defender's view of how hard each operation is to guess.
// Given the plaintext mission and an attacker's alphabet, it says how many
// (reading, action) candidates an exhaustive search over that alphabet has
// to consider for an operation, and whether the operation lies among them
// at all. The attacker (exhaustive_search.h) never sees this: it is how the
// operator's audit sizes the search it then runs for real.
//
//   plain operation   |S| x |A| candidates
//   token operation   |S| x 2^128 x |A| (each reading carries a 128-bit token)
#ifndef SWARMPROOF_AUDIT_INPUT_SPACE_H_
#define SWARMPROOF_AUDIT_INPUT_SPACE_H_

#include <cstddef>

#include "audit/alphabet.h"
#include "mission/mission.h"

namespace swarmproof {

struct OperationInputSpace {
  bool token = false;
  // The operation's reading (its colour, for a token operation) and action
  // are in the alphabet, and it has no location: the search finds it.
  bool in_alphabet = false;
  double log2_candidates = 0;
};

// True iff the mission's readings carry tokens.
bool HasTokens(const Mission& mission);

// REQUIRES: index < mission.operations.size(); alphabet non-empty
OperationInputSpace InputSpaceOf(const Mission& mission, size_t index, const CandidateAlphabet& alphabet);

}  // namespace swarmproof

#endif  // SWARMPROOF_AUDIT_INPUT_SPACE_H_
