# The pure core: deterministic code with no I/O, no clock and no DDS. One
# component per folder, each naming what it builds on (cmake/swarmproof.cmake
# refuses any other include). From the bottom up:
#   util      Result, byte fields, the seeded RNG, page-backed buffers
#   crypto    digests, hashers, Ed25519, X25519, HKDF and ChaCha20-Poly1305, framed files
#   trust     credentials, revocations, and the seals on every DDS sample
#   merkle    RFC 9162 trees and inclusion proofs
#   mission   missions, their trees, tree and proof files, announcements
#   metrics   AC, AC_ul, I_e
#   world     the kinematic world (arena, robots, tasks), stepped by its caller
#   sync      peer messages, a robot's mission state, the prover/verifier engine
#   robot     the controllers (the paper's FSMs), the robot step function, swarmd's clock policy
#   lockstep  the sim-bridge's bookkeeping of which robots answer which tick
#   adversary tampered robots, for tests and the attack experiments
#   sim       the in-process swarm runner
#   profile   world profiles: every setting of a run, from one JSON file
#   audit     the captured-robot attacker (exhaustive search of a tree)
#   view      swarmctl view's decisions: the state folded from samples, replay, homography, origins, client bounds
#   receipt   job receipts: robots' signed performance records, assembled and checked against the customer's tree
add_subdirectory(util)
add_subdirectory(crypto)
add_subdirectory(trust)
add_subdirectory(merkle)
add_subdirectory(mission)
add_subdirectory(metrics)
add_subdirectory(world)
add_subdirectory(sync)
add_subdirectory(robot)
add_subdirectory(lockstep)
add_subdirectory(adversary)
add_subdirectory(sim)
add_subdirectory(profile)
add_subdirectory(audit)
add_subdirectory(view)
add_subdirectory(receipt)
