# The sim-bridge's lockstep bookkeeping (which robots answer, which commands
# count), pure so that it is tested with made-up times.
swarmproof_component(NAME lockstep KIND STATIC
  SRCS lockstep_tracker.cc
  DEPS sync util)
