swarmproof_component(NAME sim KIND STATIC
  SRCS swarm_sim.cc message_bus.cc
  DEPS robot adversary sync mission metrics world util)
