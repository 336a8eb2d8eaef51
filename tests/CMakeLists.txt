# One test binary per lib/ unit, mirroring lib/'s folders.
include(GoogleTest)

function(swarmproof_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE swarmproof_core GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

swarmproof_test(crypto_hasher_test crypto/hasher_test.cc)
swarmproof_test(merkle_tree_test merkle/merkle_tree_test.cc)
swarmproof_test(merkle_inclusion_proof_test merkle/inclusion_proof_test.cc)
swarmproof_test(mission_mission_test mission/mission_test.cc)
swarmproof_test(mission_mission_tree_test mission/mission_tree_test.cc)
swarmproof_test(mission_tree_file_test mission/tree_file_test.cc)
swarmproof_test(mission_proof_json_test mission/proof_json_test.cc)

# The operator's CLI, end to end, with the real binary.
add_test(NAME swarmctl_cli_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/swarmctl_cli_test.sh $<TARGET_FILE:swarmctl>
                 ${CMAKE_SOURCE_DIR}/missions)
swarmproof_test(sync_sync_engine_test sync/sync_engine_test.cc)
swarmproof_test(robot_mission_state_test robot/mission_state_test.cc)
swarmproof_test(mission_announcement_test mission/announcement_test.cc)

# The daemon's DDS layer: the codec in memory, and real DDS on loopback (each
# test on its own domain id in 100..140, so they run in parallel).
swarmproof_test(dds_codec_test daemon/dds_codec_test.cc)
target_link_libraries(dds_codec_test PRIVATE swarmproof_dds)
add_executable(dds_loopback_peer daemon/dds_loopback_peer.cc)
target_link_libraries(dds_loopback_peer PRIVATE swarmproof_dds)
swarmproof_test(dds_loopback_test daemon/dds_loopback_test.cc)
target_link_libraries(dds_loopback_test PRIVATE swarmproof_dds)
target_compile_definitions(dds_loopback_test PRIVATE SWARMPROOF_DDS_LOOPBACK_PEER="$<TARGET_FILE:dds_loopback_peer>")
add_dependencies(dds_loopback_test dds_loopback_peer)
swarmproof_test(world_rng_test world/rng_test.cc)
swarmproof_test(world_fixed_vector_test world/fixed_vector_test.cc)
swarmproof_test(world_arena_test world/arena_test.cc)
swarmproof_test(world_kinematics_test world/kinematics_test.cc)
swarmproof_test(world_world_config_test world/world_config_test.cc)
swarmproof_test(world_world_test world/world_test.cc)
swarmproof_test(world_world_snapshot_test world/world_snapshot_test.cc)

# Multi-process swarm tests: real swarmd processes over real DDS on loopback.
# One ctest entry per test case, each on its own DDS domain ids, so they run
# in parallel.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(swarm_cases
  five_daemons_reach_n_through_proofs_alone
  daemons_beyond_range_never_exchange_anything
  sigkill_and_restart_keeps_every_operation
  corrupt_state_file_is_reported_and_rebuilt_from_peers
  unsigned_or_wrongly_signed_push_changes_nothing)
set(swarm_domain 150)
foreach(case IN LISTS swarm_cases)
  add_test(NAME swarm_${case}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/daemon/swarm_test.py
                   $<TARGET_FILE_DIR:swarmd> ${CMAKE_SOURCE_DIR}/missions ${swarm_domain} SwarmTest.test_${case})
  set_tests_properties(swarm_${case} PROPERTIES TIMEOUT 180)
  math(EXPR swarm_domain "${swarm_domain} + 4")
endforeach()
swarmproof_test(sim_swarm_sim_test sim/swarm_sim_test.cc)

# The main job end to end: swarmctl run with real swarmd and sim-bridge
# processes over DDS.
add_test(NAME swarm_run_foraging4
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/swarm_run_test.py
                 $<TARGET_FILE_DIR:swarmctl> ${CMAKE_SOURCE_DIR}/missions 175 foraging4)
add_test(NAME swarm_run_maze16
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/swarm_run_test.py
                 $<TARGET_FILE_DIR:swarmctl> ${CMAKE_SOURCE_DIR}/missions 176 maze16)
set_tests_properties(swarm_run_foraging4 swarm_run_maze16 PROPERTIES TIMEOUT 500)

