swarmproof_component(NAME audit KIND STATIC
  SRCS alphabet.cc input_space.cc exhaustive_search.cc
  DEPS mission merkle crypto util)
