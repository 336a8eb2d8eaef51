#include "receipt/record_relay.h"

#include <array>
#include <string_view>

#include "crypto/hasher.h"

namespace swarmproof {
namespace {

void PutBe(uint8_t* out, uint64_t v, size_t bytes) {
  for (size_t i = 0; i < bytes; ++i) out[i] = static_cast<uint8_t>(v >> (8 * (bytes - 1 - i)));
}

uint64_t Score(Hasher& h, const PerformanceRecord& r, uint64_t candidate) {
  static constexpr std::string_view kContext("swarmproof-record-relay-v1\0", 27);
  std::array<uint8_t, 4 + 8 + 8> fields{};
  PutBe(fields.data(), r.robot, 4);
  PutBe(fields.data() + 4, r.index, 8);
  PutBe(fields.data() + 12, candidate, 8);
  std::array<uint8_t, 64> digest{};
  h.Hash({std::span(reinterpret_cast<const uint8_t*>(kContext.data()), kContext.size()),
          std::span(r.root.data(), r.root.size()), std::span<const uint8_t>(fields)},
         digest.data());
  uint64_t s = 0;
  for (size_t i = 0; i < 8; ++i) s = (s << 8) | digest[i];
  return s;
}

}  // namespace

bool IsRecordRelayer(const PerformanceRecord& r, uint64_t self, std::span<const uint64_t> robots, size_t relayers) {
  if (self == r.serial) return false;  // its own: published, not relayed
  Hasher h(HashAlgorithm::kSha256);
  const uint64_t mine = Score(h, r, self);
  size_t above = 0;
  for (uint64_t other : robots) {
    if (other == self || other == r.serial) continue;
    const uint64_t theirs = Score(h, r, other);
    if (theirs > mine || (theirs == mine && other < self)) {
      if (++above >= relayers) return false;
    }
  }
  return true;
}

}  // namespace swarmproof
