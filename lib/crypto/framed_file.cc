#include "crypto/framed_file.h"

#include <cassert>
#include <cstring>
#include <string>

#include "crypto/hasher.h"

namespace swarmproof {
namespace {

[[maybe_unused]] bool Valid(const FrameFormat& f) {
  if (f.magic.empty() || f.oldest_version > f.version) return false;
  switch (f.version_field) {
    case FrameVersion::kNone: return f.version == 0;
    case FrameVersion::kU8: return f.version <= 0xff;
    case FrameVersion::kU32: return true;
  }
  return false;
}

uint32_t ReadVersion(const FrameFormat& f, std::span<const uint8_t> bytes) {
  const size_t at = f.magic.size();
  switch (f.version_field) {
    case FrameVersion::kNone: return 0;
    case FrameVersion::kU8: return bytes[at];
    case FrameVersion::kU32: {
      uint32_t v = 0;
      for (int i = 0; i < 4; ++i) v |= uint32_t{bytes[at + i]} << (8 * i);
      return v;
    }
  }
  return 0;
}

// REQUIRES: bytes.size() >= f.header_size()
Result<Unframed> CheckHeader(const FrameFormat& f, std::span<const uint8_t> bytes) {
  const uint32_t version = ReadVersion(f, bytes);
  if (version < f.oldest_version || version > f.version) {
    std::string reads = std::to_string(f.version);
    if (f.oldest_version + 1 == f.version) {
      reads = std::to_string(f.oldest_version) + " and " + reads;
    } else if (f.oldest_version < f.version) {
      reads = std::to_string(f.oldest_version) + " to " + reads;
    }
    return Error::Corruption(std::string(f.name) + " format version " + std::to_string(version) +
                             " is not supported (this build reads " + reads + ")");
  }
  return Unframed{version, bytes.subspan(f.header_size())};
}

Error NotThisKind(const FrameFormat& f) {
  return Error::Corruption("not a " + std::string(f.kind) + " (bad magic or too short)");
}

bool HasMagic(const FrameFormat& f, std::span<const uint8_t> bytes) {
  return bytes.size() >= f.magic.size() && std::memcmp(bytes.data(), f.magic.data(), f.magic.size()) == 0;
}

}  // namespace

ByteWriter BeginFrame(const FrameFormat& format, size_t payload_size) {
  assert(Valid(format));
  ByteWriter w;
  w.Reserve(format.header_size() + payload_size + format.trailer_size());
  w.Raw(format.magic);
  if (format.version_field == FrameVersion::kU8) w.U8(static_cast<uint8_t>(format.version));
  if (format.version_field == FrameVersion::kU32) w.U32(format.version);
  return w;
}

std::vector<uint8_t> EndFrame(const FrameFormat& format, ByteWriter w) {
  std::vector<uint8_t> bytes = std::move(w).Finish();
  assert(HasMagic(format, bytes));
  if (!format.checksum) return bytes;
  const size_t n = bytes.size();
  bytes.resize(n + kFrameChecksumSize);
  Hasher sha(HashAlgorithm::kSha256);
  sha.Hash({std::span<const uint8_t>(bytes.data(), n)}, bytes.data() + n);
  return bytes;
}

Result<Unframed> Unframe(const FrameFormat& format, std::span<const uint8_t> bytes, size_t min_payload) {
  assert(Valid(format));
  if (bytes.size() < format.header_size() + min_payload + format.trailer_size() || !HasMagic(format, bytes)) {
    return NotThisKind(format);
  }
  if (format.checksum) {
    if (Status s = CheckFrameChecksum(format, bytes); !s.ok()) return s.failure();
  }
  auto frame = CheckHeader(format, bytes);
  if (frame.ok()) frame->payload = frame->payload.first(frame->payload.size() - format.trailer_size());
  return frame;
}

Result<Unframed> UnframeHeader(const FrameFormat& format, std::span<const uint8_t> bytes, size_t header_size) {
  assert(Valid(format) && header_size >= format.header_size());
  if (bytes.size() < header_size || !HasMagic(format, bytes)) return NotThisKind(format);
  return CheckHeader(format, bytes);
}

Status CheckFrameChecksum(const FrameFormat& format, std::span<const uint8_t> bytes) {
  assert(format.checksum);
  uint8_t sum[kFrameChecksumSize];
  if (bytes.size() >= kFrameChecksumSize) {
    const size_t n = bytes.size() - kFrameChecksumSize;
    Hasher sha(HashAlgorithm::kSha256);
    sha.Hash({bytes.first(n)}, sum);
    if (std::memcmp(sum, bytes.data() + n, kFrameChecksumSize) == 0) return OkStatus();
  }
  return Error::Corruption(std::string(format.name) + " checksum does not match: truncated or corrupt");
}

}  // namespace swarmproof
