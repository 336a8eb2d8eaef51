# Test-only: the samples that break the codec's rules, and swarmd-tampered,
# the daemon with a tampered robot inside (main.cc). TESTONLY: the layering
# check refuses any production component that depends on them.
swarmproof_component(NAME malformed_samples KIND STATIC TESTONLY
  SRCS malformed_samples.cc
  DEPS dds sync crypto util)
# The tampered daemon shares this folder's headers with the samples.
swarmproof_component(NAME swarmd-tampered KIND EXECUTABLE TESTONLY
  SRCS main.cc
  DEPS swarmd malformed_samples adversary dds robot sync mission merkle util)
