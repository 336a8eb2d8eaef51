# Not in swarmd: the in-process attack experiments (swarmctl attack) and the
# test-only tampered daemon (tests/tampered-robot) link it.
swarmproof_component(NAME adversary KIND STATIC
  SRCS adversary.cc
  DEPS robot sync util)
