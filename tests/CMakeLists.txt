# The tests: one GoogleTest binary per lib/ unit, mirroring lib/'s folders;
# the platform and shell units; then the real binaries over real DDS.
include(GoogleTest)
find_package(Python3 REQUIRED COMPONENTS Interpreter)

# DDS domain ids: every test that uses DDS gets a block of its own here, so
# that ctest can run them all at once. Tests take ids from
# SWARMPROOF_TEST_DOMAIN_FIRST to SWARMPROOF_TEST_DOMAIN_LAST (1..199 by
# default; two build trees tested at once on one machine need disjoint
# ranges); 200..232 are left to the benchmarks (tools/bench) and to runs by
# hand.
set(SWARMPROOF_TEST_DOMAIN_FIRST 1 CACHE STRING "First DDS domain id the tests may use")
set(SWARMPROOF_TEST_DOMAIN_LAST 199 CACHE STRING "Last DDS domain id the tests may use")
# SWARMPROOF_TEST_DOMAIN_WRAP=ON lets a range too small for every test start
# over at its first id (with a warning): tests that then share ids must not
# run at the same time (ctest -j1 for those), so it is off by default.
option(SWARMPROOF_TEST_DOMAIN_WRAP "Reuse the test domain range from its start when it runs out" OFF)
set_property(GLOBAL PROPERTY SWARMPROOF_NEXT_TEST_DOMAIN ${SWARMPROOF_TEST_DOMAIN_FIRST})
function(swarmproof_allocate_domains out count)
  get_property(next GLOBAL PROPERTY SWARMPROOF_NEXT_TEST_DOMAIN)
  math(EXPR after "${next} + ${count}")
  math(EXPR limit "${SWARMPROOF_TEST_DOMAIN_LAST} + 1")
  if(after GREATER limit AND SWARMPROOF_TEST_DOMAIN_WRAP)
    message(WARNING "test DDS domain ids ${SWARMPROOF_TEST_DOMAIN_FIRST}..${SWARMPROOF_TEST_DOMAIN_LAST} ran out; "
                    "reusing them from the start (tests sharing ids must not run at once)")
    set(next ${SWARMPROOF_TEST_DOMAIN_FIRST})
    math(EXPR after "${next} + ${count}")
  endif()
  if(after GREATER limit)
    message(FATAL_ERROR "the tests need more DDS domain ids than ${SWARMPROOF_TEST_DOMAIN_FIRST}.."
                        "${SWARMPROOF_TEST_DOMAIN_LAST} (asked for ${count} more at ${next})")
  endif()
  set_property(GLOBAL PROPERTY SWARMPROOF_NEXT_TEST_DOMAIN ${after})
  set(${out} ${next} PARENT_SCOPE)
endfunction()

# swarmproof_test(<name> SRCS <file>... DEPS <component>... [DOMAINS <n>]
#                 [UNIT] [PROPERTIES <ctest properties>...])
# A GoogleTest binary, one ctest entry per test case. DOMAINS gives it a block
# of n DDS domain ids (tests/support/test_domain.h). UNIT marks a test of the
# core alone (label "unit", target unit_tests): tools/test.sh also builds and
# runs those with assert() on.
set_property(GLOBAL PROPERTY SWARMPROOF_UNIT_TESTS "")
function(swarmproof_test name)
  cmake_parse_arguments(T "UNIT" "DOMAINS" "SRCS;DEPS;PROPERTIES" ${ARGN})
  if(T_UNIT)
    set_property(GLOBAL APPEND PROPERTY SWARMPROOF_UNIT_TESTS ${name})
    list(APPEND T_PROPERTIES LABELS unit)
  endif()
  add_executable(${name} ${T_SRCS})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main)
  foreach(dep IN LISTS T_DEPS)
    target_link_libraries(${name} PRIVATE swarmproof_${dep})
  endforeach()
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${SWARMPROOF_SOURCE_ROOT}
                                             ${SWARMPROOF_SOURCE_ROOT}/lib)
  if(T_DOMAINS)
    swarmproof_allocate_domains(base ${T_DOMAINS})
    target_compile_definitions(${name} PRIVATE SWARMPROOF_TEST_DOMAIN_BASE=${base}
                                               SWARMPROOF_TEST_DOMAIN_COUNT=${T_DOMAINS})
  endif()
  if(T_PROPERTIES)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${T_PROPERTIES})
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

