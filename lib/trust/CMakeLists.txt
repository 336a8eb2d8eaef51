swarmproof_component(NAME trust KIND STATIC
  SRCS credential.cc revocation.cc seal.cc
  DEPS crypto util)
