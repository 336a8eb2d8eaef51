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
