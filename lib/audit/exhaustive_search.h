// ExhaustiveSearch: the attacker who captured a robot. It holds what the
// robot holds, the MissionTree (n, the leaf hashes, the interior nodes, the
// scheme and hash), and a CandidateAlphabet, and recovers which (sensor,
// action) each leaf is by hashing candidates until their leaf hashes match.
// It is never given the plaintext mission: judging its answer is the
// caller's business (swarmctl audit compares it with the mission file).
//
// One pass covers every leaf at once: the leaf hashes are sorted, and each
// candidate's leaf hash is looked up among them, so the cost is the size of
// the candidate space, not that times n. Costs, in hash evaluations:
//   the actions:             |A|, once (h_a = H(a))
//   each candidate reading:  1 + |A| (h_s = H(s), then one leaf hash per action)
// so a whole plain search costs |A| + |S| (1 + |A|). With tokens, each
// alphabet sensor s is tried as "s#T" (mission_token.h) for T = token 0, 1,
// 2, ... in counter order (outer loop over tokens, inner over sensors), a
// space of |S| x 2^128 readings that no search exhausts; it is here to
// measure the rate such a search runs at, and to show that a token is found
// when, and only when, it lies within the hashes spent.
//
// Leaves with a location (h_l) are not among the candidates: the alphabet
// has no locations.
//
// The search is stepped by its caller with a hash budget, so it uses no
// clock: the shell decides how long to go on and reports progress.
// Deterministic: same tree, alphabet and budgets give the same state.
// Thread-safety: none. The tree must outlive the search.
#ifndef SWARMPROOF_AUDIT_EXHAUSTIVE_SEARCH_H_
#define SWARMPROOF_AUDIT_EXHAUSTIVE_SEARCH_H_

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "audit/alphabet.h"
#include "crypto/digest.h"
#include "merkle/tree_hasher.h"
#include "mission/mission_tree.h"

namespace swarmproof {

struct RecoveredOperation {
  std::string sensor;
  std::string action;
  friend bool operator==(const RecoveredOperation&, const RecoveredOperation&) = default;
};

struct SearchSpace {
  CandidateAlphabet alphabet;
  bool tokens = false;  // try "s#TOKEN" for every token instead of s alone
};

class ExhaustiveSearch {
 public:
  // REQUIRES: space.alphabet.sensors and .actions non-empty
  ExhaustiveSearch(const MissionTree& tree, SearchSpace space);

  // Hashes candidates, whole readings at a time, until at least max_hashes
  // more hash evaluations are spent (at most |A| past it) or the search is
  // done. Returns done().
  bool Run(uint64_t max_hashes);

  // Every leaf recovered: the attacker, who knows n, stops.
  bool complete() const { return recovered_count_ == recovered_.size(); }
  // Every candidate tried (never, with tokens).
  bool exhausted() const { return exhausted_; }
  bool done() const { return complete() || exhausted(); }

  uint64_t hashes() const { return hashes_; }
  uint64_t readings_tried() const { return readings_tried_; }
  // Indexed by leaf; set once the leaf's (sensor, action) is found.
  const std::vector<std::optional<RecoveredOperation>>& recovered() const { return recovered_; }
  uint64_t recovered_count() const { return recovered_count_; }
  // Indexed by leaf: hashes() as it was when the leaf was found (0 if not yet).
  const std::vector<uint64_t>& found_at() const { return found_at_; }

  // log2 of the hash evaluations that trying the whole space takes:
  // |A| + |S| x T x (1 + |A|), T = 2^128 with tokens, else 1.
  double log2_space_hashes() const;
  // log2 of the number of (reading, action) candidates: |S| x T x |A|.
  double log2_candidates() const;

 private:
  void TryReading(const std::string& reading);

  const MissionTree& tree_;
  SearchSpace space_;
  TreeHasher hasher_;
  std::vector<std::pair<uint64_t, uint64_t>> leaf_index_;  // (first 8 bytes, leaf), sorted
  std::vector<Digest> action_hashes_;  // empty until the first Run
  std::vector<std::optional<RecoveredOperation>> recovered_;
  std::vector<uint64_t> found_at_;
  uint64_t recovered_count_ = 0;
  uint64_t hashes_ = 0;
  uint64_t readings_tried_ = 0;
  bool exhausted_ = false;
  // Where the enumeration stands: the next sensor, and with tokens the
  // token counter (the token's low 64 bits; the high 64 stay 0).
  size_t next_sensor_ = 0;
  uint64_t next_token_ = 0;
  std::string reading_;  // reused buffer
};

}  // namespace swarmproof

#endif  // SWARMPROOF_AUDIT_EXHAUSTIVE_SEARCH_H_
