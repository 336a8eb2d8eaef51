// ByteWriter / ByteReader: the little-endian fields of the binary formats
// (tree, state and records files, performance records, world snapshots, the
// sim-bridge's checkpoint). Their magic, version and SHA-256 trailer are
// crypto/framed_file.h's: util/ depends on nothing else in lib/.
//
// Doubles travel as their IEEE 754 bit patterns, so a value read back is the
// value written, bit for bit (NaNs and signed zeros included): a text format
// would need a shortest-round-trip printer to promise that.
//
// ByteReader never reads past its span. Once a read runs out of bytes the
// reader is failed for good and every later read returns zero, so a decoder
// can read a whole record and check ok() once; what it read from a failed
// reader is garbage and must not be used.
//
// Thread-safety: none; value types.
#ifndef SWARMPROOF_UTIL_BYTE_CODEC_H_
#define SWARMPROOF_UTIL_BYTE_CODEC_H_

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace swarmproof {

class ByteWriter {
 public:
  void U8(uint8_t v) { out_.push_back(v); }
  void U32(uint32_t v) {
    for (int i = 0; i < 4; ++i) out_.push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
  void U64(uint64_t v) {
    for (int i = 0; i < 8; ++i) out_.push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
  void I32(int32_t v) { U32(static_cast<uint32_t>(v)); }
  void F64(double v) { U64(std::bit_cast<uint64_t>(v)); }
  void Bytes(std::span<const uint8_t> b) { out_.insert(out_.end(), b.begin(), b.end()); }
  void Raw(std::string_view s) { out_.insert(out_.end(), s.begin(), s.end()); }
  // A length (u32) and the bytes. REQUIRES: s.size() < 2^32
  void String(std::string_view s) {
    U32(static_cast<uint32_t>(s.size()));
    Raw(s);
  }
  // A length (u64) and the bytes.
  void Blob(std::span<const uint8_t> b) {
    U64(b.size());
    Bytes(b);
  }

  // Room for n bytes in all, so that writing them allocates once.
  void Reserve(size_t n) { out_.reserve(n); }
  size_t size() const { return out_.size(); }
  // The bytes written so far.
  std::vector<uint8_t> Finish() && { return std::move(out_); }

 private:
  std::vector<uint8_t> out_;
};

class ByteReader {
 public:
  explicit ByteReader(std::span<const uint8_t> b) : b_(b) {}

  bool ok() const { return ok_; }
  size_t remaining() const { return b_.size() - pos_; }
  // Whether at least n more bytes are there (without failing the reader):
  // checked before allocating for a count read from the input.
  bool Has(size_t n) const { return ok_ && remaining() >= n; }

  uint8_t U8() { return Take(1) ? b_[pos_ - 1] : 0; }
  uint32_t U32() {
    if (!Take(4)) return 0;
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= uint32_t{b_[pos_ - 4 + i]} << (8 * i);
    return v;
  }
  uint64_t U64() {
    if (!Take(8)) return 0;
    uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= uint64_t{b_[pos_ - 8 + i]} << (8 * i);
    return v;
  }
  int32_t I32() { return static_cast<int32_t>(U32()); }
  double F64() { return std::bit_cast<double>(U64()); }
  // n raw bytes; empty on failure.
  std::span<const uint8_t> Bytes(size_t n) { return Take(n) ? b_.subspan(pos_ - n, n) : std::span<const uint8_t>(); }
  std::string String() {
    const uint32_t n = U32();
    const auto b = Bytes(n);
    return std::string(b.begin(), b.end());
  }
  std::span<const uint8_t> Blob() {
    const uint64_t n = U64();
    if (n > remaining()) {
      ok_ = false;
      return {};
    }
    return Bytes(static_cast<size_t>(n));
  }

 private:
  bool Take(size_t n) {
    if (!ok_ || remaining() < n) {
      ok_ = false;
      return false;
    }
    pos_ += n;
    return true;
  }

  std::span<const uint8_t> b_;
  size_t pos_ = 0;
  bool ok_ = true;
};

}  // namespace swarmproof

#endif  // SWARMPROOF_UTIL_BYTE_CODEC_H_
