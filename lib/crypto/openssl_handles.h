// Owning handles for the OpenSSL objects the crypto code makes, so that each
// is freed on every path out of a function. Internal to lib/crypto and to
// platform/keys.cc (which reads and writes the same keys as PEM).
#ifndef SWARMPROOF_CRYPTO_OPENSSL_HANDLES_H_
#define SWARMPROOF_CRYPTO_OPENSSL_HANDLES_H_

#include <openssl/evp.h>

#include <memory>

namespace swarmproof::openssl {

struct PkeyFree {
  void operator()(EVP_PKEY* k) const { EVP_PKEY_free(k); }
};
struct PkeyCtxFree {
  void operator()(EVP_PKEY_CTX* c) const { EVP_PKEY_CTX_free(c); }
};
struct MdCtxFree {
  void operator()(EVP_MD_CTX* c) const { EVP_MD_CTX_free(c); }
};
using Pkey = std::unique_ptr<EVP_PKEY, PkeyFree>;
using PkeyCtx = std::unique_ptr<EVP_PKEY_CTX, PkeyCtxFree>;
using MdCtx = std::unique_ptr<EVP_MD_CTX, MdCtxFree>;

}  // namespace swarmproof::openssl

#endif  // SWARMPROOF_CRYPTO_OPENSSL_HANDLES_H_
