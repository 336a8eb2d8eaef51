#include "crypto/ed25519.h"

#include <openssl/evp.h>

#include <memory>

#include "crypto/openssl_handles.h"

namespace swarmproof {
using openssl::MdCtx;
using openssl::Pkey;

Result<std::vector<uint8_t>> Ed25519Sign(const Ed25519PrivateKey& key, std::span<const uint8_t> message) {
  Pkey pkey(EVP_PKEY_new_raw_private_key(EVP_PKEY_ED25519, nullptr, key.data(), key.size()));
  MdCtx ctx(EVP_MD_CTX_new());
  if (!pkey || !ctx) return Error{"cannot load the Ed25519 private key"};
  std::vector<uint8_t> sig(kEd25519SignatureSize);
  size_t len = sig.size();
  if (EVP_DigestSignInit(ctx.get(), nullptr, nullptr, nullptr, pkey.get()) != 1 ||
      EVP_DigestSign(ctx.get(), sig.data(), &len, message.data(), message.size()) != 1 || len != sig.size()) {
    return Error{"Ed25519 signing failed"};
  }
  return sig;
}

Result<Ed25519PublicKey> Ed25519PublicKeyOf(const Ed25519PrivateKey& key) {
  Pkey pkey(EVP_PKEY_new_raw_private_key(EVP_PKEY_ED25519, nullptr, key.data(), key.size()));
  Ed25519PublicKey pub{};
  size_t len = pub.size();
  if (!pkey || EVP_PKEY_get_raw_public_key(pkey.get(), pub.data(), &len) != 1 || len != pub.size()) {
    return Error{"cannot derive the Ed25519 public key"};
  }
  return pub;
}

bool Ed25519Verify(const Ed25519PublicKey& key, std::span<const uint8_t> message, std::span<const uint8_t> signature) {
  if (signature.size() != kEd25519SignatureSize) return false;
  Pkey pkey(EVP_PKEY_new_raw_public_key(EVP_PKEY_ED25519, nullptr, key.data(), key.size()));
  MdCtx ctx(EVP_MD_CTX_new());
  if (!pkey || !ctx) return false;
  return EVP_DigestVerifyInit(ctx.get(), nullptr, nullptr, nullptr, pkey.get()) == 1 &&
         EVP_DigestVerify(ctx.get(), signature.data(), signature.size(), message.data(), message.size()) == 1;
}

}  // namespace swarmproof
