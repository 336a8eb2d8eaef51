#include "platform/keys.h"

#include <openssl/evp.h>
#include <openssl/pem.h>
#include <sys/stat.h>

#include <cstdio>
#include <memory>

#include "crypto/openssl_handles.h"
#include "platform/file_io.h"

namespace swarmproof {
namespace {

using openssl::Pkey;
struct BioFree {
  void operator()(BIO* b) const { BIO_free(b); }
};
using Bio = std::unique_ptr<BIO, BioFree>;

Result<std::string> ToPem(EVP_PKEY* key, bool is_private) {
  Bio bio(BIO_new(BIO_s_mem()));
  if (!bio) return Error{"out of memory"};
  const int ok = is_private ? PEM_write_bio_PrivateKey(bio.get(), key, nullptr, nullptr, 0, nullptr, nullptr)
                            : PEM_write_bio_PUBKEY(bio.get(), key);
  if (ok != 1) return Error{"cannot encode the key as PEM"};
  char* data = nullptr;
  const long len = BIO_get_mem_data(bio.get(), &data);
  return std::string(data, static_cast<size_t>(len));
}

Result<Pkey> FromPem(const std::string& path, bool is_private, int type = EVP_PKEY_ED25519) {
  auto text = ReadFileText(path, 64 << 10);
  if (!text.ok()) return Error{path + ": " + text.error()};
  Bio bio(BIO_new_mem_buf(text->data(), static_cast<int>(text->size())));
  Pkey key(is_private ? PEM_read_bio_PrivateKey(bio.get(), nullptr, nullptr, nullptr)
                      : PEM_read_bio_PUBKEY(bio.get(), nullptr, nullptr, nullptr));
  if (!key) return Error{path + ": not a PEM " + std::string(is_private ? "private" : "public") + " key"};
  if (EVP_PKEY_get_id(key.get()) != type) {
    return Error{path + (type == EVP_PKEY_ED25519 ? ": not an Ed25519 key" : ": not an X25519 key")};
  }
  return key;
}

Result<std::array<uint8_t, 32>> GenerateRaw(const char* type) {
  Pkey key(EVP_PKEY_Q_keygen(nullptr, nullptr, type));
  std::array<uint8_t, 32> out{};
  size_t len = out.size();
  if (!key || EVP_PKEY_get_raw_private_key(key.get(), out.data(), &len) != 1 || len != out.size()) {
    return Error{std::string("cannot generate an ") + type + " key"};
  }
  return out;
}

Status WritePrivatePem(const std::string& path, const std::array<uint8_t, 32>& key, int type) {
  Pkey pkey(EVP_PKEY_new_raw_private_key(type, nullptr, key.data(), key.size()));
  if (!pkey) return Error{"cannot load the key"};
  auto pem = ToPem(pkey.get(), true);
  if (!pem.ok()) return pem.failure();
  const mode_t old = ::umask(077);  // the temporary file is created 0600
  Status s = WriteFileAtomic(path, *pem);
  ::umask(old);
  if (s.ok()) ::chmod(path.c_str(), 0600);
  return s;
}

Result<std::array<uint8_t, 32>> ReadPrivatePem(const std::string& path, int type) {
  auto key = FromPem(path, true, type);
  if (!key.ok()) return key.failure();
  std::array<uint8_t, 32> out{};
  size_t len = out.size();
  if (EVP_PKEY_get_raw_private_key(key->get(), out.data(), &len) != 1) return Error{path + ": cannot read the key"};
  return out;
}

}  // namespace

Result<Ed25519PrivateKey> GenerateEd25519Key() { return GenerateRaw("ED25519"); }
Result<X25519PrivateKey> GenerateX25519Key() { return GenerateRaw("X25519"); }

Status WritePrivateKeyPem(const std::string& path, const Ed25519PrivateKey& key) {
  return WritePrivatePem(path, key, EVP_PKEY_ED25519);
}
Status WriteX25519PrivateKeyPem(const std::string& path, const X25519PrivateKey& key) {
  return WritePrivatePem(path, key, EVP_PKEY_X25519);
}
Result<Ed25519PrivateKey> ReadPrivateKeyPem(const std::string& path) { return ReadPrivatePem(path, EVP_PKEY_ED25519); }
Result<X25519PrivateKey> ReadX25519PrivateKeyPem(const std::string& path) {
  return ReadPrivatePem(path, EVP_PKEY_X25519);
}

Status WritePublicKeyPem(const std::string& path, const Ed25519PublicKey& key) {
  Pkey pkey(EVP_PKEY_new_raw_public_key(EVP_PKEY_ED25519, nullptr, key.data(), key.size()));
  if (!pkey) return Error{"cannot load the key"};
  auto pem = ToPem(pkey.get(), false);
  if (!pem.ok()) return pem.failure();
  return WriteFileAtomic(path, *pem);
}

Result<Ed25519PublicKey> ReadPublicKeyPem(const std::string& path) {
  auto key = FromPem(path, false);
  if (!key.ok()) return key.failure();
  Ed25519PublicKey out{};
  size_t len = out.size();
  if (EVP_PKEY_get_raw_public_key(key->get(), out.data(), &len) != 1) return Error{path + ": cannot read the key"};
  return out;
}

}  // namespace swarmproof
