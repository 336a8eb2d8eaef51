#include "wire_sample.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>

#include <dds/ddsi/ddsi_cdrstream.h>

#include "platform/dds/codec.h"
#include "fuzz_check.h"

namespace swarmproof::fuzz {
namespace {

constexpr uint32_t kXcdr1 = 1;  // Cyclone's CDR_ENC_VERSION_1

[[noreturn]] void Unsupported(uint32_t op) {
  std::fprintf(stderr, "wire_sample: marshalling op 0x%08x is not one this walker knows; extend it\n", op);
  std::abort();
}

bool IsScalar(uint32_t typecode) {
  return typecode == DDS_OP_VAL_1BY || typecode == DDS_OP_VAL_2BY || typecode == DDS_OP_VAL_4BY ||
         typecode == DDS_OP_VAL_8BY || typecode == DDS_OP_VAL_BLN;
}

size_t ScalarSize(uint32_t typecode) {
  switch (typecode) {
    case DDS_OP_VAL_1BY: case DDS_OP_VAL_BLN: return 1;
    case DDS_OP_VAL_2BY: return 2;
    case DDS_OP_VAL_4BY: return 4;
    case DDS_OP_VAL_8BY: return 8;
    default: Unsupported(typecode);
  }
}

// One member of a struct, decoded from its ADR instruction.
struct Member {
  uint32_t type;         // DDS_OP_VAL_*
  uint32_t offset;       // in the struct
  uint32_t bound = 0;    // BST: array size (with the NUL); BSQ: element bound
  uint32_t subtype = 0;  // BSQ: element type
  size_t element_size = 0;
  const uint32_t* element_ops = nullptr;  // BSQ of structs or sequences; EXT: the nested struct's
  size_t words = 0;                       // instruction length
};

Member Decode(const uint32_t* op) {
  if (DDS_OP(*op) != DDS_OP_ADR) Unsupported(*op);
  Member m{DDS_OP_TYPE(*op), op[1]};
  if (IsScalar(m.type)) {
    m.words = 2;
  } else if (m.type == DDS_OP_VAL_BST) {
    m.bound = op[2];
    m.words = 3;
  } else if (m.type == DDS_OP_VAL_EXT) {
    // A struct member (the Seal): its own instructions, at offsets within it.
    m.element_ops = op + DDS_OP_ADR_JSR(op[2]);
    m.words = DDS_OP_ADR_JMP(op[2]);
  } else if (m.type == DDS_OP_VAL_BSQ) {
    m.bound = op[2];
    m.subtype = DDS_OP_SUBTYPE(*op);
    if (IsScalar(m.subtype)) {
      m.element_size = ScalarSize(m.subtype);
      m.words = 3;
    } else if (m.subtype == DDS_OP_VAL_STU || m.subtype == DDS_OP_VAL_BSQ) {
      m.element_size = op[3];
      m.element_ops = op + DDS_OP_ADR_JSR(op[4]);
      m.words = DDS_OP_ADR_JMP(op[4]);
    } else {
      Unsupported(*op);
    }
  } else {
    Unsupported(*op);
  }
  return m;
}

template <typename Visit>
void ForEachMember(const uint32_t* ops, Visit&& visit) {
  for (const uint32_t* op = ops; DDS_OP(*op) != DDS_OP_RTS;) {
    const Member m = Decode(op);
    visit(m);
    op += m.words;
  }
}

dds_sequence_t* SequenceAt(void* base, uint32_t offset) {
  return reinterpret_cast<dds_sequence_t*>(static_cast<char*>(base) + offset);
}
const dds_sequence_t* SequenceAt(const void* base, uint32_t offset) {
  return reinterpret_cast<const dds_sequence_t*>(static_cast<const char*>(base) + offset);
}

void MaskBooleans(uint8_t* bytes, size_t n) {
  for (size_t i = 0; i < n; ++i) bytes[i] &= 1;
}

void Fill(const uint32_t* ops, void* sample, ByteSource& in, FillReport* report) {
  char* base = static_cast<char*>(sample);
  ForEachMember(ops, [&](const Member& m) {
    if (IsScalar(m.type)) {
      in.Read(base + m.offset, ScalarSize(m.type));
      if (m.type == DDS_OP_VAL_BLN) MaskBooleans(reinterpret_cast<uint8_t*>(base + m.offset), 1);
      return;
    }
    if (m.type == DDS_OP_VAL_EXT) return Fill(m.element_ops, base + m.offset, in, report);
    if (m.type == DDS_OP_VAL_BST) {
      in.Read(base + m.offset, m.bound);
      if (std::memchr(base + m.offset, '\0', m.bound) == nullptr) report->unterminated_string = true;
      return;
    }
    dds_sequence_t* seq = SequenceAt(sample, m.offset);
    const uint32_t length = in.U32();
    const uint8_t shape = in.Byte() % 3;
    seq->_release = false;  // ours to free (FreeFilledSample), never Cyclone's
    if (shape == 1) {
      seq->_length = length;
      if (length > 0) report->inconsistent_sequence = true;
      return;
    }
    if (shape == 2 && length > m.bound) {
      seq->_length = length;
      seq->_buffer = static_cast<uint8_t*>(std::malloc(0));
      report->inconsistent_sequence = true;
      return;
    }
    const uint32_t n = std::min({length, m.bound + 2, kMaxFilledElements});
    if (n > m.bound) report->inconsistent_sequence = true;
    seq->_length = seq->_maximum = n;
    if (n == 0) return;
    seq->_buffer = static_cast<uint8_t*>(std::calloc(n, m.element_size));
    if (m.element_ops == nullptr) {
      in.Read(seq->_buffer, n * m.element_size);
      if (m.subtype == DDS_OP_VAL_BLN) MaskBooleans(seq->_buffer, n);
    } else {
      for (uint32_t i = 0; i < n; ++i) Fill(m.element_ops, seq->_buffer + i * m.element_size, in, report);
    }
  });
}

void Describe(const uint32_t* ops, const void* sample, std::vector<uint8_t>* out) {
  const char* base = static_cast<const char*>(sample);
  auto put = [out](const void* bytes, size_t n) {
    const auto* b = static_cast<const uint8_t*>(bytes);
    out->insert(out->end(), b, b + n);
  };
  ForEachMember(ops, [&](const Member& m) {
    if (IsScalar(m.type)) return put(base + m.offset, ScalarSize(m.type));
    if (m.type == DDS_OP_VAL_BST) return put(base + m.offset, m.bound);
    if (m.type == DDS_OP_VAL_EXT) return Describe(m.element_ops, base + m.offset, out);
    const dds_sequence_t* seq = SequenceAt(sample, m.offset);
    put(&seq->_length, sizeof seq->_length);
    out->push_back(0);  // shape: consistent
    if (m.element_ops == nullptr) return put(seq->_buffer, seq->_length * m.element_size);
    for (uint32_t i = 0; i < seq->_length; ++i) Describe(m.element_ops, seq->_buffer + i * m.element_size, out);
  });
}

void Free(const uint32_t* ops, void* sample) {
  ForEachMember(ops, [&](const Member& m) {
    if (m.type == DDS_OP_VAL_EXT) return Free(m.element_ops, static_cast<char*>(sample) + m.offset);
    if (m.type != DDS_OP_VAL_BSQ) return;
    dds_sequence_t* seq = SequenceAt(sample, m.offset);
    // Only a consistent sequence has filled elements, _maximum of them.
    if (m.element_ops != nullptr && seq->_buffer != nullptr) {
      for (uint32_t i = 0; i < seq->_maximum; ++i) Free(m.element_ops, seq->_buffer + i * m.element_size);
    }
    std::free(seq->_buffer);
    seq->_buffer = nullptr;
  });
}

// ---- The codec's check, per type.

std::vector<uint8_t> Serialize(const dds_topic_descriptor_t& descriptor, const void* sample) {
  return SerializeSample(descriptor.m_ops, sample);
}

template <typename Wire>
bool DecodeAndCheck(const void* sample, bool must_refuse, const dds_topic_descriptor_t& descriptor) {
  const Wire& wire = *static_cast<const Wire*>(sample);
  // The seal is the sealed codec's (platform/dds/sealed_codec.cc, SealOf):
  // it refuses a tag whose length breaks its bound or has no buffer, and the
  // codec's round trip below carries no seal.
  Wire unsealed = wire;
  if constexpr (requires { wire.seal; }) {
    const auto& tag = wire.seal.tag;
    if (tag._length > kEd25519SignatureSize || (tag._length > 0 && tag._buffer == nullptr)) return false;
    unsealed.seal = {};
  }
  auto decoded = dds::Decode(wire);
  if (!decoded.ok()) {
    CheckRefusal(decoded.error());
    return false;
  }
  FUZZ_CHECK(!must_refuse, std::string(descriptor.m_typename) + ": a garbled sample decoded");
  auto encoded = dds::Encode(*decoded);
  FUZZ_CHECK(encoded.ok(), "a decoded message does not encode: " + encoded.error());
  auto again = dds::Decode(encoded->sample());
  FUZZ_CHECK(again.ok(), "an encoded message does not decode: " + again.error());
  FUZZ_CHECK(Serialize(descriptor, &unsealed) == Serialize(descriptor, &encoded->sample()),
             std::string(descriptor.m_typename) + ": decoding then encoding changed the sample");
  return true;
}

#define SWARMPROOF_WIRE_TYPE(T)                                                                   \
  WireType {                                                                                      \
    #T, &swarmproof_wire_##T##_desc, [](const void* sample, bool must_refuse) {                  \
      return DecodeAndCheck<swarmproof_wire_##T>(sample, must_refuse, swarmproof_wire_##T##_desc); \
    }                                                                                             \
  }

const WireType kWireTypes[] = {
    SWARMPROOF_WIRE_TYPE(Beacon),        SWARMPROOF_WIRE_TYPE(ProofQuery),  SWARMPROOF_WIRE_TYPE(ProofReply),
    SWARMPROOF_WIRE_TYPE(MissionAnnouncement), SWARMPROOF_WIRE_TYPE(Pose), SWARMPROOF_WIRE_TYPE(SensorEventContent),
    SWARMPROOF_WIRE_TYPE(PerceptionContent), SWARMPROOF_WIRE_TYPE(MotionCommandContent), SWARMPROOF_WIRE_TYPE(WorldStatus),
    SWARMPROOF_WIRE_TYPE(RobotStatus),
};

}  // namespace

