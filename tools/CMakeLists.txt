# Shell code shared by the programs: file I/O and the like. Never in lib/.
add_library(swarmproof_shell STATIC common/file_io.cc common/keys.cc common/process.cc)
target_include_directories(swarmproof_shell PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swarmproof_shell PUBLIC swarmproof_core)

add_executable(swarmctl
  swarmctl/main.cc
  swarmctl/mission_io.cc
  swarmctl/mission_commands.cc
  swarmctl/bench_table1.cc
  swarmctl/key_commands.cc
  swarmctl/swarm_commands.cc
  swarmctl/run_command.cc
  swarmctl/run_picture.cc
  swarmctl/experiment_command.cc
  swarmctl/attack_command.cc
  swarmctl/audit_command.cc
  swarmctl/tokens_command.cc
)
target_link_libraries(swarmctl PRIVATE swarmproof_shell swarmproof_dds CLI11::CLI11 nlohmann_json::nlohmann_json spdlog::spdlog)

if(SWARMPROOF_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_executable(swarmproof_bench bench/merkle_bench.cc)
  target_link_libraries(swarmproof_bench PRIVATE swarmproof_core benchmark::benchmark)
  # Proof query round trip over DDS between two processes; run it through
  # tools/bench/dds_rtt.sh, which compares it with ddsperf.
  add_executable(swarmproof_dds_bench bench/dds_rtt_bench.cc)
  target_link_libraries(swarmproof_dds_bench PRIVATE swarmproof_dds CLI11::CLI11 nlohmann_json::nlohmann_json)
endif()
