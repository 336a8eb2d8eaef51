#include "crypto/hasher.h"

// The SHA-256 fast path drives the compression function through the low-level
// API, which OpenSSL 3 marks deprecated but still ships and dispatches to
// SHA-NI. It is the only way to skip the EVP layer's per-call cost.
#define OPENSSL_SUPPRESS_DEPRECATED 1
#include <openssl/evp.h>
#include <openssl/sha.h>

#include <bit>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <utility>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace swarmproof {
namespace {

const EVP_MD* FetchedMd(HashAlgorithm algorithm) {
  // Fetched once per process; OpenSSL keeps these for the process lifetime.
  static const EVP_MD* sha256 = EVP_MD_fetch(nullptr, "SHA2-256", nullptr);
  static const EVP_MD* sha3 = EVP_MD_fetch(nullptr, "SHA3-256", nullptr);
  static const EVP_MD* sha512 = EVP_MD_fetch(nullptr, "SHA2-512", nullptr);
  const EVP_MD* md = nullptr;
  switch (algorithm) {
    case HashAlgorithm::kSha256: md = sha256; break;
    case HashAlgorithm::kSha3_256: md = sha3; break;
    case HashAlgorithm::kSha512: md = sha512; break;
  }
  if (md == nullptr) throw std::runtime_error("OpenSSL cannot provide the requested hash algorithm");
  return md;
}

const SHA256_CTX& Sha256InitialState() {
  static const SHA256_CTX state = [] {
    SHA256_CTX c;
    SHA256_Init(&c);
    return c;
  }();
  return state;
}

// Writes SHA-256's padding for a message of `len` bytes into block[len,
// total), total being the message's padded size (64 or 128 bytes).
// REQUIRES: len <= 119
void PadSha256(uint8_t* block, size_t len) {
  const size_t total = len <= 55 ? 64 : 128;
  block[len] = 0x80;
  std::memset(block + len + 1, 0, total - len - 1 - 8);
  const uint64_t bits = static_cast<uint64_t>(len) * 8;
  for (int i = 0; i < 8; ++i) block[total - 1 - i] = static_cast<uint8_t>(bits >> (8 * i));
}

// Writes the state words of a finished SHA-256 as the big-endian digest.
void StoreSha256State(const SHA256_CTX& c, uint8_t* out) {
  for (int i = 0; i < 8; ++i) {
    uint32_t w = c.h[i];
    if constexpr (std::endian::native == std::endian::little) w = __builtin_bswap32(w);
    std::memcpy(out + 4 * i, &w, 4);
  }
}

// SHA-256 of a fully padded two-block message. With num == 0 and a whole
// number of blocks, SHA256_Update hands both blocks to the (SHA-NI) block
// function in one call and buffers nothing, so the state words are the digest
// without SHA256_Final.
void Sha256TwoBlocks(const uint8_t* block, uint8_t* out) {
  SHA256_CTX c = Sha256InitialState();
  SHA256_Update(&c, block, 128);
  StoreSha256State(c, out);
}

// Writes prefix || left[0, 32) || right[0, 32) to block[0, 65), the data of
// a prefixed 65-byte message, leaving its padding as it was.
//
// Why not three memcpy calls: the block function reads the message with
// 16-byte loads at offsets 0, 16, 32, ... Stored at offsets 0, 1 and 33, the
// data straddles those loads, and a load that needs bytes of two stores still
// in flight cannot be forwarded from them: it waits until they reach the
// cache, which measured here as ~95 instead of ~66 ns per node hash. So the
// five 16-byte chunks are assembled in registers and stored whole, each store
// exactly one later load. The fifth chunk rewrites block[65, 80) with the
// padding's own bytes (0x80, then zeros).
// REQUIRES: block 16-byte aligned; block[65, 80) holds 0x80 then zeros.
void StorePrefixed64(uint8_t* block, uint8_t prefix, const uint8_t* left, const uint8_t* right) {
#if defined(__SSE2__)
  const __m128i l0 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(left));
  const __m128i l1 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(left + 16));
  const __m128i r0 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(right));
  const __m128i r1 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(right + 16));
  __m128i* chunk = reinterpret_cast<__m128i*>(block);
  // Each chunk is the last byte of one 16-byte input piece followed by the
  // first 15 of the next (x86 is little-endian: byte shifts move data up).
  _mm_store_si128(chunk + 0, _mm_or_si128(_mm_cvtsi32_si128(prefix), _mm_slli_si128(l0, 1)));
  _mm_store_si128(chunk + 1, _mm_or_si128(_mm_srli_si128(l0, 15), _mm_slli_si128(l1, 1)));
  _mm_store_si128(chunk + 2, _mm_or_si128(_mm_srli_si128(l1, 15), _mm_slli_si128(r0, 1)));
  _mm_store_si128(chunk + 3, _mm_or_si128(_mm_srli_si128(r0, 15), _mm_slli_si128(r1, 1)));
  _mm_store_si128(chunk + 4, _mm_or_si128(_mm_srli_si128(r1, 15), _mm_cvtsi32_si128(0x80 << 8)));
#else
  block[0] = prefix;
  std::memcpy(block + 1, left, 32);
  std::memcpy(block + 33, right, 32);
#endif
}

// SHA-256 of a message of at most 119 bytes (two blocks after padding),
// assembled from parts. Returns false if the message is too long.
bool Sha256Small(std::initializer_list<std::span<const uint8_t>> parts, uint8_t* out) {
  alignas(16) uint8_t block[128];
  size_t len = 0;
  for (const auto& p : parts) {
    if (len + p.size() > 119) return false;
    if (!p.empty()) std::memcpy(block + len, p.data(), p.size());
    len += p.size();
  }
  PadSha256(block, len);
  SHA256_CTX c = Sha256InitialState();
  SHA256_Update(&c, block, len <= 55 ? 64 : 128);
  StoreSha256State(c, out);
  return true;
}

}  // namespace

