swarmproof_component(NAME robot KIND STATIC
  SRCS controller.cc robot.cc
  DEPS sync mission world util)
