swarmproof_component(NAME crypto KIND STATIC
  SRCS digest.cc hasher.cc ed25519.cc x25519.cc aead.cc framed_file.cc
  DEPS util
  EXTERNAL OpenSSL::Crypto)