std::string_view HashAlgorithmName(HashAlgorithm algorithm) {
  switch (algorithm) {
    case HashAlgorithm::kSha256: return "sha256";
    case HashAlgorithm::kSha3_256: return "sha3-256";
    case HashAlgorithm::kSha512: return "sha512";
  }
  return "unknown";
}

std::optional<HashAlgorithm> ParseHashAlgorithm(std::string_view name) {
  if (name == "sha256" || name == "sha2-256") return HashAlgorithm::kSha256;
  if (name == "sha3-256") return HashAlgorithm::kSha3_256;
  if (name == "sha512" || name == "sha2-512") return HashAlgorithm::kSha512;
  return std::nullopt;
}

std::optional<HashAlgorithm> HashAlgorithmFromByte(uint8_t value) {
  switch (value) {
    case 1: return HashAlgorithm::kSha256;
    case 2: return HashAlgorithm::kSha3_256;
    case 3: return HashAlgorithm::kSha512;
    default: return std::nullopt;
  }
}

size_t DigestSize(HashAlgorithm algorithm) {
  return algorithm == HashAlgorithm::kSha512 ? 64 : 32;
}

Hasher::Hasher(HashAlgorithm algorithm)
    : algorithm_(algorithm), digest_size_(DigestSize(algorithm)), ctx_(EVP_MD_CTX_new()) {
  if (ctx_ == nullptr) throw std::bad_alloc();
  FetchedMd(algorithm);  // fail early if the provider lacks it
  PadSha256(message64_, 64);
  PadSha256(message65_, 65);
}

Hasher::~Hasher() { EVP_MD_CTX_free(ctx_); }

Hasher::Hasher(Hasher&& other) noexcept
    : algorithm_(other.algorithm_), digest_size_(other.digest_size_), ctx_(std::exchange(other.ctx_, nullptr)) {
  PadSha256(message64_, 64);
  PadSha256(message65_, 65);
}

Hasher& Hasher::operator=(Hasher&& other) noexcept {
  if (this != &other) {
    EVP_MD_CTX_free(ctx_);
    algorithm_ = other.algorithm_;
    digest_size_ = other.digest_size_;
    ctx_ = std::exchange(other.ctx_, nullptr);
  }
  return *this;
}

void Hasher::HashGeneric(std::initializer_list<std::span<const uint8_t>> parts, uint8_t* out) {
  if (ctx_ == nullptr) ctx_ = EVP_MD_CTX_new();  // a moved-from Hasher stays usable
  unsigned int len = 0;
  bool ok = EVP_DigestInit_ex2(ctx_, FetchedMd(algorithm_), nullptr) == 1;
  for (const auto& p : parts) ok = ok && EVP_DigestUpdate(ctx_, p.data(), p.size()) == 1;
  ok = ok && EVP_DigestFinal_ex(ctx_, out, &len) == 1;
  // A digest failure here means OpenSSL itself is broken: nothing sane remains.
  if (!ok || len != digest_size_) std::abort();
}

void Hasher::Hash(std::initializer_list<std::span<const uint8_t>> parts, uint8_t* out) {
  if (algorithm_ == HashAlgorithm::kSha256) {
    size_t len = 0;
    for (const auto& p : parts) len += p.size();
    // RFC 9162 leaves arrive as {0x00, 64 bytes}: copy with fixed sizes.
    if (parts.size() == 2 && parts.begin()[0].size() == 1 && parts.begin()[1].size() == 64) {
      const uint8_t* data = parts.begin()[1].data();
      StorePrefixed64(message65_, parts.begin()[0][0], data, data + 32);
      Sha256TwoBlocks(message65_, out);
      return;
    }
    if (len == 64 || len == 65) {
      uint8_t* block = len == 64 ? message64_ : message65_;
      uint8_t* at = block;
      for (const auto& p : parts) {
        if (!p.empty()) std::memcpy(at, p.data(), p.size());
        at += p.size();
      }
      Sha256TwoBlocks(block, out);
      return;
    }
    if (Sha256Small(parts, out)) return;
  }
  HashGeneric(parts, out);
}

Digest Hasher::Hash(std::span<const uint8_t> data) {
  Digest d;
  Hash({data}, d.mutable_data());
  return Digest(std::span<const uint8_t>(d.data(), digest_size_));
}

Digest Hasher::Hash(std::string_view text) {
  return Hash(std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(text.data()), text.size()));
}

void Hasher::HashPair(int prefix, const uint8_t* left, const uint8_t* right, uint8_t* out) {
  if (algorithm_ == HashAlgorithm::kSha256) {
    // Only the data bytes change; the padding after them is already in place.
    // Both messages' data loads are 16-byte aligned chunks (see
    // StorePrefixed64); the unprefixed one's 32-byte copies store exactly such
    // chunks already.
    if (prefix >= 0) {
      StorePrefixed64(message65_, static_cast<uint8_t>(prefix), left, right);
      Sha256TwoBlocks(message65_, out);
    } else {
      std::memcpy(message64_, left, 32);
      std::memcpy(message64_ + 32, right, 32);
      Sha256TwoBlocks(message64_, out);
    }
    return;
  }
  const uint8_t p = static_cast<uint8_t>(prefix);
  const std::span<const uint8_t> l(left, digest_size_), r(right, digest_size_);
  if (prefix >= 0) {
    Hash({std::span<const uint8_t>(&p, 1), l, r}, out);
  } else {
    Hash({l, r}, out);
  }
}

}  // namespace swarmproof
