#include "crypto/x25519.h"

#include <openssl/evp.h>

#include <memory>

#include "crypto/openssl_handles.h"

namespace swarmproof {
using openssl::Pkey;
using openssl::PkeyCtx;

Result<X25519PublicKey> X25519PublicKeyOf(const X25519PrivateKey& key) {
  Pkey pkey(EVP_PKEY_new_raw_private_key(EVP_PKEY_X25519, nullptr, key.data(), key.size()));
  X25519PublicKey pub{};
  size_t len = pub.size();
  if (!pkey || EVP_PKEY_get_raw_public_key(pkey.get(), pub.data(), &len) != 1 || len != pub.size()) {
    return Error{"cannot derive the X25519 public key"};
  }
  return pub;
}

Result<SharedSecret> X25519Agree(const X25519PrivateKey& mine, const X25519PublicKey& theirs) {
  Pkey own(EVP_PKEY_new_raw_private_key(EVP_PKEY_X25519, nullptr, mine.data(), mine.size()));
  Pkey peer(EVP_PKEY_new_raw_public_key(EVP_PKEY_X25519, nullptr, theirs.data(), theirs.size()));
  if (!own || !peer) return Error::Mismatch("cannot load an X25519 key");
  PkeyCtx ctx(EVP_PKEY_CTX_new(own.get(), nullptr));
  SharedSecret secret{};
  size_t len = secret.size();
  // OpenSSL refuses a small-order peer key here (the all-zero result).
  if (!ctx || EVP_PKEY_derive_init(ctx.get()) != 1 || EVP_PKEY_derive_set_peer(ctx.get(), peer.get()) != 1 ||
      EVP_PKEY_derive(ctx.get(), secret.data(), &len) != 1 || len != secret.size()) {
    return Error::Mismatch("X25519 key agreement failed (a peer key of small order?)");
  }
  uint8_t any = 0;
  for (uint8_t b : secret) any |= b;
  if (any == 0) return Error::Mismatch("X25519 key agreement gave the all-zero secret: the peer key is of small order");
  return secret;
}

}  // namespace swarmproof
