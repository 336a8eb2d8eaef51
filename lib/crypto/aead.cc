#include "crypto/aead.h"

#include <openssl/core_names.h>
#include <openssl/evp.h>
#include <openssl/kdf.h>

#include <memory>

namespace swarmproof {
namespace {

struct CipherCtxFree {
  void operator()(EVP_CIPHER_CTX* c) const { EVP_CIPHER_CTX_free(c); }
};
using CipherCtx = std::unique_ptr<EVP_CIPHER_CTX, CipherCtxFree>;

struct KdfCtxFree {
  void operator()(EVP_KDF_CTX* c) const { EVP_KDF_CTX_free(c); }
};
using KdfCtx = std::unique_ptr<EVP_KDF_CTX, KdfCtxFree>;

// Fetched once: fetching is the slow part of an OpenSSL 3 call.
const EVP_CIPHER* ChaCha20Poly1305() {
  static EVP_CIPHER* cipher = EVP_CIPHER_fetch(nullptr, "ChaCha20-Poly1305", nullptr);
  return cipher;
}

EVP_KDF* Hkdf() {
  static EVP_KDF* kdf = EVP_KDF_fetch(nullptr, "HKDF", nullptr);
  return kdf;
}

int Len(size_t n) { return static_cast<int>(n); }

}  // namespace

Result<AeadKey> HkdfSha256(std::span<const uint8_t> salt, std::span<const uint8_t> secret,
                           std::span<const uint8_t> info) {
  if (Hkdf() == nullptr) return Error{"OpenSSL has no HKDF"};
  KdfCtx ctx(EVP_KDF_CTX_new(Hkdf()));
  if (!ctx) return Error{"cannot make an HKDF context"};
  char digest[] = "SHA256";
  OSSL_PARAM params[] = {
      OSSL_PARAM_construct_utf8_string(OSSL_KDF_PARAM_DIGEST, digest, 0),
      OSSL_PARAM_construct_octet_string(OSSL_KDF_PARAM_KEY, const_cast<uint8_t*>(secret.data()), secret.size()),
      OSSL_PARAM_construct_octet_string(OSSL_KDF_PARAM_SALT, const_cast<uint8_t*>(salt.data()), salt.size()),
      OSSL_PARAM_construct_octet_string(OSSL_KDF_PARAM_INFO, const_cast<uint8_t*>(info.data()), info.size()),
      OSSL_PARAM_construct_end()};
  AeadKey key{};
  if (EVP_KDF_derive(ctx.get(), key.data(), key.size(), params) != 1) return Error{"HKDF-SHA256 failed"};
  return key;
}

Result<std::vector<uint8_t>> AeadSeal(const AeadKey& key, const AeadNonce& nonce, std::span<const uint8_t> aad,
                                      std::span<const uint8_t> plaintext) {
  CipherCtx ctx(EVP_CIPHER_CTX_new());
  if (!ctx || ChaCha20Poly1305() == nullptr) return Error{"OpenSSL has no ChaCha20-Poly1305"};
  std::vector<uint8_t> out(plaintext.size() + kAeadTagSize);
  int n = 0;
  if (EVP_EncryptInit_ex2(ctx.get(), ChaCha20Poly1305(), key.data(), nonce.data(), nullptr) != 1 ||
      (!aad.empty() && EVP_EncryptUpdate(ctx.get(), nullptr, &n, aad.data(), Len(aad.size())) != 1) ||
      (!plaintext.empty() && EVP_EncryptUpdate(ctx.get(), out.data(), &n, plaintext.data(), Len(plaintext.size())) != 1) ||
      EVP_EncryptFinal_ex(ctx.get(), out.data() + plaintext.size(), &n) != 1 ||
      EVP_CIPHER_CTX_ctrl(ctx.get(), EVP_CTRL_AEAD_GET_TAG, Len(kAeadTagSize), out.data() + plaintext.size()) != 1) {
    return Error{"ChaCha20-Poly1305 sealing failed"};
  }
  return out;
}

Result<std::vector<uint8_t>> AeadOpen(const AeadKey& key, const AeadNonce& nonce, std::span<const uint8_t> aad,
                                      std::span<const uint8_t> sealed) {
  if (sealed.size() < kAeadTagSize) {
    return Error::InvalidArgument("sealed box of " + std::to_string(sealed.size()) + " bytes is shorter than its tag");
  }
  CipherCtx ctx(EVP_CIPHER_CTX_new());
  if (!ctx || ChaCha20Poly1305() == nullptr) return Error{"OpenSSL has no ChaCha20-Poly1305"};
  const size_t length = sealed.size() - kAeadTagSize;
  std::vector<uint8_t> out(length);
  uint8_t tag[kAeadTagSize];
  std::copy(sealed.begin() + static_cast<std::ptrdiff_t>(length), sealed.end(), tag);
  int n = 0;
  if (EVP_DecryptInit_ex2(ctx.get(), ChaCha20Poly1305(), key.data(), nonce.data(), nullptr) != 1 ||
      (!aad.empty() && EVP_DecryptUpdate(ctx.get(), nullptr, &n, aad.data(), Len(aad.size())) != 1) ||
      (length > 0 && EVP_DecryptUpdate(ctx.get(), out.data(), &n, sealed.data(), Len(length)) != 1) ||
      EVP_CIPHER_CTX_ctrl(ctx.get(), EVP_CTRL_AEAD_SET_TAG, Len(kAeadTagSize), tag) != 1) {
    return Error{"ChaCha20-Poly1305 opening failed"};
  }
  if (EVP_DecryptFinal_ex(ctx.get(), out.data() + length, &n) != 1) {
    return Error::Mismatch("the box's tag does not check: forged, altered, or sealed under another key");
  }
  return out;
}

}  // namespace swarmproof
