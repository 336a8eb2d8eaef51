swarmproof_component(NAME sync KIND STATIC
  SRCS messages.cc mission_state.cc sync_engine.cc link_faults.cc
  DEPS mission metrics crypto util)
