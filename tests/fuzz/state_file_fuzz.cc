// libFuzzer target: swarmd's mission state file (lib/sync/mission_state.h),
// which a robot reads back after a restart, decoded against each fixture
// tree (fixtures.h), as it is and with its checksum made right
// (checksum.h). Invariants: nothing crashes; every refusal is one line; a
// state that decodes holds at most the tree's operations, each of whose
// evidence is that operation, and is exactly the file it came from when
// encoded again (one state, one file). The same input is also read as
// swarmd's records.bin (lib/receipt/performance_record.h): a records file
// that decodes is exactly the encoding of its records.
#include <algorithm>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "checksum.h"
#include "fixtures.h"
#include "fuzz_check.h"
#include "receipt/performance_record.h"
#include "sync/mission_state.h"

namespace swarmproof::fuzz {
namespace {

void DecodeAndCheck(const Fixture& fixture, std::span<const uint8_t> bytes) {
  Result<MissionState> state = DecodeMissionState(fixture.tree, bytes);
  if (!state.ok()) return CheckRefusal(state.error());
  FUZZ_CHECK(state->index() <= fixture.tree->size(), "a state with more operations than its mission");
  for (uint64_t k = 0; k < state->index(); ++k) {
    FUZZ_CHECK(state->records()[k].evidence == fixture.evidence[k], "a state holds evidence of another operation");
  }
  const std::vector<uint8_t> again = EncodeMissionState(*state);
  FUZZ_CHECK(std::equal(again.begin(), again.end(), bytes.begin(), bytes.end()),
             "a decoded state file is not the encoding of its state (" + std::to_string(bytes.size()) + " bytes)");
}

void DecodeRecordsAndCheck(std::span<const uint8_t> bytes) {
  Result<std::vector<SignedRecord>> records = DecodeRecordFile(bytes);
  if (!records.ok()) return CheckRefusal(records.error());
  const std::vector<uint8_t> again = EncodeRecordFile(*records);
  FUZZ_CHECK(std::equal(again.begin(), again.end(), bytes.begin(), bytes.end()),
             "a decoded records file is not the encoding of its records");
}

void Run(std::span<const uint8_t> input) {
  const std::optional<std::vector<uint8_t>> fixed = WithChecksumFixed(input);
  for (size_t f = 0; f < kFixtureCount; ++f) {
    DecodeAndCheck(GetFixture(f), input);
    if (fixed) DecodeAndCheck(GetFixture(f), *fixed);
  }
  DecodeRecordsAndCheck(input);
  if (fixed) DecodeRecordsAndCheck(*fixed);
}

}  // namespace
}  // namespace swarmproof::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  swarmproof::fuzz::Run({data, size});
  return 0;
}
