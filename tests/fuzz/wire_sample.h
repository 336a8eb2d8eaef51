// Wire samples for the codec harnesses: the IDL's topic types, and C sample
// structs built from fuzz bytes by walking Cyclone's marshalling ops (the
// m_ops of each dds_topic_descriptor_t idlc generates), so one walker covers
// every type and an IDL change cannot leave a field unfuzzed.
//
// FillSample reads, for each member in IDL order: a scalar or bounded
// string's bytes as they are (doubles may be NaN, a string may lack its NUL;
// booleans take the low bit, since a C bool holding 2 is undefined behaviour
// and Cyclone's deserialiser never produces one); for a sequence, a 32-bit
// length, then a shape byte, then its elements. The shape makes the sample
// hostile in the ways a garbled sample can be while staying consistent
// where it must:
//   consistent  a buffer of exactly _length elements (length clamped to the
//               bound + 2, and to kMaxFilledElements), elements read in turn
//   null        _length as read, no buffer
//   empty       _length as read (only above the bound), a zero-size buffer
// The codec cannot tell a buffer shorter than a length within the bound from
// a real one (Cyclone never makes one), so that lie is never told: an
// inconsistent sequence always has a length above its bound or no buffer.
// The codec must refuse every such sample; FillReport says whether one was
// made.
//
// DescribeSample writes the bytes FillSample reads back into an equal sample
// (for seed corpora from real encoded messages).
#ifndef SWARMPROOF_TESTS_FUZZ_WIRE_SAMPLE_H_
#define SWARMPROOF_TESTS_FUZZ_WIRE_SAMPLE_H_

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <dds/dds.h>

namespace swarmproof::fuzz {

// The topic types in idl/swarmproof.idl, each with its descriptor and the
// codec's check of a sample of it: Decode (platform/dds/codec.h) either refuses
// with one line, or gives a message that encodes again, whose encoding
// decodes, and whose encoding serialises to the same CDR bytes as the
// sample did; a sample the caller knows to be garbled (must_refuse) must be
// refused. Aborts (FUZZ_CHECK) otherwise; returns whether it decoded.
struct WireType {
  const char* name;
  const dds_topic_descriptor_t* descriptor;
  bool (*decode_and_check)(const void* sample, bool must_refuse);
};
std::span<const WireType> WireTypes();

// Reads fuzz bytes front to back; past the end it yields zeros.
class ByteSource {
 public:
  explicit ByteSource(std::span<const uint8_t> bytes) : bytes_(bytes) {}
  void Read(void* out, size_t n);
  uint8_t Byte();
  uint32_t U32();

 private:
  std::span<const uint8_t> bytes_;
  size_t pos_ = 0;
};

inline constexpr uint32_t kMaxFilledElements = 1u << 16;

struct FillReport {
  bool inconsistent_sequence = false;  // a length above its bound, or no buffer
  bool unterminated_string = false;    // a bounded string with no NUL inside its array
};

// REQUIRES: sample points at a zeroed object of the ops' type
FillReport FillSample(const uint32_t* ops, void* sample, ByteSource& in);
// Frees what FillSample allocated.
void FreeFilledSample(const uint32_t* ops, void* sample);

void DescribeSample(const uint32_t* ops, const void* sample, std::vector<uint8_t>* out);

// The sample's XCDR1 payload (native byte order, no encapsulation header), as
// Cyclone's writer serialises it.
// REQUIRES: the sample's sequences are consistent
std::vector<uint8_t> SerializeSample(const uint32_t* ops, const void* sample);

}  // namespace swarmproof::fuzz

#endif  // SWARMPROOF_TESTS_FUZZ_WIRE_SAMPLE_H_
