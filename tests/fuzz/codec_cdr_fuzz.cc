// libFuzzer target: raw CDR bytes, as a garbled DDS sample really arrives,
// through Cyclone's own deserialiser for the topic's type and then the
// codec's Decode. This is the receive path of every reader in swarmd and the
// sim-bridge: Cyclone checks and byte-swaps the payload in place
// (dds_stream_normalize_data), reads it into a fresh C sample
// (dds_stream_read), and the codec decides. Nothing may crash, and a sample
// that decodes must survive Encode and Decode again unchanged.
//
// Input: one byte choosing the type (modulo the number of types), then the
// serialised data as a DATA submessage carries it: the 4-byte encapsulation
// header (representation identifier, big-endian; options, whose low two bits
// count the padding at the end), then the payload. Identifiers other than
// plain CDR and CDR2, either byte order, are refused as Cyclone refuses them
// for these (final) types. tools/fuzz.sh --target codec_cdr runs it.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include <dds/ddsi/ddsi_cdrstream.h>

#include "wire_sample.h"

namespace {

struct Encapsulation {
  uint32_t xcdr_version;
  bool big_endian;
};

bool ParseEncapsulation(const uint8_t* header, Encapsulation* out) {
  const unsigned identifier = (unsigned{header[0]} << 8) | header[1];
  switch (identifier) {
    case 0x0000: *out = {1, true}; return true;   // CDR_BE
    case 0x0001: *out = {1, false}; return true;  // CDR_LE
    case 0x0006: *out = {2, true}; return true;   // CDR2_BE
    case 0x0007: *out = {2, false}; return true;  // CDR2_LE
    default: return false;
  }
}

constexpr bool kHostBigEndian = __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__;

// libddsc is not instrumented, so AddressSanitizer sees its stray writes
// only when they go through an intercepted call (memcpy, memset...). The
// buffers handed to it therefore sit between canaries, checked after every
// call: a write past either end is reported at once, with the input.
class Guarded {
 public:
  // Room for the known XCDR2 overrun at its worst (4 bytes past the end for
  // each of 256 8-byte values), and then some.
  static constexpr size_t kCanary = 2048;
  explicit Guarded(size_t size) : size_(size), block_(static_cast<uint8_t*>(std::calloc(size + 2 * kCanary, 1))) {
    std::memset(block_, kFill, kCanary);
    std::memset(block_ + kCanary + size, kFill, kCanary);
  }
  ~Guarded() { std::free(block_); }
  Guarded(const Guarded&) = delete;
  Guarded& operator=(const Guarded&) = delete;
  char* data() { return reinterpret_cast<char*>(block_ + kCanary); }
  bool LeadingIntact() const {
    for (size_t i = 0; i < kCanary; ++i) {
      if (block_[i] != kFill) return false;
    }
    return true;
  }
  // How far past the end something wrote: 0 if nowhere.
  size_t TrailingOverrun() const {
    for (size_t i = kCanary; i > 0; --i) {
      if (block_[kCanary + size_ + i - 1] != kFill) return i;
    }
    return 0;
  }
  void Check(const char* after) const {
    if (!LeadingIntact() || TrailingOverrun() != 0) {
      std::fprintf(stderr, "codec_cdr: %s wrote outside its %zu-byte buffer\n", after, size_);
      std::abort();
    }
  }

 private:
  static constexpr uint8_t kFill = 0xa5;
  size_t size_;
  uint8_t* block_;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace swarmproof::fuzz;
  if (size < 5) return 0;
  const auto types = WireTypes();
  const WireType& type = types[data[0] % types.size()];
  const uint8_t* header = data + 1;
  Encapsulation encapsulation;
  if (!ParseEncapsulation(header, &encapsulation)) return 0;
  const uint32_t padding = header[3] & 3u;
  const auto payload_size = static_cast<uint32_t>(size - 5);
  if (payload_size < padding) return 0;

  // Cyclone normalises a copy of the payload it owns, in place.
  Guarded payload(payload_size);
  std::memcpy(payload.data(), data + 5, payload_size);
  const uint32_t* ops = type.descriptor->m_ops;
  const uint32_t cdr_size = payload_size - padding;
  uint32_t actual_size = 0;
  const bool normalized = dds_stream_normalize_data(payload.data(), &actual_size, cdr_size,
                                                    encapsulation.big_endian != kHostBigEndian,
                                                    encapsulation.xcdr_version, ops) != nullptr;
  // Cyclone 0.10.2's normaliser (Debian 12's libddsc) bounds-checks 8-byte
  // values in XCDR2 data, which are aligned to 4 there, as if they were 4
  // bytes long: a lone member with 4 bytes left, or a sequence of N such
  // values with only 4 N bytes left, passes the check, the sample counts as
  // longer than it is, and byte-swapping writes past the end, by up to 4 per
  // value (a whole sequence<unsigned long long, 256> of RobotStatus: 1 KiB).
  // Fixed upstream (eclipse-cyclonedds/cyclonedds#1559); see docs/fuzzing.md.
  // Inputs that hit that (XCDR2, past the end only, within the canary) are
  // counted and go no further, so that the target keeps looking for anything
  // else; SWARMPROOF_FUZZ_STRICT=1 makes them findings again.
  const size_t overrun = payload.TrailingOverrun();
  const bool known_overrun = encapsulation.xcdr_version == 2 && payload.LeadingIntact() &&
                             overrun < Guarded::kCanary &&
                             (overrun > 0 || (normalized && actual_size > cdr_size)) &&
                             (!normalized || actual_size < cdr_size + Guarded::kCanary);
  static const bool strict = std::getenv("SWARMPROOF_FUZZ_STRICT") != nullptr;
  if (known_overrun && !strict) {
    static bool said = false;
    if (!said) std::fprintf(stderr, "codec_cdr: skipping inputs that hit Cyclone 0.10.2's XCDR2 overrun (docs/fuzzing.md)\n");
    said = true;
    return 0;
  }
  payload.Check("dds_stream_normalize_data");
  if (!normalized) return 0;
  dds_istream_t is;
  dds_istream_init(&is, actual_size, payload.data(), encapsulation.xcdr_version);
  Guarded sample(type.descriptor->m_size);
  dds_stream_read(&is, sample.data(), ops);
  sample.Check("dds_stream_read");
  type.decode_and_check(sample.data(), /*must_refuse=*/false);
  dds_stream_free_sample(sample.data(), ops);
  sample.Check("dds_stream_free_sample");
  return 0;
}
