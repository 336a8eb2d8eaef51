# sim-bridge: the process that owns the world (lib/world) and talks to every
# swarmd over DDS. The logic is a library so that tests can drive it without
# the process; main.cc is only the command line.
swarmproof_component(NAME bridge KIND STATIC
  SRCS tracker_line.cc udp.cc world_driver.cc record.cc checkpoint.cc radio_relay.cc tracker_link.cc bridge.cc bridge_lockstep.cc bridge_realtime.cc bridge_checkpoint.cc
  DEPS dds platform trust lockstep robot sync mission world crypto util
  EXTERNAL nlohmann_json::nlohmann_json spdlog::spdlog)
add_executable(sim-bridge main.cc command_line.cc)
target_link_libraries(sim-bridge PRIVATE swarmproof_bridge CLI11::CLI11)
