# sim-bridge: the process that owns the world (lib/world) and talks to every
# swarmd over DDS. The logic is a library so that tests can drive it without
# the process; main.cc is only the command line.
add_library(swarmproof_bridge STATIC
  tracker_line.cc
  udp.cc
  world_driver.cc
  record.cc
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

# A libFuzzer target for the tracker line parser (Clang only; off by
# default). See fuzz/tracker_line_fuzz.cc for how to run it.
option(SWARMPROOF_BUILD_FUZZ "Build the sim-bridge's libFuzzer targets (needs Clang)" OFF)
if(SWARMPROOF_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SWARMPROOF_BUILD_FUZZ needs Clang (libFuzzer)")
  endif()
  add_executable(tracker_line_fuzz fuzz/tracker_line_fuzz.cc tracker_line.cc)
  # Headers only from the core and the codec (the parser calls neither), so
  # the target builds in seconds without them.
  target_include_directories(tracker_line_fuzz PRIVATE ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/lib)
  target_compile_options(tracker_line_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(tracker_line_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(tracker_line_fuzz PRIVATE swarmproof_wire Eigen3::Eigen nlohmann_json::nlohmann_json)
endif()
