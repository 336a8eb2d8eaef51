// Hasher: the hash functions a mission can be encoded with, behind one
// interface that is cheap enough to call once per Merkle node.
//
// OpenSSL 3's one-shot calls fetch the algorithm on every call, which costs
// more than hashing a 65-byte node (measured: about 360 ns against 130 ns with
// a reused context, for one 64-byte message with SHA-NI). A Hasher
// fetches once and reuses one context; for SHA-256 messages that fit in two
// compression blocks it pads the message itself and drives the compression
// function directly. The two lengths every tree hashes by the million, 65
// bytes (prefix || 64 bytes: RFC 9162 nodes and leaves) and 64 bytes (paper
// nodes), go through prebuilt padded blocks in which only the data bytes are
// rewritten, compressed with one two-block call.
//
// Thread-safety: a Hasher is not thread-safe. Use one per thread.
#ifndef SWARMPROOF_CRYPTO_HASHER_H_
#define SWARMPROOF_CRYPTO_HASHER_H_

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <span>
#include <string_view>

#include "crypto/digest.h"

typedef struct evp_md_ctx_st EVP_MD_CTX;

namespace swarmproof {

// The numeric values are stored in tree files and on the wire: never reuse one.
enum class HashAlgorithm : uint8_t {
  kSha256 = 1,
  kSha3_256 = 2,
  kSha512 = 3,
};

// "sha256", "sha3-256", "sha512".
std::string_view HashAlgorithmName(HashAlgorithm algorithm);
std::optional<HashAlgorithm> ParseHashAlgorithm(std::string_view name);
// nullopt for a byte that names no algorithm (e.g. from a corrupt file).
std::optional<HashAlgorithm> HashAlgorithmFromByte(uint8_t value);
size_t DigestSize(HashAlgorithm algorithm);

class Hasher {
 public:
  explicit Hasher(HashAlgorithm algorithm);
  ~Hasher();
  Hasher(const Hasher&) = delete;
  Hasher& operator=(const Hasher&) = delete;
  Hasher(Hasher&& other) noexcept;
  Hasher& operator=(Hasher&& other) noexcept;

  HashAlgorithm algorithm() const { return algorithm_; }
  size_t digest_size() const { return digest_size_; }

  // Hashes the concatenation of parts into out[0, digest_size()).
  void Hash(std::initializer_list<std::span<const uint8_t>> parts, uint8_t* out);
  Digest Hash(std::span<const uint8_t> data);
  Digest Hash(std::string_view text);

  // H(prefix || left || right) over two digests of digest_size() bytes each;
  // no prefix byte when prefix < 0. This is the Merkle inner-node hash.
  void HashPair(int prefix, const uint8_t* left, const uint8_t* right, uint8_t* out);

 private:
  void HashGeneric(std::initializer_list<std::span<const uint8_t>> parts, uint8_t* out);

  // The two padded SHA-256 messages of the fixed-size path, each two blocks.
  // Invariant: every byte past the data (the 0x80 marker, the zeros, the bit
  // length) is the padding of a message of that length; calls only overwrite
  // data bytes, [0, 64) and [0, 65) respectively.
  static constexpr size_t kPairBlockBytes = 128;
  alignas(64) uint8_t message64_[kPairBlockBytes];
  alignas(64) uint8_t message65_[kPairBlockBytes];

  HashAlgorithm algorithm_;
  size_t digest_size_;
  EVP_MD_CTX* ctx_ = nullptr;
};

}  // namespace swarmproof

#endif  // SWARMPROOF_CRYPTO_HASHER_H_
