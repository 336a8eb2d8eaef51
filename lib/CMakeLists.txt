# The pure core: deterministic code with no I/O, no clock and no DDS.
add_library(swarmproof_core STATIC
  crypto/digest.cc
  crypto/hasher.cc
  merkle/tree_hasher.cc
  merkle/merkle_tree.cc
  merkle/inclusion_proof.cc
  mission/operation.cc
  mission/mission.cc
  mission/mission_tree.cc
  mission/tree_file.cc
  mission/proof_json.cc
  util/page_allocator.cc
)
target_include_directories(swarmproof_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swarmproof_core
  PUBLIC OpenSSL::Crypto Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json)
target_sources(swarmproof_core PRIVATE
  sync/messages.cc
  sync/sync_engine.cc
  robot/mission_state.cc
  robot/robot.cc
  crypto/ed25519.cc
  mission/announcement.cc
  robot/controller.cc
  sim/swarm_sim.cc
)
# Mission tokens, and the captured-robot attacker the audit runs.
target_sources(swarmproof_core PRIVATE
  mission/mission_token.cc
  audit/alphabet.cc
  audit/input_space.cc
  audit/exhaustive_search.cc
)
# The kinematic world: robots, walls, cells and tasks, stepped by its caller.
target_sources(swarmproof_core PRIVATE
  world/world_config.cc
  world/world.cc
  world/world_snapshot.cc
)
target_link_libraries(swarmproof_core PUBLIC Eigen3::Eigen)
# Faults injected into a robot's outgoing peer messages (swarmd --inject-*).
target_sources(swarmproof_core PRIVATE sync/link_faults.cc)
# Tampered robots, for tests and the attack experiments.
target_sources(swarmproof_core PRIVATE adversary/adversary.cc)
