#include "crypto/hasher.h"

// The SHA-256 fast path drives the compression function through the low-level
// API, which OpenSSL 3 marks deprecated but still ships and dispatches to
// SHA-NI. It is the only way to skip the EVP layer's per-call cost.
#define OPENSSL_SUPPRESS_DEPRECATED 1
#include <openssl/evp.h>
#include <openssl/sha.h>

#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <utility>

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
  const size_t blocks = len <= 55 ? 1 : 2;
  const size_t total = blocks * 64;
  block[len] = 0x80;
  std::memset(block + len + 1, 0, total - len - 1 - 8);
  const uint64_t bits = static_cast<uint64_t>(len) * 8;
  for (int i = 0; i < 8; ++i) block[total - 1 - i] = static_cast<uint8_t>(bits >> (8 * i));
  SHA256_CTX c = Sha256InitialState();
  SHA256_Transform(&c, block);
  if (blocks == 2) SHA256_Transform(&c, block + 64);
  for (int i = 0; i < 8; ++i) {
    const uint32_t w = c.h[i];
    out[4 * i] = static_cast<uint8_t>(w >> 24);
    out[4 * i + 1] = static_cast<uint8_t>(w >> 16);
    out[4 * i + 2] = static_cast<uint8_t>(w >> 8);
    out[4 * i + 3] = static_cast<uint8_t>(w);
  }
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
}

Hasher::~Hasher() { EVP_MD_CTX_free(ctx_); }

Hasher::Hasher(Hasher&& other) noexcept
    : algorithm_(other.algorithm_), digest_size_(other.digest_size_), ctx_(std::exchange(other.ctx_, nullptr)) {}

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
  if (algorithm_ == HashAlgorithm::kSha256 && Sha256Small(parts, out)) return;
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
  const uint8_t p = static_cast<uint8_t>(prefix);
  const std::span<const uint8_t> l(left, digest_size_), r(right, digest_size_);
  if (prefix >= 0) {
    Hash({std::span<const uint8_t>(&p, 1), l, r}, out);
  } else {
    Hash({l, r}, out);
  }
}

}  // namespace swarmproof