std::span<const WireType> WireTypes() { return kWireTypes; }

void ByteSource::Read(void* out, size_t n) {
  const size_t available = std::min(n, bytes_.size() - pos_);
  std::memcpy(out, bytes_.data() + pos_, available);
  std::memset(static_cast<char*>(out) + available, 0, n - available);
  pos_ += available;
}

uint8_t ByteSource::Byte() {
  uint8_t b;
  Read(&b, 1);
  return b;
}

uint32_t ByteSource::U32() {
  uint32_t v;
  Read(&v, sizeof v);
  return v;
}

FillReport FillSample(const uint32_t* ops, void* sample, ByteSource& in) {
  FillReport report;
  Fill(ops, sample, in, &report);
  return report;
}

void FreeFilledSample(const uint32_t* ops, void* sample) { Free(ops, sample); }

void DescribeSample(const uint32_t* ops, const void* sample, std::vector<uint8_t>* out) { Describe(ops, sample, out); }

std::vector<uint8_t> SerializeSample(const uint32_t* ops, const void* sample) {
  dds_ostream_t os;
  dds_ostream_init(&os, 0, kXcdr1);
  dds_stream_write(&os, static_cast<const char*>(sample), ops);
  std::vector<uint8_t> bytes(os.m_buffer, os.m_buffer + os.m_index);
  dds_ostream_fini(&os);
  return bytes;
}

}  // namespace swarmproof::fuzz
