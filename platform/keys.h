// Key files: the operator's Ed25519 key, and a participant's Ed25519 and
// X25519 keys (platform/credentials.h), in PEM (PKCS#8 private, SubjectPublicKeyInfo
// public) so that `openssl pkey` can read them too.
#ifndef SWARMPROOF_PLATFORM_KEYS_H_
#define SWARMPROOF_PLATFORM_KEYS_H_

#include <string>

#include "crypto/ed25519.h"
#include "crypto/x25519.h"
#include "util/result.h"

namespace swarmproof {

// A new key from OpenSSL's random generator.
Result<Ed25519PrivateKey> GenerateEd25519Key();

Status WritePrivateKeyPem(const std::string& path, const Ed25519PrivateKey& key);  // mode 0600
Status WritePublicKeyPem(const std::string& path, const Ed25519PublicKey& key);
Result<Ed25519PrivateKey> ReadPrivateKeyPem(const std::string& path);
Result<Ed25519PublicKey> ReadPublicKeyPem(const std::string& path);

Result<X25519PrivateKey> GenerateX25519Key();
Status WriteX25519PrivateKeyPem(const std::string& path, const X25519PrivateKey& key);  // mode 0600
Result<X25519PrivateKey> ReadX25519PrivateKeyPem(const std::string& path);

}  // namespace swarmproof

#endif  // SWARMPROOF_PLATFORM_KEYS_H_