# The sim-bridge (sim-bridge/): its pure parts in memory, then the real
# binary over DDS on loopback, each process test on its own domain id in
# 211..220 so that they run in parallel.
swarmproof_test(sim_bridge_tracker_line_test sim-bridge/tracker_line_test.cc)
target_link_libraries(sim_bridge_tracker_line_test PRIVATE swarmproof_bridge)
swarmproof_test(sim_bridge_world_driver_test sim-bridge/world_driver_test.cc)
target_link_libraries(sim_bridge_world_driver_test PRIVATE swarmproof_bridge)
add_executable(sim_bridge_process_test sim-bridge/bridge_process_test.cc)
target_link_libraries(sim_bridge_process_test PRIVATE swarmproof_bridge GTest::gtest GTest::gtest_main)
target_include_directories(sim_bridge_process_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
gtest_discover_tests(sim_bridge_process_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
target_compile_definitions(sim_bridge_process_test PRIVATE SWARMPROOF_SIM_BRIDGE="$<TARGET_FILE:sim-bridge>")
add_dependencies(sim_bridge_process_test sim-bridge)
# tools/replay-trace.py into `sim-bridge --tracker` (domain 216).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME sim_bridge_replay_trace_test
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/sim-bridge/replay_trace_test.py
                 $<TARGET_FILE_DIR:sim-bridge> ${CMAKE_SOURCE_DIR}/tools 216)
set_tests_properties(sim_bridge_replay_trace_test PROPERTIES TIMEOUT 60)
swarmproof_test(robot_controller_test robot/controller_test.cc)
add_test(NAME sim_bridge_tracker_mission_test
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/sim-bridge/tracker_mission_test.py
                 $<TARGET_FILE_DIR:swarmd> ${CMAKE_SOURCE_DIR}/tools ${CMAKE_SOURCE_DIR}/missions
                 ${CMAKE_CURRENT_SOURCE_DIR}/sim-bridge/data/foraging2_trace.jsonl 217)
set_tests_properties(sim_bridge_tracker_mission_test PROPERTIES TIMEOUT 200)
swarmproof_test(sync_link_faults_test sync/link_faults_test.cc)
# Tampered robots (lib/adversary) against honest ones.
swarmproof_test(adversary_adversary_test adversary/adversary_test.cc)
# The captured-robot attacker (lib/audit) and token missions in the swarm.
swarmproof_test(audit_exhaustive_search_test audit/exhaustive_search_test.cc)
target_compile_definitions(audit_exhaustive_search_test PRIVATE SWARMPROOF_MISSIONS_DIR="${CMAKE_SOURCE_DIR}/missions")
swarmproof_test(audit_alphabet_test audit/alphabet_test.cc)
swarmproof_test(audit_token_mission_sim_test audit/token_mission_sim_test.cc)
# tools/agreement.py's statistics against hand-worked values (no DDS).
add_test(NAME agreement_stats_test
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/agreement_stats_test.py ${CMAKE_SOURCE_DIR}/tools)
# tools/plot-figures.py on a quick real `swarmctl experiment` (skips without
# Debian's matplotlib).
add_test(NAME plot_figures_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/plot_figures_test.sh $<TARGET_FILE:swarmctl>
                 ${CMAKE_SOURCE_DIR}/tools/plot-figures.py ${CMAKE_SOURCE_DIR}/missions/maze.json)
set_tests_properties(plot_figures_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
# A lossy LAN: three hosts as network namespaces on a bridge, 20% of UDP
# dropped by nftables, DDS multicast over each host's veth (domains 200..202).
# Needs root; skipped (exit 77) where namespaces cannot be made.
add_test(NAME lossy_lan_test
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/daemon/lossy_lan_test.py
                 $<TARGET_FILE_DIR:swarmd> ${CMAKE_SOURCE_DIR}/missions 200)
set_tests_properties(lossy_lan_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 150)
# The samples `swarmd --adversary malformed` writes, against the codec.
swarmproof_test(adversary_malformed_samples_test adversary/malformed_samples_test.cc
                ${CMAKE_SOURCE_DIR}/daemon/swarmd/malformed_samples.cc)
target_link_libraries(adversary_malformed_samples_test PRIVATE swarmproof_dds)
target_compile_options(adversary_malformed_samples_test PRIVATE "SHELL:-iquote ${CMAKE_SOURCE_DIR}/daemon")
# Tampered swarmd processes among honest ones over DDS (domains 180..189).
set(adversary_domain 180)
foreach(case IN ITEMS complete_among_mixed_and_malformed_ones complete_among_flooding_and_forging_ones)
  add_test(NAME adversary_swarm_${case}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/daemon/adversary_test.py
                   $<TARGET_FILE_DIR:swarmd> ${CMAKE_SOURCE_DIR}/missions ${adversary_domain}
                   AdversaryTest.test_honest_daemons_${case})
  set_tests_properties(adversary_swarm_${case} PROPERTIES TIMEOUT 120)
  math(EXPR adversary_domain "${adversary_domain} + 1")
endforeach()

# Crashes (DDS domains 190..199): the sim-bridge's checkpoint in memory and
# through the real binary killed and resumed, then random SIGKILLs of swarmd
# processes and of the bridge during a mission.
swarmproof_test(sim_bridge_checkpoint_test sim-bridge/checkpoint_test.cc)
target_link_libraries(sim_bridge_checkpoint_test PRIVATE swarmproof_bridge)
add_executable(sim_bridge_checkpoint_process_test sim-bridge/checkpoint_process_test.cc)
target_link_libraries(sim_bridge_checkpoint_process_test PRIVATE swarmproof_bridge GTest::gtest GTest::gtest_main)
target_include_directories(sim_bridge_checkpoint_process_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(sim_bridge_checkpoint_process_test PRIVATE SWARMPROOF_SIM_BRIDGE="$<TARGET_FILE:sim-bridge>")
add_dependencies(sim_bridge_checkpoint_process_test sim-bridge)
gtest_discover_tests(sim_bridge_checkpoint_process_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
add_test(NAME swarm_crash_test
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/daemon/crash_test.py
                 $<TARGET_FILE_DIR:swarmd> ${CMAKE_SOURCE_DIR}/missions 190)
set_tests_properties(swarm_crash_test PROPERTIES TIMEOUT 150)
