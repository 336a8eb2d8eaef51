// libFuzzer target: every wire type's C sample struct, filled from the fuzz
// bytes with hostile but consistent contents (wire_sample.h: any scalar, NaN
// included; strings with or without their NUL; sequence lengths above their
// bounds, with or without a buffer), through the codec's Decode. A sample
// with a garbled sequence or string must be refused; one that decodes must
// survive Encode and Decode again unchanged.
//
// Input: one byte choosing the type (modulo the number of types), then the
// bytes FillSample reads. tools/fuzz.sh --target codec_sample runs it.
#include <cstdint>
#include <cstdlib>

#include "wire_sample.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace swarmproof::fuzz;
  if (size == 0) return 0;
  const auto types = WireTypes();
  const WireType& type = types[data[0] % types.size()];
  ByteSource in({data + 1, size - 1});
  void* sample = std::calloc(1, type.descriptor->m_size);
  const FillReport report = FillSample(type.descriptor->m_ops, sample, in);
  type.decode_and_check(sample, report.inconsistent_sequence || report.unterminated_string);
  FreeFilledSample(type.descriptor->m_ops, sample);
  std::free(sample);
  return 0;
}
