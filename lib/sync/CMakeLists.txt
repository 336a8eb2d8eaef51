swarmproof_component(NAME sync KIND STATIC
  SRCS messages.cc mission_state.cc sync_engine.cc link_faults.cc tree_fetch.cc chunk_server.cc
  DEPS mission metrics crypto util)