# Test-only support code (tests/support/).
add_subdirectory(support)
# ---- Test support: the allocation counter (support/limit_malloc.h), which
# replaces operator new and delete in every test binary that lists its .cc.
swarmproof_test(support_limit_malloc_test SRCS support/limit_malloc_test.cc support/limit_malloc.cc UNIT)

# ---- lib/, unit by unit
swarmproof_test(util_rng_test SRCS util/rng_test.cc DEPS util UNIT)
swarmproof_test(util_result_test SRCS util/result_test.cc DEPS util UNIT)
swarmproof_test(crypto_hasher_test SRCS crypto/hasher_test.cc DEPS crypto UNIT)
swarmproof_test(crypto_aead_test SRCS crypto/aead_test.cc DEPS crypto UNIT)
swarmproof_test(crypto_framed_file_test SRCS crypto/framed_file_test.cc DEPS crypto UNIT)
swarmproof_test(trust_credential_test SRCS trust/credential_test.cc DEPS trust UNIT)
swarmproof_test(trust_seal_test SRCS trust/seal_test.cc DEPS trust UNIT)
swarmproof_test(merkle_tree_test SRCS merkle/merkle_tree_test.cc DEPS merkle UNIT)
swarmproof_test(merkle_inclusion_proof_test SRCS merkle/inclusion_proof_test.cc DEPS merkle UNIT)
swarmproof_test(merkle_consistency_proof_test SRCS merkle/consistency_proof_test.cc DEPS merkle UNIT)
swarmproof_test(merkle_chunk_proof_test SRCS merkle/chunk_proof_test.cc DEPS merkle UNIT)
swarmproof_test(merkle_tree_assembler_test SRCS merkle/tree_assembler_test.cc DEPS merkle UNIT)
swarmproof_test(mission_mission_test SRCS mission/mission_test.cc DEPS mission UNIT)
swarmproof_test(mission_mission_tree_test SRCS mission/mission_tree_test.cc DEPS mission UNIT)
swarmproof_test(mission_tree_file_test SRCS mission/tree_file_test.cc DEPS mission UNIT)
swarmproof_test(mission_proof_json_test SRCS mission/proof_json_test.cc DEPS mission UNIT)
swarmproof_test(mission_announcement_test SRCS mission/announcement_test.cc DEPS mission UNIT)
swarmproof_test(receipt_receipt_test SRCS receipt/receipt_test.cc DEPS receipt UNIT)
swarmproof_test(receipt_record_relay_test SRCS receipt/record_relay_test.cc DEPS receipt UNIT)
swarmproof_test(mission_mission_update_test SRCS mission/mission_update_test.cc DEPS mission UNIT)
swarmproof_test(world_fixed_vector_test SRCS world/fixed_vector_test.cc DEPS world UNIT)
swarmproof_test(world_neighbour_grid_test SRCS world/neighbour_grid_test.cc DEPS world UNIT)
swarmproof_test(world_arena_test SRCS world/arena_test.cc DEPS world UNIT)
swarmproof_test(world_radio_test SRCS world/radio_test.cc DEPS world util UNIT)
swarmproof_test(world_kinematics_test SRCS world/kinematics_test.cc DEPS world UNIT)
swarmproof_test(world_world_config_test SRCS world/world_config_test.cc DEPS world UNIT)
swarmproof_test(world_world_test SRCS world/world_test.cc support/limit_malloc.cc DEPS world UNIT)
swarmproof_test(world_world_snapshot_test SRCS world/world_snapshot_test.cc DEPS world UNIT)
swarmproof_test(metrics_accepted_by_finish_test SRCS metrics/accepted_by_finish_test.cc DEPS metrics UNIT)
swarmproof_test(metrics_run_figures_test SRCS metrics/run_figures_test.cc DEPS metrics UNIT)
swarmproof_test(sync_mission_state_test SRCS sync/mission_state_test.cc DEPS sync UNIT)
swarmproof_test(sync_sync_engine_test SRCS sync/sync_engine_test.cc support/limit_malloc.cc DEPS sync adversary UNIT)
swarmproof_test(sync_link_faults_test SRCS sync/link_faults_test.cc DEPS sync UNIT)
swarmproof_test(sync_tree_fetch_test SRCS sync/tree_fetch_test.cc DEPS sync UNIT)
swarmproof_test(sync_cells_test SRCS sync/cells_test.cc DEPS sync util UNIT)
swarmproof_test(sync_chunk_server_test SRCS sync/chunk_server_test.cc DEPS sync UNIT)
swarmproof_test(robot_controller_test SRCS robot/controller_test.cc DEPS robot UNIT)
swarmproof_test(robot_bridge_clock_test SRCS robot/bridge_clock_test.cc DEPS robot UNIT)
swarmproof_test(lockstep_lockstep_tracker_test SRCS lockstep/lockstep_tracker_test.cc DEPS lockstep UNIT)
swarmproof_test(adversary_adversary_test SRCS adversary/adversary_test.cc DEPS adversary sim UNIT)
swarmproof_test(sim_swarm_sim_test SRCS sim/swarm_sim_test.cc DEPS sim UNIT)
swarmproof_test(sim_swarm_sim_update_test SRCS sim/swarm_sim_update_test.cc DEPS sim UNIT)
swarmproof_test(robot_controller_models_test SRCS robot/controller_models_test.cc DEPS robot UNIT)
swarmproof_test(sim_profile_settings_test SRCS sim/profile_settings_test.cc DEPS sim UNIT)
swarmproof_test(world_start_circle_test SRCS world/start_circle_test.cc DEPS world UNIT)
swarmproof_test(profile_world_profile_test SRCS profile/world_profile_test.cc DEPS profile UNIT)
target_compile_definitions(profile_world_profile_test PRIVATE SWARMPROOF_MISSIONS_DIR="${SWARMPROOF_SOURCE_ROOT}/missions")
swarmproof_test(audit_exhaustive_search_test SRCS audit/exhaustive_search_test.cc DEPS audit UNIT)
target_compile_definitions(audit_exhaustive_search_test PRIVATE SWARMPROOF_MISSIONS_DIR="${SWARMPROOF_SOURCE_ROOT}/missions")
swarmproof_test(audit_alphabet_test SRCS audit/alphabet_test.cc DEPS audit UNIT)
swarmproof_test(audit_token_mission_sim_test SRCS audit/token_mission_sim_test.cc DEPS audit sim UNIT)
swarmproof_test(view_view_model_test SRCS view/view_model_test.cc DEPS view UNIT)
swarmproof_test(view_view_record_test SRCS view/view_record_test.cc DEPS view UNIT)
swarmproof_test(view_replay_clock_test SRCS view/replay_clock_test.cc DEPS view UNIT)
swarmproof_test(view_homography_test SRCS view/homography_test.cc DEPS view UNIT)
swarmproof_test(view_origin_test SRCS view/origin_test.cc DEPS view UNIT)
swarmproof_test(view_client_queue_test SRCS view/client_queue_test.cc DEPS view UNIT)

