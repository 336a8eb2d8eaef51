swarmproof_component(NAME crypto KIND STATIC
  SRCS digest.cc hasher.cc ed25519.cc
  DEPS util
  EXTERNAL OpenSSL::Crypto)
