#include "crypto/ed25519.h"

#include <openssl/evp.h>

#include <memory>

#include "crypto/openssl_handles.h"

namespace swarmproof {
using openssl::MdCtx;
using openssl::Pkey;

// One-shot forms of Ed25519Signer / Ed25519Verifier (below).
Result<std::vector<uint8_t>> Ed25519Sign(const Ed25519PrivateKey& key, std::span<const uint8_t> message) {
  auto signer = Ed25519Signer::Create(key);
  if (!signer.ok()) return signer.failure();
  return signer->Sign(message);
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
  auto verifier = Ed25519Verifier::Create(key);
  return verifier.ok() && verifier->Verify(message, signature);
}

void Ed25519Signer::Free::operator()(void* k) const { EVP_PKEY_free(static_cast<EVP_PKEY*>(k)); }
void Ed25519Verifier::Free::operator()(void* k) const { EVP_PKEY_free(static_cast<EVP_PKEY*>(k)); }

Result<Ed25519Signer> Ed25519Signer::Create(const Ed25519PrivateKey& key) {
  EVP_PKEY* pkey = EVP_PKEY_new_raw_private_key(EVP_PKEY_ED25519, nullptr, key.data(), key.size());
  if (pkey == nullptr) return Error{"cannot load the Ed25519 private key"};
  return Ed25519Signer(pkey);
}

Result<std::vector<uint8_t>> Ed25519Signer::Sign(std::span<const uint8_t> message) const {
  MdCtx ctx(EVP_MD_CTX_new());
  if (!ctx) return Error{"cannot make a signing context"};
  std::vector<uint8_t> sig(kEd25519SignatureSize);
  size_t len = sig.size();
  if (EVP_DigestSignInit(ctx.get(), nullptr, nullptr, nullptr, static_cast<EVP_PKEY*>(pkey_.get())) != 1 ||
      EVP_DigestSign(ctx.get(), sig.data(), &len, message.data(), message.size()) != 1 || len != sig.size()) {
    return Error{"Ed25519 signing failed"};
  }
  return sig;
}

Result<Ed25519Verifier> Ed25519Verifier::Create(const Ed25519PublicKey& key) {
  EVP_PKEY* pkey = EVP_PKEY_new_raw_public_key(EVP_PKEY_ED25519, nullptr, key.data(), key.size());
  if (pkey == nullptr) return Error::Mismatch("not an Ed25519 public key");
  return Ed25519Verifier(pkey);
}

bool Ed25519Verifier::Verify(std::span<const uint8_t> message, std::span<const uint8_t> signature) const {
  if (signature.size() != kEd25519SignatureSize) return false;
  MdCtx ctx(EVP_MD_CTX_new());
  if (!ctx) return false;
  return EVP_DigestVerifyInit(ctx.get(), nullptr, nullptr, nullptr, static_cast<EVP_PKEY*>(pkey_.get())) == 1 &&
         EVP_DigestVerify(ctx.get(), signature.data(), signature.size(), message.data(), message.size()) == 1;
}

}  // namespace swarmproof