get_property(unit_tests GLOBAL PROPERTY SWARMPROOF_UNIT_TESTS)
add_custom_target(unit_tests DEPENDS ${unit_tests})

# The layering rules themselves (cmake/swarmproof.cmake): the real tree
# passes, and each kind of wrong arrow planted in a copy is refused.
add_test(NAME layering_check_test
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_layering_test.py
                 ${SWARMPROOF_SOURCE_ROOT}/tools/check-layering.py ${PROJECT_BINARY_DIR}/components.json
                 ${SWARMPROOF_SOURCE_ROOT})

# The shells' size (tools/check-sizes.py): no file of daemon/, sim-bridge/ or
# tools/swarmctl/ over 500 lines, no function there over 120.
add_test(NAME shell_sizes_test
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_sizes_test.py
                 ${SWARMPROOF_SOURCE_ROOT}/tools/check-sizes.py ${SWARMPROOF_SOURCE_ROOT})

# docs/architecture.md's drawing of the components is the build's own.
add_test(NAME architecture_doc_test
         COMMAND ${Python3_EXECUTABLE} ${SWARMPROOF_SOURCE_ROOT}/tools/architecture-graph.py
                 ${PROJECT_BINARY_DIR}/components.json --check ${SWARMPROOF_SOURCE_ROOT}/docs/architecture.md)

