#include "audit/exhaustive_search.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>

#include "mission/mission_token.h"
#include "mission/operation.h"

namespace swarmproof {
namespace {

uint64_t Prefix(const uint8_t* digest) {
  uint64_t p = 0;
  std::memcpy(&p, digest, sizeof p);  // every digest is at least 32 bytes
  return p;
}

MissionTokenBytes CounterToken(uint64_t counter) {
  MissionTokenBytes bytes{};
  for (int i = 0; i < 8; ++i) bytes[kMissionTokenBytes - 1 - i] = static_cast<uint8_t>(counter >> (8 * i));
  return bytes;
}

}  // namespace

ExhaustiveSearch::ExhaustiveSearch(const MissionTree& tree, SearchSpace space)
    : tree_(tree), space_(std::move(space)), hasher_(tree.scheme(), tree.algorithm()), recovered_(tree.size()),
      found_at_(tree.size(), 0) {
  assert(!space_.alphabet.sensors.empty() && !space_.alphabet.actions.empty());
  leaf_index_.reserve(tree.size());
  for (uint64_t i = 0; i < tree.size(); ++i) leaf_index_.emplace_back(Prefix(tree.tree().Node(0, i)), i);
  std::sort(leaf_index_.begin(), leaf_index_.end());
}

void ExhaustiveSearch::TryReading(const std::string& reading) {
  OperationHashes h;
  h.h_s = hasher_.hasher().Hash(reading);
  ++hashes_;
  ++readings_tried_;
  uint8_t leaf[kMaxDigestSize];
  const size_t size = hasher_.digest_size();
  for (size_t a = 0; a < action_hashes_.size(); ++a) {
    h.h_a = action_hashes_[a];
    OperationLeafHash(hasher_, h, leaf);
    ++hashes_;
    const uint64_t prefix = Prefix(leaf);
    auto it = std::lower_bound(leaf_index_.begin(), leaf_index_.end(), std::make_pair(prefix, uint64_t{0}));
    for (; it != leaf_index_.end() && it->first == prefix; ++it) {
      if (recovered_[it->second] || std::memcmp(tree_.tree().Node(0, it->second), leaf, size) != 0) continue;
      recovered_[it->second] = RecoveredOperation{reading, space_.alphabet.actions[a]};
      found_at_[it->second] = hashes_;
      ++recovered_count_;
    }
  }
}

bool ExhaustiveSearch::Run(uint64_t max_hashes) {
  const uint64_t stop = hashes_ + max_hashes;
  if (action_hashes_.empty() && !done()) {
    for (const std::string& a : space_.alphabet.actions) action_hashes_.push_back(hasher_.hasher().Hash(a));
    hashes_ += action_hashes_.size();
  }
  const std::vector<std::string>& sensors = space_.alphabet.sensors;
  while (!done() && hashes_ < stop) {
    const std::string& base = sensors[next_sensor_];
    if (space_.tokens) {
      reading_.assign(base);
      reading_.push_back(kTokenSeparator);
      const size_t at = reading_.size();
      reading_.resize(at + kMissionTokenChars);
      EncodeMissionToken(CounterToken(next_token_), reading_.data() + at);
      TryReading(reading_);
    } else {
      TryReading(base);
    }
    if (++next_sensor_ == sensors.size()) {
      next_sensor_ = 0;
      // A plain search ends after one pass; a token search would need 2^128
      // passes, and a 64-bit counter cannot wrap within any real run.
      if (!space_.tokens) exhausted_ = true;
      else ++next_token_;
    }
  }
  return done();
}

double ExhaustiveSearch::log2_candidates() const {
  const double s = static_cast<double>(space_.alphabet.sensors.size());
  const double a = static_cast<double>(space_.alphabet.actions.size());
  return std::log2(s) + std::log2(a) + (space_.tokens ? kMissionTokenBits : 0);
}

double ExhaustiveSearch::log2_space_hashes() const {
  const double s = static_cast<double>(space_.alphabet.sensors.size());
  const double a = static_cast<double>(space_.alphabet.actions.size());
  const double per_pass = std::log2(s) + std::log2(1 + a);
  const double readings = per_pass + (space_.tokens ? kMissionTokenBits : 0);
  // |A| + 2^readings, without overflowing a double's exponent range.
  return readings + std::log2(1 + a / std::exp2(readings));
}

}  // namespace swarmproof
