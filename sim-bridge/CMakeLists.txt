# sim-bridge: the process that owns the world (lib/world) and talks to every
# swarmd over DDS. The logic is a library so that tests can drive it without
# the process; main.cc is only the command line.
add_library(swarmproof_bridge STATIC
  tracker_line.cc
  udp.cc
  world_driver.cc
  record.cc
  checkpoint.cc
  bridge.cc
)
# Headers are included as "sim-bridge/...", like "daemon/dds/...": the
# source root is already on the path through swarmproof_dds.
target_include_directories(swarmproof_bridge PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(swarmproof_bridge
  PUBLIC swarmproof_dds swarmproof_core nlohmann_json::nlohmann_json
  PRIVATE swarmproof_shell spdlog::spdlog)

add_executable(sim-bridge main.cc)
target_link_libraries(sim-bridge PRIVATE swarmproof_bridge spdlog::spdlog CLI11::CLI11)