# ---- platform/: files on the real file system and on the fault-injecting
# one, the codec in memory, and real DDS on loopback
swarmproof_test(platform_file_system_test SRCS platform/file_system_test.cc DEPS platform)
swarmproof_test(platform_file_io_test SRCS platform/file_io_test.cc DEPS platform fault_fs)
swarmproof_test(platform_output_file_test SRCS platform/output_file_test.cc DEPS platform)
swarmproof_test(platform_credentials_test SRCS platform/credentials_test.cc DEPS platform)
swarmproof_test(dds_codec_test SRCS platform/dds/codec_test.cc DEPS dds)
swarmproof_test(dds_contract_test SRCS platform/dds/contract_test.cc DEPS dds DOMAINS 1)
target_compile_definitions(dds_contract_test PRIVATE SWARMPROOF_SOURCE_DIR="${SWARMPROOF_SOURCE_ROOT}")
swarmproof_test(dds_wire_size_test SRCS platform/dds/wire_size_test.cc DEPS dds DOMAINS 1)
swarmproof_test(dds_wire_bytes_test SRCS platform/dds/wire_bytes_test.cc DEPS dds)
target_compile_definitions(dds_wire_bytes_test PRIVATE SWARMPROOF_SOURCE_DIR="${SWARMPROOF_SOURCE_ROOT}")
swarmproof_test(dds_sealed_fields_test SRCS platform/dds/sealed_fields_test.cc DEPS dds)
swarmproof_test(dds_sealed_codec_test SRCS platform/dds/sealed_codec_test.cc DEPS dds platform trust DOMAINS 1)
swarmproof_test(dds_chunk_reply_writers_test SRCS platform/dds/chunk_reply_writers_test.cc DEPS dds platform trust DOMAINS 1)
add_executable(dds_loopback_peer platform/dds/loopback_peer.cc)
target_link_libraries(dds_loopback_peer PRIVATE swarmproof_dds)
swarmproof_test(dds_loopback_test SRCS platform/dds/loopback_test.cc DEPS dds DOMAINS 9)
target_compile_definitions(dds_loopback_test PRIVATE SWARMPROOF_DDS_LOOPBACK_PEER="$<TARGET_FILE:dds_loopback_peer>")
add_dependencies(dds_loopback_test dds_loopback_peer)

# ---- The test-only tampered daemon (swarmd with lib/adversary inside) and
# the samples its malformed mode writes, against the codec.
add_subdirectory(tampered-robot)
# The outsider's attack tool (tests/outsider/outsider_test.py drives it).
add_subdirectory(outsider)
swarmproof_test(adversary_malformed_samples_test SRCS adversary/malformed_samples_test.cc DEPS malformed_samples)

# ---- swarmd's units in-process: the state directory on the fault-injecting
# file system, and the daemon's restore from it over DDS on loopback.
swarmproof_test(daemon_state_store_test SRCS daemon/state_store_test.cc DEPS swarmd fault_fs)
swarmproof_test(daemon_restore_test SRCS daemon/daemon_restore_test.cc DEPS swarmd fault_fs platform trust DOMAINS 1)
# An answer ready before any reader of commands matched is held, not lost
# (the test plays the bridge against a real swarmd, real DDS on loopback).
swarmproof_test(daemon_answer_hold_test SRCS daemon/answer_hold_test.cc DEPS dds platform trust DOMAINS 1)
target_compile_definitions(daemon_answer_hold_test PRIVATE SWARMPROOF_SWARMD="$<TARGET_FILE:swarmd>")
add_dependencies(daemon_answer_hold_test swarmd)

