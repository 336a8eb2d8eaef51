#!/usr/bin/env bash
# README's main-job command: sets up, builds, and runs the main job: a
# simulated swarm of 16 robots (16 swarmd processes and the sim-bridge, over
# DDS on loopback) builds the paper's 16-wall maze.
# Extra arguments go to `swarmctl run` (e.g. --mission missions/foraging-8.json --robots 8).
set -euo pipefail
cd "$(dirname "$0")/.."
# Only the three programs the main job runs: the test command builds the rest.
bash tools/build.sh --target swarmctl --target swarmd --target sim-bridge
exec build/bin/swarmctl run --mission missions/maze.json --robots 16 --seed 1 "$@"
