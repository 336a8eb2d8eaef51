swarmproof_component(NAME robot KIND STATIC
  SRCS controller.cc robot.cc bridge_clock.cc
  DEPS sync mission world util)