# ---- The operator's CLI, end to end, with the real binary.
add_test(NAME swarmctl_cli_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/swarmctl_cli_test.sh $<TARGET_FILE:swarmctl>
                 ${SWARMPROOF_SOURCE_ROOT}/missions)

# The table of bad inputs to all three binaries: exit code, one line naming
# the option or file, nothing on disk changed.
swarmproof_allocate_domains(domain 1)
add_test(NAME bad_input_test
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/bad_input_test.py
                 $<TARGET_FILE_DIR:swarmctl> ${SWARMPROOF_SOURCE_ROOT}/missions ${domain})
set_tests_properties(bad_input_test PROPERTIES TIMEOUT 300)

# ---- Multi-process swarm tests: real swarmd processes over real DDS on
# loopback, one ctest entry per test case, each on its own domain ids.
foreach(case IN ITEMS
    five_daemons_reach_n_through_proofs_alone
    daemons_beyond_range_never_exchange_anything
    sigkill_and_restart_keeps_every_operation
    corrupt_state_file_is_reported_and_rebuilt_from_peers
    unsigned_or_wrongly_signed_push_changes_nothing
    push_to_no_robot_fails_unless_none_is_expected)
  swarmproof_allocate_domains(domain 1)
  add_test(NAME swarm_${case}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/daemon/swarm_test.py
                   $<TARGET_FILE_DIR:swarmd> ${SWARMPROOF_SOURCE_ROOT}/missions ${domain} SwarmTest.test_${case})
  set_tests_properties(swarm_${case} PROPERTIES TIMEOUT 180)
endforeach()

# A mission updated mid-run (append, forgeries refused) over DDS.
swarmproof_allocate_domains(domain 1)
add_test(NAME swarm_update_append_mid_run
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/daemon/update_test.py
                 $<TARGET_FILE_DIR:swarmd> ${SWARMPROOF_SOURCE_ROOT}/missions ${domain})
set_tests_properties(swarm_update_append_mid_run PROPERTIES TIMEOUT 120)

# Tree distribution over DDS: a tree fetched in chunks from the push process
# and from peers, forgers among them (swarmd-tampered --bad-chunks).
foreach(case IN ITEMS a_tree_reaches_every_robot_in_chunks_and_forgers_are_refused
                      an_update_fetched_in_chunks_keeps_every_operation_and_a_forged_proof_is_refused)
  swarmproof_allocate_domains(domain 1)
  add_test(NAME swarm_chunks_${case}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/daemon/tree_fetch_test.py
                   $<TARGET_FILE_DIR:swarmd> ${SWARMPROOF_SOURCE_ROOT}/missions ${domain}
                   TreeFetchTest.test_${case})
  set_tests_properties(swarm_chunks_${case} PROPERTIES TIMEOUT 120)
endforeach()

# Tampered swarmd processes among honest ones over DDS.
foreach(case IN ITEMS complete_among_mixed_and_malformed_ones complete_among_flooding_and_forging_ones)
  swarmproof_allocate_domains(domain 1)
  add_test(NAME adversary_swarm_${case}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/daemon/adversary_test.py
                   $<TARGET_FILE_DIR:swarmd> ${SWARMPROOF_SOURCE_ROOT}/missions ${domain}
                   AdversaryTest.test_honest_daemons_${case})
  set_tests_properties(adversary_swarm_${case} PROPERTIES TIMEOUT 120)
endforeach()

# ---- The outsider's attacks on a whole `swarmctl run` (tests/outsider/):
# the unattacked run first (a fixture: it writes the F_t the others compare
# with), then one ctest entry per attack. The attacks take turns on two
# domains (the ids are scarce): a RESOURCE_LOCK per domain keeps ctest from
# running two on one at once.
set(outsider_baseline ${CMAKE_CURRENT_BINARY_DIR}/outsider-baseline.json)
swarmproof_allocate_domains(outsider_domains 2)
set(outsider_turn 0)
foreach(case IN ITEMS baseline sensor_flood perception_ahead status_forge beacon_forge chunk_forge replay flood
                      insider_wrong_role insider_revoked)
  math(EXPR domain "${outsider_domains} + ${outsider_turn} % 2")
  math(EXPR outsider_turn "${outsider_turn} + 1")
  add_test(NAME outsider_${case}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/outsider/outsider_test.py
                   $<TARGET_FILE_DIR:swarmctl> ${SWARMPROOF_SOURCE_ROOT}/missions ${domain} ${outsider_baseline}
                   ${case})
  if(case STREQUAL "baseline")
    set_tests_properties(outsider_${case} PROPERTIES TIMEOUT 150 FIXTURES_SETUP outsider_baseline)
  else()
    set_tests_properties(outsider_${case} PROPERTIES TIMEOUT 200 FIXTURES_REQUIRED outsider_baseline)
  endif()
  set_tests_properties(outsider_${case} PROPERTIES RESOURCE_LOCK dds_domain_${domain})
endforeach()
# A captured robot revoked by the operator (real swarmd processes), on the
# second of those domains, in turn with the attacks.
math(EXPR domain "${outsider_domains} + 1")
add_test(NAME swarm_revoked_robot_is_ignored_while_the_others_sync
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/daemon/swarm_test.py
                 $<TARGET_FILE_DIR:swarmd> ${SWARMPROOF_SOURCE_ROOT}/missions ${domain}
                 SwarmTest.test_revoked_robot_is_ignored_while_the_others_sync)
set_tests_properties(swarm_revoked_robot_is_ignored_while_the_others_sync
                     PROPERTIES TIMEOUT 180 RESOURCE_LOCK dds_domain_${domain})

# ---- The main job end to end: swarmctl run with real swarmd and sim-bridge
# processes over DDS.
foreach(job IN ITEMS foraging4 maze16 runjson profile arena)
  swarmproof_allocate_domains(domain 1)
  add_test(NAME swarm_run_${job}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/swarm_run_test.py
                   $<TARGET_FILE_DIR:swarmctl> ${SWARMPROOF_SOURCE_ROOT}/missions ${domain} ${job})
  set_tests_properties(swarm_run_${job} PROPERTIES TIMEOUT 500)
endforeach()

# swarmctl view in headless Chromium against a live 8-robot foraging run and
# its replay (Debian's python3-selenium: Debian's interpreter); skips, saying
# why, without chromium and chromium-driver.
find_program(SWARMPROOF_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
swarmproof_allocate_domains(domain 1)
add_test(NAME view_browser_test
         COMMAND ${SWARMPROOF_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/view_browser_test.py
                 $<TARGET_FILE_DIR:swarmctl> ${SWARMPROOF_SOURCE_ROOT}/missions ${domain})
set_tests_properties(view_browser_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 400)

# The view's server under a client that stops reading, clients beyond the
# bound, other origins: the swarm's side keeps up and other pages keep
# getting updates.
swarmproof_allocate_domains(domain 1)
add_test(NAME view_slow_client_test
         COMMAND ${SWARMPROOF_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/view_slow_client_test.py
                 $<TARGET_FILE_DIR:swarmctl> ${SWARMPROOF_SOURCE_ROOT}/missions ${domain})
set_tests_properties(view_slow_client_test PROPERTIES TIMEOUT 300)

# Job receipts: README's receipt workflow as written against a real swarm,
# the receipt forged every way and refused offline; collect waiting for, and
# naming, what is missing, and a receipt that outlives its performer.
swarmproof_allocate_domains(domain 2)
add_test(NAME receipt_workflow_test
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/receipt_workflow_test.py
                 $<TARGET_FILE_DIR:swarmctl> ${SWARMPROOF_SOURCE_ROOT} ${domain})
set_tests_properties(receipt_workflow_test PROPERTIES TIMEOUT 240)

# README's by-hand workflow, exactly as written (it uses domain 232, which
# no other test takes).
add_test(NAME readme_by_hand_test
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/readme_by_hand_test.py
                 $<TARGET_FILE_DIR:swarmctl> ${SWARMPROOF_SOURCE_ROOT})
set_tests_properties(readme_by_hand_test PROPERTIES TIMEOUT 420)

# A listener learns no secret: every packet of real runs, captured in a
# network namespace the test makes (root, tcpdump).
swarmproof_allocate_domains(domain 1)
add_test(NAME eavesdrop_test
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/eavesdrop_test.py
                 $<TARGET_FILE_DIR:swarmctl> ${SWARMPROOF_SOURCE_ROOT}/missions ${domain})
set_tests_properties(eavesdrop_test PROPERTIES TIMEOUT 600)

# ---- sim-bridge/: its pure parts in memory, then the real binary over DDS.
swarmproof_test(sim_bridge_tracker_line_test SRCS sim-bridge/tracker_line_test.cc DEPS bridge)
# docs/tracker-protocol.md's example lines, read from the document.
swarmproof_test(sim_bridge_tracker_protocol_doc_test SRCS sim-bridge/tracker_protocol_doc_test.cc DEPS bridge)
target_compile_definitions(sim_bridge_tracker_protocol_doc_test PRIVATE SWARMPROOF_SOURCE_DIR="${SWARMPROOF_SOURCE_ROOT}")
swarmproof_test(sim_bridge_world_driver_test SRCS sim-bridge/world_driver_test.cc support/limit_malloc.cc DEPS bridge sim)
swarmproof_test(sim_bridge_checkpoint_test SRCS sim-bridge/checkpoint_test.cc DEPS bridge fault_fs)
swarmproof_test(sim_bridge_bridge_resume_test SRCS sim-bridge/bridge_resume_test.cc DEPS bridge fault_fs platform trust DOMAINS 1)
swarmproof_test(sim_bridge_process_test SRCS sim-bridge/bridge_process_test.cc DEPS bridge platform trust DOMAINS 7
                PROPERTIES TIMEOUT 120)
target_compile_definitions(sim_bridge_process_test PRIVATE SWARMPROOF_SIM_BRIDGE="$<TARGET_FILE:sim-bridge>")
add_dependencies(sim_bridge_process_test sim-bridge)
swarmproof_test(sim_bridge_checkpoint_process_test SRCS sim-bridge/checkpoint_process_test.cc DEPS bridge platform trust DOMAINS 3
                PROPERTIES TIMEOUT 120)
target_compile_definitions(sim_bridge_checkpoint_process_test PRIVATE SWARMPROOF_SIM_BRIDGE="$<TARGET_FILE:sim-bridge>")
add_dependencies(sim_bridge_checkpoint_process_test sim-bridge)
# tools/replay-trace.py into `sim-bridge --tracker`.
swarmproof_allocate_domains(domain 1)
add_test(NAME sim_bridge_replay_trace_test
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/sim-bridge/replay_trace_test.py
                 $<TARGET_FILE_DIR:sim-bridge> ${SWARMPROOF_SOURCE_ROOT}/tools ${domain})
set_tests_properties(sim_bridge_replay_trace_test PROPERTIES TIMEOUT 60)
# tools/tracker-example.py (docs/tracker-protocol.md's example client) into
# `sim-bridge --tracker`, with Debian's interpreter.
swarmproof_allocate_domains(domain 1)
add_test(NAME tracker_example_test
         COMMAND ${SWARMPROOF_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/tracker_example_test.py
                 $<TARGET_FILE_DIR:sim-bridge> ${SWARMPROOF_SOURCE_ROOT}/tools ${domain})
set_tests_properties(tracker_example_test PROPERTIES TIMEOUT 60)
swarmproof_allocate_domains(domain 1)
add_test(NAME sim_bridge_tracker_mission_test
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/sim-bridge/tracker_mission_test.py
                 $<TARGET_FILE_DIR:swarmd> ${SWARMPROOF_SOURCE_ROOT}/tools ${SWARMPROOF_SOURCE_ROOT}/missions
                 ${CMAKE_CURRENT_SOURCE_DIR}/sim-bridge/data/foraging2_trace.jsonl ${domain})
set_tests_properties(sim_bridge_tracker_mission_test PROPERTIES TIMEOUT 200)

# ---- The Debian package (cmake/packaging.cmake): cpack, dpkg-deb -c, dpkg -x
# into a throwaway root, the files, man pages, completion, and
# systemd-analyze verify on the units. About 10 s (cpack). Needs swarmd,
# sim-bridge, swarmctl and package-files built (all of `all`).
add_test(NAME package_test
         COMMAND ${SWARMPROOF_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/packaging/package_test.py
                 ${PROJECT_BINARY_DIR} ${SWARMPROOF_SOURCE_ROOT})
set_tests_properties(package_test PROPERTIES TIMEOUT 90)

# ---- Crashes: random SIGKILLs of swarmd processes and of the bridge during
# a mission.
swarmproof_allocate_domains(domain 1)
add_test(NAME swarm_crash_test
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/daemon/crash_test.py
                 $<TARGET_FILE_DIR:swarmd> ${SWARMPROOF_SOURCE_ROOT}/missions ${domain})
set_tests_properties(swarm_crash_test PROPERTIES TIMEOUT 240)
# The foraging crash window: a swarmd killed right after its
# release (swarmd-tampered --crash-after-release) records the operation once
# restarted, from the bridge's word on what it delivered.
swarmproof_allocate_domains(domain 1)
add_test(NAME swarm_delivery_crash_test
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/daemon/delivery_crash_test.py
                 $<TARGET_FILE_DIR:swarmd> ${SWARMPROOF_SOURCE_ROOT}/missions ${domain})
set_tests_properties(swarm_delivery_crash_test PROPERTIES TIMEOUT 240)

# ---- A lossy LAN: three hosts as network namespaces on a bridge, 20% of UDP
# dropped by nftables, DDS multicast over each host's veth (three domains).
# Needs root; skipped (exit 77) where namespaces cannot be made.
swarmproof_allocate_domains(domain 3)
add_test(NAME lossy_lan_test
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/daemon/lossy_lan_test.py
                 $<TARGET_FILE_DIR:swarmd> ${SWARMPROOF_SOURCE_ROOT}/missions ${domain})
set_tests_properties(lossy_lan_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 150)

# ---- tools/: the statistics of tools/agreement.py against hand-worked
# values, and tools/plot-figures.py on a quick real `swarmctl experiment`
# (skips without Debian's matplotlib).
# Debian's own interpreter (found above): python3-scipy and python3-matplotlib are its modules.
add_test(NAME agreement_stats_test
         COMMAND ${SWARMPROOF_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/agreement_stats_test.py
                 ${SWARMPROOF_SOURCE_ROOT}/tools)
add_test(NAME plot_figures_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/plot_figures_test.sh $<TARGET_FILE:swarmctl>
                 ${SWARMPROOF_SOURCE_ROOT}/tools/plot-figures.py ${SWARMPROOF_SOURCE_ROOT}/missions/maze.json)
set_tests_properties(plot_figures_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
# The RTPS census (tools/bench/rtps-census.py) on a capture made byte by byte.
add_test(NAME rtps_census_test
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/rtps_census_test.py
                 ${SWARMPROOF_SOURCE_ROOT}/tools/bench/rtps-census.py)
set_tests_properties(rtps_census_test PROPERTIES TIMEOUT 120)
add_test(NAME plot_communication_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/plot_communication_test.sh $<TARGET_FILE:swarmctl>
                 ${SWARMPROOF_SOURCE_ROOT}/tools/plot-communication.py ${SWARMPROOF_SOURCE_ROOT}/missions/maze.json)
set_tests_properties(plot_communication_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
